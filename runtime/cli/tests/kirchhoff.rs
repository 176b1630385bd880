//! `maarco_kirchhoff` (docs/model.md section 13) through every command that chooses a
//! model: `models` lists it with its title, `eval` takes `"model"`, a scenario's `model`
//! key or the `--model` flag runs it in `simulate`, `linearize` and `trim`, and
//! `paper --model` runs the six cases with it. Nothing in the CLI names it: the registry of generated models carries it.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn maarco(args: &[&str], cwd: &Path, input: Option<&str>) -> Output {
    use std::io::Write;
    let mut c = Command::new(env!("CARGO_BIN_EXE_maarco"))
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let mut stdin = c.stdin.take().unwrap();
    stdin.write_all(input.unwrap_or("").as_bytes()).unwrap();
    drop(stdin);
    let o = c.wait_with_output().unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("maarco-kirchhoff-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

#[test]
fn every_command_that_chooses_a_model_runs_maarco_kirchhoff() {
    let d = tmp("commands");
    let models = String::from_utf8(maarco(&["models"], &d, None).stdout).unwrap();
    assert!(
        models.contains("model maarco_kirchhoff: MAARCO amphibious rover")
            && models.contains("Munk's moment"),
        "{models}"
    );

    // eval: the chassis at an angle of attack, not turning: Munk's moment about j_R is
    // the one difference from maarco in f (docs/model.md section 13).
    let point = r#"{"q": [0,0,0,0,0,0], "u": [0.5,0,0.2,0,0,0], "params": {"k_add": 0}}"#;
    let eval = |model: &str| {
        let case = point.replacen('{', &format!("{{\"model\": \"{model}\", "), 1);
        json(&maarco(&["eval"], &d, Some(&case)))
    };
    let (k, m) = (eval("maarco_kirchhoff"), eval("maarco"));
    assert_eq!(k["M"], m["M"], "the same M");
    let f = |v: &serde_json::Value, r: usize| v["f"][r].as_f64().unwrap();
    for r in [0, 1, 2, 3, 5] {
        assert!((f(&k, r) - f(&m, r)).abs() <= 1e-12, "f[{r}]");
    }
    assert!(f(&k, 4) - f(&m, 4) > 1e-3, "Munk's moment about j_R");

    // A scenario naming the model: simulate, linearize and trim.
    let scenario = "model = \"maarco_kirchhoff\"\nduration = 1\n[initial]\nu = [0.2, 0, 0, 0, 0, 0]\n\
                    [inputs]\nT2 = 5\nT5 = 5\nB2 = 4.905\nB5 = 4.905\n";
    fs::write(d.join("k.toml"), scenario).unwrap();
    maarco(&["simulate", "k.toml", "--out", "sim"], &d, None);
    let meta: serde_json::Value =
        serde_json::from_slice(&fs::read(d.join("sim/k.json")).unwrap()).unwrap();
    assert_eq!(meta["model"]["name"], "maarco_kirchhoff");
    for command in ["linearize", "trim"] {
        let out = json(&maarco(
            &[command, "k.toml", "--out", "-", "--quiet"],
            &d,
            None,
        ));
        let text = out.to_string();
        assert!(text.contains("maarco_kirchhoff"), "{command}: {text:.400}");
    }

    // --model in place of the file's key (or of no key): simulate, linearize and trim.
    let plain = scenario.replacen("model = \"maarco_kirchhoff\"\n", "model = \"maarco\"\n", 1);
    fs::write(d.join("p.toml"), &plain).unwrap();
    fs::write(
        d.join("n.toml"),
        scenario.replacen("model = \"maarco_kirchhoff\"\n", "", 1),
    )
    .unwrap();
    for file in ["p.toml", "n.toml"] {
        let out = format!("sim-{file}");
        maarco(
            &[
                "simulate",
                file,
                "--model",
                "maarco_kirchhoff",
                "--out",
                &out,
            ],
            &d,
            None,
        );
        let stem = file.trim_end_matches(".toml");
        let meta: serde_json::Value =
            serde_json::from_slice(&fs::read(d.join(format!("{out}/{stem}.json"))).unwrap())
                .unwrap();
        assert_eq!(meta["model"]["name"], "maarco_kirchhoff", "{file}");
        // The same rows as the file that names the model.
        assert_eq!(
            fs::read(d.join(format!("{out}/{stem}.csv"))).unwrap(),
            fs::read(d.join("sim/k.csv")).unwrap(),
            "{file}"
        );
    }
    for command in ["linearize", "trim"] {
        let by_flag = json(&maarco(
            &[
                command,
                "p.toml",
                "--model",
                "maarco_kirchhoff",
                "--out",
                "-",
                "--quiet",
            ],
            &d,
            None,
        ));
        let by_key = json(&maarco(
            &[command, "k.toml", "--out", "-", "--quiet"],
            &d,
            None,
        ));
        assert_eq!(by_flag["A"], by_key["A"], "{command}");
        assert_eq!(by_flag["eigenvalues"], by_key["eigenvalues"], "{command}");
    }
    let bad = Command::new(env!("CARGO_BIN_EXE_maarco"))
        .args([
            "simulate",
            "p.toml",
            "--model",
            "maarco_wide",
            "--out",
            "wide",
        ])
        .current_dir(&d)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--model") && err.contains("maarco_kirchhoff"),
        "{err}"
    );
    assert!(
        !d.join("wide").exists(),
        "nothing written for a refused model"
    );

    // paper --model: the six cases, the model on the page and in every run's metadata.
    maarco(
        &[
            "paper",
            "--model",
            "maarco_kirchhoff",
            "--out",
            "paper",
            "--duration",
            "1",
            "--quiet",
        ],
        &d,
        None,
    );
    let index = fs::read_to_string(d.join("paper/index.html")).unwrap();
    assert!(index.contains("model maarco_kirchhoff"));
    let meta: serde_json::Value =
        serde_json::from_slice(&fs::read(d.join("paper/forward_thrust.json")).unwrap()).unwrap();
    assert_eq!(meta["model"]["name"], "maarco_kirchhoff");
    let _ = fs::remove_dir_all(&d);
}
