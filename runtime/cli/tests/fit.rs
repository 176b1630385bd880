//! `maarco fit`: synthetic tank runs made by `maarco simulate` with known
//! coefficients and noise, fitted back from the defaults; two coefficients that act only
//! together reported not identifiable; bad input refused by name.

use serde_json::Value;
use std::path::{Path, PathBuf};

/// Run `maarco ARGS` in-process: (exit code, stdout, stderr).
fn maarco(args: &[&str]) -> (i32, String, String) {
    let mut argv = vec!["maarco"];
    argv.extend_from_slice(args);
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = maarco_cli::run(argv, &mut std::io::empty(), &mut out, &mut err);
    (
        code,
        String::from_utf8_lossy(&out).into_owned(),
        String::from_utf8_lossy(&err).into_owned(),
    )
}

/// A fresh scratch folder for `test`.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("maarco-fit-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// A tank run: thrust steps, a turning arm and a current, `params` its `[params]` lines.
fn scenario(params: &str) -> String {
    format!(
        r#"name = "tank"
duration = 6.0
output_interval = 0.1
rtol = 1e-9
atol = 1e-12

[initial]
q = [0, 0, 0, 0, 0, 0]
u = [0, 0, 0, 0, 0, 0]

[inputs]
T2 = {{ step = [[0, 8], [2, 3], [4, 6]] }}
T5 = {{ step = [[0, 5], [3, 9]] }}
B2 = 4.905
B5 = 4.905
theta_A = {{ smooth = [[1, 1.5707963267948966], [3, 1.2]] }}
vF = [0.05, -0.03, 0]

[params]
{params}
"#
    )
}

/// Deterministic normal deviates (a linear congruential generator and Box-Muller).
struct Noise(u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

/// `maarco simulate` of `toml` in `dir`, its CSV's columns `cols` with noise `sigma`
/// written as `DATA.csv` there (every `every`-th row).
fn synthetic(dir: &Path, toml: &str, cols: &[(&str, f64)], seed: u64) -> PathBuf {
    let truth = dir.join("truth.toml");
    std::fs::write(&truth, toml).expect("write");
    let out = dir.join("sim");
    let (code, _, err) = maarco(&[
        "-q",
        "simulate",
        truth.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out.join("tank.csv")).expect("the run's CSV");
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let at: Vec<usize> = cols
        .iter()
        .map(|(c, _)| header.iter().position(|h| h == c).expect("a CSV column"))
        .collect();
    let mut noise = Noise(seed);
    let mut text = format!(
        "# synthetic tank run: maarco simulate, noise {:?}\nt,{}\n",
        cols,
        cols.iter().map(|c| c.0).collect::<Vec<_>>().join(",")
    );
    for line in lines {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().expect("a number"))
            .collect();
        text.push_str(&format!("{}", v[0]));
        for (k, &i) in at.iter().enumerate() {
            text.push_str(&format!(",{}", v[i] + cols[k].1 * noise.normal()));
        }
        text.push('\n');
    }
    let data = dir.join("DATA.csv");
    std::fs::write(&data, text).expect("write");
    data
}

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("FIT.json")).expect("JSON")
}

const POSE: [(&str, f64); 6] = [
    ("x", 0.002),
    ("y", 0.002),
    ("z", 0.002),
    ("phi", 0.004),
    ("theta", 0.004),
    ("psi", 0.004),
];

#[test]
fn a_synthetic_tank_run_is_fitted_back_within_its_standard_errors() {
    let dir = scratch("recover");
    let truth = [("CD_basic", 1.45), ("Cdn", 0.9), ("cm_x", 0.3)];
    let lines: String = truth.iter().map(|(n, v)| format!("{n} = {v}\n")).collect();
    let data = synthetic(&dir, &scenario(&lines), &POSE, 26);
    let guess = dir.join("guess.toml");
    std::fs::write(&guess, scenario("")).expect("write");
    let fit = dir.join("FIT.json");
    for sigma in [false, true] {
        let mut args = vec![
            "fit",
            guess.to_str().unwrap(),
            "--data",
            data.to_str().unwrap(),
            "--free",
            "CD_basic,Cdn,cm_x",
            "--out",
            fit.to_str().unwrap(),
        ];
        let s = "x=0.002,y=0.002,z=0.002,phi=0.004,theta=0.004,psi=0.004";
        if sigma {
            args.extend(["--sigma", s]);
        }
        let (code, out, err) = maarco(&args);
        eprintln!("{out}{err}");
        assert_eq!(code, 0, "{out}{err}");
        let j = read_json(&fit);
        assert_eq!(j["converged"], true);
        assert_eq!(j["sigma_estimated"], !sigma);
        for (name, value) in truth {
            let est = j["estimate"][name].as_f64().expect("an estimate");
            let se = j["std_error"][name].as_f64().expect("a standard error");
            assert_eq!(j["identifiable"][name], true, "{name}");
            assert!(se > 0.0 && se < 0.05 * value, "{name}: std_error {se}");
            assert!(
                (est - value).abs() <= 4.0 * se,
                "{name}: {est} vs {value} (se {se})"
            );
            assert_eq!(
                j["initial"][name].as_f64(),
                Some(match name {
                    "CD_basic" => 1.1,
                    "Cdn" => 1.2,
                    _ => 0.225,
                })
            );
        }
        // The residuals are the noise: RMS near each column's sigma.
        for (c, s) in POSE {
            let rms = j["residual_rms"][c].as_f64().expect("an RMS");
            assert!(rms > 0.7 * s && rms < 1.3 * s, "{c}: {rms} vs {s}");
        }
        assert!(dir.join("FIT.svg").is_file());
        if !sigma {
            example_in_the_docs(&j, &truth, &dir.join("FIT.svg"));
        }
    }
}

/// docs/identification.md's table (between its markers) is this fit's: compared, or
/// written with the figure `docs/identification.svg` when `MAARCO_UPDATE_DOCS=1`.
fn example_in_the_docs(j: &Value, truth: &[(&str, f64)], svg: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut table = String::from(
        "| parameter | truth | first guess | estimate | std_error | (estimate - truth) / std_error |\n|---|---|---|---|---|---|\n",
    );
    for (name, value) in truth {
        let (e, se) = (
            j["estimate"][name].as_f64().unwrap(),
            j["std_error"][name].as_f64().unwrap(),
        );
        table.push_str(&format!(
            "| `{name}` | {value} | {} | {e:.4} | {se:.2e} | {:+.2} |\n",
            j["initial"][name].as_f64().unwrap(),
            (e - value) / se
        ));
    }
    let rms: Vec<String> = POSE
        .iter()
        .map(|(c, s)| {
            format!(
                "`{c}` {:.2e} (noise {s})",
                j["residual_rms"][c].as_f64().unwrap()
            )
        })
        .collect();
    // No iteration counts: they follow the last bits of the generated arithmetic.
    table.push_str(&format!("\nConverged; residual RMS: {}.\n", rms.join(", ")));
    let doc_path = root.join("docs/identification.md");
    let doc = std::fs::read_to_string(&doc_path).expect("docs/identification.md");
    let (start, end) = ("<!-- fit-example:start -->\n", "<!-- fit-example:end -->");
    let a = doc.find(start).expect("the start marker") + start.len();
    let b = doc.find(end).expect("the end marker");
    let figure = root.join("docs/identification.svg");
    let svg_text = std::fs::read_to_string(svg).expect("FIT.svg");
    if std::env::var_os("MAARCO_UPDATE_DOCS").is_some() {
        std::fs::write(&doc_path, format!("{}{table}{}", &doc[..a], &doc[b..])).expect("write");
        std::fs::write(&figure, &svg_text).expect("write");
        return;
    }
    assert_eq!(
        &doc[a..b],
        table,
        "docs/identification.md's example is not this fit's: MAARCO_UPDATE_DOCS=1 cargo test -p maarco-cli --test fit"
    );
    // The figure is not compared: its text layout follows the machine's fonts.
    assert!(
        figure.is_file(),
        "docs/identification.svg: MAARCO_UPDATE_DOCS=1 cargo test -p maarco-cli --test fit"
    );
}

#[test]
fn two_masses_that_only_act_together_are_not_identifiable() {
    let dir = scratch("together");
    // The sliding masses stay at the centre: m_px and m_py only ever act as their sum.
    let data = synthetic(&dir, &scenario(""), &POSE, 7);
    let guess = dir.join("guess.toml");
    std::fs::write(&guess, scenario("")).expect("write");
    let fit = dir.join("FIT.json");
    let (code, out, err) = maarco(&[
        "fit",
        guess.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
        "--free",
        "m_px,m_py,CD_basic",
        "--out",
        fit.to_str().unwrap(),
    ]);
    eprintln!("{out}{err}");
    assert!(code == 0 || code == 1, "{out}{err}");
    let j = read_json(&fit);
    assert_eq!(j["identifiable"]["m_px"], false);
    assert_eq!(j["identifiable"]["m_py"], false);
    assert_eq!(j["identifiable"]["CD_basic"], true);
    assert!(j["std_error"]["m_px"].is_null());
    let msg = j["unidentified"][0].as_str().expect("a message");
    assert!(
        msg.contains("m_px") && msg.contains("m_py") && !msg.contains("CD_basic"),
        "{msg}"
    );
    assert!(out.contains("not identifiable"), "{out}");
}

#[test]
fn bad_input_is_refused_by_name() {
    let dir = scratch("bad");
    let guess = dir.join("guess.toml");
    std::fs::write(&guess, scenario("")).expect("write");
    let g = guess.to_str().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).expect("write");
        p.to_str().unwrap().to_string()
    };
    let good = write("good.csv", "# ok\nt,x,psi\n0,0,0\n1,0.1,0.2\n2,0.2,0.3\n");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "--free".into(),
                "CD_bsic".into(),
                "--data".into(),
                good.clone(),
            ],
            "`CD_bsic` is not a parameter",
        ),
        (
            vec!["--free".into(), "l1".into(), "--data".into(), good.clone()],
            "no generated sensitivities",
        ),
        (
            vec![
                "--free".into(),
                "cm_x".into(),
                "--data".into(),
                write("col.csv", "t,x,speed\n0,0,0\n"),
            ],
            "column `speed` is not a state",
        ),
        (
            vec![
                "--free".into(),
                "cm_x".into(),
                "--data".into(),
                write("time.csv", "t,x\n0,0\n2,1\n1,2\n"),
            ],
            ":4: t = 1 does not come after",
        ),
        (
            vec![
                "--free".into(),
                "cm_x".into(),
                "--data".into(),
                write("late.csv", "t,x\n0,0\n7,1\n"),
            ],
            "past the scenario's duration",
        ),
        (
            vec![
                "--free".into(),
                "cm_x,cI".into(),
                "--data".into(),
                write("few.csv", "t,x\n0,0\n1,0\n"),
            ],
            "too few for 2 free parameters",
        ),
        (
            vec![
                "--free".into(),
                "cm_x".into(),
                "--data".into(),
                good.clone(),
                "--sigma".into(),
                "x=0.1".into(),
            ],
            "no value for data column `psi`",
        ),
    ];
    for (extra, expected) in cases {
        let mut args = vec!["fit".to_string(), g.to_string()];
        args.extend(extra);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, out, err) = maarco(&refs);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(err.contains(expected), "{args:?}: {err}");
    }
    // A file maarco did not write is never replaced.
    let mine = dir.join("mine.json");
    std::fs::write(&mine, "{}").expect("write");
    let (code, _, err) = maarco(&[
        "fit",
        g,
        "--data",
        &good,
        "--free",
        "cm_x",
        "--out",
        mine.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(std::fs::read_to_string(&mine).unwrap(), "{}");
}
