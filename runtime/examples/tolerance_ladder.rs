//! Convergence study behind the default tolerances (BENCHMARKS.md, "Default tolerances").
//!
//! For each paper case (20 s, output every 0.05 s): the largest position error
//! `max |x|, |y|, |z|` over all output samples against a reference run at rtol 1e-12 /
//! atol 1e-14, and the RHS evaluations, for a ladder of tolerances (mostly `atol = rtol * 1e-3`).
//! With `--steps CASE` it prints that case's accepted step sizes over time instead.
//!
//! Run: `cargo run --release -p maarco-runtime --example tolerance_ladder [-- --steps yaw_thrust]`

use maarco_runtime::integrator::Options;
use maarco_runtime::model::RoverModel;
use maarco_runtime::paper::paper_cases;
use maarco_runtime::rover::Rover;
use maarco_runtime::scenario::Scenario;
use maarco_runtime::sim::{Sample, SimOutcome, simulate};

/// `simulate` of case `s` at the given tolerances; panics if the integration fails.
fn run(s: &Scenario, rtol: f64, atol: f64, progress: &mut dyn FnMut(f64)) -> SimOutcome {
    let m = Rover::from_partial(&s.params);
    let mut cfg = s.config.clone();
    cfg.options = Options {
        rtol,
        atol,
        ..Options::default()
    };
    let o = simulate(&m, &s.inputs, &cfg, progress);
    assert!(o.failure.is_none(), "{} failed at rtol {rtol:e}", s.name);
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
    let cases = paper_cases(None, None);
    if let Some(i) = args.iter().position(|a| a == "--steps") {
        let name = args.get(i + 1).map_or("yaw_thrust", String::as_str);
        let s = cases
            .iter()
            .find(|s| s.name == name)
            .expect("a paper case name");
        let d = Options::default();
        let mut times = vec![0.0];
        run(s, d.rtol, d.atol, &mut |t| times.push(t));
        println!(
            "# {name}: accepted steps at the defaults (rtol {:e}, atol {:e})",
            d.rtol, d.atol
        );
        println!("# t_start  h");
        for w in times.windows(2) {
            println!("{:.6} {:.6e}", w[0], w[1] - w[0]);
        }
        return;
    }

    // `(rtol, atol)`: atol = rtol * 1e-3, plus two looser atol at rtol 1e-8.
    let ladder: [(f64, f64); 10] = [
        (1e-6, 1e-9),
        (3e-7, 3e-10),
        (1e-7, 1e-10),
        (3e-8, 3e-11),
        (1e-8, 1e-11),
        (1e-8, 1e-10),
        (1e-8, 1e-9),
        (3e-9, 3e-12),
        (1e-9, 1e-12),
        (1e-10, 1e-13),
    ];
    println!("case rtol atol rhs_evaluations max_position_error_m");
    let mut totals = vec![0usize; ladder.len()];
    for s in &cases {
        let reference = run(s, 1e-12, 1e-14, &mut |_| {});
        println!(
            "{} 1e-12 1e-14 {} 0 (reference)",
            s.name, reference.stats.evaluations
        );
        for (k, &(rtol, atol)) in ladder.iter().enumerate() {
            let o = run(s, rtol, atol, &mut |_| {});
            totals[k] += o.stats.evaluations;
            println!(
                "{} {rtol:e} {atol:e} {} {:.3e}",
                s.name,
                o.stats.evaluations,
                max_pos_diff(&o.samples, &reference.samples)
            );
        }
    }
    for ((rtol, atol), n) in ladder.iter().zip(totals) {
        println!("all_six {rtol:e} {atol:e} {n}");
    }
}
