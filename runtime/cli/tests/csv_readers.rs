//! A run's CSV as other tools read it: the header is the first line
//! and nothing but rows follows, so `numpy.genfromtxt(f, delimiter=",", names=True)` and a
//! plain `pandas.read_csv(f)` take it as it is (SCENARIOS.md gives the two lines); the
//! metadata (model, units, completeness) is the `NAME.json` beside it.
//!
//! This is the plain-Rust check. NumPy and pandas run the two lines of SCENARIOS.md in
//! `runtime/cli/tests/python/test_csv_readers.py`, which `cargo xtask test` runs in its
//! Python step (the virtualenv has both, `xtask/python-requirements.txt`).

use std::fs;
use std::path::Path;

fn simulate(d: &Path) -> std::path::PathBuf {
    fs::write(
        d.join("run.toml"),
        "duration = 1\n[inputs]\nT2 = 10\nvF = [0.1, 0, 0]\n",
    )
    .unwrap();
    let args = [
        "maarco",
        "simulate",
        &d.join("run.toml").display().to_string(),
        "--out",
        &d.join("out").display().to_string(),
        "-q",
    ]
    .map(String::from);
    let (mut o, mut e) = (Vec::new(), Vec::new());
    let code = maarco_cli::run(args, &mut &b""[..], &mut o, &mut e);
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&e));
    d.join("out/run.csv")
}

/// The header, the rows' count and every value, read with nothing but `str::split`.
#[test]
fn the_csv_is_a_header_and_rows() {
    let sandbox = tempfile::tempdir().unwrap();
    let csv = simulate(sandbox.path());
    let text = fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "t", "the first line is the header");
    assert_eq!(header.last(), Some(&"kinetic_energy"));
    let mut rows = 0;
    for (k, line) in lines.enumerate() {
        let values: Vec<f64> = line
            .split(',')
            .map(|v| {
                v.parse()
                    .unwrap_or_else(|_| panic!("row {k}: {v:?} is no number"))
            })
            .collect();
        assert_eq!(values.len(), header.len(), "row {k}");
        rows += 1;
    }
    assert_eq!(rows, 21, "rows at 0, 0.05, ..., 1");
    let meta: serde_json::Value =
        serde_json::from_slice(&fs::read(csv.with_extension("json")).unwrap()).unwrap();
    assert_eq!(meta["rows"], 21);
    let names: Vec<&str> = meta["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, header, "the metadata names the CSV's columns");
}
