//! Sixteen pseudo-random scenarios (fixed seed) with every kind of input profile, in both
//! attitude layouts, at the default tolerances with the default method (Adams) and with
//! DOP853, against DOPRI5 at rtol 1e-12: every run must finish and stay within the 1e-7
//! position requirement the defaults were chosen for (BENCHMARKS.md, "Default
//! tolerances"). The paper cases are planar or symmetric and have constant inputs; these
//! are neither, and their knots fall where they may (one at 7.8 s, one ulp below the
//! output time 0.1 * 78, made Adams fail before its first step ignored such an output).

use maarco_cli::input::scenario::parse_scenario;
use maarco_generated::maarco::Model as Maarco;
use maarco_ode::{Method, Options};
use maarco_sim::rover::Rover;
use maarco_sim::sim::simulate;

/// xorshift64: a fixed, dependency-free sequence in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % 10_000) as f64 / 10_000.0
    }
}

/// Scenario `case` as TOML: thrust step and table, ballast, a sliding-mass move, a
/// swinging arm, a current, an initial motion.
fn scenario(case: usize, r: &mut Rng) -> String {
    let attitude = if case.is_multiple_of(2) {
        "quaternion"
    } else {
        "euler"
    };
    let t2 = format!(
        "{{ step = [[0, {:.2}], [{:.2}, {:.2}]] }}",
        10.0 * r.next(),
        1.0 + 8.0 * r.next(),
        10.0 * r.next()
    );
    let t5 = format!(
        "{{ table = [[0, {:.2}], [{:.2}, {:.2}], [{:.2}, {:.2}]] }}",
        10.0 * r.next(),
        2.0 + 3.0 * r.next(),
        10.0 * r.next(),
        6.0 + 3.0 * r.next(),
        10.0 * r.next()
    );
    let (b2, b5) = (3.0 + 4.0 * r.next(), 3.0 + 4.0 * r.next());
    let x_p = format!(
        "{{ smooth = [[0, 0], [{:.2}, {:.3}]] }}",
        2.0 + 5.0 * r.next(),
        0.15 * r.next() - 0.075
    );
    let theta_a = format!(
        "{{ sine = {{ amplitude = {:.2}, frequency = {:.2}, offset = 1.5707963267948966 }} }}",
        0.5 * r.next(),
        0.5 * r.next()
    );
    let v_f = format!(
        "[{:.3}, {:.3}, {:.3}]",
        0.1 * r.next() - 0.05,
        0.1 * r.next() - 0.05,
        0.05 * r.next()
    );
    let u0 = format!(
        "[{:.3}, {:.3}, 0, {:.3}, {:.3}, 0]",
        0.1 * r.next(),
        0.05 * r.next(),
        0.3 * r.next(),
        0.3 * r.next()
    );
    format!(
        "name = \"random_{case}\"\nduration = 10.0\noutput_interval = 0.1\n\
         attitude = \"{attitude}\"\n[initial]\nu = {u0}\n[inputs]\nT2 = {t2}\nT5 = {t5}\n\
         B2 = {b2}\nB5 = {b5}\nx_p = {x_p}\ntheta_A = {theta_a}\nvF = {v_f}\n"
    )
}

#[test]
fn random_scenarios_meet_the_accuracy_requirement_with_both_high_order_methods() {
    let mut r = Rng(12345);
    // Measured on the sixteen: Adams at most 5.7e-8, DOP853 3.8e-8; Adams needs about
    // 0.65x DOP853's evaluations.
    let mut evaluations = [0usize; 2];
    for case in 0..16 {
        let src = scenario(case, &mut r);
        let s = parse_scenario("random.toml", &src).expect("valid scenario");
        let rover = Rover::<Maarco>::new(&s.params).expect("valid parameters");
        let run = |options: Options| {
            let mut cfg = s.config.clone();
            cfg.options = options;
            let o = simulate(&rover, &s.inputs, &cfg, &mut |_| {});
            if let Some(f) = &o.failure {
                panic!("case {case} with {}: {f}\n{src}", options.method);
            }
            o
        };
        let reference = run(Options {
            method: Method::Dopri5,
            rtol: 1e-12,
            atol: 1e-14,
            ..Options::default()
        });
        for (k, method) in [Method::Adams, Method::Dop853].into_iter().enumerate() {
            let o = run(Options {
                method,
                ..Options::default()
            });
            evaluations[k] += o.stats.evaluations;
            let worst = o
                .samples
                .iter()
                .zip(&reference.samples)
                .flat_map(|(a, b)| (0..3).map(move |i| (a.q[i] - b.q[i]).abs()))
                .fold(0.0, f64::max);
            assert!(worst < 1e-7, "case {case}, {method}: {worst:e}\n{src}");
        }
    }
    assert!(
        evaluations[0] * 4 < evaluations[1] * 3,
        "Adams {} vs DOP853 {} evaluations",
        evaluations[0],
        evaluations[1]
    );
}
