#!/usr/bin/env python3
"""The anchor of `maarco sweep`'s benchmark: the same sweep driven from Python,
SciPy's `solve_ivp` on PyDy's generated right-hand side, timed over a few runs and
extrapolated; and, as it goes, an independent re-integration of those runs.

It reads a sweep's `runs.parquet` (pyarrow), takes its first N runs' swept values (the
forward-thrust coefficients sweep, runtime/cli/scenarios/sweeps/
forward_thrust_coefficients.toml: only coefficients are swept, so no derived parameter
changes), builds PyDy's right-hand side of the same model (`scripts/pydy_maarco.py`
derives M, f and q' with `KanesMethod`, independently of our generator;
`pydy.codegen.ode_function_generators.generate_ode_function`, generator `cython` by
default, the fastest PyDy offers), and integrates each run over the scenario's 20 s with
`solve_ivp` (LSODA: Adams and BDF, as close as SciPy comes to our Adams; the scenario's
rtol and atol; the output grid of 0.05 s as `t_eval`). It prints the time per run and
that time times the sweep's runs, and how far each run's end state lies from the
sweep's `final_*` (relative to the state's scale). The derivation and code generation
are timed apart and not counted per run.

    cargo build --release -p maarco-cli --bin maarco
    target/release/maarco sweep runtime/cli/scenarios/sweeps/forward_thrust_coefficients.toml --out /tmp/fwd-sweep
    python3 scripts/sweep_anchor.py /tmp/fwd-sweep/runs.parquet --runs 100

Needs: `pip install numpy scipy sympy pydy cython pyarrow` and a C compiler (Cython).
Run by hand, never by the tests or CI.
"""

import argparse
import json
import math
import pathlib
import sys
import time

import numpy as np
import pyarrow.parquet as pq
from scipy.integrate import solve_ivp

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import pydy_maarco as pm  # noqa: E402

# The forward-thrust case's constant inputs (runtime/cli/scenarios/forward_thrust.toml);
# every other input 0.
INPUTS = {"T2": 10.0, "T5": 10.0, "B2": 4.905, "B5": 4.905,
          "theta_A": math.pi / 2, "theta_C": math.pi / 2}  # fmt: skip
DURATION, INTERVAL, RTOL, ATOL = 20.0, 0.05, 3e-9, 3e-12
# Parameters whose change would move a derived one (b, a, the masses): not handled here.
FEEDS_DERIVED = {"rho"} | {f"d{k}" for k in range(1, 7)} | {f"l{k}" for k in range(1, 7)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs_parquet", help="a sweep's runs.parquet")
    ap.add_argument("--runs", type=int, default=100, help="runs integrated and timed")
    ap.add_argument("--method", default="LSODA", help="solve_ivp's method")
    ap.add_argument("--generator", default="cython", help="PyDy's generator (cython, lambdify)")
    a = ap.parse_args()

    table = pq.read_table(a.runs_parquet)
    meta = json.loads(table.schema.metadata[b"maarco.sweep"])
    swept = [s["name"] for s in meta["swept"]]
    bad = [n for n in swept if n in FEEDS_DERIVED or n not in pm.PARAM_NAMES]
    if bad:
        sys.exit(f"{a.runs_parquet}: sweeps {bad}: this anchor handles swept coefficients only")
    rows = table.slice(0, a.runs).to_pydict()
    n = len(rows["run"])

    t0 = time.perf_counter()
    Mmat, fvec, qdot, q_s, u_s, r_s, p_s, _ = pm.derive()
    t_derive = time.perf_counter() - t0
    from pydy.codegen.ode_function_generators import generate_ode_function

    t0 = time.perf_counter()
    rhs = generate_ode_function(fvec, q_s, u_s, p_s, mass_matrix=Mmat,
                                coordinate_derivatives=qdot, specifieds=r_s,
                                generator=a.generator)  # fmt: skip
    t_gen = time.perf_counter() - t0
    print(f"PyDy: KanesMethod {t_derive:.1f} s, generate_ode_function ({a.generator}) {t_gen:.1f} s")

    r = np.array([INPUTS.get(name, 0.0) for name in pm.INPUT_NAMES])
    grid = np.linspace(0.0, DURATION, round(DURATION / INTERVAL) + 1)
    # At rest PyDy's drag is 0/0 (docs/model.md's formula as written; our generator adds
    # the smallest double to |dv|^2): the runs start at u1 = 1e-9 m/s, which moves the end
    # state by about 1e-9 m.
    x0 = np.zeros(12)
    x0[6] = 1e-9
    final = ["x", "y", "z", "phi", "theta", "psi", "u1", "u2", "u3", "u4", "u5", "u6"]
    worst, evals = 0.0, 0
    t0 = time.perf_counter()
    for k in range(n):
        p = pm.default_params()
        for name in swept:
            p[name] = rows[name][k]
        pv = np.array([p[name] for name in pm.PARAM_NAMES])
        sol = solve_ivp(lambda t, x: rhs(x, t, r, pv), (0.0, DURATION), x0, method=a.method,
                        t_eval=grid, rtol=RTOL, atol=ATOL)  # fmt: skip
        if not sol.success:
            sys.exit(f"run {rows['run'][k]}: solve_ivp failed: {sol.message}")
        evals += sol.nfev
        end = sol.y[:, -1]
        ours = np.array([rows[f"final_{s}"][k] for s in final])
        if not np.all(np.isfinite(end)):
            sys.exit(f"run {rows['run'][k]}: solve_ivp's end state is not finite: {end}")
        scale = max(1.0, float(np.max(np.abs(ours))))
        worst = max(worst, float(np.max(np.abs(end - ours))) / scale)
    per_run = (time.perf_counter() - t0) / n
    total = meta["total_runs"]
    print(f"solve_ivp ({a.method}, rtol {RTOL}, atol {ATOL}) on PyDy's rhs: {n} runs, "
          f"{per_run * 1e3:.1f} ms per run ({evals / n:.0f} rhs calls), "
          f"{total} runs extrapolated: {per_run * total:.0f} s on one core")  # fmt: skip
    print(f"end states against the sweep's final_*: worst difference {worst:.2e} "
          "(relative to max(1, |state|))")
    return 0 if worst < 1e-6 else 1


if __name__ == "__main__":
    sys.exit(main())
