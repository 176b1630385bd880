//! A run's CSV as other tools read it (issue 28, item 9): the header is the first line
//! and nothing but rows follows, so `numpy.genfromtxt(f, delimiter=",", names=True)` and a
//! plain `pandas.read_csv(f)` take it as it is (SCENARIOS.md gives the two lines); the
//! metadata (model, units, completeness) is the `NAME.json` beside it.
//!
//! The plain-Rust check always runs. The NumPy and pandas ones run where a Python imports
//! them (`$MAARCO_PYTHON`, the xtask's virtualenv in the target directory, `python3`), and
//! say on stderr when they are skipped.

use std::fs;
use std::path::Path;
use std::process::Command;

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

/// The Pythons to try: `$MAARCO_PYTHON`, the virtualenv `cargo xtask test` keeps in the
/// target directory (NumPy is in it), `python3`.
fn pythons() -> Vec<std::path::PathBuf> {
    let mut v: Vec<std::path::PathBuf> = std::env::var_os("MAARCO_PYTHON")
        .map(Into::into)
        .into_iter()
        .collect();
    // target/<profile>/deps/<this test>: the target directory is three up.
    if let Some(target) = std::env::current_exe()
        .ok()
        .and_then(|e| e.ancestors().nth(3).map(Path::to_path_buf))
    {
        v.push(target.join("python-venv/bin/python"));
    }
    v.push("python3".into());
    v
}

/// `python -c SCRIPT CSV` with the first of [`pythons`] that imports `module`, or `None`
/// (said) when none does.
fn python(module: &str, script: &str, csv: &Path) -> Option<String> {
    let imports = |exe: &std::path::PathBuf| {
        Command::new(exe)
            .args(["-c", &format!("import {module}")])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let Some(exe) = pythons().into_iter().find(imports) else {
        eprintln!("skipped: no Python here imports {module} (set MAARCO_PYTHON to one that does)");
        return None;
    };
    let o = Command::new(&exe)
        .args(["-c", script])
        .arg(csv)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{module}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    Some(String::from_utf8_lossy(&o.stdout).trim().to_string())
}

#[test]
fn numpy_and_pandas_read_it_in_one_line() {
    let sandbox = tempfile::tempdir().unwrap();
    let csv = simulate(sandbox.path());
    let text = fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    let last_t: f64 = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    // The lines of SCENARIOS.md, then what they read.
    let numpy = "import sys, numpy\n\
                 d = numpy.genfromtxt(sys.argv[1], delimiter=',', names=True)\n\
                 print(','.join(d.dtype.names)); print(len(d)); print(repr(float(d['t'][-1])))";
    if let Some(out) = python("numpy", numpy, &csv) {
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines, [header, "21", &format!("{last_t:?}")], "numpy");
    }
    let pandas = "import sys, pandas\n\
                  d = pandas.read_csv(sys.argv[1])\n\
                  print(','.join(d.columns)); print(len(d)); print(repr(float(d['t'].iloc[-1])))";
    if let Some(out) = python("pandas", pandas, &csv) {
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines, [header, "21", &format!("{last_t:?}")], "pandas");
    }
}
