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
//! time (with `--method`) instead.
//!
//! Run: `cargo run --release -p maarco-runtime --example tolerance_ladder --
//! [--method dopri5|dop853] [--reference dopri5|dop853] [--h-max S] [--steps yaw_thrust]`

use maarco_runtime::integrator::{Method, Options};
use maarco_runtime::model::RoverModel;
use maarco_runtime::paper::paper_cases;
use maarco_runtime::rover::Rover;
use maarco_runtime::scenario::Scenario;
use maarco_runtime::sim::{Sample, SimOutcome, simulate};

/// The reference tolerances.
const REFERENCE: (f64, f64) = (1e-12, 1e-14);

/// The method named after `flag` on the command line (`default` without the flag); exits
/// with status 2 on a bad or missing name.
fn method_arg(args: &[String], flag: &str, default: Method) -> Method {
    match args.iter().position(|a| a == flag) {
        None => default,
        Some(i) => match args.get(i + 1).map(|m| m.parse()) {
            Some(Ok(m)) => m,
            Some(Err(e)) => {
                eprintln!("{flag}: {e}");
                std::process::exit(2);
            }
            None => {
                eprintln!("{flag} needs a value: dopri5 or dop853");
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
) -> SimOutcome {
    let m = Rover::from_partial(&s.params);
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
fn max_pos_diff(a: &[Sample], b: &[Sample]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..3).map(move |i| (x.q[i] - y.q[i]).abs()))
        .fold(0.0, f64::max)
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
            Method::Dop853 => Method::Dopri5,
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
