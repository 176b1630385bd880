//! Convergence study behind the default tolerances (BENCHMARKS.md, "Default tolerances").
//!
//! For each paper case (20 s, output every 0.05 s): the largest position error
//! `max |x|, |y|, |z|` over all output samples against a reference run at rtol 1e-12 /
//! atol 1e-14, and the RHS evaluations, for a ladder of tolerances (mostly `atol = rtol * 1e-3`)
//! integrated with `--method` (default dopri5). The reference is integrated with
//! `--reference` (default dopri5); each case also prints how far a run of the other method
//! at the reference tolerances is from it (`reference_check`), so the reference's own error
//! can be judged. `--h-max S` bounds the step of the ladder runs (not of the reference;
//! default: no bound). With `--steps CASE` it prints that case's accepted step sizes over
//! time (with `--method`) instead. With `--perturbed RTOL/ATOL ...` it checks the given
//! tolerances on the six cases and five nearby variants of each (thrusts, ballast, slide
//! positions and a weak current moved a little, which breaks the cases' symmetries):
//! a setting that is accurate only on the exact paper cases shows it there.
//!
//! Run: `cargo run --release -p maarco-cli --example tolerance_ladder --
//! [--method dopri5|dop853|adams] [--reference dopri5|dop853|adams] [--h-max S] [--steps yaw_thrust]
//! [--perturbed 3e-9/3e-12 1e-9/3e-10]`

use maarco_cli::input::paper::paper_cases;
use maarco_generated::maarco::{INFO, Inputs, Model as Maarco};
use maarco_ode::{Method, Options};
use maarco_sim::Scenario;
use maarco_sim::rover::Rover;
use maarco_sim::sim::{Sample, SimOutcome, simulate};
use maarco_sim::{InputProfile, Profile};

/// The reference tolerances.
const REFERENCE: (f64, f64) = (1e-12, 1e-14);

/// The method named after `flag` on the command line (`default` without the flag); exits
/// with status 2 on a bad or missing name.
fn method_arg(args: &[String], flag: &str, default: Method) -> Method {
    match args.iter().position(|a| a == flag) {
        None => default,
        Some(i) => match args.get(i + 1).map(|m| (m, Method::from_name(m))) {
            Some((_, Some(m))) => m,
            Some((name, None)) => {
                eprintln!(
                    "{flag}: unknown integrator \"{name}\", expected dopri5, dop853 or adams"
                );
                std::process::exit(2);
            }
            None => {
                eprintln!("{flag} needs a value: dopri5, dop853 or adams");
                std::process::exit(2);
            }
        },
    }
}

/// `simulate` of case `s` with `method` at the given tolerances and largest step; panics
/// if the integration fails.
fn run(
    s: &Scenario,
    (method, h_max): (Method, f64),
    rtol: f64,
    atol: f64,
    progress: &mut dyn FnMut(f64),
) -> SimOutcome<Inputs> {
    let m = Rover::<Maarco>::new(&s.params).expect("valid parameters");
    let mut cfg = s.config.clone();
    cfg.options = Options {
        method,
        rtol,
        atol,
        h_max,
        ..Options::default()
    };
    let o = simulate(&m, &s.inputs, &cfg, progress);
    assert!(
        o.failure.is_none(),
        "{} failed with {method} at rtol {rtol:e}",
        s.name
    );
    o
}

/// Largest position difference over all samples.
fn max_pos_diff(a: &[Sample<Inputs>], b: &[Sample<Inputs>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..3).map(move |i| (x.q[i] - y.q[i]).abs()))
        .fold(0.0, f64::max)
}

/// The paper case `s` moved a little: thrusts and ballast scaled by `1 + d`, `1 - d`,
/// `1 + d / 2`, slide positions shifted by `dx`, `-dx`, a current `(vf, -vf / 2, 0)`.
fn perturbed(s: &Scenario, (d, dx, vf): (f64, f64, f64)) -> Scenario {
    let mut s = s.clone();
    let nudge = |p: &mut Profile, scale: f64, add: f64| {
        if let Profile::Constant(v) = p {
            *v = *v * scale + add;
        }
    };
    for (name, component, scale, add) in [
        ("T2", 0, 1.0 + d, 0.0),
        ("T5", 0, 1.0 - d, 0.0),
        ("B2", 0, 1.0 + d / 2.0, 0.0),
        ("x_p", 0, 1.0, dx),
        ("y_p", 0, 1.0, -dx),
        ("vF", 0, 1.0, vf),
        ("vF", 1, 1.0, -vf / 2.0),
    ] {
        match s.inputs.get_mut(&INFO, name) {
            Some(InputProfile::Scalar(p)) => nudge(p, scale, add),
            Some(InputProfile::Vector(v)) => nudge(&mut v[component], scale, add),
            None => panic!("the model has no input {name}"),
        }
    }
    s
}

/// `--perturbed`: the worst position error of each `RTOL/ATOL` over the paper cases and
/// their variants, against the reference tolerances.
fn run_perturbed(cases: &[Scenario], method: Method, settings: &[String]) {
    let tols: Vec<(f64, f64)> = settings
        .iter()
        .map(|a| {
            let parsed = a
                .split_once('/')
                .and_then(|(r, t)| Some((r.parse().ok()?, t.parse().ok()?)));
            parsed.unwrap_or_else(|| {
                eprintln!("--perturbed takes RTOL/ATOL pairs, got `{a}`");
                std::process::exit(2);
            })
        })
        .collect();
    // The paper case itself first, then five variants.
    let variants = [
        (0.0, 0.0, 0.0),
        (0.01, 0.0, 0.0),
        (-0.013, 0.001, 0.0),
        (0.027, -0.002, 0.0),
        (0.0, 0.0, 0.01),
        (0.005, 0.0005, -0.02),
    ];
    let (ref_rtol, ref_atol) = REFERENCE;
    println!(
        "# method {method}; reference {method} at rtol {ref_rtol:e} atol {ref_atol:e}; \
         max position error [m] per case and variant"
    );
    println!("case variant {}", settings.join(" "));
    let mut worst = vec![(0.0f64, String::new()); tols.len()];
    let mut rhs = vec![0usize; tols.len()];
    for s in cases {
        for (k, &v) in variants.iter().enumerate() {
            let p = perturbed(s, v);
            let reference = run(&p, (method, f64::INFINITY), ref_rtol, ref_atol, &mut |_| {});
            let mut line = format!("{} {k}", s.name);
            for (j, &(rtol, atol)) in tols.iter().enumerate() {
                let o = run(&p, (method, f64::INFINITY), rtol, atol, &mut |_| {});
                let e = max_pos_diff(&o.samples, &reference.samples);
                rhs[j] += o.stats.evaluations;
                if e > worst[j].0 {
                    worst[j] = (e, format!("{} variant {k}", s.name));
                }
                line.push_str(&format!(" {e:.1e}"));
            }
            println!("{line}");
        }
    }
    println!("# setting worst_max_position_error_m (where) rhs_evaluations_all");
    for ((a, (e, at)), n) in settings.iter().zip(&worst).zip(&rhs) {
        println!("{a} {e:.2e} ({at}) {n}");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let method = method_arg(&args, "--method", Method::Dopri5);
    let ref_method = method_arg(&args, "--reference", Method::Dopri5);
    let h_max: f64 = match args.iter().position(|a| a == "--h-max") {
        None => f64::INFINITY,
        Some(i) => match args.get(i + 1).map(|v| v.parse::<f64>()) {
            Some(Ok(h)) if h > 0.0 => h,
            _ => {
                eprintln!("--h-max needs a positive number of seconds");
                std::process::exit(2);
            }
        },
    };
    let cases = paper_cases(None, None);
    if let Some(i) = args.iter().position(|a| a == "--perturbed") {
        let settings: Vec<String> = args[i + 1..]
            .iter()
            .take_while(|a| !a.starts_with("--"))
            .cloned()
            .collect();
        if settings.is_empty() {
            eprintln!("--perturbed needs at least one RTOL/ATOL pair");
            std::process::exit(2);
        }
        run_perturbed(&cases, method, &settings);
        return;
    }
    if let Some(i) = args.iter().position(|a| a == "--steps") {
        let name = args.get(i + 1).map_or("yaw_thrust", String::as_str);
        let s = cases
            .iter()
            .find(|s| s.name == name)
            .expect("a paper case name");
        let d = Options::default();
        let mut times = vec![0.0];
        run(s, (method, h_max), d.rtol, d.atol, &mut |t| times.push(t));
        println!(
            "# {name}: accepted steps of {method} at the default tolerances (rtol {:e}, atol {:e})",
            d.rtol, d.atol
        );
        println!("# t_start  h");
        for w in times.windows(2) {
            println!("{:.6} {:.6e}", w[0], w[1] - w[0]);
        }
        return;
    }

    // `(rtol, atol)`: mostly atol = rtol * 1e-3; a few looser atol (rtol 1e-8 and, for
    // DOP853, coarser rungs, where it becomes interesting).
    let ladder: [(f64, f64); 15] = [
        (1e-5, 1e-8),
        (3e-6, 3e-9),
        (1e-6, 1e-9),
        (3e-7, 3e-10),
        (1e-7, 1e-9),
        (1e-7, 1e-10),
        (3e-8, 1e-9),
        (3e-8, 3e-11),
        (1e-8, 1e-11),
        (1e-8, 1e-10),
        (1e-8, 1e-9),
        (3e-9, 3e-12),
        (1e-9, 1e-12),
        (1e-10, 1e-13),
        (1e-11, 1e-14),
    ];
    let (ref_rtol, ref_atol) = REFERENCE;
    println!(
        "# method {method}, h_max {h_max}; reference {ref_method} at rtol {ref_rtol:e} atol {ref_atol:e}"
    );
    println!("case rtol atol rhs_evaluations max_position_error_m");
    let mut totals = vec![0usize; ladder.len()];
    let mut worst = vec![0.0f64; ladder.len()];
    for s in &cases {
        let reference = run(
            s,
            (ref_method, f64::INFINITY),
            ref_rtol,
            ref_atol,
            &mut |_| {},
        );
        let other = match ref_method {
            Method::Dopri5 => Method::Dop853,
            Method::Dop853 | Method::Adams => Method::Dopri5,
        };
        let check = run(s, (other, f64::INFINITY), ref_rtol, ref_atol, &mut |_| {});
        println!(
            "{} {ref_rtol:e} {ref_atol:e} {} 0 (reference, {ref_method}); reference_check {other} {} {:.3e}",
            s.name,
            reference.stats.evaluations,
            check.stats.evaluations,
            max_pos_diff(&check.samples, &reference.samples)
        );
        for (k, &(rtol, atol)) in ladder.iter().enumerate() {
            let o = run(s, (method, h_max), rtol, atol, &mut |_| {});
            totals[k] += o.stats.evaluations;
            let e = max_pos_diff(&o.samples, &reference.samples);
            worst[k] = worst[k].max(e);
            println!(
                "{} {rtol:e} {atol:e} {} {e:.3e}",
                s.name, o.stats.evaluations
            );
        }
    }
    println!("# all six: rtol atol rhs_evaluations worst_max_position_error_m");
    for (((rtol, atol), n), w) in ladder.iter().zip(totals).zip(worst) {
        println!("all_six {rtol:e} {atol:e} {n} {w:.3e}");
    }
}
