#!/usr/bin/env python3
"""Reference runs of Hairer's DOPRI5 (as SciPy runs it) that pin maarco-ode's DOPRI5.

SciPy's `scipy.integrate.ode(f).set_integrator('dopri5', ...)` calls Hairer's `dopri5.f`
(version of April 25, 1996): up to SciPy 1.16 the Fortran compiled into SciPy, from 1.17
(the version the data file was made with, 1.17.1) SciPy's mechanical C translation of it
(`scipy/integrate/_dop`, pull request 21683). Beware that SciPy 1.17.1's DOP853
(`set_integrator('dop853')`) does not reproduce a gfortran build of `dop853.f` (125
accepted steps against 93 on the Kepler orbit at rtol 1e-9), which is why DOP853 is
pinned to the Fortran (scripts/fortran/). This script runs DOPRI5 on fixed problems
and writes, for each run, the counters (accepted steps, all rejected steps, function
evaluations), the end time of every accepted step and the final state, all floats in
shortest round-trip form, to the file the test `runtime/ode/tests/pinned_dopri5.rs` reads:

    python3 -m venv venv && venv/bin/pip install scipy numpy
    venv/bin/python scripts/dopri5_reference.py > runtime/ode/tests/data/dopri5_scipy.txt

Options, the same for every run: scalar rtol and atol (ITOL = 0); Hairer's defaults
(safety 0.9, step ratio between 0.2 and 10, beta 0.04: SciPy passes beta = 0, which
DOPRI5 reads as its default 0.04); automatic initial step (first_step = 0: HINIT);
max_step = 1e300 (no limit; SciPy's default 0 would make DOPRI5 take HMAX = t_end - t0);
nsteps = 10**6; one run starts with a given first step instead. SciPy gives no dense output for DOPRI5 (its wrapper calls SOLOUT with
IOUT = 1, so CONTD5 has no coefficients); the step end times are what it gives.

DOPRI5 counts as rejected (IWORK(20)) only rejections after the first accepted step;
the file gives all of them, IWORK(18) - IWORK(19) (attempted minus accepted steps), which
is what maarco-ode counts. DOPRI5 counts two evaluations for its start (IWORK(17)) even
when the first step is given and HINIT's evaluation is not made.
"""

import math
import sys

import numpy as np
import scipy
from scipy.integrate import ode

ECC = 0.5  # Kepler orbit's eccentricity, as in runtime/ode/src/common.rs's fixtures


def kepler(_t, y):
    r3 = (y[0] * y[0] + y[1] * y[1]) ** 1.5
    return [y[2], y[3], -y[0] / r3, -y[1] / r3]


KEPLER0 = [1.0 - ECC, 0.0, 0.0, math.sqrt((1.0 + ECC) / (1.0 - ECC))]

# The restricted three-body problem of Hairer's own DOPRI5 driver (dr_dop5.f): the
# Arenstorf orbit, one period.
MU = 0.012277471
MUP = 1.0 - MU


def arenstorf(_t, y):
    # Squares as products (x ** 2 is pow(x, 2), which may round differently): the
    # arithmetic of the Rust test's right-hand side, operation for operation.
    a, b = y[0] + MU, y[0] - MUP
    d1 = (a * a + y[1] * y[1]) ** 1.5
    d2 = (b * b + y[1] * y[1]) ** 1.5
    return [
        y[2],
        y[3],
        y[0] + 2.0 * y[3] - MUP * (y[0] + MU) / d1 - MU * (y[0] - MUP) / d2,
        y[1] - 2.0 * y[2] - MUP * y[1] / d1 - MU * y[1] / d2,
    ]


ARENSTORF0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224]
ARENSTORF_END = 17.0652165601579625588917206249


def forced(t, y):
    """A damped oscillator driven by a sine: a time-dependent right-hand side."""
    return [y[1], -4.0 * y[0] - 0.3 * y[1] + math.sin(1.7 * t)]


# name, f, y0, t_end, rtol, atol, first step (0: HINIT).
CASES = [
    ("kepler_1e-6", kepler, KEPLER0, 6.0 * math.pi, 1e-6, 1e-9, 0.0),
    ("kepler_1e-9", kepler, KEPLER0, 6.0 * math.pi, 1e-9, 1e-12, 0.0),
    # A first step 10^4 times too long: its errors are so large that the step-size
    # factor's lower bound (h / 5 per rejection) is what shrinks it.
    ("kepler_first_step_2", kepler, KEPLER0, 6.0 * math.pi, 1e-10, 1e-13, 2.0),
    ("arenstorf_1e-7", arenstorf, ARENSTORF0, ARENSTORF_END, 1e-7, 1e-7, 0.0),
    ("forced_200s_1e-8", forced, [0.5, 0.0], 200.0, 1e-8, 1e-11, 0.0),
]


def run(f, y0, t_end, rtol, atol, first_step):
    steps = []
    r = ode(f).set_integrator(
        "dopri5",
        rtol=rtol,
        atol=atol,
        nsteps=10**6,
        max_step=1e300,
        first_step=first_step,
        safety=0.9,
        ifactor=10.0,
        dfactor=0.2,
        beta=0.0,
    )
    r.set_solout(lambda t, _y: steps.append(t))
    r.set_initial_value(y0, 0.0)
    y = r.integrate(t_end)
    if not r.successful():
        sys.exit(f"DOPRI5 failed: return code {r.get_return_code()}")
    iw = r._integrator.iwork
    nfcn, nstep, naccpt = int(iw[16]), int(iw[17]), int(iw[18])
    # SOLOUT is called at the start too (NR = 1): drop that one.
    assert steps[0] == 0.0 and len(steps) == naccpt + 1, (len(steps), naccpt)
    return naccpt, nstep - naccpt, nfcn, steps[1:], list(y)


def main():
    print(f"# Hairer's DOPRI5 through SciPy {scipy.__version__} (NumPy {np.__version__}),")
    print("# made by scripts/dopri5_reference.py; options in its docstring.")
    for name, f, y0, t_end, rtol, atol, first_step in CASES:
        acc, rej, nfcn, steps, y = run(f, y0, t_end, rtol, atol, first_step)
        print(f"case {name}")
        print(f"tolerances {rtol!r} {atol!r}")
        print(f"first_step {first_step!r}")
        print(f"t_end {t_end!r}")
        print(f"counts {acc} {rej} {nfcn}")
        print("final " + " ".join(repr(float(v)) for v in y))
        print("steps " + " ".join(repr(float(t)) for t in steps))


if __name__ == "__main__":
    main()
