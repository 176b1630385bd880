"""Bad input is a `maarco.InputError` (a ValueError) whose message and `key` name what is
wrong and where, never a crash."""

import math

import numpy as np
import pytest

import maarco

Q = np.zeros(6)
U = np.array([0.2, 0, 0, 0, 0, 0])


def raises(key, *words):
    """A context that expects an InputError with this key and these words."""

    class Check:
        def __enter__(self):
            self.ctx = pytest.raises(maarco.InputError)
            self.info = self.ctx.__enter__()
            return self

        def __exit__(self, *exc):
            handled = self.ctx.__exit__(*exc)
            e = self.info.value
            assert isinstance(e, ValueError)
            assert e.key == key, (e.key, str(e))
            for w in words:
                assert w in str(e), (w, str(e))
            return handled

    return Check()


def test_models_by_name():
    with raises("model", "maarco_wide", "maarco, maarco_strip"):
        maarco.Model("maarco_wide")


def test_parameters_name_their_key_and_domain():
    m = maarco.Model()
    with raises("params.rho", "params.rho", "positive", "-1.0"):
        m.eval(Q, U, params={"rho": -1.0})
    with raises("params.m_px", "non-negative"):
        m.eval(Q, U, params={"m_px": -0.1})
    with raises("params.rho", "NaN"):
        m.eval(Q, U, params={"rho": math.nan})
    with raises("params.rhoo", "no parameter rhoo", "did you mean rho?"):
        m.eval(Q, U, params={"rhoo": 1000.0})
    # A derived parameter outside its domain is reported at the given one it comes from.
    with raises("params.d1", "derived", "m1"):
        m.eval(Q, U, params={"d1": 1e-320})
    with raises("params.rho", "a number, or an (N,) array"):
        m.eval(Q, U, params={"rho": "heavy"})
    with raises("params.rho", "shape"):
        m.eval(Q, U, params={"rho": np.ones((2, 2))})
    with raises("params", "dict"):
        m.eval(Q, U, params=[("rho", 1000.0)])


def test_states_and_inputs():
    m = maarco.Model()
    with raises("q", "6 numbers", "(5,)"):
        m.eval(np.zeros(5), U)
    with raises("u", "(N, 6)"):
        m.eval(Q, np.zeros((3, 7)))
    bad = Q.copy()
    bad[3] = math.inf
    with raises("q[3]", "phi", "inf"):
        m.eval(bad, U)
    with raises("inputs.T2", "NaN"):
        m.eval(Q, U, inputs={"T2": math.nan})
    with raises("inputs.T7", "no input T7"):
        m.eval(Q, U, inputs={"T7": 1.0})
    with raises("inputs.vF", "3 numbers"):
        m.eval(Q, U, inputs={"vF": [1.0, 2.0]})
    with raises("inputs.vF_x", "twice"):
        m.eval(Q, U, inputs={"vF": [1.0, 2.0, 3.0], "vF_x": 1.0})


def test_a_batch_names_the_point_and_its_lengths():
    m = maarco.Model()
    q = np.zeros((4, 6))
    q[2, 1] = math.nan
    with raises("q[1]", "point 2") as c:
        m.eval(q, U)
    assert c.info.value.point == 2
    rho = np.array([1000.0, 1000.0, 1000.0, -5.0])
    with raises("params.rho", "point 3", "positive"):
        m.eval(np.zeros((4, 6)), U, params={"rho": rho})
    with raises("inputs.T2", "3 points", "q has 4"):
        m.eval(np.zeros((4, 6)), U, inputs={"T2": np.zeros(3)})


def test_an_indefinite_mass_matrix_names_the_parameters():
    m = maarco.Model()
    with raises("params.m_rov", "positive definite", "x_p = 0.02", "m_px"):
        m.eval(Q, U, params={"m_px": 1e20, "m_rov": 1e-20}, inputs={"x_p": 0.02})
