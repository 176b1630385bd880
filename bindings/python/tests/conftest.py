"""Shared fixtures: the `maarco` command-line tool the package is compared with.

`MAARCO_BIN` names the binary (`cargo xtask test` sets it to the one its build made);
without it, `target/debug/maarco` of the repository, built with cargo if missing.
"""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def _binary():
    given = os.environ.get("MAARCO_BIN")
    if given:
        return pathlib.Path(given)
    path = ROOT / "target" / "debug" / "maarco"
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "-p", "maarco-cli", "--bin", "maarco"], cwd=ROOT, check=True
        )
    return path


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """cli(*args, input=None) -> stdout of `maarco ARGS` (a failure fails the test)."""
    binary = _binary()
    assert binary.exists(), f"no maarco binary at {binary}"

    def run(*args, input=None):
        r = subprocess.run(
            [str(binary), *map(str, args)],
            input=input,
            capture_output=True,
            text=True,
        )
        assert r.returncode == 0, f"maarco {' '.join(map(str, args))}: {r.stderr}"
        return r.stdout

    return run


@pytest.fixture(scope="session")
def cli_eval(cli):
    """cli_eval(cases, jacobians=False) -> the parsed output of `maarco eval`."""

    def run(cases, jacobians=False):
        args = ["eval", "--jacobians"] if jacobians else ["eval"]
        return json.loads(cli(*args, input=json.dumps(cases)))

    return run
