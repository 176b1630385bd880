"""`Model.eval` against `maarco eval`: the same numbers bit for bit, at one point and in
batches (states, inputs and parameters per point), Jacobians included; the metadata
against `maarco models`."""

import numpy as np
import pytest

import maarco

MODELS = maarco.models()


def bits(a):
    """The bytes of a float64 array: equal bytes are equal numbers, -0.0 and NaN too."""
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).tobytes()


def random_points(model, n, seed):
    """n points: states, every scalar input moved, a few parameters off their defaults
    (within the physical range, so M stays positive definite)."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-0.5, 0.5, (n, 6))
    u = rng.uniform(-0.4, 0.4, (n, 6))
    inputs = {}
    for d in model.input_details:
        if d["input"] in model.configuration_inputs and d["index"] == 0:
            inputs[d["name"]] = d["default"] + rng.uniform(-0.05, 0.05, n)
        else:
            inputs[d["name"]] = d["default"] + rng.uniform(-2.0, 2.0, n)
    params = {
        "rho": rng.uniform(990.0, 1030.0, n),
        "m_px": rng.uniform(0.3, 0.8, n),
        "Cdn": rng.uniform(1.0, 1.4, n),
    }
    return q, u, inputs, params


def cases(model, q, u, inputs, params):
    """The points as `maarco eval` cases (vector inputs by their own name there)."""
    out = []
    vectors = {d["input"] for d in model.input_details if d["kind"] == "vector"}
    for i in range(len(q)):
        ins = {
            name: float(v[i])
            for name, v in inputs.items()
            if not any(name.startswith(vec + "_") for vec in vectors)
        }
        for vec in vectors:
            ins[vec] = [float(inputs[f"{vec}_{c}"][i]) for c in "xyz"]
        out.append(
            {
                "model": model.name,
                "q": q[i].tolist(),
                "u": u[i].tolist(),
                "inputs": ins,
                "params": {k: float(v[i]) for k, v in params.items()},
            }
        )
    return out


@pytest.mark.parametrize("name", MODELS)
def test_a_batch_is_maarco_eval_bit_for_bit(name, cli_eval):
    model = maarco.Model(name)
    q, u, inputs, params = random_points(model, 25, seed=1)
    got = model.eval(q, u, inputs=inputs, params=params, jacobians=True)
    want = cli_eval(cases(model, q, u, inputs, params), jacobians=True)
    assert got["M"].shape == (25, 6, 6) and got["f"].shape == (25, 6)
    for key in ["M", "f", "qdot", "df_dq", "df_du", "dqdot_dq", "dqdot_du"]:
        assert bits(got[key]) == bits([w[key] for w in want]), key
    assert list(got["df_dinputs"]) == model.inputs
    for s in model.inputs:
        assert bits(got["df_dinputs"][s]) == bits([w["df_dinputs"][s] for w in want]), s
    assert list(got["dM_dinputs"]) == model.configuration_inputs
    for z in model.configuration_inputs:
        assert bits(got["dM_dinputs"][z]) == bits([w["dM_dinputs"][z] for w in want]), z


@pytest.mark.parametrize("name", MODELS)
def test_one_point_has_no_leading_axis_and_is_maarco_eval(name, cli_eval):
    model = maarco.Model(name)
    q, u, inputs, params = random_points(model, 3, seed=2)
    want = cli_eval(cases(model, q, u, inputs, params), jacobians=True)
    for i in range(3):
        got = model.eval(
            q[i],
            list(u[i]),
            inputs={k: float(v[i]) for k, v in inputs.items()},
            params={k: v[i] for k, v in params.items()},
            jacobians=True,
        )
        assert got["M"].shape == (6, 6) and got["qdot"].shape == (6,)
        assert got["df_dinputs"]["T2"].shape == (6,)
        for key in ["M", "f", "qdot", "df_du"]:
            assert bits(got[key]) == bits(want[i][key]), (i, key)


def test_shared_arguments_and_defaults():
    model = maarco.Model()
    q = np.zeros(6)
    u = np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0])
    # One batched argument sets N; the others are shared by every point.
    thrust = np.array([0.0, 5.0, 10.0])
    got = model.eval(q, u, inputs={"T2": thrust})
    assert got["f"].shape == (3, 6)
    for i, t in enumerate(thrust):
        one = model.eval(q, u, inputs={"T2": float(t)})
        assert bits(got["f"][i]) == bits(one["f"])
    # A vector input by its own name equals its components by theirs.
    a = model.eval(q, u, inputs={"vF": [0.1, -0.2, 0.05]})
    b = model.eval(q, u, inputs={"vF_x": 0.1, "vF_y": -0.2, "vF_z": 0.05})
    assert bits(a["f"]) == bits(b["f"])
    # Left out: every default. A derived parameter follows the given ones.
    d = model.eval(q, u)
    rho = {p["name"]: p for p in model.params}["rho"]["default"]
    assert bits(d["f"]) == bits(model.eval(q, u, params={"rho": rho})["f"])
    heavier = model.eval(q, u, params={"rho": 1.1 * rho})
    assert heavier["M"][0, 0] > d["M"][0, 0], "the masses follow rho through their formulas"
    # Lists, tuples and integer arrays are accepted as float64.
    e = model.eval([0, 0, 0, 0, 0, 0], (0.2, 0, 0, 0, 0, 0))
    assert bits(e["f"]) == bits(d["f"])


def test_metadata_is_maarco_models(cli):
    text = cli("models")
    for name in MODELS:
        model = maarco.Model(name)
        assert model.name == name
        section = text.split(f"model {name}:")[1].split("\nmodel ")[0]
        rows = [line.split() for line in section.splitlines()]
        listed = [r[0] for r in rows if len(r) > 3 and r[0] in {p["name"] for p in model.params}]
        assert listed == [p["name"] for p in model.params]
        for p in model.params:
            row = next(r for r in rows if r and r[0] == p["name"])
            assert row[1] == p["unit"] and row[2] == p["domain"], p
            assert (p["formula"] is not None) == p["derived"]
            assert (p["default"] is None) == p["derived"]
        assert model.coordinates == ["x", "y", "z", "phi", "theta", "psi"]
        assert model.speeds == [f"u{i}" for i in range(1, 7)]
        assert model.inputs[:4] == ["T2", "T5", "B2", "B5"]
        assert model.inputs[-3:] == ["aF_x", "aF_y", "aF_z"]
        assert "x_p_dd" in model.inputs
        assert [d["name"] for d in model.input_details] == model.inputs


def test_the_interpreter_is_released_during_a_batch():
    import threading
    import time

    model = maarco.Model()
    q = np.zeros((200_000, 6))
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    time.sleep(0.01)
    start = time.perf_counter()
    model.eval(q, q)
    end = time.perf_counter()
    done.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # With the interpreter held for the whole call, the other thread could not run.
    assert end - start < 0.02 or len(during) >= 2, (end - start, len(during))
