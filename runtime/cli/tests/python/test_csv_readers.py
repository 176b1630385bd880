"""A run's CSV as NumPy and pandas read it: the two lines SCENARIOS.md gives, run as written.

The header is the CSV's first line and nothing but rows follows, so
`numpy.genfromtxt(f, delimiter=",", names=True)` and a plain `pandas.read_csv(f)` take it
as it is. What they read is compared with the file as Python's own `csv` module and
`float` read it, value by value. `cargo xtask test` runs this file in its Python step
(the virtualenv has NumPy and pandas); `MAARCO_BIN` names the `maarco` binary, else
`target/debug/maarco` of the repository.
"""

import csv
import os
import pathlib
import re
import subprocess

import numpy
import pandas
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[4]
SCENARIO = "duration = 1\n[inputs]\nT2 = 10\nvF = [0.1, 0, 0]\n"


def binary():
    given = os.environ.get("MAARCO_BIN")
    path = pathlib.Path(given) if given else ROOT / "target" / "debug" / "maarco"
    assert path.exists(), f"no maarco binary at {path} (build it, or set MAARCO_BIN)"
    return path


@pytest.fixture(scope="module")
def run_csv(tmp_path_factory):
    d = tmp_path_factory.mktemp("csv")
    (d / "run.toml").write_text(SCENARIO)
    r = subprocess.run(
        [str(binary()), "simulate", str(d / "run.toml"), "--out", str(d / "out"), "-q"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    return d / "out" / "run.csv"


def documented_lines():
    """The NumPy and pandas lines of SCENARIOS.md's Output section, as written there."""
    doc = (ROOT / "runtime" / "cli" / "SCENARIOS.md").read_text()
    block = re.search(r"```python\n(.*?)```", doc, re.S).group(1)
    lines = [l.split("#")[0].strip() for l in block.splitlines() if l.strip()]
    numpy_line = next(l for l in lines if "numpy.genfromtxt" in l)
    pandas_line = next(l for l in lines if "pandas.read_csv" in l)
    return numpy_line, pandas_line


def read(line, path):
    """Run one documented line with its file name replaced by `path`; the `d` it makes."""
    code = re.sub(r'"out/NAME\.csv"', repr(str(path)), line)
    assert code != line, f"the line names no out/NAME.csv: {line}"
    scope = {"numpy": numpy, "pandas": pandas}
    exec(code, scope)
    return scope["d"]


def plain(path):
    """The header and the rows as the `csv` module and `float` read them."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


def test_numpy_reads_the_documented_line(run_csv):
    header, rows = plain(run_csv)
    d = read(documented_lines()[0], run_csv)
    assert list(d.dtype.names) == header
    assert len(d) == len(rows) == 21, "rows at 0, 0.05, ..., 1"
    for k, name in enumerate(header):
        assert [float(x) for x in d[name]] == [r[k] for r in rows], name


def test_pandas_reads_the_documented_line(run_csv):
    header, rows = plain(run_csv)
    d = read(documented_lines()[1], run_csv)
    assert list(d.columns) == header
    assert len(d) == len(rows) == 21
    for k, name in enumerate(header):
        assert [float(x) for x in d[name]] == [r[k] for r in rows], name
