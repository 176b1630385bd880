//! The example is a test: its forward-thrust run (the program `maarco-examples`, run as
//! a user runs it) ends within 1e-6 m of `maarco paper`'s (the CLI run here, in process).

use std::path::PathBuf;
use std::process::Command;

/// The example's final position with `steps` RK4 steps.
fn example(steps: usize) -> [f64; 3] {
    let out = Command::new(env!("CARGO_BIN_EXE_maarco-examples"))
        .arg(steps.to_string())
        .output()
        .expect("the example runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let q = text
        .lines()
        .find_map(|l| l.strip_prefix("q ["))
        .unwrap_or_else(|| panic!("no q in {text}"));
    let v: Vec<f64> = q
        .trim_end_matches(']')
        .split(", ")
        .map(|x| x.parse().unwrap())
        .collect();
    [v[0], v[1], v[2]]
}

/// `maarco paper`'s final position of the forward-thrust case.
fn paper() -> [f64; 3] {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("examples-paper");
    if out.exists() {
        std::fs::remove_dir_all(&out).unwrap();
    }
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    let args = ["maarco", "paper", "--quiet", "--out", out.to_str().unwrap()];
    let code = maarco_cli::run(args, &mut std::io::empty(), &mut stdout, &mut stderr);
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

fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn the_example_reproduces_maarco_paper() {
    let paper = paper();
    let ours = example(4000);
    let d = distance(&ours, &paper);
    eprintln!("example {ours:?}, maarco paper {paper:?}: {d:e} m apart");
    assert!(d <= 1e-6, "{d:e} m");
    assert!(ours[0] > 30.0, "the rover moved forward: {ours:?}");
    // The comparison can fail: 100 steps of 0.2 s are some 1e-5 m off.
    let coarse = distance(&example(100), &paper);
    assert!(coarse > 1e-6, "100 steps agree to {coarse:e} m");
}
