"""`maarco sweep`'s Parquet files as pyarrow reads them.

The tables are written by the `parquet` crate's own column writers (no Arrow layer on
the Rust side), so this is the check that a standard reader takes them: the column
types SCENARIOS.md names (`run` int64, the values and metrics double, `turn_radius`
null where a run does not turn, `status` a UTF-8 string), the sweep's metadata in the
footer, the long-form trajectories, and a job array's shards merged equal to the
unsharded sweep, all as pyarrow sees them. What pyarrow reads is also checked against
itself across files: each run's last trajectory row is its `final_*` row.

`cargo xtask test` runs this file in its Python step (the virtualenv has pyarrow);
`MAARCO_BIN` names the `maarco` binary, else `target/debug/maarco` of the repository.
"""

import json
import os
import pathlib
import subprocess

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[4]

# The forward-thrust case, short: 4 draws at each of 2 grid points; a yaw thrust on
# half the grid so that some runs turn and some do not (null turn radius).
SCENARIO = """name = "fwd"
duration = 3.0
output_interval = 0.1
[inputs]
T2 = 10
T5 = 10
B2 = 4.905
B5 = 4.905
[sweep]
runs = 4
seed = 11
[sweep.params]
Cdn = { normal = [1.2, 0.1] }
CA0 = { uniform = [0.2, 0.3] }
[sweep.inputs]
T5 = { grid = [10.0, 14.0] }
"""

STATE = ["x", "y", "z", "phi", "theta", "psi", "u1", "u2", "u3", "u4", "u5", "u6"]


def binary():
    given = os.environ.get("MAARCO_BIN")
    path = pathlib.Path(given) if given else ROOT / "target" / "debug" / "maarco"
    assert path.exists(), f"no maarco binary at {path} (build it, or set MAARCO_BIN)"
    return path


def maarco(*args):
    env = {
        k: v
        for k, v in os.environ.items()
        if not k.startswith("SLURM_ARRAY_") and k != "JOB_COMPLETION_INDEX"
    }
    r = subprocess.run(
        [str(binary()), *args], capture_output=True, text=True, env=env
    )
    assert r.returncode == 0, f"maarco {args}: {r.stderr}"
    return r


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep")
    (d / "fwd.toml").write_text(SCENARIO)
    f = str(d / "fwd.toml")
    maarco("sweep", f, "--out", str(d / "whole"), "--trajectories", "--chunk", "3", "-q")
    for i in range(3):
        maarco("sweep", f, "--out", str(d / "sharded"), "--trajectories",
               "--shard", f"{i}/3", "-q")
    maarco("sweep", "merge", str(d / "sharded"), "-q")
    return d


def test_the_runs_table_has_the_documented_types(sweeps):
    t = pq.read_table(sweeps / "whole" / "runs.parquet")
    assert t.num_rows == 8
    types = {f.name: f.type for f in t.schema}
    assert types["run"] == pa.int64()
    assert types["draw"] == pa.int64()
    assert types["steps"] == pa.int64()
    assert types["status"] == pa.string()
    for name in ["Cdn", "CA0", "T5", "max_abs_phi", "max_abs_theta", "path_length",
                 "mean_speed", "turn_radius", "t_end"] + [f"final_{s}" for s in STATE]:
        assert types[name] == pa.float64(), name
    assert t.column("run").to_pylist() == list(range(8))
    assert t.column("status").to_pylist() == ["ok"] * 8
    assert t.column("T5").to_pylist() == [10.0, 14.0] * 4
    # T2 = T5 = 10 goes straight: no turn radius (null, not NaN); T5 = 14 turns.
    radius = t.column("turn_radius").to_pylist()
    assert radius[0::2] == [None] * 4
    assert all(r is not None and r > 0 for r in radius[1::2]), radius
    assert t.column("t_end").to_pylist() == [3.0] * 8


def test_the_footer_carries_the_sweep(sweeps):
    meta = pq.read_metadata(sweeps / "whole" / "runs.parquet").metadata
    doc = json.loads(meta[b"maarco.sweep"])
    assert doc["total_runs"] == 8 and doc["seed"] == 11
    assert doc["runs"] == [0, 8] and doc["shard"] == {"index": 0, "count": 1}
    # In the model's order (parameters, then inputs), whatever the file's.
    assert [s["name"] for s in doc["swept"]] == ["CA0", "Cdn", "T5"]
    units = {c["name"]: c["unit"] for c in doc["columns"]}
    assert units["final_x"] == "m" and units["final_u6"] == "rad/s"


def test_trajectories_end_on_the_final_state(sweeps):
    runs = pq.read_table(sweeps / "whole" / "runs.parquet").to_pydict()
    traj = pq.read_table(sweeps / "whole" / "trajectories.parquet")
    assert traj.schema.field("run").type == pa.int64()
    assert traj.schema.field("t").type == pa.float64()
    rows = traj.to_pydict()
    assert len(rows["run"]) == 8 * 31
    for k in range(8):
        last = max(i for i, r in enumerate(rows["run"]) if r == k)
        assert rows["t"][last] == 3.0
        for s in STATE:
            assert rows[s][last] == runs[f"final_{s}"][k], (k, s)


def test_shards_merged_equal_the_unsharded_sweep(sweeps):
    for name in ["runs.parquet", "trajectories.parquet"]:
        whole = pq.read_table(sweeps / "whole" / name)
        merged = pq.read_table(sweeps / "sharded" / name)
        assert whole.equals(merged), name
        shards = pa.concat_tables(
            pq.read_table(sweeps / "sharded" / name.replace(".parquet", f".shard-{i}-of-3.parquet"))
            for i in range(3)
        )
        assert shards.equals(whole.replace_schema_metadata(shards.schema.metadata)), name
