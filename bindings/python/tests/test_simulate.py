"""`maarco.simulate` against `maarco simulate`'s CSV, the controller in the loop (the
hold is exact: inputs change only at the samples), its exceptions, and `linearize` and
`trim` against the CLI's JSON."""

import json
import math

import numpy as np
import pytest

import maarco

SCENARIOS = "runtime/cli/scenarios"

GUSTY = """
name = "gusty"
duration = 3.0
output_interval = 0.1
[initial]
u = [0.3, 0, 0, 0, 0, 0.05]
[params]
m_px = 0.6
[inputs]
T2 = { step = [[0, 4], [1.05, 6]] }
T5 = 5
B2 = 4.905
B5 = 4.905
x_p = { smooth = [[0, 0], [2, -0.02]] }
vF = [0, { table = [[0, 0], [1.5, 0.1], [2.5, 0]] }, 0]
"""


def read_csv(path):
    """The CSV's columns by header name, every number as the f64 it prints."""
    lines = [l for l in path.read_text().splitlines() if not l.startswith("#")]
    names = lines[0].split(",")
    rows = [[float(x) for x in l.split(",")] for l in lines[1:]]
    return {n: np.array([r[i] for r in rows]) for i, n in enumerate(names)}


def bits(a):
    """The bytes of an array (float64, or complex128 for eigenvalues)."""
    a = np.asarray(a)
    dtype = np.complex128 if np.iscomplexobj(a) else np.float64
    return np.ascontiguousarray(a, dtype=dtype).tobytes()


@pytest.mark.parametrize(
    "source", ["yaw_thrust.toml", "pitch_sliding_mass.toml", "gusty"]
)
def test_simulate_is_maarco_simulate_bit_for_bit(source, root, cli, tmp_path):
    if source == "gusty":
        path = tmp_path / "gusty.toml"
        path.write_text(GUSTY)
    else:
        path = root / SCENARIOS / source
    cli("simulate", path, "--out", tmp_path / "out", "--quiet")
    want = read_csv(tmp_path / "out" / (path.stem + ".csv"))
    got = maarco.simulate(path)
    assert list(got) == list(want), "the CSV header's columns, in order"
    for name in want:
        assert bits(got[name]) == bits(want[name]), name
    # The same from the TOML text and from a str path.
    text = maarco.simulate(path.read_text())
    assert bits(text["x"]) == bits(want["x"])
    assert bits(maarco.simulate(str(path))["psi"]) == bits(want["psi"])


def test_model_override_and_euler(root, cli, tmp_path):
    path = root / SCENARIOS / "forward_thrust.toml"
    strip = maarco.simulate(path, model="maarco_strip")
    point = maarco.simulate(path)
    assert strip["u1"][-1] != point["u1"][-1]
    assert strip["u1"][-1] == pytest.approx(point["u1"][-1], rel=0.2)
    # Surge along a principal axis: the Kirchhoff variant moves as maarco at first
    # (docs/kirchhoff.md), before Munk's moment turns it.
    kirchhoff = maarco.simulate(path, model="maarco_kirchhoff")
    assert kirchhoff["t"][40] == 2.0
    assert kirchhoff["u1"][40] == pytest.approx(point["u1"][40], rel=1e-6)
    assert max(abs(x) for x in kirchhoff["theta"]) > 1.0 > max(abs(x) for x in point["theta"])


def test_a_constant_controller_is_the_scenario(root):
    """A controller that holds what the scenario has (constant inputs) changes nothing but
    the integrator's restarts: the same motion to the integration's tolerance."""
    path = root / SCENARIOS / "yaw_thrust.toml"
    free = maarco.simulate(path)
    held = maarco.simulate(
        path, controller=lambda t, s: {"T2": 10.0, "T5": 5.0}, control_interval=0.5
    )
    assert bits(held["t"]) == bits(free["t"])
    for name in ["x", "y", "psi", "u1", "u6"]:
        scale = np.max(np.abs(free[name]))
        assert np.max(np.abs(held[name] - free[name])) < 1e-6 * (1 + scale), name


def test_the_hold_is_exact(root):
    """Inputs change only at the samples k * interval, and hold their value between."""
    calls = []

    def controller(t, state):
        calls.append((t, state))
        return {"T2": 3.0 + 10.0 * t, "B2": 4.905 + math.sin(t)}

    dt = 0.3
    out = maarco.simulate(GUSTY, controller=controller, control_interval=dt)
    times = [c[0] for c in calls]
    assert times == [k * dt for k in range(len(times))]
    assert times[-1] < 3.0 <= times[-1] + dt + 1e-12
    # Every row shows the value of the last sample at or before it.
    for t, t2, b2 in zip(out["t"], out["T2"], out["B2"]):
        k = max(i for i, s in enumerate(times) if s <= t)
        assert t2 == 3.0 + 10.0 * times[k], t
        assert b2 == 4.905 + math.sin(times[k]), t
    # Inputs the controller leaves alone follow the scenario (its step at 1.05 s).
    assert out["T5"][0] == 5.0
    assert out["vF_y"][20] == pytest.approx(0.1 * 0.5 / 1.0)
    # The state a call sees is the row's at that time.
    for t, state in calls:
        i = np.flatnonzero(np.isclose(out["t"], t, atol=0, rtol=0))
        if len(i):
            row = i[0]
            assert list(state["q"]) == [out[n][row] for n in ["x", "y", "z", "phi", "theta", "psi"]]
            assert list(state["u"]) == [out[f"u{j}"][row] for j in range(1, 7)]
            assert list(state["quaternion"]) == [out[n][row] for n in ["qw", "qx", "qy", "qz"]]
    # state["inputs"] are the scenario's own, not the held ones.
    assert calls[0][1]["inputs"]["T2"] == 4.0
    assert calls[-1][1]["inputs"]["T2"] == 6.0


def test_a_held_prescribed_motion_has_zero_rate():
    out = maarco.simulate(GUSTY, controller=lambda t, s: {"x_p": -0.01}, control_interval=0.5)
    assert set(out["x_p"]) == {-0.01}
    assert set(out["x_p_d"]) == {0.0} and set(out["x_p_dd"]) == {0.0}


def test_a_controller_exception_propagates_with_the_rows_so_far():
    class Boom(Exception):
        pass

    def controller(t, state):
        if t >= 1.0:
            raise Boom("sensor lost")
        return {"T2": 2.0}

    with pytest.raises(Boom) as info:
        maarco.simulate(GUSTY, controller=controller, control_interval=0.25)
    e = info.value
    assert e.t == 1.0
    part = e.partial
    assert list(part["t"]) == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9])
    assert part["t"][-1] < 1.0 and set(part["T2"]) == {2.0}


def test_bad_controller_outputs_and_arguments():
    with pytest.raises(maarco.InputError) as info:
        maarco.simulate(GUSTY, controller=lambda t, s: {"T7": 1.0})
    assert info.value.key == "controller.T7" and "T7" in str(info.value)
    assert info.value.t == 0.0 and len(info.value.partial["t"]) == 0
    with pytest.raises(maarco.InputError) as info:
        maarco.simulate(GUSTY, controller=lambda t, s: {"T2": float("nan")})
    assert info.value.key == "controller.T2" and "finite" in str(info.value)
    with pytest.raises(maarco.InputError) as info:
        maarco.simulate(GUSTY, controller=lambda t, s: [1.0])
    assert "dict" in str(info.value)
    for bad in [0.0, -1.0, math.inf, 1e-12]:
        with pytest.raises(maarco.InputError) as info:
            maarco.simulate(GUSTY, controller=lambda t, s: None, control_interval=bad)
        assert info.value.key == "control_interval"
    with pytest.raises(maarco.InputError):
        maarco.simulate(GUSTY, controller=42)


def test_bad_scenarios_name_file_line_and_key(tmp_path):
    with pytest.raises(maarco.InputError) as info:
        maarco.simulate("duration = 5\n[inputs]\nT2 = 'fast'\n")
    e = info.value
    assert e.key == "inputs.T2" and e.line == 3 and e.file == "<string>", str(e)
    with pytest.raises(maarco.InputError) as info:
        maarco.simulate("duration = 5\n[params]\nrho = -3\n")
    assert info.value.key == "params.rho" and "positive" in str(info.value)
    missing = tmp_path / "nope.toml"
    with pytest.raises(maarco.InputError) as info:
        maarco.simulate(missing)
    assert "nope.toml" in str(info.value)
    with pytest.raises(maarco.InputError):
        maarco.simulate("duration = 5", model="maarco_wide")


def test_an_integration_failure_carries_the_rows(tmp_path):
    text = GUSTY.replace('output_interval = 0.1', 'output_interval = 0.1\nmax_steps = 5')
    with pytest.raises(maarco.SimulationError) as info:
        maarco.simulate(text)
    e = info.value
    assert "max_steps" in str(e) and e.t is not None
    assert 0 < len(e.partial["t"]) < 31


@pytest.mark.parametrize("at", [0.0, 1.5])
def test_linearize_is_maarco_linearize(at, root, cli, tmp_path):
    path = tmp_path / "gusty.toml"
    path.write_text(GUSTY)
    out = tmp_path / "lin.json"
    cli("linearize", path, "--at", at, "--out", out)
    want = json.loads(out.read_text())
    got = maarco.linearize(path, at=at)
    assert bits(got["A"]) == bits(want["local"]["A"])
    assert bits(got["B"]) == bits(want["local"]["B"])
    assert bits(got["euler"]["A"]) == bits(want["euler"]["A"])
    assert got["state_names"] == want["local"]["states"]
    assert got["input_names"] == want["inputs"] == maarco.Model().inputs
    assert bits(got["q"]) == bits(want["q"]) and bits(got["u"]) == bits(want["u"])
    ev = np.array([complex(a, b) for a, b in want["modes"]["eigenvalues"]])
    assert bits(got["eigenvalues"]) == bits(ev)
    assert got["modes"]["list"] == want["modes"]["list"]


def test_trim_is_maarco_trim(root, cli, tmp_path):
    path = root / SCENARIOS / "forward_thrust.toml"
    out = tmp_path / "trim.json"
    cli("trim", path, "--out", out)
    want = json.loads(out.read_text())
    got = maarco.trim(path)
    assert bits(got["trim"]["u"]) == bits(want["trim"]["u"])
    assert bits(got["u"]) == bits(want["u"])
    assert got["trim"]["iterations"] == want["trim"]["iterations"]
    assert bits(got["A"]) == bits(want["local"]["A"])
    assert got["u"][0] > 0.1, "cruising ahead"
    with pytest.raises(maarco.InputError) as info:
        maarco.linearize(path, at=99.0)
    assert info.value.key == "at"
