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


def test_a_shared_m_is_one_matrix_broadcast(cli_eval):
    """Parameters and configuration inputs shared: `M` and `dM_dinputs` are one matrix
    seen at every point (read-only, stride 0), the numbers `maarco eval` gives at each;
    `copy_m=True` gives N writable copies of the same bits."""
    model = maarco.Model()
    q, u, _, _ = random_points(model, 12, seed=4)
    inputs = {"T2": np.linspace(0.0, 12.0, 12), "vF_x": np.linspace(-0.2, 0.2, 12), "x_p": 0.01}
    got = model.eval(q, u, inputs=inputs, jacobians=True)
    m = got["M"]
    assert m.shape == (12, 6, 6) and m.strides[0] == 0 and not m.flags.writeable
    with pytest.raises(ValueError):
        m[0, 0, 0] = 1.0
    dm = got["dM_dinputs"]["x_p"]
    assert dm.shape == (12, 6, 6) and dm.strides[0] == 0
    ins = {
        d["name"]: np.broadcast_to(inputs.get(d["name"], d["default"]), (12,))
        for d in model.input_details
    }
    want = cli_eval(cases(model, q, u, ins, {}), jacobians=True)
    assert bits(m) == bits([w["M"] for w in want])
    assert bits(dm) == bits([w["dM_dinputs"]["x_p"] for w in want])
    assert bits(got["f"]) == bits([w["f"] for w in want])
    # NumPy's own idiom works on the view: u' at every point.
    udot = np.linalg.solve(m, got["f"][..., None])[..., 0]
    assert np.allclose(np.einsum("nij,nj->ni", m, udot), got["f"], rtol=1e-12, atol=1e-9)
    copied = model.eval(q, u, inputs=inputs, jacobians=True, copy_m=True)
    c = copied["M"]
    assert c.flags.writeable and c.flags.c_contiguous and bits(c) == bits(m)
    assert copied["dM_dinputs"]["x_p"].flags.writeable
    assert bits(copied["dM_dinputs"]["x_p"]) == bits(dm)
    # A configuration input per point: M per point, a plain array.
    moving = model.eval(q, u, inputs={"x_p": np.linspace(0.0, 0.02, 12)})
    assert moving["M"].strides[0] != 0 and moving["M"].flags.writeable


def test_threads_change_no_bit():
    """Any number of threads (the keyword, the environment variable) gives the same bits;
    the failing point reported is the lowest one, whichever thread found it."""
    import os
    import subprocess
    import sys

    model = maarco.Model()
    q, u, inputs, params = random_points(model, 300, seed=5)
    one = model.eval(q, u, inputs=inputs, params=params, jacobians=True, threads=1)
    for t in [2, 3, 8, 0, None]:
        many = model.eval(q, u, inputs=inputs, params=params, jacobians=True, threads=t)
        for key in ["M", "f", "qdot", "df_dq", "dqdot_du"]:
            assert bits(many[key]) == bits(one[key]), (t, key)
        for s in model.inputs:
            assert bits(many["df_dinputs"][s]) == bits(one["df_dinputs"][s]), (t, s)
    bad = q.copy()
    bad[250, 3] = np.nan
    bad[40, 1] = np.inf
    bad[41, 0] = np.nan
    for t in [1, 4]:
        with pytest.raises(maarco.InputError) as e:
            model.eval(bad, u, inputs=inputs, threads=t)
        assert e.value.point == 40 and e.value.key == "q[1]", (t, str(e.value))
    with pytest.raises(maarco.InputError) as e:
        model.eval(q, u, threads=-2)
    assert e.value.key == "threads" and "0 for automatic" in str(e.value)
    # The environment variable, read by each call (in a child: the variable is global).
    code = (
        "import maarco, numpy as np\n"
        "try:\n"
        "    maarco.Model().eval(np.zeros((3, 6)), np.zeros(6))\n"
        "except maarco.InputError as e:\n"
        "    print(e.key)\n"
        "print(maarco.Model().eval(np.zeros((3, 6)), np.zeros(6), threads=2)['f'].shape)\n"
    )
    env = dict(os.environ, MAARCO_THREADS="many")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.stdout.split() == ["MAARCO_THREADS", "(3,", "6)"], (out.stdout, out.stderr)


def test_any_layout_of_the_states_is_read():
    """C-order float64 arrays are read in place; other orders, strides and types are
    converted: the same bits."""
    model = maarco.Model()
    q, u, inputs, _ = random_points(model, 20, seed=6)
    want = model.eval(q, u, inputs=inputs)
    fortran = model.eval(np.asfortranarray(q), u[::1], inputs=inputs)
    strided = np.repeat(q, 2, axis=0)[::2]
    as_f32 = model.eval(q.astype(np.float32), u, inputs=inputs)
    view = model.eval(strided, u, inputs={k: np.repeat(v, 2)[::2] for k, v in inputs.items()})
    for got in [fortran, view]:
        assert bits(got["f"]) == bits(want["f"]) and bits(got["qdot"]) == bits(want["qdot"])
    q32 = q.astype(np.float32).astype(np.float64)
    assert bits(as_f32["f"]) == bits(model.eval(q32, u, inputs=inputs)["f"])
