//! All six paper cases on one thread, timed inside the process: the minimum, tenth
//! percentile and median of 400 runs (BENCHMARKS.md). On a shared machine the minimum and
//! the tenth percentile are steadier than criterion's estimates; criterion's
//! `cargo bench --bench paper` remains the reference figure.
//!
//! Run: `cargo run --release -p maarco-cli --example paper_timing -- [METHOD [RTOL ATOL]]`
//! (default: the runtime's default method and tolerances).

use maarco_cli::input::paper::paper_cases;
use maarco_generated::maarco::Model as Maarco;
use maarco_ode::{Method, Options};
use maarco_sim::rover::Rover;
use maarco_sim::sim::simulate;
use std::hint::black_box;
use std::time::Instant;

/// Argument `i` parsed by `parse`, or `default` when absent; exits with status 2 when
/// malformed.
fn arg<T>(args: &[String], i: usize, default: T, parse: impl Fn(&str) -> Option<T>) -> T {
    match args.get(i) {
        None => default,
        Some(v) => parse(v).unwrap_or_else(|| {
            eprintln!("usage: paper_timing [dopri5|dop853|adams [RTOL ATOL]]; bad `{v}`");
            std::process::exit(2);
        }),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let d = Options::default();
    let number = |v: &str| v.parse::<f64>().ok();
    let method = arg(&args, 1, d.method, Method::from_name);
    let rtol = arg(&args, 2, d.rtol, number);
    let atol = arg(&args, 3, d.atol, number);
    let cases = paper_cases(None, None);
    let prepared: Vec<_> = cases
        .iter()
        .map(|s| {
            let mut cfg = s.config.clone();
            cfg.options = Options {
                method,
                rtol,
                atol,
                ..d
            };
            (
                Rover::<Maarco>::new(&s.params).expect("valid parameters"),
                cfg,
            )
        })
        .collect();
    let (mut evaluations, mut accepted) = (0, 0);
    for (s, (m, c)) in cases.iter().zip(&prepared) {
        let o = simulate(m, &s.inputs, c, &mut |_| {});
        assert!(o.failure.is_none(), "{}", s.name);
        evaluations += o.stats.evaluations;
        accepted += o.stats.accepted;
    }
    let mut ms: Vec<f64> = (0..400)
        .map(|_| {
            let t = Instant::now();
            for (s, (m, c)) in cases.iter().zip(&prepared) {
                black_box(simulate(black_box(m), &s.inputs, black_box(c), &mut |_| {}));
            }
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    println!(
        "{method} rtol {rtol:e} atol {atol:e}: {evaluations} RHS evaluations, {accepted} \
         accepted steps; all six on one thread: min {:.3} ms, p10 {:.3} ms, median {:.3} ms",
        ms[0], ms[40], ms[200]
    );
}
