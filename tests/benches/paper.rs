//! Whole simulations through the library entry point (`maarco_sim::sim::simulate`, the
//! one `maarco paper` uses, without writing files): forward thrust at PyDy's RK45 tolerances
//! and at the runtime defaults, all six paper cases at the runtime defaults (one thread and
//! side by side), and all six with the other integrators for comparison.
//!
//! Run: `cargo bench -p maarco-tests --bench paper` (figures in BENCHMARKS.md).

use criterion::{Criterion, criterion_group, criterion_main};

#[path = "common/settings.rs"]
mod settings;
use maarco_cli::input::paper::paper_cases;
use maarco_generated::maarco::{Inputs, Model as Maarco};
use maarco_ode::{Method, Options};
use maarco_sim::Scenario;
use maarco_sim::batch::{Job, default_threads, simulate_all};
use maarco_sim::rover::Rover;
use maarco_sim::sim::{SimConfig, SimOutcome, simulate};
use std::hint::black_box;

/// Model, inputs and config of a case, with the runtime's default method and tolerances
/// (the paper scenario files use the same; set here so a change there cannot move the
/// figures).
fn prepared(s: &Scenario, rtol_atol: Option<(f64, f64)>) -> (Rover<Maarco>, SimConfig) {
    let mut cfg = s.config.clone();
    let (rtol, atol) = rtol_atol.unwrap_or((Options::default().rtol, Options::default().atol));
    cfg.options = Options {
        rtol,
        atol,
        ..Options::default()
    };
    (
        Rover::<Maarco>::new(&s.params).expect("valid parameters"),
        cfg,
    )
}

fn run(s: &Scenario, m: &Rover<Maarco>, cfg: &SimConfig) -> SimOutcome<Inputs> {
    simulate(black_box(m), &s.inputs, black_box(cfg), &mut |_| {})
}

fn bench(c: &mut Criterion) {
    let cases = paper_cases(None, None);
    let ft = cases
        .iter()
        .find(|s| s.name == "forward_thrust")
        .expect("forward_thrust is a paper case");
    // PyDy's figure is scipy's RK45, i.e. Dormand-Prince 5(4): compare with DOPRI5.
    let mut loose = prepared(ft, Some((1e-6, 1e-9)));
    loose.1.options.method = Method::Dopri5;
    let default = prepared(ft, None);
    let all: Vec<(Rover<Maarco>, SimConfig)> = cases.iter().map(|s| prepared(s, None)).collect();

    // The work done, printed once for BENCHMARKS.md (PyDy's RK45 needs 458 RHS calls).
    for (label, (m, cfg)) in [
        ("DOPRI5 at rtol 1e-6/atol 1e-9", &loose),
        ("defaults", &default),
    ] {
        let o = run(ft, m, cfg);
        assert!(o.failure.is_none());
        eprintln!(
            "forward_thrust 20 s, {label}: {} RHS evaluations, {} accepted / {} rejected steps",
            o.stats.evaluations, o.stats.accepted, o.stats.rejected
        );
    }
    // Both tolerances: a step count that hardly falls with the looser one means the step
    // size is limited by stability (stiffness), not accuracy.
    for (s, (m, cfg)) in cases.iter().zip(&all) {
        let o = run(s, m, cfg);
        let (lm, mut lcfg) = prepared(s, Some((1e-6, 1e-9)));
        lcfg.options.method = Method::Dopri5;
        let l = run(s, &lm, &lcfg);
        assert!(o.failure.is_none() && l.failure.is_none(), "{}", s.name);
        eprintln!(
            "{}: defaults {} RHS evaluations ({} accepted / {} rejected); \
             DOPRI5 at rtol 1e-6/atol 1e-9 {} ({} / {}); {} samples",
            s.name,
            o.stats.evaluations,
            o.stats.accepted,
            o.stats.rejected,
            l.stats.evaluations,
            l.stats.accepted,
            l.stats.rejected,
            o.samples.len()
        );
    }

    let mut grp = c.benchmark_group("simulate");
    grp.bench_function("forward_thrust_20s_rtol1e-6_atol1e-9", |b| {
        b.iter(|| run(ft, &loose.0, &loose.1))
    });
    grp.bench_function("forward_thrust_20s_defaults", |b| {
        b.iter(|| run(ft, &default.0, &default.1))
    });
    grp.bench_function("all_six_20s_defaults", |b| {
        b.iter(|| {
            for (s, (m, cfg)) in cases.iter().zip(&all) {
                black_box(run(s, m, cfg));
            }
        })
    });
    // The same six as `maarco paper` runs them: side by side on the machine's cores.
    let jobs: Vec<Job<'_, Rover<Maarco>, _>> = cases
        .iter()
        .zip(&all)
        .map(|(s, (m, cfg))| Job {
            model: m,
            inputs: &s.inputs,
            config: cfg,
        })
        .collect();
    let threads = default_threads();
    eprintln!("all six in parallel: {threads} threads");
    grp.bench_function("all_six_20s_defaults_parallel", |b| {
        b.iter(|| black_box(simulate_all(&jobs, threads)))
    });
    // The other methods, for the comparison of the integrators (BENCHMARKS.md, "Default
    // tolerances"): DOPRI5 at its own loosest robust tolerances, DOP853 (the default
    // before Adams) at the default tolerances, and Adams at the tighter 1e-9 / 1e-12,
    // where it is as accurate as DOP853 at the defaults.
    let variants: [(&str, Method, f64, f64); 3] = [
        ("all_six_20s_dopri5_1e-8", Method::Dopri5, 1e-8, 1e-10),
        ("all_six_20s_dop853_3e-9", Method::Dop853, 3e-9, 3e-12),
        ("all_six_20s_adams_1e-9", Method::Adams, 1e-9, 1e-12),
    ];
    for (label, method, rtol, atol) in variants {
        let runs: Vec<(Rover<Maarco>, SimConfig)> = cases
            .iter()
            .map(|s| {
                let (m, mut cfg) = prepared(s, None);
                cfg.options = Options {
                    method,
                    rtol,
                    atol,
                    ..Options::default()
                };
                (m, cfg)
            })
            .collect();
        let n: usize = cases
            .iter()
            .zip(&runs)
            .map(|(s, (m, cfg))| run(s, m, cfg).stats.evaluations)
            .sum();
        eprintln!("all six, {method} at rtol {rtol:e} / atol {atol:e}: {n} RHS evaluations");
        grp.bench_function(label, |b| {
            b.iter(|| {
                for (s, (m, cfg)) in cases.iter().zip(&runs) {
                    black_box(run(s, m, cfg));
                }
            })
        });
    }
    grp.finish();
}

criterion_group! {
    name = benches;
    config = settings::criterion();
    targets = bench
}
criterion_main!(benches);
