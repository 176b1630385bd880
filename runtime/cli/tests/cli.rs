//! End-to-end tests of the `maarco` binary (whatever model main.rs wires in). Short
//! durations keep them fast in debug builds.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn maarco(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_maarco"))
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .output()
        .expect("runs")
}

fn maarco_stdin(args: &[&str], input: &str) -> Output {
    use std::io::Write;
    let mut c = Command::new(env!("CARGO_BIN_EXE_maarco"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    c.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    c.wait_with_output().unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("maarco-cli-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const CASES: [&str; 6] = [
    "forward_thrust",
    "rise_buoyancy",
    "yaw_thrust",
    "roll_buoyancy",
    "roll_sliding_mass",
    "pitch_sliding_mass",
];

fn scenario(case: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{case}.toml"))
        .display()
        .to_string()
}

/// `maarco paper --model maarco_strip`: the six cases with the strip drag law, the model
/// named in every CSV's comment line and on the page; the turning case moves otherwise than
/// with the point model (its drag torque), and an unknown model is refused naming the known.
#[test]
fn paper_runs_the_six_cases_with_the_strip_model() {
    let d = tmp("paper-strip");
    let run = |args: &[&str]| {
        let o = maarco(args, &d);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    run(&[
        "paper",
        "--model",
        "maarco_strip",
        "--out",
        "strip",
        "--duration",
        "1",
        "--quiet",
    ]);
    run(&["paper", "--out", "point", "--duration", "1", "--quiet"]);
    let index = fs::read_to_string(d.join("strip/index.html")).unwrap();
    assert!(
        index.contains("model maarco_strip"),
        "the page does not name the model"
    );
    let psi_at_end = |csv: &str| -> f64 {
        let last = csv.lines().last().unwrap();
        last.split(',').nth(6).unwrap().parse().unwrap()
    };
    for c in CASES {
        let strip = fs::read_to_string(d.join(format!("strip/{c}.csv"))).unwrap();
        let point = fs::read_to_string(d.join(format!("point/{c}.csv"))).unwrap();
        let meta: serde_json::Value =
            serde_json::from_slice(&fs::read(d.join(format!("strip/{c}.json"))).unwrap()).unwrap();
        assert_eq!(meta["model"]["name"], "maarco_strip", "{c}");
        assert_eq!(
            strip.lines().next(),
            point.lines().next(),
            "{c}: the same columns"
        );
        assert_eq!(
            strip.lines().count(),
            1 + 21,
            "{c}: rows at 0, 0.05, ..., 1"
        );
        if c == "yaw_thrust" {
            let (s, p) = (psi_at_end(&strip), psi_at_end(&point));
            assert!(
                p.abs() > 1e-3 && (s - p).abs() > 1e-6 * p.abs(),
                "psi(1 s): strip {s}, point {p}"
            );
        }
    }
    let o = maarco(
        &[
            "paper",
            "--model",
            "maarco_wide",
            "--out",
            "wide",
            "--quiet",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("maarco_strip"), "{}", stderr(&o));
    assert!(!d.join("wide").exists());
}

#[test]
fn paper_writes_everything_and_matches_scenario_files() {
    let d = tmp("paper");
    let o = maarco(&["paper", "--out", "p", "--duration", "2", "--quiet"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stderr.is_empty(), "{}", stderr(&o));
    let index = fs::read_to_string(d.join("p/index.html")).unwrap();
    // One 3-D view per case, the viewer inlined, nothing loaded from elsewhere.
    assert_eq!(
        index
            .matches("<script type=\"application/json\" class=\"rv-data\">")
            .count(),
        6
    );
    assert!(index.contains("DATA FORMAT, version 2") && !index.contains("src=\"http"));
    // Every case's modes at its final state.
    assert_eq!(index.matches("<h3>Modes at the final state").count(), 6);
    for c in CASES {
        for f in [format!("{c}.svg"), format!("{c}.dynamics.svg")] {
            assert!(index.contains(&format!("src=\"{f}\"")), "index lacks {f}");
            let svg = fs::read_to_string(d.join("p").join(&f)).unwrap();
            assert!(svg.starts_with("<svg") && svg.contains("time t [s]"), "{f}");
        }
        assert!(
            index.contains(&format!("\"id\":\"fig-{c}-1\"")),
            "{c}: view without its figures"
        );
        let csv = fs::read_to_string(d.join(format!("p/{c}.csv"))).unwrap();
        let mut lines = csv.lines();
        assert!(
            lines
                .next()
                .unwrap()
                .starts_with("t,x,y,z,phi,theta,psi,u1,u2,u3,u4,u5,u6,"),
            "{c}: the header is the first line"
        );
        assert_eq!(csv.lines().count(), 1 + 41, "{c}: rows at 0, 0.05, ..., 2");
        let meta: serde_json::Value =
            serde_json::from_slice(&fs::read(d.join(format!("p/{c}.json"))).unwrap()).unwrap();
        assert_eq!(
            (&meta["model"]["name"], &meta["rows"], &meta["complete"]),
            (
                &serde_json::json!("maarco"),
                &serde_json::json!(41),
                &serde_json::json!(true)
            ),
            "{c}"
        );
        // The shipped scenario file reproduces `maarco paper` byte for byte.
        let o = maarco(
            &[
                "simulate",
                &scenario(c),
                "--out",
                "s",
                "--duration",
                "2",
                "--quiet",
            ],
            &d,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(
            csv,
            fs::read_to_string(d.join(format!("s/{c}.csv"))).unwrap(),
            "{c}: paper and scenario differ"
        );
    }
    // Running again into our own directory is fine.
    let o = maarco(&["paper", "--out", "p", "--duration", "0.1", "--quiet"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn foreign_directory_and_user_files_are_protected() {
    let d = tmp("dirs");
    fs::create_dir_all(d.join("mine")).unwrap();
    fs::write(d.join("mine/forward_thrust.csv"), "precious").unwrap();
    let o = maarco(
        &["paper", "--out", "mine", "--duration", "0.1", "--quiet"],
        &d,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("was not created by maarco") && stderr(&o).contains("--force"),
        "{}",
        stderr(&o)
    );
    let o = maarco(
        &[
            "paper",
            "--out",
            "mine",
            "--duration",
            "0.1",
            "--quiet",
            "--force",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("refusing to overwrite") && stderr(&o).contains("forward_thrust.csv"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        fs::read_to_string(d.join("mine/forward_thrust.csv")).unwrap(),
        "precious"
    );
    fs::remove_file(d.join("mine/forward_thrust.csv")).unwrap();
    fs::write(d.join("mine/notes.txt"), "keep").unwrap();
    let o = maarco(
        &[
            "paper",
            "--out",
            "mine",
            "--duration",
            "0.1",
            "--quiet",
            "--force",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        fs::read_to_string(d.join("mine/notes.txt")).unwrap(),
        "keep"
    );
    fs::remove_dir_all(&d).unwrap();
}

fn bad_scenario(name: &str, text: &str, expect: &[&str]) {
    let d = tmp(name);
    fs::write(d.join("s.toml"), text).unwrap();
    let o = maarco(&["simulate", "s.toml", "--out", "o", "--quiet"], &d);
    assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
    let e = stderr(&o);
    assert!(!e.contains("panicked"), "{e}");
    for x in expect {
        assert!(e.contains(x), "{name}: message lacks {x:?}: {e}");
    }
    assert!(
        !d.join("o").exists(),
        "{name}: nothing written for bad input"
    );
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_scenarios_are_reported_with_file_key_and_line() {
    bad_scenario(
        "unknown",
        "duration = 1\n[inputs]\nT7 = 1\n",
        &["s.toml:3:", "T7"],
    );
    bad_scenario(
        "type",
        "duration = 1\n[inputs]\nB2 = true\n",
        &["s.toml:3:", "inputs.B2", "boolean"],
    );
    bad_scenario(
        "nonfinite",
        "duration = 1\n[params]\nrho = nan\n",
        &["s.toml:3:", "params.rho", "non-finite"],
    );
    bad_scenario(
        "negative",
        "duration = -5\n",
        &["s.toml:1:", "duration", "positive"],
    );
    bad_scenario(
        "tol",
        "duration = 1\n\nrtol = 0\n",
        &["s.toml:3:", "rtol", "out of range"],
    );
    bad_scenario(
        "param",
        "duration = 1\n[params]\nl2 = 0\n",
        &["s.toml:3:", "params.l2", "positive"],
    );
    bad_scenario(
        "rough",
        "duration = 1\n[inputs]\nx_p = { table = [[0, 0], [1, 0.05]] }\n",
        &["s.toml:3:", "inputs.x_p", "derivatives"],
    );
    bad_scenario("syntax", "duration = = 1\n", &["s.toml:1:"]);
    let d = tmp("missing");
    let o = maarco(&["simulate", "nope.toml", "--quiet"], &d);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nope.toml"), "{}", stderr(&o));
}

#[test]
fn integration_failure_writes_incomplete_output() {
    let d = tmp("fail");
    fs::write(
        d.join("s.toml"),
        "name = \"short\"\nduration = 5\nmax_steps = 5\n[inputs]\nT2 = 10\nT5 = 5\n",
    )
    .unwrap();
    let o = maarco(&["simulate", "s.toml", "--out", "o", "--quiet"], &d);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("more than 5 steps") && e.contains("at t = ") && e.contains("state"),
        "{e}"
    );
    let csv = fs::read_to_string(d.join("o/short.csv")).unwrap();
    assert!(
        csv.lines().all(|l| !l.starts_with('#')),
        "only the header and rows"
    );
    let meta: serde_json::Value =
        serde_json::from_slice(&fs::read(d.join("o/short.json")).unwrap()).unwrap();
    assert_eq!(meta["complete"], false);
    assert!(
        meta["incomplete"]
            .as_str()
            .unwrap()
            .starts_with("integration failed"),
        "{meta}"
    );
    assert_eq!(
        meta["rows"].as_u64().unwrap() as usize,
        csv.lines().count() - 1
    );
    assert!(
        fs::read_to_string(d.join("o/index.html"))
            .unwrap()
            .contains("incomplete")
    );
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn eval_from_stdin_and_file() {
    let case =
        r#"{"q": [0,0,0,0.1,0.2,0.3], "u": [1,0,0,0,0,0.5], "inputs": {"T2": 10, "B2": 4.905}}"#;
    let o = maarco_stdin(&["eval"], case);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["M"].as_array().unwrap().len(), 6);
    let o = maarco_stdin(&["eval"], &format!("[{case}, {case}]"));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v.as_array().unwrap().len(), 2);
    let d = tmp("eval");
    fs::write(d.join("c.json"), case).unwrap();
    let o = maarco(&["eval", "c.json"], &d);
    assert!(o.status.success());
    // One bad case: an error naming it and no output at all.
    let o = maarco_stdin(
        &["eval"],
        &format!(r#"[{case}, {{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {{"rho": 0}}}}]"#),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    assert!(
        stderr(&o).contains("case 1") && stderr(&o).contains("params.rho"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn bad_usage_exits_non_zero_without_panic() {
    let d = tmp("usage");
    for args in [
        &["paper", "--duration", "-1"][..],
        &["paper", "--dt", "0"],
        &["frobnicate"],
        &["paper", "--attitude", "rodrigues"],
    ] {
        let o = maarco(args, &d);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(!stderr(&o).contains("panicked"));
    }
    assert!(!d.join("paper-out").exists());
}

/// The folder's page lists every run in the folder: a second
/// `simulate` and a `paper` into the same folder add theirs, a run run again keeps its
/// place, a run whose CSV is gone leaves the page, and a run from a page that kept no
/// summaries (an older version's) is listed by its files.
#[test]
fn the_index_lists_every_run_in_the_folder() {
    let d = tmp("every-run");
    for (name, thrust) in [("first", 10), ("second", 4)] {
        fs::write(
            d.join(format!("{name}.toml")),
            format!("duration = 0.5\n[inputs]\nT2 = {thrust}\n"),
        )
        .unwrap();
    }
    let run = |args: &[&str]| {
        let o = maarco(args, &d);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    };
    let page = || fs::read_to_string(d.join("o/index.html")).unwrap();
    let order = |page: &str, names: &[&str]| -> Vec<usize> {
        names
            .iter()
            .map(|n| {
                page.find(&format!("<section id=\"{n}\">"))
                    .unwrap_or_else(|| panic!("the page lacks {n}"))
            })
            .collect()
    };
    run(&["simulate", "first.toml", "--out", "o", "-q"]);
    run(&["simulate", "second.toml", "--out", "o", "-q"]);
    let p = page();
    assert!(p.contains("2 runs in this folder"), "{p}");
    assert!(
        p.contains("rv-data\">{\"version\":2,\"name\":\"first\""),
        "the first run's view stays"
    );
    run(&["paper", "--duration", "0.2", "--out", "o", "-q"]);
    run(&["simulate", "first.toml", "--out", "o", "-q"]);
    let p = page();
    let at = order(
        &p,
        &["first", "second", "forward_thrust", "pitch_sliding_mass"],
    );
    assert!(
        at.windows(2).all(|w| w[0] < w[1]),
        "in the order they came: {at:?}"
    );
    assert!(
        p.contains("8 runs in this folder"),
        "the six paper cases too"
    );
    assert_eq!(p.matches("<section id=\"first\">").count(), 1, "first once");
    // A run whose CSV is gone leaves the page at the next command.
    fs::remove_file(d.join("o/second.csv")).unwrap();
    run(&["simulate", "first.toml", "--out", "o", "-q"]);
    assert!(!page().contains("<section id=\"second\">"));
    // A page without the markers (an older maarco's): its runs are listed by their files.
    fs::write(d.join("o/index.html"), "<html>old</html>").unwrap();
    run(&["simulate", "first.toml", "--out", "o", "-q"]);
    let p = page();
    assert!(
        p.contains("<a href=\"yaw_thrust.csv\">yaw_thrust.csv</a>") && p.contains("an earlier run"),
        "{p}"
    );
    assert_eq!(
        p.matches("<section id=").count(),
        7,
        "first and the six paper cases"
    );
    fs::remove_dir_all(&d).unwrap();
}

/// `maarco models` says where a first scenario goes: the net vertical
/// force at rest with the defaults, the speed it sinks at, and the ballast that balances
/// it, each computed from the model; followed, the advice holds: that ballast makes the
/// rover neutral, and the sinking speed is what a run reaches.
#[test]
fn models_says_the_defaults_sink_and_what_balances_them() {
    let o = maarco(&["models"], Path::new("."));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let line = text
        .lines()
        .find(|l| l.contains("at rest with every input at its default"))
        .expect("the defaults' line");
    assert!(line.contains("the rover sinks"), "{line}");
    let number_after = |what: &str| -> f64 {
        let rest =
            &line[line.find(what).unwrap_or_else(|| panic!("{what}: {line}")) + what.len()..];
        rest.split_whitespace().next().unwrap().parse().unwrap()
    };
    let speed = number_after("to a steady ");
    let ballast = number_after("B2 + B5 = ");
    // The advice, followed: neutral with it, sinking at that speed without.
    let case = format!(
        r#"{{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {{"B2": {}, "B5": {}}}}}"#,
        ballast / 2.0,
        ballast / 2.0
    );
    let o = maarco_stdin(&["eval"], &case);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["f"][2].as_f64().unwrap().abs() < 1e-3, "{}", v["f"]);
    let d = tmp("defaults");
    fs::write(d.join("s.toml"), "duration = 60\noutput_interval = 1\n").unwrap();
    let o = maarco(&["simulate", "s.toml", "--out", "o", "-q"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = fs::read_to_string(d.join("o/s.csv")).unwrap();
    let u3: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(9)
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (u3 + speed).abs() < 1e-3 * speed,
        "the run sinks at {u3}, models says {speed}"
    );
    fs::remove_dir_all(&d).unwrap();
}
