"""`Model.eval` over 1e5 and 1e6 states against the Rust loop and against SymPy's
`lambdify` of the same `M` and `f` (PyDy's derivation, scripts/pydy_maarco.py), and the
package's import time: the figures of BENCHMARKS.md, "Python", in one run.

    pip install ./bindings/python sympy pydy scipy     # a release build of the package
    cargo build --release -p maarco-sim --example eval_batch
    python bindings/python/bench/bench_eval.py [--sizes 100000 1000000] [--reps 5]

Every figure is the best of `--reps` repetitions, in ns per state. The states: q uniform
in [-0.5, 0.5], u in [-0.4, 0.4] (the Rust example makes the same distribution), the
default parameters, T2 = 10 N, the other inputs at their defaults. `Model.eval`
allocates its outputs (M, f, qdot) on every call, as the Rust loop does; with the inputs
shared, `M` is one matrix (a broadcast view in Python, one entry in Rust). Both run on
the automatic number of threads and on one (`threads=1`, the example's last argument).
SymPy's
`lambdify` (modules="numpy", cse=True) gets the states as arrays, one per coordinate
and speed, and the inputs and parameters as numbers: NumPy evaluates each operation over
all states at once. Without SymPy and PyDy that column is left out; `--lambdify-max N`
limits its sizes (its memory grows with N).
"""

import argparse
import pathlib
import re
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[3]


def best(f, reps):
    t = []
    for _ in range(reps):
        start = time.perf_counter()
        f()
        t.append(time.perf_counter() - start)
    return min(t)


def states(n, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.5, 0.5, (n, 6)), rng.uniform(-0.4, 0.4, (n, 6))


def import_time(reps):
    """Seconds of `import maarco` in a fresh interpreter (best of reps)."""
    code = "import time; t = time.perf_counter(); import maarco; print(time.perf_counter() - t)"
    out = []
    for _ in range(reps):
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
        out.append(float(r.stdout))
    numpy_code = "import time; t = time.perf_counter(); import numpy; print(time.perf_counter() - t)"
    np_t = min(
        float(subprocess.run([sys.executable, "-c", numpy_code], capture_output=True, text=True, check=True).stdout)
        for _ in range(reps)
    )
    return min(out), np_t


def rust_loop(n, reps, varying, threads):
    exe = ROOT / "target" / "release" / "examples" / "eval_batch"
    if not exe.exists():
        return None
    mode = "varying" if varying else "shared"
    r = subprocess.run(
        [str(exe), str(n), str(reps), mode, str(threads)], capture_output=True, text=True, check=True
    )
    return float(re.search(r"([0-9.]+) ns per state", r.stdout).group(1))


def lambdified():
    """SymPy's lambdify of PyDy's M and f for MAARCO, and how to call it on states."""
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import sympy as sp

        import pydy_maarco as pm
    except ImportError as e:
        print(f"(no SymPy/PyDy column: {e})")
        return None
    t0 = time.perf_counter()
    Mmat, fvec, _qdot, q_s, u_s, r_s, p_s, _ = pm.derive()
    # A flat list out (no array built of entries that are numbers and arrays: M depends on
    # no state, so NumPy computes it once per call; f at every state).
    f = sp.lambdify([q_s, u_s, r_s, p_s], list(Mmat) + list(fvec), modules="numpy", cse=True)
    print(f"(PyDy derivation and lambdify: {time.perf_counter() - t0:.1f} s)")
    params = pm.default_params()
    p = [params[n] for n in pm.PARAM_NAMES]
    r = [10.0 if n == "T2" else 0.0 for n in pm.INPUT_NAMES]
    for k, n in enumerate(pm.INPUT_NAMES):
        if n in ("theta_A", "theta_C"):
            r[k] = np.pi / 2
        if n in ("B2", "B5"):
            r[k] = 0.0

    def call(q, u, inputs=None):
        if inputs is None:
            return f(list(q.T), list(u.T), r, p)
        return f(list(q.T), list(u.T), [inputs[n] for n in pm.INPUT_NAMES], p)

    return call


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[100_000, 1_000_000])
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--lambdify-max", type=int, default=1_000_000)
    a = ap.parse_args()

    imp, imp_np = import_time(a.reps)
    print(f"import maarco: {imp * 1e3:.1f} ms (of which numpy alone: {imp_np * 1e3:.1f} ms)")
    import maarco

    m = maarco.Model("maarco")
    lam = lambdified()
    print(
        f"{'N':>9} {'Model.eval':>11} {'(1 thread)':>11} {'Rust loop':>10} {'(1 thread)':>11} "
        f"{'ratio':>6} {'lambdify':>10} {'speed-up':>9}   (ns per state)"
    )
    for varying in [False, True]:
        print("inputs per state (M at every state):" if varying else "inputs shared (M once):")
        for n in a.sizes:
            q, u = states(n)
            inputs = {"T2": 10.0}
            if varying:
                rng = np.random.default_rng(7)
                inputs = {
                    d["name"]: (10.0 if d["name"] == "T2" else d["default"]) + rng.uniform(-0.05, 0.05, n)
                    for d in m.input_details
                }
            ours = best(lambda: m.eval(q, u, inputs=inputs), a.reps) / n * 1e9
            ours1 = best(lambda: m.eval(q, u, inputs=inputs, threads=1), a.reps) / n * 1e9
            rust = rust_loop(n, a.reps, varying, 0)
            rust1 = rust_loop(n, a.reps, varying, 1)
            sym = None
            if lam is not None and n <= a.lambdify_max:
                arg = inputs if varying else None
                sym = best(lambda: lam(q, u, arg), max(1, min(a.reps, 3))) / n * 1e9
            ratio = f"{ours / rust:6.2f}" if rust else "     -"
            nan = float("nan")
            print(
                f"{n:>9} {ours:>11.1f} {ours1:>11.1f} {rust if rust else nan:>10.1f} "
                f"{rust1 if rust1 else nan:>11.1f} {ratio} "
                f"{sym if sym else nan:>10.1f} {(sym / ours) if sym else nan:>8.1f}x"
            )
    if lam is not None:
        # The two agree (lambdify's f against ours at a few of the states).
        q, u = states(5, seed=3)
        mine = m.eval(q, u, inputs={"T2": 10.0})
        out = lam(q, u)
        f_sym = np.array([np.broadcast_to(x, (5,)) for x in out[36:42]], dtype=float).T
        print(f"(check: |f_lambdify - f_ours| <= {np.max(np.abs(f_sym - mine['f'])):.1e})")


if __name__ == "__main__":
    main()
