"""The six paper cases through the FMU in FMPy (Model Exchange with FMPy's CVode, and
Co-Simulation with our integrator), timed against `maarco simulate` of the same scenario
files, and compared with `maarco paper`'s rows. Prints a Markdown table (BENCHMARKS.md,
"FMUs").

    cargo build --release -p maarco-cli && cargo xtask fmu
    target/python-venv/bin/python scripts/fmu_paper.py [--model maarco] [--runs 5]

(`target/python-venv` is the virtualenv `cargo xtask test` makes; any Python with
`pip install fmpy==0.3.32` will do.) Each time is the median of `--runs` runs: for the
CLI the whole `maarco simulate -q` process (integration, CSV, figures, HTML report);
for FMPy the `simulate_fmu` call in this process on the FMU already unzipped (its
default tolerance, the FMU's `<DefaultExperiment tolerance>`).
"""

import argparse
import csv
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile

import numpy as np
from fmpy import read_model_description, simulate_fmu

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The scenario files `maarco paper` embeds and runs.
CASES = sorted(f[:-5] for f in os.listdir(os.path.join(ROOT, "runtime/cli/scenarios"))
               if f.endswith(".toml"))


def rows_of(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(lines)]


def dcm(phi, theta, psi):
    c1, s1, c2, s2, c3, s3 = (math.cos(phi), math.sin(phi), math.cos(theta),
                              math.sin(theta), math.cos(psi), math.sin(psi))
    rx = np.array([[1, 0, 0], [0, c1, s1], [0, -s1, c1]])
    ry = np.array([[c2, 0, -s2], [0, 1, 0], [s2, 0, c2]])
    rz = np.array([[c3, s3, 0], [-s3, c3, 0], [0, 0, 1]])
    return rx @ ry @ rz


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="maarco")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--maarco", default=os.path.join(ROOT, "target/release/maarco"))
    ap.add_argument("--fmu", default=None)
    a = ap.parse_args()
    fmu = a.fmu or os.path.join(ROOT, "target/fmu", a.model + ".fmu")
    for p in [a.maarco, fmu]:
        if not os.path.exists(p):
            sys.exit(f"{p} is missing: cargo build --release -p maarco-cli && cargo xtask fmu")
    work = tempfile.mkdtemp(prefix="fmu-paper-")
    try:
        unzipped = os.path.join(work, "fmu")
        with zipfile.ZipFile(fmu) as z:
            z.extractall(unzipped)
        md = read_model_description(unzipped)
        paper = os.path.join(work, "paper")
        subprocess.run([a.maarco, "paper", "--model", a.model, "--out", paper, "-q"],
                       check=True, capture_output=True)
        print(f"| case ({a.model}) | `maarco simulate` | FMPy ME (CVode) | FMPy CS | "
              "ME: position, attitude vs `maarco paper` | CS: position, attitude |")
        print("|---|---|---|---|---|---|")
        for case in CASES:
            rows = rows_of(os.path.join(paper, case + ".csv"))
            first = rows[0]
            sv = {v.name: first[v.name] for v in md.modelVariables if v.causality == "input"}
            sv.update({n: first[n] for n in ["x", "y", "z", "u1", "u2", "u3", "u4", "u5", "u6"]})
            sv.update({n + "_0": first[n] for n in ["phi", "theta", "psi"]})
            scenario = os.path.join(ROOT, "runtime/cli/scenarios", case + ".toml")
            cli = []
            for k in range(a.runs):
                out = os.path.join(work, f"sim{k}")
                t0 = time.perf_counter()
                subprocess.run([a.maarco, "simulate", "-q", "--out", out, scenario],
                               check=True, capture_output=True)
                cli.append(time.perf_counter() - t0)
                shutil.rmtree(out)
            line = [case, f"{statistics.median(cli) * 1e3:.0f} ms"]
            errors = []
            for kind in ["ModelExchange", "CoSimulation"]:
                times = []
                for _ in range(a.runs):
                    t0 = time.perf_counter()
                    r = simulate_fmu(unzipped, fmi_type=kind, stop_time=rows[-1]["t"],
                                     output_interval=rows[1]["t"] - rows[0]["t"], start_values=sv,
                                     output=["x", "y", "z", "phi", "theta", "psi"])
                    times.append(time.perf_counter() - t0)
                line.append(f"{statistics.median(times) * 1e3:.0f} ms")
                pe = ae = 0.0
                for row in rows:
                    k = int(np.argmin(np.abs(r["time"] - row["t"])))
                    pe = max(pe, max(abs(r[n][k] - row[n]) for n in "xyz"))
                    ae = max(ae, float(np.abs(dcm(r["phi"][k], r["theta"][k], r["psi"][k])
                                              - dcm(row["phi"], row["theta"], row["psi"])).max()))
                errors.append(f"{pe:.1e} m, {ae:.1e}")
            print("| " + " | ".join(line + errors) + " |")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
