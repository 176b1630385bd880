//! `maarco linearize` and `maarco trim` end to end: outputs, exit codes, messages.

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

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("maarco-lin-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn scenario(case: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{case}.toml"))
        .display()
        .to_string()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&fs::read(path).unwrap()).unwrap()
}

#[test]
fn linearize_writes_named_matrices_and_a_table() {
    let d = tmp("lin");
    let o = maarco(
        &[
            "linearize",
            &scenario("yaw_thrust"),
            "--at",
            "1.5",
            "--out",
            "lin.json",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let table = text(&o.stdout);
    assert!(
        table.contains("linearized at t = 1.5 s") && table.contains("moves most"),
        "{table}"
    );
    let v = json(&d.join("lin.json"));
    assert_eq!(v["scenario"], "yaw_thrust");
    assert_eq!(v["t"], 1.5);
    assert_eq!(v["inputs"].as_array().unwrap().len(), 22);
    assert_eq!(v["inputs"][16], "vF_x");
    assert_eq!(v["local"]["states"][3], "rot_1");
    assert_eq!(v["euler"]["states"][4], "theta");
    for m in ["local", "euler"] {
        assert_eq!(v[m]["A"].as_array().unwrap().len(), 12);
        assert_eq!(v[m]["B"].as_array().unwrap().len(), 12);
        assert_eq!(v[m]["B"][6].as_array().unwrap().len(), 22);
    }
    let modes = v["modes"]["list"].as_array().unwrap();
    let count: usize = modes
        .iter()
        .map(|m| {
            if m["oscillatory"].as_bool().unwrap() {
                2
            } else {
                1
            }
        })
        .sum();
    assert_eq!(count, 12);
    assert_eq!(v["modes"]["eigenvalues"].as_array().unwrap().len(), 12);
    // Turning: the run moved (the state at 1.5 s is not the initial one).
    assert!(v["u"][5].as_f64().unwrap().abs() > 1.0, "{}", v["u"]);
    // `--out -`: the JSON on stdout, the table on stderr.
    let o = maarco(
        &["linearize", &scenario("forward_thrust"), "--out", "-"],
        &d,
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["t"], 0.0);
    assert!(text(&o.stderr).contains("modes of A"));
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn trim_writes_the_trim_point() {
    let d = tmp("trim");
    let o = maarco(&["trim", &scenario("rise_buoyancy"), "--out", "t.json"], &d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v = json(&d.join("t.json"));
    let u3 = v["trim"]["u"][2].as_f64().unwrap();
    assert!(u3 > 0.5, "rises: {}", v["trim"]);
    assert!(
        v["trim"]["residual_norm"].as_f64().unwrap()
            <= 1e-12 * v["trim"]["scale"].as_f64().unwrap()
    );
    assert!(text(&o.stdout).contains("u3 = "), "{}", text(&o.stdout));
    fs::remove_dir_all(&d).unwrap();
}

/// The simplest equilibria, as a user writes them: neutral ballast at
/// rest and from a moving start, for both drag laws. Each is a trim point at rest whose
/// force scale is the size of the forces that cancel, not their rounding-level sum.
#[test]
fn trim_finds_the_neutral_equilibria() {
    let d = tmp("neutral");
    for (file, text_) in [
        (
            "rest.toml",
            "duration = 1\n[inputs]\nB2 = 4.905\nB5 = 4.905\n",
        ),
        (
            "moving.toml",
            "duration = 1\n[initial]\nu = [0.5, 0, 0.1, 0, 0, 0.3]\n[inputs]\nB2 = 4.905\nB5 = 4.905\n",
        ),
        (
            "strip.toml",
            "model = \"maarco_strip\"\nduration = 1\n[inputs]\nB2 = 4.905\nB5 = 4.905\n",
        ),
    ] {
        fs::write(d.join(file), text_).unwrap();
        let o = maarco(&["trim", file, "--out", "t.json"], &d);
        assert!(o.status.success(), "{file}: {}", text(&o.stderr));
        let v = json(&d.join("t.json"));
        let u: Vec<f64> = (0..6)
            .map(|i| v["trim"]["u"][i].as_f64().unwrap())
            .collect();
        assert!(u.iter().all(|x| x.abs() < 1e-5), "{file}: at rest: {u:?}");
        let scale = v["trim"]["scale"].as_f64().unwrap();
        assert!(
            scale > 1.0,
            "{file}: the scale is newtons, not rounding: {scale}"
        );
    }
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_times_and_outputs_are_refused() {
    let d = tmp("bad");
    for at in ["-1", "21", "nan", "inf"] {
        let o = maarco(&["linearize", &scenario("forward_thrust"), "--at", at], &d);
        assert_eq!(o.status.code(), Some(2), "--at {at}");
        let e = text(&o.stderr);
        assert!(e.contains("--at") && e.contains("20"), "{e}");
    }
    // Never through a link, never onto a folder.
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(d.join("elsewhere.json"), d.join("link.json")).unwrap();
        let o = maarco(
            &["trim", &scenario("forward_thrust"), "--out", "link.json"],
            &d,
        );
        assert_eq!(o.status.code(), Some(2));
        assert!(
            text(&o.stderr).contains("symbolic link"),
            "{}",
            text(&o.stderr)
        );
        assert!(!d.join("elsewhere.json").exists());
    }
    fs::create_dir_all(d.join("folder")).unwrap();
    let o = maarco(
        &["trim", &scenario("forward_thrust"), "--out", "folder"],
        &d,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("is a directory"),
        "{}",
        text(&o.stderr)
    );
    let o = maarco(
        &[
            "trim",
            &scenario("forward_thrust"),
            "--out",
            "nowhere/t.json",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    // A scenario error names its file and key, as for `simulate`.
    fs::write(d.join("bad.toml"), "duration = -1\n").unwrap();
    let o = maarco(&["trim", "bad.toml"], &d);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("bad.toml:1:") && text(&o.stderr).contains("duration"));
    // Nothing written by the refused runs but what the test made.
    let mut left: Vec<String> = fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["bad.toml", "folder", "link.json"]);
    fs::remove_dir_all(&d).unwrap();
}

#[test]
fn no_trim_point_and_a_failed_run_are_errors() {
    let d = tmp("fail");
    // No drag at all: nothing balances the thrust.
    let src = fs::read_to_string(scenario("forward_thrust"))
        .unwrap()
        .replace(
            "[inputs]",
            "[params]\nCA0 = 0\nCdn = 0\nCD_basic = 0\n\n[inputs]",
        );
    fs::write(d.join("nodrag.toml"), src).unwrap();
    let o = maarco(&["trim", "nodrag.toml", "--out", "t.json"], &d);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(
        e.contains("no trim point found after") && e.contains("residual"),
        "{e}"
    );
    assert!(!d.join("t.json").exists());
    // The run to --at fails: the error says so, nothing written.
    let src = fs::read_to_string(scenario("yaw_thrust"))
        .unwrap()
        .replace("atol = 3e-12", "atol = 3e-12\nmax_steps = 5");
    fs::write(d.join("short.toml"), src).unwrap();
    let o = maarco(
        &["linearize", "short.toml", "--at", "5", "--out", "l.json"],
        &d,
    );
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(
        e.contains("the run to t = 5 failed") && e.contains("max_steps"),
        "{e}"
    );
    assert!(!d.join("l.json").exists());
    fs::remove_dir_all(&d).unwrap();
}
