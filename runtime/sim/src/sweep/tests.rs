use super::law::{Draws, Law};
use super::metrics::MetricsBuilder;
use super::plan::{Plan, Swept};
use super::runs::{Status, run_one, run_range};
use super::shard::{Shard, chunks};
use crate::profiles::{InputProfile, InputProfiles, Profile};
use crate::rover::Rover;
use crate::scenario::Scenario;
use crate::sim::{Sample, SimConfig, simulate};
use maarco_generated::maarco::{INFO, Model};
use maarco_generated::model::Domain;
use std::sync::atomic::AtomicBool;

/// `n` draws of `law` for the name `name` under `seed` (draw indices `0..n`).
fn draws(law: &Law, domain: Domain, seed: u64, name: &str, n: u64) -> Vec<f64> {
    let d = Draws::new(seed, name);
    (0..n)
        .map(|i| d.value(law, domain, i).expect("in the domain"))
        .collect()
}

fn mean_var(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / (n - 1.0);
    (m, v)
}

/// The sample mean and variance of `x` against a law's mean, variance and fourth central
/// moment: each within `Z` standard errors of its sampling distribution (the mean's
/// `sqrt(var / n)`, the variance's `sqrt((mu4 - var^2) / n)`), nothing tuned to the draws.
fn check_moments(what: &str, x: &[f64], mean: f64, var: f64, mu4: f64) {
    const Z: f64 = 5.0;
    let n = x.len() as f64;
    let (m, v) = mean_var(x);
    let se_mean = (var / n).sqrt();
    let se_var = ((mu4 - var * var) / n).sqrt();
    assert!(
        (m - mean).abs() < Z * se_mean,
        "{what}: mean {m} vs {mean} (standard error {se_mean:.2e})"
    );
    assert!(
        (v - var).abs() < Z * se_var,
        "{what}: variance {v} vs {var} (standard error {se_var:.2e})"
    );
}

/// Draws per moment check. The tolerances are 5 standard errors at whatever n, so n sets
/// only the smallest bias a check can see: about 5 / sqrt(n), 2.5 % of an sd here.
const N: u64 = 40_000;

#[test]
fn normal_draws_have_the_laws_moments() {
    let (mean, sd) = (1.2, 0.1);
    for seed in [42, 7] {
        let x = draws(&Law::Normal { mean, sd }, Domain::Positive, seed, "Cdn", N);
        let var = sd * sd;
        check_moments("normal", &x, mean, var, 3.0 * var * var);
    }
}

#[test]
fn uniform_draws_have_the_laws_moments() {
    let (a, b) = (0.2, 0.3);
    let x = draws(
        &Law::Uniform { low: a, high: b },
        Domain::Positive,
        42,
        "CA0",
        N,
    );
    assert!(x.iter().all(|&v| (a..b).contains(&v)));
    let w = b - a;
    check_moments("uniform", &x, 0.5 * (a + b), w * w / 12.0, w.powi(4) / 80.0);
}

#[test]
fn lognormal_draws_have_the_laws_moments() {
    let (mu, sigma) = (-1.4, 0.2);
    let x = draws(
        &Law::LogNormal { mu, sigma },
        Domain::Positive,
        42,
        "k_add",
        N,
    );
    // ln X is normal(mu, sigma).
    let logs: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let s2 = sigma * sigma;
    check_moments("ln of lognormal", &logs, mu, s2, 3.0 * s2 * s2);
    // X itself: E = exp(mu + s2/2), Var = (e^s2 - 1) e^(2 mu + s2); mu4 from the raw
    // moments E[X^k] = exp(k mu + k^2 s2 / 2).
    let raw = |k: f64| (k * mu + k * k * s2 / 2.0).exp();
    let m = raw(1.0);
    let var = raw(2.0) - m * m;
    let mu4 = raw(4.0) - 4.0 * m * raw(3.0) + 6.0 * m * m * raw(2.0) - 3.0 * m.powi(4);
    check_moments("lognormal", &x, m, var, mu4);
}

/// The standard normal's CDF by Simpson's rule on its density (no erf in `std`).
fn phi_cdf(x: f64) -> f64 {
    let (a, n) = (-12.0, 200_000);
    let h = (x - a) / n as f64;
    let f = |t: f64| (-0.5 * t * t).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let mut s = f(a) + f(x);
    for k in 1..n {
        s += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn draws_outside_the_domain_are_redrawn_giving_the_truncated_law() {
    // A positive parameter, normal(0.3, 0.5): about 27 % of draws fall below 0.
    let (mu, sd) = (0.3, 0.5);
    let x = draws(
        &Law::Normal { mean: mu, sd },
        Domain::Positive,
        3,
        "m_px",
        N,
    );
    assert!(x.iter().all(|&v| v > 0.0));
    // The normal truncated to (0, inf): with alpha = -mu/sd, lambda = pdf(alpha) / (1 -
    // cdf(alpha)), mean mu + sd lambda, variance sd^2 (1 + alpha lambda - lambda^2).
    let alpha = -mu / sd;
    let pdf = (-0.5 * alpha * alpha).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let lambda = pdf / (1.0 - phi_cdf(alpha));
    let mean = mu + sd * lambda;
    let var = sd * sd * (1.0 + alpha * lambda - lambda * lambda);
    // Its fourth central moment, by Simpson on the truncated density.
    let z = 1.0 - phi_cdf(alpha);
    let (n, hi) = (100_000, mu + 12.0 * sd);
    let h = hi / n as f64;
    let g = |t: f64| {
        let u = (t - mu) / sd;
        (t - mean).powi(4) * (-0.5 * u * u).exp() / (sd * (2.0 * std::f64::consts::PI).sqrt() * z)
    };
    let mut mu4 = g(0.0) + g(hi);
    for k in 1..n {
        mu4 += g(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    mu4 *= h / 3.0;
    check_moments("truncated normal", &x, mean, var, mu4);
}

#[test]
fn streams_are_uncorrelated_across_names_and_draws() {
    let law = Law::Normal { mean: 0.0, sd: 1.0 };
    let a = draws(&law, Domain::Any, 42, "Cdn", N);
    let b = draws(&law, Domain::Any, 42, "CA0", N);
    let c = draws(&law, Domain::Any, 43, "Cdn", N);
    let corr = |x: &[f64], y: &[f64]| {
        let (mx, vx) = mean_var(x);
        let (my, vy) = mean_var(y);
        let n = x.len() as f64;
        x.iter()
            .zip(y)
            .map(|(p, q)| (p - mx) * (q - my))
            .sum::<f64>()
            / ((n - 1.0) * (vx * vy).sqrt())
    };
    // Under independence the sample correlation has standard error 1/sqrt(n).
    let limit = 5.0 / (N as f64).sqrt();
    assert!(corr(&a, &b).abs() < limit, "names {}", corr(&a, &b));
    assert!(corr(&a, &c).abs() < limit, "seeds {}", corr(&a, &c));
    assert!(corr(&a[1..], &a[..a.len() - 1]).abs() < limit, "lag 1");
}

fn law_normal(mean: f64, sd: f64) -> Law {
    Law::Normal { mean, sd }
}

fn plan(seed: u64, draws: u64, extra: bool) -> Plan {
    let mut swept = vec![
        Swept::input(&INFO, "T2", Law::Grid(vec![5.0, 10.0, 15.0])).unwrap(),
        Swept::param(&INFO, "Cdn", law_normal(1.2, 0.1)).unwrap(),
        Swept::input(&INFO, "vF_x", Law::Grid(vec![0.0, 0.1])).unwrap(),
    ];
    if extra {
        swept.push(
            Swept::param(
                &INFO,
                "CA0",
                Law::Uniform {
                    low: 0.2,
                    high: 0.3,
                },
            )
            .unwrap(),
        );
    }
    Plan::new(seed, draws, swept).unwrap()
}

#[test]
fn a_runs_values_depend_on_the_seed_and_its_index_only() {
    let p = plan(42, 50, false);
    assert_eq!(p.points(), 6);
    assert_eq!(p.total(), 300);
    // Plan order is the model's: parameters, then inputs in INFO order.
    let names: Vec<&str> = p.swept().iter().map(|s| s.name).collect();
    assert_eq!(names, ["Cdn", "T2", "vF_x"]);
    let more = plan(42, 80, true);
    let names: Vec<&str> = more.swept().iter().map(|s| s.name).collect();
    assert_eq!(names, ["CA0", "Cdn", "T2", "vF_x"]);
    let value = |p: &Plan, run: u64| {
        let mut v = Vec::new();
        p.values(run, &mut v).unwrap();
        v
    };
    let forward: Vec<Vec<f64>> = (0..p.total()).map(|r| value(&p, r)).collect();
    let backward: Vec<Vec<f64>> = (0..p.total()).rev().map(|r| value(&p, r)).collect();
    assert!(forward.iter().eq(backward.iter().rev()));
    // A fresh plan of the same table gives the same values; another seed other draws.
    assert_eq!(value(&plan(42, 50, false), 123), forward[123]);
    assert_ne!(value(&plan(43, 50, false), 123)[0], forward[123][0]);
    // More draws per point keep the earlier runs; another swept name leaves the
    // others' draws as they were.
    for r in 0..p.total() {
        let v = value(&more, r);
        assert_eq!(v[1..], forward[r as usize], "Cdn and the grid of run {r}");
    }
}

#[test]
fn the_grid_is_a_full_factorial_with_common_draws() {
    let p = plan(1, 4, false);
    for draw in 0..4 {
        let mut seen = Vec::new();
        let mut cdn = None;
        for point in 0..p.points() {
            let run = draw * p.points() + point;
            assert_eq!(p.draw_of(run), draw);
            let mut v = Vec::new();
            p.values(run, &mut v).unwrap();
            // Every point of one draw sees the same random values.
            assert_eq!(*cdn.get_or_insert(v[0]), v[0]);
            seen.push((v[1], v[2]));
        }
        // Mixed radix, the last axis (vF_x) fastest.
        assert_eq!(
            seen,
            [
                (5.0, 0.0),
                (5.0, 0.1),
                (10.0, 0.0),
                (10.0, 0.1),
                (15.0, 0.0),
                (15.0, 0.1)
            ]
        );
    }
}

#[test]
fn bad_laws_and_names_are_refused() {
    let e = |r: Result<Swept, super::law::LawError>| r.unwrap_err().0;
    assert!(e(Swept::param(&INFO, "Cdn", law_normal(1.2, -0.1))).contains("not be negative"));
    assert!(e(Swept::param(&INFO, "Cdn", law_normal(-1.0, 0.1))).contains("median"));
    assert!(e(Swept::param(&INFO, "nope", law_normal(1.0, 0.1))).contains("unknown parameter"));
    assert!(e(Swept::input(&INFO, "Cdn", law_normal(1.0, 0.1))).contains("unknown input"));
    assert!(e(Swept::input(&INFO, "x_p_d", law_normal(0.0, 0.1))).contains("derivative"));
    let low_high = Law::Uniform {
        low: 0.3,
        high: 0.2,
    };
    assert!(e(Swept::param(&INFO, "CA0", low_high)).contains("lower end"));
    assert!(e(Swept::param(&INFO, "CA0", Law::Grid(vec![]))).contains("no value"));
    assert!(e(Swept::param(&INFO, "CA0", Law::Grid(vec![0.1, -0.1]))).contains("grid value 1"));
    let big = Law::LogNormal {
        mu: 800.0,
        sigma: 1.0,
    };
    assert!(e(Swept::param(&INFO, "CA0", big)).contains("exp(mu)"));
    // A grid of any value for an input, which has no domain.
    Swept::input(&INFO, "T2", Law::Grid(vec![-5.0, 5.0])).unwrap();
    let twice = vec![
        Swept::param(&INFO, "Cdn", law_normal(1.2, 0.1)).unwrap(),
        Swept::param(&INFO, "Cdn", law_normal(1.2, 0.2)).unwrap(),
    ];
    assert_eq!(Plan::new(1, 1, twice).unwrap_err().name, Some("Cdn"));
    let huge = vec![
        Swept::input(&INFO, "T2", Law::Grid(vec![1.0; 100_000])).unwrap(),
        Swept::input(&INFO, "T5", Law::Grid(vec![1.0; 100_000])).unwrap(),
    ];
    assert!(
        Plan::new(1, 1_000_000, huge)
            .unwrap_err()
            .message
            .contains("2^53")
    );
    assert!(Plan::new(1, 0, vec![]).is_err());
}

#[test]
fn shards_tile_the_runs_and_chunks_skip_what_is_done() {
    for total in [0, 1, 7, 100, 1001] {
        for count in [1, 2, 3, 8, 2000] {
            let mut at = 0;
            for index in 0..count {
                let r = Shard::new(index, count).unwrap().runs(total);
                assert_eq!(r.start, at);
                assert!(r.end - r.start <= total / count + 1);
                at = r.end;
            }
            assert_eq!(at, total);
        }
    }
    assert!(Shard::new(3, 3).is_none());
    assert_eq!(chunks(10..35, &[], 10), [10..20, 20..30, 30..35]);
    // An interrupted chunk committed in part is completed by a shorter one.
    let rest = chunks(10..35, &[10..20, 20..24, 30..35], 10);
    assert_eq!(rest, vec![std::ops::Range { start: 24, end: 30 }]);
    let all = std::ops::Range { start: 0, end: 10 };
    assert!(chunks(0..10, &[all], 4).is_empty());
    assert_eq!(chunks(0..10, &[3..5, 0..2], 4), [2..3, 5..8, 8..10]);
}

fn sample(t: f64, q: [f64; 6], u: [f64; 6], psi: f64) -> Sample<()> {
    let (s, c) = (0.5 * psi).sin_cos();
    Sample {
        t,
        q,
        quat: [c, 0.0, 0.0, s],
        u,
        inputs: (),
        kinetic_energy: 0.0,
    }
}

#[test]
fn metrics_of_a_circle_and_a_line() {
    // A steady turn on a circle of radius r at speed v: heading psi = v t / r, the
    // velocity along the chassis x axis. Rows every dt.
    let (r, v, duration, dt) = (3.0, 0.5, 40.0, 0.05);
    let mut b = MetricsBuilder::new(duration);
    let n = (duration / dt).round() as usize;
    for k in 0..=n {
        let t = k as f64 * dt;
        let psi = v * t / r;
        let q = [
            r * psi.sin(),
            r * (1.0 - psi.cos()),
            0.0,
            0.01 * psi.sin(),
            -0.02,
            psi,
        ];
        b.push(&sample(t, q, [v, 0.0, 0.0, 0.0, 0.0, v / r], psi));
    }
    let m = b.finish().unwrap();
    assert_eq!(m.t_end, duration);
    assert!((m.path_length - v * duration).abs() < 1e-12);
    assert!((m.mean_speed - v).abs() < 1e-12);
    assert!(
        (m.turn_radius.unwrap() - r).abs() < 1e-12,
        "{:?}",
        m.turn_radius
    );
    assert!((m.max_abs_phi - 0.01).abs() < 1e-6);
    assert_eq!(m.max_abs_theta, 0.02);
    // A straight line: no turn radius.
    let mut b = MetricsBuilder::new(10.0);
    for k in 0..=10 {
        let t = k as f64;
        b.push(&sample(
            t,
            [v * t, 0.0, 0.0, 0.0, 0.0, 0.0],
            [v, 0.0, 0.0, 0.0, 0.0, 0.0],
            0.0,
        ));
    }
    let m = b.finish().unwrap();
    assert_eq!(m.turn_radius, None);
    assert!((m.path_length - 10.0 * v).abs() < 1e-12);
    assert!(MetricsBuilder::new(1.0).finish().is_none());
}

/// The forward-thrust case, 4 s.
fn base() -> Scenario {
    let mut inputs = InputProfiles::defaults(&INFO);
    for (name, v) in [("T2", 10.0), ("T5", 10.0), ("B2", 4.905), ("B5", 4.905)] {
        inputs.set_named(&INFO, name, InputProfile::Scalar(Profile::Constant(v)));
    }
    Scenario {
        name: "forward".into(),
        description: String::new(),
        config: SimConfig {
            duration: 4.0,
            ..SimConfig::default()
        },
        model: INFO.name,
        params: vec![None; INFO.params.len()],
        inputs,
    }
}

#[test]
fn a_run_is_the_simulation_of_its_values() {
    let p = plan(42, 3, true);
    let base = base();
    let stop = AtomicBool::new(false);
    for run in [0, 7, 17] {
        let out = run_one::<Model>(&base, &p, run, &stop, true).unwrap();
        let mut v = Vec::new();
        p.values(run, &mut v).unwrap();
        assert_eq!(out.row.values, v);
        // The same scenario written out by hand: Cdn and CA0 given, T2 and vF_x set.
        let mut params = vec![None; INFO.params.len()];
        // Plan order: CA0, Cdn, T2, vF_x.
        params[INFO.param_index("CA0").unwrap()] = Some(v[0]);
        params[INFO.param_index("Cdn").unwrap()] = Some(v[1]);
        let mut inputs = base.inputs.clone();
        inputs.set_named(&INFO, "T2", InputProfile::Scalar(Profile::Constant(v[2])));
        let z = Profile::Constant(0.0);
        inputs.set_named(
            &INFO,
            "vF",
            InputProfile::Vector([Profile::Constant(v[3]), z.clone(), z]),
        );
        let rover = Rover::<Model>::new(&params).unwrap();
        let alone = simulate(&rover, &inputs, &base.config, &mut |_| {});
        assert_eq!(out.samples, alone.samples, "run {run}");
        let last = alone.samples.last().unwrap();
        let Status::Ok(m) = out.row.status else {
            panic!("run {run} failed: {:?}", out.row.status)
        };
        assert_eq!((m.q, m.u, m.t_end), (last.q, last.u, last.t));
        assert_eq!(out.row.steps, alone.stats.accepted as u64);
    }
    // Side by side on threads: the same rows in run order.
    let one = run_range::<Model>(&base, &p, 3..9, 1, &stop, false);
    let two = run_range::<Model>(&base, &p, 3..9, 2, &stop, false);
    let rows = |v: Vec<Option<super::RunOutput<_>>>| -> Vec<super::RunRow> {
        v.into_iter().map(|o| o.unwrap().row).collect()
    };
    let one = rows(one);
    assert_eq!(one, rows(two));
    assert_eq!(
        one.iter().map(|r| r.run).collect::<Vec<_>>(),
        [3, 4, 5, 6, 7, 8]
    );
    // Stopped: nothing is done.
    let stopped = AtomicBool::new(true);
    assert!(
        run_range::<Model>(&base, &p, 0..4, 2, &stopped, false)
            .iter()
            .all(Option::is_none)
    );
}

#[test]
fn a_failed_run_is_a_row_with_its_reason() {
    // A drive so wide that its derived mass overflows is refused at the start; the
    // other runs go on.
    let swept = vec![Swept::param(&INFO, "d2", Law::Grid(vec![1e200, 0.0635])).unwrap()];
    let p = Plan::new(1, 1, swept).unwrap();
    let stop = AtomicBool::new(false);
    let rows = run_range::<Model>(&base(), &p, 0..2, 2, &stop, false);
    let status: Vec<&Status> = rows
        .iter()
        .map(|o| &o.as_ref().unwrap().row.status)
        .collect();
    assert!(matches!(status[1], Status::Ok(_)), "{:?}", status[1]);
    let Status::Failed(why) = status[0] else {
        panic!("{:?}", status[0])
    };
    assert!(
        why.contains("params.m2") && why.contains("d2 = 1e200"),
        "{why}"
    );
}

#[test]
fn only_constant_inputs_are_swept() {
    let mut base = base();
    base.inputs.set_named(
        &INFO,
        "T2",
        InputProfile::Scalar(Profile::Step(vec![(0.0, 1.0), (1.0, 2.0)])),
    );
    let e = plan(1, 1, false).check_base(&INFO, &base).unwrap_err();
    assert_eq!(e.name, Some("T2"));
    assert!(e.message.contains("step profile"), "{e}");
    plan(1, 1, false).check_base(&INFO, &self::base()).unwrap();
}
