//! The C library as C programs use it: `tests/api_test.c` and `examples/simulate.c`
//! compiled with the system C compiler (`$CC`, default `cc`; C99, every warning an
//! error) against `maarco.h` and the library this build made (`libmaarco_c.a`, and the
//! `.so`), then run:
//!
//! - the API test's own checks (every error path, the conventions, threads), with the
//!   static and the shared library;
//! - its evaluations at seeded random points, parameters and inputs filled by name,
//!   against the independent reference (`maarco_tests::reference`) to 1e-9: `M`, `f`,
//!   `q'` and every Jacobian, both models;
//! - the C example's forward-thrust run against `maarco paper`'s (the CLI run here, in
//!   process) to 1e-6 m, also linked by the flags of `bindings/c/maarco.pc`.

use maarco_tests::linalg::rel_err;
use maarco_tests::reference::inputs::INPUT_NAMES;
use maarco_tests::reference::{self, DragLaw, RefParams};
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The directory this build wrote the library into: `target/<profile>/deps`, beside this
/// test. (`cargo build` copies it up to `target/<profile>`; `cargo test` does not, so a
/// copy there may be an older build's.)
fn lib_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("the test's path");
    exe.parent()
        .expect("target/<profile>/deps/<test>")
        .to_path_buf()
}

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A scratch directory of this test.
fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("c-programs")
        .join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run `cmd`, its stdout; a failure shows its stderr.
fn output(cmd: &mut Command) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed ({}):\n{}{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// Compile `source` (relative to this crate) into `exe`, linked as `link` says.
fn compile(source: &str, exe: &Path, link: &[String]) {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let include = crate_dir().join("include");
    output(
        Command::new(cc)
            .args([
                "-std=c99",
                "-O2",
                "-Wall",
                "-Wextra",
                "-pedantic",
                "-Werror",
                "-I",
            ])
            .arg(&include)
            .arg(crate_dir().join(source))
            .args(link)
            .arg("-o")
            .arg(exe),
    );
}

/// The static library and what it needs, as the header says.
fn static_link() -> Vec<String> {
    let a = lib_dir().join("libmaarco_c.a");
    assert!(a.is_file(), "{} was not built", a.display());
    vec![
        a.display().to_string(),
        "-lm".into(),
        "-lpthread".into(),
        "-ldl".into(),
    ]
}

#[test]
fn the_api_test_passes_with_the_static_and_the_shared_library() {
    let dir = scratch("api");
    let exe = dir.join("api_test");
    compile("tests/api_test.c", &exe, &static_link());
    let out = output(&mut Command::new(&exe));
    assert!(out.contains(" checks, 0 failed"), "{out}");
    let so = lib_dir().join("libmaarco_c.so");
    assert!(so.is_file(), "{} was not built", so.display());
    let shared = dir.join("api_test_shared");
    let link = vec![
        format!("-L{}", lib_dir().display()),
        "-lmaarco_c".into(),
        "-lm".into(),
    ];
    compile("tests/api_test.c", &shared, &link);
    let out = output(Command::new(&shared).env("LD_LIBRARY_PATH", lib_dir()));
    assert!(out.contains(" checks, 0 failed"), "{out}");
}

/// One point: the model, its parameters (`None`: all at their defaults, NAN in C),
/// the state and the inputs (reference names, which are the models').
struct Point {
    model: &'static str,
    law: DragLaw,
    params: Option<RefParams>,
    q: [f64; 6],
    u: [f64; 6],
    inputs: reference::RefInputs,
}

fn points() -> Vec<Point> {
    let mut rng = Rng::new(0xC0FF_EE00_0023);
    let mut out = Vec::new();
    for k in 0..60 {
        let (model, law) = match k % 3 {
            0 => ("maarco", DragLaw::Point),
            1 => ("maarco_strip", DragLaw::Strip),
            _ => ("maarco_kirchhoff", DragLaw::Kirchhoff),
        };
        // Every fourth point at the defaults: the C side leaves each parameter NAN and
        // the library derives the derived ones.
        let params = (k % 4 != 0).then(|| perturbed_params(&mut rng, 0.3));
        let (q, u) = random_state(&mut rng);
        out.push(Point {
            model,
            law,
            params,
            q,
            u,
            inputs: random_inputs(&mut rng),
        });
    }
    out
}

/// The points as `api_test eval`'s input: parameters and inputs by name.
fn points_file(points: &[Point]) -> String {
    let mut s = String::new();
    for p in points {
        s += &format!("model {}\n", p.model);
        if let Some(params) = &p.params {
            for (name, v) in RefParams::NAMES.iter().zip(params.to_array()) {
                s += &format!("param {name} {v:e}\n");
            }
        }
        for (name, v) in INPUT_NAMES.iter().zip(p.inputs.to_array()) {
            s += &format!("input {name} {v:e}\n");
        }
        let row = |v: &[f64; 6]| v.map(|x| format!("{x:e}")).join(" ");
        s += &format!("q {}\nu {}\nend\n", row(&p.q), row(&p.u));
    }
    s
}

/// `api_test eval`'s output: per point, the named vectors.
fn parse(out: &str) -> Vec<Vec<(String, Vec<f64>)>> {
    let mut points = vec![Vec::new()];
    for line in out.lines() {
        if line == "end" {
            points.push(Vec::new());
            continue;
        }
        let mut words = line.split_whitespace();
        let name = words.next().unwrap().to_string();
        let values = words.map(|w| w.parse().unwrap()).collect();
        points.last_mut().unwrap().push((name, values));
    }
    points.pop();
    points
}

#[test]
fn the_c_results_match_the_independent_reference() {
    let dir = scratch("reference");
    let exe = dir.join("api_test");
    compile("tests/api_test.c", &exe, &static_link());
    let pts = points();
    let file = dir.join("points.txt");
    std::fs::write(&file, points_file(&pts)).unwrap();
    let results = parse(&output(Command::new(&exe).arg("eval").arg(&file)));
    assert_eq!(results.len(), pts.len());
    let mut worst = (0.0f64, String::new());
    for (k, (p, got)) in pts.iter().zip(&results).enumerate() {
        let params = p.params.unwrap_or_default();
        let r = reference::evaluate_with(p.law, &params, &p.q, &p.u, &p.inputs);
        let j = reference::jacobians(p.law, &params, &p.q, &p.u, &p.inputs);
        let info = maarco_sim::vehicles::find(p.model).unwrap().info();
        // df/dw in the model's scalar input order, by name.
        let df_dw: Vec<f64> = (0..6)
            .flat_map(|r| {
                info.input_scalars.iter().map(move |s| {
                    let c = INPUT_NAMES.iter().position(|n| *n == s.name).unwrap();
                    j.df_dw[r][c]
                })
            })
            .collect();
        let flat = |m: &[[f64; 6]; 6]| m.as_flattened().to_vec();
        let want: [(&str, Vec<f64>); 8] = [
            ("M", flat(&r.m)),
            ("f", r.f.to_vec()),
            ("qdot", r.qdot.to_vec()),
            ("df_dq", flat(&j.df_dq)),
            ("df_du", flat(&j.df_du)),
            ("df_dinputs", df_dw),
            ("dqdot_dq", flat(&j.dqdot_dq)),
            ("dqdot_du", flat(&j.dqdot_du)),
        ];
        for ((name, w), (got_name, g)) in want.iter().zip(got) {
            assert_eq!(name, got_name);
            assert_eq!(w.len(), g.len(), "{name}");
            let e = rel_err(g, w);
            if e > worst.0 || e.is_nan() {
                worst = (
                    if e.is_nan() { f64::INFINITY } else { e },
                    format!(
                        "point {k} ({}): {name}\n  C {g:?}\n  reference {w:?}",
                        p.model
                    ),
                );
            }
        }
    }
    eprintln!(
        "worst relative error, C against the reference: {:e}",
        worst.0
    );
    assert!(worst.0 <= 1e-9, "{:e} at {}", worst.0, worst.1);
}

/// `maarco paper`'s final position of the forward-thrust case: the CLI run in process.
fn paper_final_position() -> [f64; 3] {
    let dir = scratch("paper");
    let out = dir.join("out");
    if out.exists() {
        std::fs::remove_dir_all(&out).unwrap();
    }
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    let code = maarco_cli::run(
        ["maarco", "paper", "--quiet", "--out", out.to_str().unwrap()],
        &mut std::io::empty(),
        &mut stdout,
        &mut stderr,
    );
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&stderr));
    let csv = std::fs::read_to_string(out.join("forward_thrust.csv")).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let last: Vec<f64> = lines
        .next_back()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let at = |n: &str| last[header.iter().position(|h| *h == n).unwrap()];
    assert_eq!(at("t"), 20.0);
    [at("x"), at("y"), at("z")]
}

/// The C example's final position with `steps` RK4 steps.
fn simulate(exe: &Path, steps: usize) -> [f64; 3] {
    let out = output(Command::new(exe).arg(steps.to_string()));
    let line = out
        .lines()
        .find_map(|l| l.strip_prefix("position "))
        .unwrap_or_else(|| panic!("no position in {out}"));
    let v: Vec<f64> = line.split(' ').map(|x| x.parse().unwrap()).collect();
    [v[0], v[1], v[2]]
}

fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn the_c_example_reproduces_maarco_paper() {
    let dir = scratch("simulate");
    let exe = dir.join("simulate");
    compile("examples/simulate.c", &exe, &static_link());
    let paper = paper_final_position();
    let ours = simulate(&exe, 4000);
    let d = distance(&ours, &paper);
    eprintln!("C example {ours:?}, maarco paper {paper:?}: {d:e} m apart");
    assert!(d <= 1e-6, "{d:e} m");
    assert!(ours[0] > 30.0, "the rover moved forward: {ours:?}");
    // The comparison can fail: 100 steps of 0.2 s are some 1e-5 m off.
    let coarse = distance(&simulate(&exe, 100), &paper);
    assert!(coarse > 1e-6, "100 steps agree to {coarse:e} m");
}

/// `bindings/c/maarco.pc` gives the flags a C build needs (pkg-config, where there is
/// one; the file names the release library, the test points it at this build's).
#[test]
fn pkg_config_links_the_example() {
    let pc = std::fs::read_to_string(crate_dir().join("maarco.pc")).unwrap();
    assert!(
        pc.contains(&format!("\nVersion: {}\n", env!("CARGO_PKG_VERSION"))),
        "maarco.pc names another version than the crate's"
    );
    let probe = Command::new("pkg-config").arg("--version").output();
    if !probe.is_ok_and(|o| o.status.success()) {
        eprintln!("no pkg-config on this machine: skipped");
        return;
    }
    let flags = output(
        Command::new("pkg-config")
            .env("PKG_CONFIG_PATH", crate_dir())
            .arg(format!("--define-variable=libdir={}", lib_dir().display()))
            .args(["--cflags", "--libs", "maarco"]),
    );
    let flags: Vec<String> = flags.split_whitespace().map(String::from).collect();
    assert!(
        flags.iter().any(|f| f.ends_with("libmaarco_c.a")),
        "{flags:?}"
    );
    let dir = scratch("pkg-config");
    let (exe, direct) = (dir.join("simulate"), dir.join("simulate_direct"));
    compile("examples/simulate.c", &exe, &flags);
    compile("examples/simulate.c", &direct, &static_link());
    let ours = simulate(&exe, 400);
    assert!(ours[0] > 30.0, "{ours:?}");
    assert_eq!(
        ours,
        simulate(&direct, 400),
        "the library pkg-config names is this build's"
    );
    let released = output(
        Command::new("pkg-config")
            .env("PKG_CONFIG_PATH", crate_dir())
            .args(["--variable=libdir", "maarco"]),
    );
    assert!(
        Path::new(released.trim()).ends_with("target/release"),
        "{released}"
    );
}

/// `examples/timing.c` (BENCHMARKS.md's C side) builds and runs, NAN parameters being
/// their defaults there too.
#[test]
fn the_timing_program_runs() {
    let dir = scratch("timing");
    let exe = dir.join("timing");
    compile("examples/timing.c", &exe, &static_link());
    let model = maarco_sim::vehicles::find("maarco").unwrap();
    let mut state: Vec<String> = [
        0.3, -0.2, 0.5, 0.1, -0.15, 0.4, 0.4, 0.05, -0.03, 0.02, -0.04, 0.08,
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    state.extend(model.inputs().iter().map(|s| s.default.to_string()));
    state.extend(model.params().iter().map(|_| "nan".to_string()));
    let mut child = Command::new(&exe)
        .args(["100", "3"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write as _;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(state.join(" ").as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for mode in ["workspace:", "workspace_moving_M:", "eval:"] {
        assert!(text.lines().any(|l| l.starts_with(mode)), "{text}");
    }
}
