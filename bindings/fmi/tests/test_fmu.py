"""The FMUs of `cargo xtask fmu` checked by importers we did not write: FMPy (validation,
Model Exchange with its CVode, Co-Simulation, the low-level API) and a C program that
loads the binary with dlopen (importer.c). `cargo xtask test` runs this file with

    MAARCO_FMUS          the FMUs, separated by ':'
    MAARCO_CLI           the `maarco` binary (its `paper` runs are the reference)
    MAARCO_PAPER_REFERENCE  the independent reference's program for the same cases
                         (tests/examples/paper_reference.rs: its own equations, inputs and
                         integrator at 1e-12; nothing generated)
    MAARCO_FMU_IMPORTER  the compiled importer.c
    MAARCO_FMU_WORK      a scratch directory

Every expected number comes from running `maarco paper` or the reference here, never from
a copy.
"""

import csv
import math
import os
import random
import shutil
import subprocess
import zipfile
import xml.etree.ElementTree as ET
from ctypes import byref, c_size_t

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Model, FMU3Slave, fmi3Boolean, fmi3Float64, fmi3ValueReference
from fmpy.validation import validate_fmu

FMUS = [p for p in os.environ.get("MAARCO_FMUS", "").split(":") if p]
CLI = os.environ.get("MAARCO_CLI", "maarco")
IMPORTER = os.environ.get("MAARCO_FMU_IMPORTER")
REFERENCE = os.environ.get("MAARCO_PAPER_REFERENCE")
WORK = os.environ.get("MAARCO_FMU_WORK", "/tmp/maarco-fmu-work")

# The paper's cases: the scenario files `maarco paper` embeds and runs.
SCENARIOS = os.path.join(os.path.dirname(__file__), "..", "..", "..", "runtime", "cli", "scenarios")
CASES = sorted(f[:-5] for f in os.listdir(SCENARIOS) if f.endswith(".toml"))

# What the comparisons with `maarco paper` found, printed at the end (BENCHMARKS.md).
FINDINGS = []


def model_of(path):
    return os.path.splitext(os.path.basename(path))[0]


@pytest.fixture(scope="session")
def fmus():
    assert FMUS, "MAARCO_FMUS names no FMU"
    return {model_of(p): p for p in FMUS}


@pytest.fixture(scope="session")
def extracted(fmus):
    """Each FMU unzipped once, with its model description."""
    out = {}
    for name, path in fmus.items():
        d = os.path.join(WORK, "unzipped", name)
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
        with zipfile.ZipFile(path) as z:
            z.extractall(d)
        out[name] = (d, read_model_description(path, validate=True))
    return out


def paper_rows(model, case):
    """`maarco paper --model MODEL`'s rows of `case`, as dicts of floats (run once per model)."""
    d = os.path.join(WORK, "paper", model)
    if not os.path.exists(os.path.join(d, case + ".csv")):
        shutil.rmtree(d, ignore_errors=True)
        subprocess.run([CLI, "paper", "--model", model, "--out", d], check=True, capture_output=True)
    with open(os.path.join(d, case + ".csv")) as f:
        lines = [l for l in f if not l.startswith("#")]
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(lines)]


def reference_rows(model, case):
    """The independent reference's rows of `case` (its program run once for all)."""
    assert REFERENCE and os.path.exists(REFERENCE), "MAARCO_PAPER_REFERENCE names no program"
    d = os.path.join(WORK, "reference")
    if not os.path.exists(os.path.join(d, model, case + ".csv")):
        shutil.rmtree(d, ignore_errors=True)
        subprocess.run([REFERENCE, d], check=True, capture_output=True)
    with open(os.path.join(d, model, case + ".csv")) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def dcm_from_euler(phi, theta, psi):
    """C = Rx(phi) Ry(theta) Rz(psi) of docs/model.md (written out here, independently)."""
    def rx(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])

    def ry(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])

    def rz(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])

    return rx(phi) @ ry(theta) @ rz(psi)


def dcm_from_quaternion(w, x, y, z):
    """C = R[C]O of the quaternion (rotation R -> O, scalar first), normalized."""
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    rot = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
    return rot.T


def start_values(md, first):
    """The FMU's start values for a paper case: its inputs and initial state, read from the
    first row of the CLI's CSV by the FMU's own variable names."""
    names = {v.name: v for v in md.modelVariables}
    sv = {}
    for v in md.modelVariables:
        if v.causality == "input":
            sv[v.name] = first[v.name]
    for n in ["x", "y", "z", "u1", "u2", "u3", "u4", "u5", "u6"]:
        sv[n] = first[n]
    for n in ["phi", "theta", "psi"]:
        assert n + "_0" in names
        sv[n + "_0"] = first[n]
    return sv


# ---- validation -----------------------------------------------------------------------

def test_every_vehicle_model_has_an_fmu(fmus):
    listed = subprocess.run([CLI, "models"], check=True, capture_output=True, text=True).stdout
    for name in fmus:
        assert name in listed
    assert {"maarco", "maarco_strip", "maarco_kirchhoff"} <= set(fmus)


@pytest.mark.parametrize("index", range(2))
def test_fmpy_validates(fmus, index):
    path = sorted(fmus.values())[index]
    problems = validate_fmu(path)
    assert problems == [], problems


def test_model_description(extracted):
    for name, (d, md) in extracted.items():
        assert md.fmiVersion == "3.0"
        assert md.modelExchange.modelIdentifier == name
        assert md.coSimulation.modelIdentifier == name
        root = ET.parse(os.path.join(d, "modelDescription.xml")).getroot()
        for kind in ["ModelExchange", "CoSimulation"]:
            flags = root.find(kind).attrib
            for flag in ["providesDirectionalDerivatives", "providesAdjointDerivatives",
                         "canGetAndSetFMUState", "canSerializeFMUState"]:
                assert flags[flag] == "true", (kind, flag)
        assert root.find("CoSimulation").attrib["canHandleVariableCommunicationStepSize"] == "true"
        assert os.path.exists(os.path.join(d, "binaries", "x86_64-linux", name + ".so"))
        outputs = [u.variable.name for u in md.outputs]
        assert outputs == ["x", "y", "z", "phi", "theta", "psi",
                           "u1", "u2", "u3", "u4", "u5", "u6", "kinetic_energy"]
        assert md.numberOfContinuousStates == 13
        states = [u.variable.derivative.name for u in md.derivatives]
        assert states == ["x", "y", "z", "qw", "qx", "qy", "qz",
                          "u1", "u2", "u3", "u4", "u5", "u6"]
        # Every parameter and input of `maarco models`, with its unit.
        listed = subprocess.run([CLI, "models"], check=True, capture_output=True, text=True).stdout
        for v in md.modelVariables:
            if v.causality in ("parameter", "input") and not v.name.endswith("_0"):
                assert v.name in listed, v.name
                assert v.start is not None


# ---- the six paper cases ----------------------------------------------------------------

def compare(md, result, rows, label):
    """Largest differences of position, attitude matrix and kinetic energy against the
    rows (the CLI's or the reference's), at their times."""
    t = result["time"]
    pos_err = att_err = ke_err = 0.0
    for r in rows:
        k = int(np.argmin(np.abs(t - r["t"])))
        assert abs(t[k] - r["t"]) < 1e-9, (label, r["t"], t[k])
        for n in "xyz":
            pos_err = max(pos_err, abs(result[n][k] - r[n]))
        c_fmu = dcm_from_euler(result["phi"][k], result["theta"][k], result["psi"][k])
        c_cli = dcm_from_quaternion(r["qw"], r["qx"], r["qy"], r["qz"])
        att_err = max(att_err, float(np.max(np.abs(c_fmu - c_cli))))
        ke_err = max(ke_err, abs(result["kinetic_energy"][k] - r["kinetic_energy"]))
    FINDINGS.append(f"{label}: position {pos_err:.2e} m, attitude {att_err:.2e}, energy {ke_err:.2e} J")
    return pos_err, att_err, ke_err


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("kind", ["ModelExchange", "CoSimulation"])
@pytest.mark.parametrize("model", ["maarco", "maarco_strip"])
def test_paper_case(fmus, extracted, model, case, kind):
    rows = paper_rows(model, case)
    _, md = extracted[model]
    duration = rows[-1]["t"]
    dt = rows[1]["t"] - rows[0]["t"]
    # No tolerance given: FMPy takes the FMU's <DefaultExperiment tolerance>, for its
    # CVode (Model Exchange) and for our integrator (Co-Simulation).
    extra = {"solver": "CVode"} if kind == "ModelExchange" else {}
    result = simulate_fmu(
        fmus[model],
        validate=True,
        fmi_type=kind,
        start_time=0.0,
        stop_time=duration,
        output_interval=dt,
        start_values=start_values(md, rows[0]),
        output=["x", "y", "z", "phi", "theta", "psi", "kinetic_energy"],
        **extra,
    )
    pos, att, ke = compare(md, result, rows, f"{model} {case} {kind}")
    assert pos <= 1e-6, f"position off by {pos} m"
    assert att <= 1e-6, f"attitude matrix off by {att}"
    assert ke <= 1e-6 * (1 + max(abs(r["kinetic_energy"]) for r in rows))
    # And against the independent reference (its own inputs for the case, its own
    # integrator at 1e-12): the same bound, from a run that shares nothing with ours.
    ref = reference_rows(model, case)
    assert len(ref) == len(rows)
    pos, att, ke = compare(md, result, ref, f"{model} {case} {kind} vs the reference")
    assert pos <= 1e-6, f"position off the reference by {pos} m"
    assert att <= 1e-6, f"attitude matrix off the reference by {att}"
    assert ke <= 1e-6 * (1 + max(abs(r["kinetic_energy"]) for r in ref))


def test_six_cases():
    assert len(CASES) == 6 and "pitch_sliding_mass" in CASES, CASES


def test_the_pitch_case_passes_ninety_degrees():
    """The comparison above would be empty if the pitch case stayed away from vertical."""
    rows = paper_rows("maarco", "pitch_sliding_mass")
    assert max(abs(r["theta"]) for r in rows) > math.pi / 2 - 0.05


# ---- low level: one instance driven by hand -------------------------------------------

class Instance:
    """An FMPy instance of an FMU with its log collected."""

    def __init__(self, extracted, model, kind="me", logging=True, token=None):
        d, md = extracted[model]
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.log = []

        def log(env, status, category, message):
            self.log.append((status, category.decode(), message.decode()))

        self.callback = log
        cls = FMU3Model if kind == "me" else FMU3Slave
        self.fmu = cls(guid=token or md.instantiationToken, unzipDirectory=d,
                       modelIdentifier=model, instanceName=f"test-{kind}")
        self.fmu.instantiate(loggingOn=logging, logMessage=log)

    def set(self, **values):
        self.fmu.setFloat64([self.vr[k] for k in values], list(values.values()))

    def get(self, *names):
        return self.fmu.getFloat64([self.vr[n] for n in names])

    def errors(self):
        return [m for s, _, m in self.log if s == 3]

    def free(self):
        self.fmu.freeInstance()


def me_at(extracted, model, inputs=None):
    """A Model Exchange instance in Continuous-Time Mode."""
    i = Instance(extracted, model)
    if inputs:
        i.set(**inputs)
    i.fmu.enterInitializationMode()
    i.fmu.exitInitializationMode()
    i.fmu.updateDiscreteStates()
    i.fmu.enterContinuousTimeMode()
    return i


def a_point(md, seed):
    """A moving, tilted state in a current with the arms and masses off centre."""
    rng = random.Random(seed)
    inputs = {"T2": 6.0, "T5": 2.5, "B2": 5.5, "B5": 4.2, "x_p": 0.03, "x_p_d": 0.1,
              "y_p": -0.02, "theta_A": 1.35, "theta_C": 1.8, "theta_C_d": -0.3,
              "vF_x": 0.15, "vF_y": -0.1, "vF_z": 0.05, "aF_x": 0.02}
    q = np.array([rng.uniform(-1, 1) for _ in range(4)])
    q /= np.linalg.norm(q)
    x = [rng.uniform(-1, 1) for _ in range(3)] + list(q) + [rng.uniform(-0.4, 0.4) for _ in range(6)]
    return inputs, x


def states(i, x=None):
    n = 13
    if x is not None:
        arr = (fmi3Float64 * n)(*x)
        i.fmu.setContinuousStates(arr, n)
    return n


def derivatives(i):
    d = (fmi3Float64 * 13)()
    i.fmu.getContinuousStateDerivatives(d, 13)
    return np.array(d)


@pytest.mark.parametrize("model", ["maarco", "maarco_strip", "maarco_kirchhoff"])
def test_directional_derivatives_are_the_central_differences(extracted, model):
    _, md = extracted[model]
    inputs, x = a_point(md, 7)
    i = me_at(extracted, model, inputs)
    states(i, x)
    state_vrs = [u.variable.derivative.valueReference for u in md.derivatives]
    der_vrs = [u.variable.valueReference for u in md.derivatives]
    out_vrs = [u.variable.valueReference for u in md.outputs]
    input_vrs = [v.valueReference for v in md.modelVariables if v.causality == "input"]
    unknowns = out_vrs + der_vrs
    deps = {u.variable.valueReference: {d.valueReference for d in u.dependencies}
            for u in list(md.outputs) + list(md.derivatives)}

    def unknown_values():
        return np.array(i.fmu.getFloat64(out_vrs) + list(derivatives(i)))

    worst = 0.0
    for j, known in enumerate(state_vrs + input_vrs):
        exact = np.array(i.fmu.getDirectionalDerivative(unknowns, [known], [1.0]))
        if j < 13:
            h = 1e-6
            xp, xm = list(x), list(x)
            xp[j] += h
            xm[j] -= h
            states(i, xp)
            fp = unknown_values()
            states(i, xm)
            fm = unknown_values()
            states(i, x)
        else:
            name = [v.name for v in md.modelVariables if v.valueReference == known][0]
            base = inputs.get(name, i.get(name)[0])
            h = 1e-6 * max(1.0, abs(base))
            i.set(**{name: base + h})
            fp = unknown_values()
            i.set(**{name: base - h})
            fm = unknown_values()
            i.set(**{name: base})
        fd = (fp - fm) / (2 * h)
        err = np.abs(exact - fd) / np.maximum(1.0, np.abs(exact))
        worst = max(worst, float(err.max()))
        assert err.max() <= 1e-6, (known, unknowns[int(err.argmax())], exact[err.argmax()], fd[err.argmax()])
        # The model structure: a known that is not listed has no effect at all.
        for u, e, f in zip(unknowns, exact, fd):
            if known not in deps[u]:
                assert e == 0.0 and abs(f) <= 1e-9, (u, known, e, f)
    FINDINGS.append(f"{model}: directional derivatives against central differences, worst {worst:.2e}")
    # The adjoint is the transpose.
    seed = [0.3 * (k + 1) for k in range(len(unknowns))]
    knowns = state_vrs + input_vrs
    adj = np.array(i.fmu.getAdjointDerivative(unknowns, knowns, seed, nSensitivity=len(knowns)))
    cols = np.array([i.fmu.getDirectionalDerivative(unknowns, [k], [1.0]) for k in knowns]).T
    assert np.allclose(adj, np.array(seed) @ cols, rtol=1e-12, atol=1e-12)
    # A seed is linear: two knowns at once is the sum.
    both = np.array(i.fmu.getDirectionalDerivative(unknowns, knowns[:2], [2.0, -0.5]))
    assert np.allclose(both, 2.0 * cols[:, 0] - 0.5 * cols[:, 1], rtol=1e-12, atol=1e-12)
    i.free()


def test_initialization_mode_derivatives(extracted):
    """In Initialization Mode the initial angles are knowns: through the initial quaternion."""
    model = "maarco"
    _, md = extracted[model]
    inputs, _ = a_point(md, 3)
    i = Instance(extracted, model)
    i.set(**inputs, u1=0.2, u5=-0.1, phi_0=0.3, theta_0=1.2, psi_0=-0.7)
    i.fmu.enterInitializationMode()
    unknowns = [u.variable.valueReference for u in md.initialUnknowns]
    for name in ["phi_0", "theta_0", "psi_0", "u1", "x_p"]:
        exact = np.array(i.fmu.getDirectionalDerivative(unknowns, [i.vr[name]], [1.0]))
        base = i.get(name)[0]
        h = 1e-6
        i.set(**{name: base + h})
        fp = np.array(i.fmu.getFloat64(unknowns))
        i.set(**{name: base - h})
        fm = np.array(i.fmu.getFloat64(unknowns))
        i.set(**{name: base})
        fd = (fp - fm) / (2 * h)
        err = np.abs(exact - fd) / np.maximum(1.0, np.abs(exact))
        assert err.max() <= 1e-6, (name, unknowns[int(err.argmax())], exact[err.argmax()], fd[err.argmax()])
    i.free()


def test_the_state_passes_pitch_ninety_degrees(extracted):
    """At theta = 90 degrees exactly the state derivative and its Jacobian are finite; only
    the Euler-angle outputs have no derivative, and say so."""
    i = me_at(extracted, "maarco", {"T2": 10.0, "T5": 10.0})
    s = math.sqrt(0.5)
    states(i, [0, 0, 0, s, 0, s, 0, 0.3, 0, 0, 0, 0.2, 0])
    d = derivatives(i)
    assert np.all(np.isfinite(d))
    theta = i.get("theta")[0]
    assert abs(abs(theta) - math.pi / 2) < 1e-7
    der_vrs = [u.variable.valueReference for u in i.md.derivatives]
    for k in [u.variable.derivative.valueReference for u in i.md.derivatives]:
        assert np.all(np.isfinite(i.fmu.getDirectionalDerivative(der_vrs, [k], [1.0])))
    with pytest.raises(FMICallException):
        i.fmu.getDirectionalDerivative([i.vr["theta"]], [i.vr["qw"]], [1.0])
    assert "gimbal lock" in i.errors()[-1]
    i.free()


# ---- Co-Simulation: steps, tolerance, FMU states --------------------------------------

def cs_instance(extracted, model, sv, tolerance=None):
    i = Instance(extracted, model, kind="cs")
    i.set(**sv)
    i.fmu.enterInitializationMode(tolerance=tolerance)
    i.fmu.exitInitializationMode()
    return i


def test_variable_steps_and_fmu_states(extracted):
    model, case = "maarco", "pitch_sliding_mass"
    rows = paper_rows(model, case)
    _, md = extracted[model]
    i = cs_instance(extracted, model, start_values(md, rows[0]))
    rng = random.Random(1)
    t, end = 0.0, rows[-1]["t"]
    saved = None
    while t < end - 1e-12:
        h = min(rng.choice([0.001, 0.013, 0.05, 0.2, 0.7]), end - t)
        *_, last = i.fmu.doStep(t, h)
        assert abs(last - (t + h)) < 1e-12
        t = last
        if saved is None and t > end / 2:
            saved = i.fmu.getFMUState()
            t_saved = t
            serial = i.fmu.serializeFMUState(saved)
    final = i.get("x", "y", "z", "phi", "theta", "psi")
    err = max(abs(final[k] - rows[-1][n]) for k, n in enumerate("xyz"))
    assert err <= 1e-6, err
    FINDINGS.append(f"{model} {case} Co-Simulation with random steps: final position {err:.2e} m")

    def rerun(state):
        i.fmu.setFMUState(state)
        tt = t_saved
        rng2 = random.Random(2)
        while tt < end - 1e-12:
            h = min(rng2.choice([0.01, 0.3]), end - tt)
            *_, tt = i.fmu.doStep(tt, h)
        return i.get("x", "y", "z", "u1")

    a = rerun(saved)
    b = rerun(saved)
    assert a == b, "the same steps from the same saved state give the same numbers"
    # A serialized state has everything but the integrator's memory: it starts afresh.
    c = rerun(i.fmu.deserializeFMUState(serial))
    assert max(abs(x - y) for x, y in zip(a, c)) <= 1e-8, (a, c)
    i.fmu.freeFMUState(saved)
    i.free()


def test_small_steps_cost_what_one_run_costs(extracted):
    """The integration goes on across communication points while the inputs stay: 1 ms
    steps cost about what one 20 s step does; a changed input restarts it, and is felt."""
    model = "maarco"
    rows = paper_rows(model, "forward_thrust")
    _, md = extracted[model]

    def run(h, change_at=None):
        i = cs_instance(extracted, model, start_values(md, rows[0]))
        t = 0.0
        while t < 2.0 - 1e-12:
            if change_at is not None and abs(t - change_at) < 1e-9:
                i.set(T2=0.0)
            *_, t = i.fmu.doStep(t, min(h, 2.0 - t))
        ev = sum(int(m.split(", ")[-1].split()[0]) for s, c, m in i.log if "evaluations" in m)
        x = i.get("x", "u1")
        i.free()
        return ev, x

    one, x_one = run(2.0)
    small, x_small = run(0.001)
    # Going on costs an Adams step (2 evaluations) per 1 ms; restarting at order one
    # cost about 18 per step.
    assert small < 3 * 2000, (one, small)
    assert abs(x_one[0] - x_small[0]) < 1e-8
    _, x_changed = run(0.001, change_at=1.0)
    assert x_changed[1] < x_small[1] - 1e-3, "the thrust cut at t = 1 slows the rover"
    FINDINGS.append(f"Co-Simulation evaluations over 2 s: one step {one}, 1 ms steps {small}")


def test_the_importers_tolerance_reaches_the_integrator(extracted):
    model, case = "maarco", "roll_sliding_mass"
    rows = paper_rows(model, case)
    _, md = extracted[model]
    results = {}
    for tol in [1e-4, 1e-10]:
        i = cs_instance(extracted, model, start_values(md, rows[0]), tolerance=tol)
        said = [m for s, c, m in i.log if c == "logEvents" and "rtol = " in m]
        assert said and float(said[0].split("rtol = ")[1].split(",")[0]) == tol, said
        t = 0.0
        while t < rows[-1]["t"] - 1e-12:
            *_, t = i.fmu.doStep(t, 0.5)
        steps = [m for s, c, m in i.log if "evaluations" in m]
        evaluations = sum(int(m.split(", ")[-1].split()[0]) for m in steps)
        err = max(abs(i.get(n)[0] - rows[-1][n]) for n in "xyz")
        results[tol] = (evaluations, err)
        i.free()
    assert results[1e-10][0] > 2 * results[1e-4][0], results
    assert results[1e-10][1] < results[1e-4][1], results
    FINDINGS.append(f"tolerance 1e-4 vs 1e-10: evaluations and final error {results}")


# ---- bad calls: fmi3Error and a message, never a crash -------------------------------------

def expect_error(i, call, *words):
    before = len(i.errors())
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == 3, e.value
    new = i.errors()[before:]
    assert new, "no message logged"
    for w in words:
        assert w in new[-1], (w, new[-1])


def test_bad_calls_are_errors_with_messages(extracted):
    model = "maarco"
    i = Instance(extracted, model)
    vr = i.vr
    expect_error(i, lambda: i.fmu.getFloat64([99999]), "unknown value reference 99999")
    expect_error(i, lambda: i.set(d1=-1.0), "d1", "positive")
    expect_error(i, lambda: i.set(T2=float("nan")), "T2", "not a finite number")
    expect_error(i, lambda: i.set(qw=0.5), "qw", "calculated", "phi_0")
    expect_error(i, lambda: i.set(kinetic_energy=1.0), "calculated")
    expect_error(i, lambda: i.set(time=1.0), "independent")
    expect_error(i, lambda: i.fmu.exitInitializationMode(), "not allowed in the Instantiated state")
    expect_error(i, lambda: i.fmu.enterContinuousTimeMode(), "not allowed")
    expect_error(i, lambda: i.fmu.fmi3GetFloat32(i.fmu.component, (fmi3ValueReference * 1)(vr["x"]), 1, None, 0), "no Float32")
    expect_error(i, lambda: i.fmu.fmi3GetFloat64(i.fmu.component, (fmi3ValueReference * 1)(vr["x"]), 1, None, 1), "values is NULL")
    expect_error(i, lambda: i.fmu.fmi3GetFloat64(i.fmu.component, (fmi3ValueReference * 2)(vr["x"], vr["y"]), 2, (fmi3Float64 * 1)(), 1), "nValues")
    # A derived parameter is set, then derived again with NaN.
    i.set(b=0.3)
    assert i.get("b")[0] == 0.3
    i.set(b=float("nan"))
    assert abs(i.get("b")[0] - i.get("a")[0] * 2) < 1e-15
    i.fmu.enterInitializationMode()
    i.fmu.exitInitializationMode()
    expect_error(i, lambda: i.set(rho=1000.0), "parameter rho", "Event Mode")
    expect_error(i, lambda: i.fmu.getDirectionalDerivative([vr["der(u1)"]], [vr["rho"]], [1.0]), "not provided", "rho")
    expect_error(i, lambda: i.fmu.getDirectionalDerivative([vr["T2"]], [vr["x"]], [1.0]), "not an unknown")
    flags = [fmi3Boolean() for _ in range(3)]
    last = fmi3Float64()
    expect_error(i, lambda: i.fmu.fmi3DoStep(i.fmu.component, 0.0, 0.1, True, *map(byref, flags), byref(last)), "Co-Simulation function")
    expect_error(i, lambda: i.fmu.fmi3DoStep(i.fmu.component, 0.0, 0.1, True, None, None, None, None), "eventHandlingNeeded is NULL")
    expect_error(i, lambda: i.fmu.setFMUState(None), "FMUState is NULL")
    expect_error(i, lambda: i.fmu.deserializeFMUState(b"not a state"), "not a serialized state")
    i.fmu.enterContinuousTimeMode()
    expect_error(i, lambda: i.fmu.setContinuousStates((fmi3Float64 * 13)(*([float("inf")] + [0.0] * 12)), 13), "x", "not a finite number")
    zero = [0.0] * 13
    states(i, zero)
    expect_error(i, lambda: derivatives(i), "quaternion is zero")
    # After all that, the instance still works: reset and run.
    i.fmu.reset()
    i.fmu.enterInitializationMode()
    i.fmu.exitInitializationMode()
    assert i.get("x") == [0.0]
    i.free()


def test_a_derived_parameter_follows_its_formula_unless_set(extracted):
    """m2 = pi/4 rho d2^2 l2. An importer that writes every parameter's start value back
    (the description's m2 is its value at the defaults) leaves it derived; another value
    sets it; NaN derives it again."""
    i = Instance(extracted, "maarco")
    start = {v.name: float(v.start) for v in i.md.modelVariables if v.causality == "parameter"}
    rho = start["rho"] * 1.025
    i.set(rho=rho)
    derived = start["m2"] * rho / start["rho"]
    assert abs(i.get("m2")[0] - derived) <= 1e-15 * derived
    i.set(m2=start["m2"])
    assert abs(i.get("m2")[0] - derived) <= 1e-15 * derived
    i.set(m2=1.5)
    assert i.get("m2")[0] == 1.5
    i.fmu.enterInitializationMode()
    i.fmu.exitInitializationMode()
    assert i.get("m2")[0] == 1.5
    i.free()
    i = Instance(extracted, "maarco")
    i.set(rho=rho, m2=1.5)
    i.set(m2=float("nan"))
    i.fmu.enterInitializationMode()
    i.fmu.exitInitializationMode()
    assert abs(i.get("m2")[0] - derived) <= 1e-15 * derived
    i.free()


def test_an_indefinite_mass_matrix_is_an_error_naming_it(extracted):
    i = Instance(extracted, "maarco", kind="cs")
    i.set(m_px=1e20, m_rov=1e-20, x_p=0.02)
    i.fmu.enterInitializationMode()
    expect_error(i, lambda: i.fmu.exitInitializationMode(), "not positive definite", "x_p = 0.02", "m_rov")
    i.free()
    # The same inputs reached in the middle of a run: the step fails, and says why.
    i = Instance(extracted, "maarco", kind="cs")
    i.set(m_px=1e20, m_rov=1e-20, x_p=0.0)
    i.fmu.enterInitializationMode()
    try:
        i.fmu.exitInitializationMode()
    except FMICallException:
        pytest.skip("M is already indefinite at x_p = 0 with these parameters")
    i.fmu.doStep(0.0, 0.1)
    i.set(x_p=0.02)
    expect_error(i, lambda: i.fmu.doStep(0.1, 0.1), "not positive definite")
    i.free()


def test_a_foreign_token_is_refused_with_a_message(extracted):
    with pytest.raises(Exception):
        Instance(extracted, "maarco", token="{00000000-0000-0000-0000-000000000000}")
    # The other model's token through this binary works: the token chooses the model.
    _, other = extracted["maarco_strip"]
    i = Instance(extracted, "maarco", token=other.instantiationToken)
    i.free()


def test_logging_off_means_no_messages(extracted):
    i = Instance(extracted, "maarco", logging=False)
    with pytest.raises(FMICallException):
        i.fmu.getFloat64([99999])
    assert i.log == []
    i.fmu.setDebugLogging(True, ["logStatusError"])
    with pytest.raises(FMICallException):
        i.fmu.getFloat64([99999])
    assert len(i.log) == 1 and i.log[0][1] == "logStatusError"
    with pytest.raises(FMICallException):
        i.fmu.setDebugLogging(True, ["logNothing"])
    i.free()


def test_variable_dependencies_at_run_time_match_the_description(extracted):
    from fmpy.fmi3 import fmi3DependencyKind
    _, md = extracted["maarco"]
    i = me_at(extracted, "maarco")
    for u in list(md.outputs) + list(md.derivatives):
        vr = u.variable.valueReference
        n = c_size_t()
        i.fmu.fmi3GetNumberOfVariableDependencies(i.fmu.component, vr, n)
        k = n.value
        deps = (fmi3ValueReference * k)()
        e1, e2 = (c_size_t * k)(), (c_size_t * k)()
        kinds = (fmi3DependencyKind * k)()
        i.fmu.fmi3GetVariableDependencies(i.fmu.component, vr, e1, deps, e2, kinds, k)
        assert sorted(deps) == sorted(d.valueReference for d in u.dependencies)
    i.free()


# ---- the second importer: a C program ------------------------------------------------------

def test_the_c_importer(extracted):
    assert IMPORTER and os.path.exists(IMPORTER), "MAARCO_FMU_IMPORTER names no program"
    model = "maarco"
    d, md = extracted[model]
    rows = paper_rows(model, "forward_thrust")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    first, last = rows[0], rows[-1]
    inputs = [f"{v.valueReference}={first[v.name]!r}" for v in md.modelVariables if v.causality == "input"]
    args = [IMPORTER, os.path.join(d, "binaries", "x86_64-linux", model + ".so"), md.instantiationToken,
            repr(last["t"]), str(vr["x"]), str(vr["y"]), str(vr["z"]), str(vr["der(x)"]), str(vr["u1"]),
            repr(last["x"]), repr(last["y"]), repr(last["z"])] + inputs
    p = subprocess.run(args, capture_output=True, text=True)
    print(p.stdout)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "C importer: all checks passed" in p.stdout
    FINDINGS.extend(l for l in p.stdout.splitlines() if "largest difference" in l)


def test_zzz_findings():
    """Print what the comparisons found (pytest -s shows it; the xtask prints it)."""
    with open(os.path.join(WORK, "findings.txt"), "w") as f:
        f.write("\n".join(FINDINGS) + "\n")
