"""The example bindings/python/examples/lqr_depth_heading.py runs, and its closed loop
settles (heading error under 2 degrees after t = 20 s, depth error under 5 cm after
t = 30 s) where the open loop does not."""

import importlib.util

import numpy as np


def test_lqr_depth_heading(root, tmp_path):
    path = root / "bindings" / "python" / "examples" / "lqr_depth_heading.py"
    spec = importlib.util.spec_from_file_location("lqr_depth_heading", path)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    r = example.main(tmp_path)
    assert r["cruise_speed"] > 0.1
    assert np.all(np.real(r["closed_poles"]) < 0), "the LQR design is stable"
    assert r["closed_heading_error_deg"] < 2.0, r
    assert r["open_heading_error_deg"] > 2.0, r
    assert r["closed_depth_error_m"] < 0.05, r
    assert r["open_depth_error_m"] > 0.05, r
    assert r["figure"].exists() and r["figure"].stat().st_size > 10_000
