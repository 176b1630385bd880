//! `maarco sweep`, run as a user runs it (the binary, one process per shard):
//! shards merged equal the unsharded table; a sweep killed (SIGKILL) or interrupted
//! (SIGINT) and resumed equals an uninterrupted one; a run's row equals `maarco simulate`
//! of the same values; bad tables are refused by key; the page and the metadata.

use maarco_cli::output::parquet::{TableReader, Values};
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn maarco() -> Command {
    maarco_env(Command::new(env!("CARGO_BIN_EXE_maarco")))
}

/// `c` without the job array's variables: a test machine inside a job array must not
/// shard these runs.
fn maarco_env(mut c: Command) -> Command {
    for k in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_STEP",
        "JOB_COMPLETION_INDEX",
    ] {
        c.env_remove(k);
    }
    c
}

fn run(args: &[&str]) -> Output {
    maarco().args(args).output().expect("maarco runs")
}

fn ok(args: &[&str]) -> String {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(0), "maarco {args:?}: {err}");
    err
}

/// `maarco sweep FILE --out OUT -q ARGS...`, which must succeed; its standard error.
fn sweep(file: &Path, out: &Path, args: &[&str]) -> String {
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    ok(&[&["sweep", f, "--out", o, "-q"], args].concat())
}

/// The forward-thrust case (duration `duration`), with a sweep of `runs` draws per point
/// of a two-value grid.
fn scenario(dir: &Path, duration: f64, runs: u64) -> PathBuf {
    let text = format!(
        r#"name = "fwd"
duration = {duration:?}
output_interval = 0.05
[inputs]
T2 = 10
T5 = 10
B2 = 4.905
B5 = 4.905
[sweep]
runs = {runs}
seed = 7
[sweep.params]
Cdn = {{ normal = [1.2, 0.1] }}
CA0 = {{ uniform = [0.2, 0.3] }}
m_px = {{ normal = [0.5, 0.3] }}
[sweep.inputs]
T5 = {{ grid = [8.0, 10.0] }}
"#
    );
    let path = dir.join("fwd.toml");
    fs::write(&path, text).unwrap();
    path
}

/// Every column of a table, its row groups joined, by name; and its metadata.
fn read(path: &Path) -> (BTreeMap<String, Values>, BTreeMap<String, String>) {
    let r = TableReader::new(fs::File::open(path).unwrap()).unwrap();
    let mut cols: Vec<Values> = r.columns().iter().map(|c| Values::empty(c.kind)).collect();
    for g in 0..r.groups() {
        for (all, part) in cols.iter_mut().zip(r.read_all(g).unwrap().columns) {
            match (all, part) {
                (Values::Int64(a), Values::Int64(b)) => a.extend(b),
                (Values::Double(a), Values::Double(b)) => a.extend(b),
                (Values::Text(a), Values::Text(b)) => a.extend(b),
                _ => panic!("column kinds differ"),
            }
        }
    }
    let names = r.columns().iter().map(|c| c.name.clone());
    (names.zip(cols).collect(), r.metadata())
}

/// Equal value for value (bit for bit: NaN never occurs, null is null), and in metadata.
fn assert_same(a: &Path, b: &Path) {
    assert_same_but(a, b, &[]);
}

/// Equal value for value, and in metadata but for the sweep metadata's `keys` (such as
/// `scenario`, the file's name as given on the command line).
fn assert_same_but(a: &Path, b: &Path, keys: &[&str]) {
    let (ca, mut ma) = read(a);
    let (cb, mut mb) = read(b);
    for m in [&mut ma, &mut mb] {
        let mut doc: serde_json::Value = serde_json::from_str(&m["maarco.sweep"]).unwrap();
        for k in keys {
            doc.as_object_mut().unwrap().remove(*k);
        }
        m.insert("maarco.sweep".into(), doc.to_string());
    }
    assert_eq!(ca.keys().collect::<Vec<_>>(), cb.keys().collect::<Vec<_>>());
    for (name, va) in &ca {
        assert!(
            va == &cb[name],
            "column {name} differs between {a:?} and {b:?}"
        );
    }
    assert_eq!(ma, mb, "metadata of {a:?} and {b:?}");
}

fn int(c: &Values) -> &[i64] {
    match c {
        Values::Int64(v) => v,
        _ => panic!("not int64"),
    }
}

fn dbl(c: &Values) -> &[Option<f64>] {
    match c {
        Values::Double(v) => v,
        _ => panic!("not double"),
    }
}

fn text(c: &Values) -> &[String] {
    match c {
        Values::Text(v) => v,
        _ => panic!("not text"),
    }
}

#[test]
fn shards_merged_equal_the_unsharded_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let file = scenario(tmp.path(), 2.0, 10);
    let f = file.to_str().unwrap();
    let whole = tmp.path().join("whole");
    sweep(&file, &whole, &["--trajectories", "--chunk", "3"]);
    let sharded = tmp.path().join("sharded");
    let s = sharded.to_str().unwrap();
    // Three shards at once, into one folder, as a job array runs them.
    let children: Vec<_> = (0..3)
        .map(|i| {
            maarco()
                .args(["sweep", f, "--out", s, "--trajectories", "--quiet"])
                .arg("--shard")
                .arg(format!("{i}/3"))
                .arg("--jobs")
                .arg("1")
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for c in children {
        let out = c.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for i in 0..3 {
        assert!(
            sharded
                .join(format!("runs.shard-{i}-of-3.parquet"))
                .is_file()
        );
        assert!(!sharded.join(format!("runs.shard-{i}-of-3.parts")).exists());
    }
    assert!(
        !sharded.join("index.html").exists(),
        "a shard writes no page"
    );
    let said = ok(&["sweep", "merge", s]);
    assert!(said.contains("merged 3 shards, 20 runs"), "{said}");
    assert_same(&whole.join("runs.parquet"), &sharded.join("runs.parquet"));
    assert_same(
        &whole.join("trajectories.parquet"),
        &sharded.join("trajectories.parquet"),
    );
    let (runs, _) = read(&whole.join("runs.parquet"));
    assert_eq!(int(&runs["run"]), (0..20).collect::<Vec<i64>>());
    // Draw-major: run i is draw i / 2 at grid point i % 2.
    assert_eq!(
        int(&runs["draw"]),
        (0..20).map(|i| i / 2).collect::<Vec<i64>>()
    );
    let t5: Vec<f64> = dbl(&runs["T5"]).iter().map(|x| x.unwrap()).collect();
    assert_eq!(
        t5,
        (0..20)
            .map(|i| if i % 2 == 0 { 8.0 } else { 10.0 })
            .collect::<Vec<_>>()
    );
    // Common random numbers: both points of a draw have the same Cdn; draws differ.
    let cdn = dbl(&runs["Cdn"]);
    assert!((0..10).all(|d| cdn[2 * d] == cdn[2 * d + 1]));
    assert_ne!(cdn[0], cdn[2]);
    // m_px ~ normal(0.5, 0.3) on a non-negative parameter: redrawn below 0.
    assert!(dbl(&runs["m_px"]).iter().all(|x| x.unwrap() >= 0.0));
    assert!(text(&runs["status"]).iter().all(|s| s == "ok"));
    // The trajectories: 41 rows per run, in run order.
    let (traj, _) = read(&whole.join("trajectories.parquet"));
    let r = int(&traj["run"]);
    assert_eq!(r.len(), 20 * 41);
    assert!(r.windows(2).all(|w| w[0] <= w[1]));
    let page = fs::read_to_string(whole.join("index.html")).unwrap();
    for needle in [
        "Content-Security-Policy",
        "path_length",
        "Against Cdn",
        "<svg",
        "20 runs reached their end",
    ] {
        assert!(page.contains(needle), "the page lacks {needle}");
    }
    assert!(!page.contains("<script"), "the page runs no script");
    // Merging checks what it is given.
    fs::remove_file(sharded.join("runs.shard-1-of-3.parquet")).unwrap();
    let out = run(&["sweep", "merge", s]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("runs.shard-1-of-3.parquet"));
    fs::copy(
        sharded.join("runs.shard-0-of-3.parquet"),
        sharded.join("runs.shard-1-of-3.parquet"),
    )
    .unwrap();
    let out = run(&["sweep", "merge", s]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("metadata says shard 0/3"), "{err}");
    // A shard of another sweep (another seed): refused, naming the fingerprints.
    let other = fs::read_to_string(&file)
        .unwrap()
        .replace("seed = 7", "seed = 8");
    let other_file = tmp.path().join("other.toml");
    fs::write(&other_file, other).unwrap();
    fs::remove_file(sharded.join("runs.shard-1-of-3.parquet")).unwrap();
    fs::remove_file(sharded.join("trajectories.shard-1-of-3.parquet")).unwrap();
    sweep(&other_file, &sharded, &["--shard", "1/3", "--trajectories"]);
    let out = run(&["sweep", "merge", s]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("different scenario files"), "{err}");
}

/// Wait until `dir` holds at least `n` committed chunks (or the child ended).
fn wait_for_chunks(child: &mut std::process::Child, dir: &Path, n: usize) -> bool {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(120) {
        let count = fs::read_dir(dir)
            .map(|d| {
                d.filter_map(Result::ok)
                    .filter(|e| {
                        let n = e.file_name();
                        let n = n.to_string_lossy();
                        n.starts_with("chunk-") && n.ends_with(".parquet")
                    })
                    .count()
            })
            .unwrap_or(0);
        if count >= n {
            return true;
        }
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    false
}

#[test]
fn a_killed_or_interrupted_sweep_resumes_to_the_uninterrupted_table() {
    let tmp = tempfile::tempdir().unwrap();
    let file = scenario(tmp.path(), 20.0, 30);
    let f = file.to_str().unwrap();
    let whole = tmp.path().join("whole");
    ok(&["sweep", f, "--out", whole.to_str().unwrap(), "-q"]);
    for signal in ["KILL", "INT"] {
        let out = tmp.path().join(signal);
        let o = out.to_str().unwrap();
        let mut child = maarco()
            .args(["sweep", f, "--out", o, "--chunk", "4", "--jobs", "1", "-q"])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let parts = out.join("runs.parts");
        assert!(
            wait_for_chunks(&mut child, &parts, 2),
            "{signal}: the sweep ended before two of its 15 chunks were committed"
        );
        let status = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let ended = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&ended.stderr);
        if signal == "INT" {
            assert_eq!(ended.status.code(), Some(130), "{err}");
            assert!(
                err.contains("interrupted:") && err.contains("the same command again"),
                "{err}"
            );
        } else {
            assert_eq!(ended.status.code(), None, "killed by the signal");
        }
        assert!(
            !out.join("runs.parquet").exists(),
            "{signal}: no table of an unfinished sweep"
        );
        let kept = fs::read_dir(&parts).unwrap().count();
        assert!(kept >= 3, "{signal}: the chunks and the marker stay");
        // The same command again: only the missing runs, then the table.
        let said = ok(&["sweep", f, "--out", o, "--chunk", "4", "--jobs", "2"]);
        assert!(said.contains("already done"), "{said}");
        let computed: u64 = said
            .split(" computed here")
            .next()
            .and_then(|s| s.rsplit('(').next())
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or_else(|| panic!("{said}"));
        assert!(
            computed < 60,
            "{signal}: resumed computed {computed} of 60 runs: {said}"
        );
        assert!(!parts.exists(), "the chunks go once the table is in place");
        assert_same(&whole.join("runs.parquet"), &out.join("runs.parquet"));
        // And once more: nothing to do.
        let said = ok(&["sweep", f, "--out", o]);
        assert!(said.contains("nothing to do"), "{said}");
    }
}

/// The CSV's rows as numbers, by column name.
fn csv(path: &Path) -> BTreeMap<String, Vec<f64>> {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols: BTreeMap<String, Vec<f64>> =
        names.iter().map(|n| (n.clone(), Vec::new())).collect();
    for l in lines {
        for (n, v) in names.iter().zip(l.split(',')) {
            cols.get_mut(n).unwrap().push(v.parse().unwrap());
        }
    }
    cols
}

#[test]
fn a_runs_row_is_maarco_simulate_of_its_values() {
    let tmp = tempfile::tempdir().unwrap();
    let file = scenario(tmp.path(), 6.0, 3);
    let out = tmp.path().join("sw");
    sweep(&file, &out, &[]);
    let (runs, meta) = read(&out.join("runs.parquet"));
    let doc: serde_json::Value = serde_json::from_str(&meta["maarco.sweep"]).unwrap();
    assert_eq!(doc["total_runs"], 6);
    assert_eq!(doc["seed"], 7);
    let units: BTreeMap<String, String> = doc["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["name"].as_str().unwrap().into(),
                c["unit"].as_str().unwrap().into(),
            )
        })
        .collect();
    assert_eq!(units["final_u4"], "rad/s");
    assert_eq!(units["path_length"], "m");
    let base = fs::read_to_string(&file).unwrap();
    let base = &base[..base.find("[sweep]").unwrap()];
    for k in [0usize, 3, 5] {
        let v = |n: &str| dbl(&runs[n])[k].unwrap();
        // The same values written as a plain scenario (shortest round-trip text).
        let one = base
            .replace("T5 = 10\n", &format!("T5 = {:?}\n", v("T5")))
            .replace(
                "[inputs]",
                &format!(
                    "[params]\nCdn = {:?}\nCA0 = {:?}\nm_px = {:?}\n[inputs]",
                    v("Cdn"),
                    v("CA0"),
                    v("m_px")
                ),
            );
        let path = tmp.path().join(format!("one{k}.toml"));
        fs::write(&path, one).unwrap();
        let sim = tmp.path().join(format!("sim{k}"));
        ok(&[
            "simulate",
            path.to_str().unwrap(),
            "--out",
            sim.to_str().unwrap(),
            "-q",
        ]);
        let rows = csv(&sim.join("fwd.csv"));
        let last = rows["t"].len() - 1;
        for name in [
            "x", "y", "z", "phi", "theta", "psi", "u1", "u2", "u3", "u4", "u5", "u6",
        ] {
            assert_eq!(
                v(&format!("final_{name}")).to_bits(),
                rows[name][last].to_bits(),
                "run {k}: final_{name}"
            );
        }
        assert_eq!(v("t_end"), 6.0);
        // The metrics from the CSV's rows, independently: |v| by the trapezoidal rule,
        // the largest |phi|, |theta|.
        let t = &rows["t"];
        let speed: Vec<f64> = (0..t.len())
            .map(|i| (rows["u1"][i].powi(2) + rows["u2"][i].powi(2) + rows["u3"][i].powi(2)).sqrt())
            .collect();
        let path_length: f64 = (1..t.len())
            .map(|i| 0.5 * (t[i] - t[i - 1]) * (speed[i] + speed[i - 1]))
            .sum();
        assert!(
            (v("path_length") - path_length).abs() <= 1e-12 * path_length,
            "run {k}"
        );
        assert!((v("mean_speed") - path_length / 6.0).abs() <= 1e-12 * path_length);
        let max_abs = |n: &str| rows[n].iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert_eq!(v("max_abs_phi"), max_abs("phi"));
        assert_eq!(v("max_abs_theta"), max_abs("theta"));
    }
}

#[test]
fn a_turning_runs_radius_is_the_circle_it_draws() {
    // The yaw-thrust case turns steadily: over the last quarter the path is a circle,
    // whose radius the positions give independently (three far-apart points of it).
    let tmp = tempfile::tempdir().unwrap();
    let yaw = fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/yaw_thrust.toml"
    ))
    .unwrap();
    let text = format!("{yaw}\n[sweep]\nruns = 1\n[sweep.params]\nCdn = {{ grid = [1.2] }}\n");
    let file = tmp.path().join("yaw.toml");
    fs::write(&file, text).unwrap();
    let out = tmp.path().join("sw");
    sweep(&file, &out, &["--trajectories"]);
    let (runs, _) = read(&out.join("runs.parquet"));
    let radius = dbl(&runs["turn_radius"])[0].expect("the yaw case turns");
    let (traj, _) = read(&out.join("trajectories.parquet"));
    let (t, x, y) = (dbl(&traj["t"]), dbl(&traj["x"]), dbl(&traj["y"]));
    let end = t.last().unwrap().unwrap();
    let at = |frac: f64| {
        let i = t.iter().position(|s| s.unwrap() >= frac * end).unwrap();
        (x[i].unwrap(), y[i].unwrap())
    };
    // The circumradius of three points on the path.
    let (a, b, c) = (at(0.8), at(0.9), at(1.0));
    let d = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0).hypot(p.1 - q.1);
    let area2 = ((b.0 - a.0) * (c.1 - a.1) - (c.0 - a.0) * (b.1 - a.1)).abs();
    let circum = d(a, b) * d(b, c) * d(c, a) / (2.0 * area2);
    assert!(
        (radius - circum).abs() < 0.01 * circum,
        "turn_radius {radius} against the path's circle {circum}"
    );
}

/// Refused by key: the message names the file, the line and `sweep.<section>.<name>`.
#[test]
fn bad_tables_are_refused_by_key() {
    let tmp = tempfile::tempdir().unwrap();
    let head = "duration = 1.0\n[inputs]\nT2 = { step = [[0, 1], [0.5, 2]] }\n[sweep]\nruns = 4\n";
    let cases: &[(&str, &str, &str)] = &[
        (
            "[sweep.params]\nnope = { normal = [1, 0.1] }\n",
            "sweep.params.nope",
            "unknown parameter",
        ),
        (
            "[sweep.params]\nCdn = { normal = [1.2, -0.1] }\n",
            "sweep.params.Cdn",
            "negative",
        ),
        (
            "[sweep.params]\nCdn = { normal = [1.2] }\n",
            "sweep.params.Cdn.normal",
            "2 numbers",
        ),
        (
            "[sweep.params]\nCdn = { gauss = [1.2, 0.1] }\n",
            "sweep.params.Cdn.gauss",
            "unknown law",
        ),
        (
            "[sweep.params]\nCdn = 1.2\n",
            "sweep.params.Cdn",
            "a fixed value goes in [params]",
        ),
        (
            "[sweep.params]\nCdn = { normal = [-1.2, 0.1] }\n",
            "sweep.params.Cdn",
            "median",
        ),
        (
            "[sweep.params]\nCA0 = { uniform = [0.3, 0.2] }\n",
            "sweep.params.CA0",
            "lower end",
        ),
        (
            "[sweep.params]\nCA0 = { grid = [] }\n",
            "sweep.params.CA0",
            "no value",
        ),
        (
            "[sweep.params]\nCA0 = { grid = [0.1, -0.1] }\n",
            "sweep.params.CA0",
            "grid value 1",
        ),
        (
            "[sweep.params]\nCA0 = { normal = [0.2, nan] }\n",
            "sweep.params.CA0.normal[1]",
            "non-finite",
        ),
        (
            "[sweep.inputs]\nT2 = { grid = [1, 2] }\n",
            "sweep.inputs.T2",
            "varies in time",
        ),
        (
            "[sweep.inputs]\nx_p_d = { grid = [1, 2] }\n",
            "sweep.inputs.x_p_d",
            "derivative",
        ),
        (
            "[sweep.inputs]\nCdn = { grid = [1, 2] }\n",
            "sweep.inputs.Cdn",
            "unknown input",
        ),
        ("[sweep.params]\n", "sweep", "sweeps nothing"),
        (
            "[sweep.parameters]\nCdn = { grid = [1] }\n",
            "sweep.parameters",
            "unknown field `parameters`",
        ),
    ];
    for (k, (tail, key, message)) in cases.iter().enumerate() {
        let file = tmp.path().join(format!("bad{k}.toml"));
        fs::write(&file, format!("{head}{tail}")).unwrap();
        let out = tmp.path().join(format!("out{k}"));
        let o = run(&[
            "sweep",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{tail}: {err}");
        assert!(err.contains(&format!("key `{key}`")), "{tail}: {err}");
        assert!(err.contains(message), "{tail}: {err}");
        assert!(
            err.contains(&format!("bad{k}.toml:")),
            "{tail}: the file and line: {err}"
        );
        assert!(!out.exists(), "{tail}: nothing written");
    }
    // runs: a whole number at least 1, named.
    for (runs, message) in [
        ("0", "at least 1"),
        ("2.5", "whole number"),
        ("\"x\"", "integer"),
    ] {
        let file = tmp.path().join("runs.toml");
        fs::write(
            &file,
            format!(
                "duration = 1.0\n[sweep]\nruns = {runs}\n[sweep.params]\nCdn = {{ grid = [1] }}\n"
            ),
        )
        .unwrap();
        let o = run(&[
            "sweep",
            file.to_str().unwrap(),
            "--out",
            tmp.path().join("r").to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains("runs.toml:3:")
                && err.contains("key `sweep.runs`")
                && err.contains(message),
            "{err}"
        );
    }
    // No [sweep] table at all.
    let plain = tmp.path().join("plain.toml");
    fs::write(&plain, "duration = 1.0\n").unwrap();
    let o = run(&[
        "sweep",
        plain.to_str().unwrap(),
        "--out",
        tmp.path().join("p").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no [sweep] table"));
    // `maarco simulate` of a sweep's file runs the scenario once.
    let file = scenario(tmp.path(), 1.0, 4);
    ok(&[
        "simulate",
        file.to_str().unwrap(),
        "--out",
        tmp.path().join("s").to_str().unwrap(),
        "-q",
    ]);
    // Sharding flags.
    let o = run(&["sweep", file.to_str().unwrap(), "--shard", "3/3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--shard takes I/N"));
    let o = maarco()
        .args([
            "sweep",
            file.to_str().unwrap(),
            "--out",
            tmp.path().join("k").to_str().unwrap(),
        ])
        .env("JOB_COMPLETION_INDEX", "1")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("give --shards N"));
}

#[test]
fn a_user_folder_is_never_written_into() {
    let tmp = tempfile::tempdir().unwrap();
    let file = scenario(tmp.path(), 1.0, 2);
    let out = tmp.path().join("mine");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not created by maarco"));
    // A user's file where the table goes stays, even with --force.
    fs::write(out.join("runs.parquet"), "mine").unwrap();
    let o = run(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("refusing to overwrite"));
    assert_eq!(
        fs::read_to_string(out.join("runs.parquet")).unwrap(),
        "mine"
    );
}

/// The code block of `docs/cluster.md` whose info string names `file=NAME`.
fn cluster_block(doc: &str, name: &str) -> String {
    let open = doc
        .lines()
        .position(|l| l.starts_with("```") && l.ends_with(&format!("file={name}")))
        .unwrap_or_else(|| panic!("docs/cluster.md has no block file={name}"));
    doc.lines()
        .skip(open + 1)
        .take_while(|l| !l.starts_with("```"))
        .map(|l| format!("{l}\n"))
        .collect()
}

/// The JSON-style `command: [...]` of a manifest.
fn manifest_command(yaml: &str) -> Vec<String> {
    let line = yaml
        .lines()
        .find_map(|l| l.trim().strip_prefix("command:"))
        .expect("a command");
    serde_json::from_str(line.trim()).expect("the command is a flow sequence of strings")
}

/// The number after `key:` in a manifest.
fn manifest_number(yaml: &str, key: &str) -> u64 {
    yaml.lines()
        .find_map(|l| l.trim().strip_prefix(&format!("{key}:")))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no {key}"))
}

/// `children`, all started, each waited for and required to succeed.
fn all_succeed(children: Vec<std::process::Child>, what: &str) {
    for c in children {
        let out = c.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{what}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// docs/cluster.md as written: the Slurm array script run by bash once per task with the
/// variables Slurm sets, the Indexed Job's command once per completion index, each as a
/// separate process at the same time, then each merge; both equal the unsharded sweep.
#[test]
fn the_cluster_recipes_run_as_written() {
    let doc = fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/cluster.md"
    ))
    .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let file = scenario(tmp.path(), 1.0, 12);
    let whole = tmp.path().join("whole");
    sweep(&file, &whole, &[]);
    let bin = Path::new(env!("CARGO_BIN_EXE_maarco")).parent().unwrap();
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );

    // Slurm: the script, in the folder of sweep.toml.
    let slurm = tmp.path().join("slurm");
    fs::create_dir(&slurm).unwrap();
    fs::copy(&file, slurm.join("sweep.toml")).unwrap();
    let script = cluster_block(&doc, "maarco-sweep.sbatch");
    fs::write(slurm.join("maarco-sweep.sbatch"), &script).unwrap();
    let array = script
        .lines()
        .find_map(|l| l.strip_prefix("#SBATCH --array="))
        .expect("an --array line");
    let (lo, hi) = array.split_once('-').unwrap();
    let (lo, hi): (u64, u64) = (lo.parse().unwrap(), hi.parse().unwrap());
    let tasks: Vec<_> = (lo..=hi)
        .map(|id| {
            maarco_env(Command::new("bash"))
                .arg("maarco-sweep.sbatch")
                .current_dir(&slurm)
                .env("PATH", &path)
                .env("SLURM_ARRAY_TASK_ID", id.to_string())
                .env("SLURM_ARRAY_TASK_COUNT", (hi - lo + 1).to_string())
                .env("SLURM_ARRAY_TASK_MIN", lo.to_string())
                .env("SLURM_ARRAY_TASK_MAX", hi.to_string())
                .env("SLURM_ARRAY_TASK_STEP", "1")
                .env("SLURM_CPUS_PER_TASK", "1")
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    all_succeed(tasks, "a Slurm array task");
    let merge = doc
        .lines()
        .find_map(|l| {
            l.split_once("--wrap '")
                .map(|(_, w)| w.trim_end_matches('\''))
        })
        .expect("the merge's --wrap");
    let out = maarco_env(Command::new("bash"))
        .args(["-c", merge])
        .current_dir(&slurm)
        .env("PATH", &path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let merged = slurm.join("sweep-out/runs.parquet");
    assert_same_but(&whole.join("runs.parquet"), &merged, &["scenario"]);

    // Kubernetes: /data is a folder of the test.
    let data = tmp.path().join("data");
    fs::create_dir(&data).unwrap();
    fs::copy(&file, data.join("sweep.toml")).unwrap();
    let job = cluster_block(&doc, "maarco-sweep-job.yaml");
    let count = manifest_number(&job, "completions");
    let on_volume = |args: Vec<String>| -> Vec<String> {
        args.into_iter()
            .map(|a| a.replacen("/data", data.to_str().unwrap(), 1))
            .collect()
    };
    let command = on_volume(manifest_command(&job));
    assert_eq!(command[0], "maarco");
    let at = command
        .iter()
        .position(|a| a == "--shards")
        .expect("--shards");
    assert_eq!(
        command[at + 1],
        count.to_string(),
        "--shards is completions"
    );
    let pods: Vec<_> = (0..count)
        .map(|i| {
            maarco()
                .args(&command[1..])
                .env("JOB_COMPLETION_INDEX", i.to_string())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    all_succeed(pods, "a pod of the Indexed Job");
    let merge = on_volume(manifest_command(&cluster_block(
        &doc,
        "maarco-sweep-merge.yaml",
    )));
    ok(&merge[1..].iter().map(String::as_str).collect::<Vec<_>>());
    let merged = data.join("sweep-out/runs.parquet");
    assert_same_but(&whole.join("runs.parquet"), &merged, &["scenario"]);
}
