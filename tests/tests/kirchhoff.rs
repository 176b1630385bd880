//! The generated `maarco_kirchhoff` (docs/model.md section 13) where it differs from
//! `maarco` in what it does, against the independent reference (its `M`, `f` and
//! Jacobians at the 252 points are in cross_check.rs):
//!
//! - the ideal-fluid run conserves `u^T M u / 2`, on the generated equations integrated
//!   by the reference's integrator and by the runtime's (the run `maarco simulate` makes),
//!   and `maarco` does not;
//! - pure translation along a principal axis gives `maarco`'s `f`;
//! - the six paper cases run by the runtime agree with the reference's integration of
//!   its own section 13; 5.1 only over its first seconds, as it tumbles (Munk's moment)
//!   from round-off, whose timing no two correct implementations share.

mod support;

use maarco_cli::input::scenario::parse_scenario;
use maarco_generated::maarco::{self as point, Model as Maarco};
use maarco_generated::maarco_kirchhoff::{self as kirchhoff, Model as Kirchhoff};
use maarco_generated::model::Vehicle;
use maarco_sim::rover::Rover;
use maarco_sim::sim::simulate as runtime_simulate;
use maarco_tests::linalg::rel_err;
use maarco_tests::reference::frames::mv;
use maarco_tests::reference::{DragLaw, RefInputs};
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state};
use maarco_tests::simulate::{PAPER_CASES, RefScenario, simulate};
use support::equations::simulate_generated;
use support::names::{gen_inputs, gen_params};

/// The kinetic energy's spread `(max - min) / T(0)` over a run's samples.
fn spread(energies: impl Iterator<Item = f64> + Clone) -> f64 {
    let e0 = energies.clone().next().expect("a sample");
    let (lo, hi) = energies.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), e| {
        (l.min(e), h.max(e))
    });
    (hi - lo) / e0
}

/// Section 13's ideal-fluid run on the generated equations, integrated by the
/// reference's integrator (`rtol = 1e-12`, 60 s): the variant keeps `u^T M u / 2` to
/// 1e-8 of its start, the generated `maarco` spreads it by about 26 %.
#[test]
fn the_generated_variant_conserves_energy_in_the_ideal_fluid() {
    let run = |law| {
        let s = RefScenario::ideal_fluid(law);
        let run = match law {
            DragLaw::Kirchhoff => simulate_generated::<Kirchhoff>(&s),
            _ => simulate_generated::<Maarco>(&s),
        };
        assert_eq!(run.failure, None, "{law:?}");
        assert_eq!(run.samples.len(), 61);
        let [lo, hi] = run.kinetic_energy_range;
        (hi - lo) / run.samples[0].kinetic_energy
    };
    let (k, m) = (run(DragLaw::Kirchhoff), run(DragLaw::Point));
    eprintln!("ideal fluid, reference integrator: spread {k:e} (maarco_kirchhoff), {m:e} (maarco)");
    assert!(k <= 1e-8, "maarco_kirchhoff: {k:e}");
    assert!((0.24..0.28).contains(&m), "maarco: {m}");
}

/// The same run as a user makes it: a scenario file read by the CLI's reader and
/// integrated by the runtime (DOP853, `rtol = 1e-12`), the energy its samples carry (the
/// CSV's `kinetic_energy`), every 0.1 s.
#[test]
fn the_runtime_holds_the_energy_of_the_ideal_fluid() {
    let toml = |model: &str| {
        format!(
            "model = \"{model}\"\nduration = 60.0\noutput_interval = 0.1\n\
             integrator = \"dop853\"\nrtol = 1e-12\natol = 1e-14\n\
             [initial]\nu = [0.3, 0.1, 0.05, 0.5, 0.3, 0.2]\n\
             [params]\ng = 0\nCD_basic = 0\nCA0 = 0\nCdn = 0\n"
        )
    };
    fn energies<V: Vehicle>(toml: &str) -> Vec<f64> {
        let s = parse_scenario("ideal.toml", toml).expect("a valid scenario");
        assert_eq!(s.model, V::INFO.name);
        let rover = Rover::<V>::new(&s.params).expect("valid parameters");
        let out = runtime_simulate(&rover, &s.inputs, &s.config, &mut |_| {});
        assert!(out.failure.is_none(), "{:?}", out.failure);
        assert_eq!(out.samples.len(), 601);
        out.samples.iter().map(|x| x.kinetic_energy).collect()
    }
    let k = energies::<Kirchhoff>(&toml("maarco_kirchhoff"));
    let m = energies::<Maarco>(&toml("maarco"));
    assert!((k[0] - 0.5038).abs() < 1e-4, "T(0) = {}", k[0]);
    let (sk, sm) = (spread(k.iter().copied()), spread(m.iter().copied()));
    eprintln!("ideal fluid, runtime: spread {sk:e} (maarco_kirchhoff), {sm:e} (maarco)");
    assert!(sk <= 1e-8, "maarco_kirchhoff: {sk:e}");
    assert!(sm > 0.2, "maarco: {sm}");
}

/// A rover translating without rotation, its relative velocity along a chassis axis and
/// the arms at multiples of pi/2 (so that the axis is principal for every body's added
/// mass), the flow not accelerating: no Munk moment, no impulse term, the generated
/// variant's `f` is the generated `maarco`'s (gravity, drag, thrust, ballast, sliding
/// masses on). At an angle of attack it is not.
#[test]
fn translation_along_a_principal_axis_gives_maarcos_forcing() {
    let mut rng = Rng::new(0x27_03);
    let mut differs = 0;
    for n in 0..90 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, _) = random_state(&mut rng);
        let quarter = |r: &mut Rng| core::f64::consts::FRAC_PI_2 * (r.unit() * 4.0).floor();
        let inp = RefInputs {
            theta_A: quarter(&mut rng),
            theta_A_d: 0.0,
            theta_A_dd: 0.0,
            theta_C: quarter(&mut rng),
            theta_C_d: 0.0,
            theta_C_dd: 0.0,
            aF: [0.0; 3],
            ..random_inputs(&mut rng)
        };
        let mut u = [0.0; 6];
        u[..3].copy_from_slice(&mv(&maarco_tests::reference::attitude(&q), &inp.vF));
        u[n % 3] += rng.sym(2.0);
        let f = |u: &[f64; 6]| {
            (
                kirchhoff::forcing(
                    &q,
                    u,
                    &gen_inputs::<Kirchhoff>(&inp),
                    &gen_params::<Kirchhoff>(&p),
                ),
                point::forcing(
                    &q,
                    u,
                    &gen_inputs::<Maarco>(&inp),
                    &gen_params::<Maarco>(&p),
                ),
            )
        };
        let (fk, fm) = f(&u);
        assert!(rel_err(&fk, &fm) <= 1e-13, "point {n}: {fk:?} vs {fm:?}");
        // Off the axis the variants part (Munk's moment, the impulse terms).
        u[(n + 1) % 3] += 0.3;
        let (fk, fm) = f(&u);
        if rel_err(&fk, &fm) > 1e-6 {
            differs += 1;
        }
    }
    assert_eq!(differs, 90, "off a principal axis the variants must differ");
}

/// The runtime's run of a paper case under `maarco_kirchhoff` (DOP853 at 1e-12).
fn runtime_run(toml: &str) -> Vec<(f64, [f64; 6], [f64; 6])> {
    let s = parse_scenario("case.toml", toml).expect("valid scenario");
    assert_eq!(s.model, "maarco_kirchhoff");
    let rover = Rover::<Kirchhoff>::new(&s.params).expect("valid parameters");
    let out = runtime_simulate(&rover, &s.inputs, &s.config, &mut |_| {});
    assert!(out.failure.is_none(), "{:?}", out.failure);
    out.samples.iter().map(|x| (x.t, x.q, x.u)).collect()
}

/// The six paper cases under the variant: the runtime (on the generated equations, its
/// own integrator) against the reference's own section 13 and integrator, both at tight
/// tolerances, over 20 s; 5.1 (`forward_thrust`) over its first 3 s, before the
/// round-off-seeded tumble.
#[test]
fn the_paper_cases_under_kirchhoff_agree_with_the_reference() {
    for (name, (case, _, file)) in PAPER_CASES.iter().zip(maarco_cli::input::paper::CASES) {
        assert_eq!(*name, case, "paper case order");
        let until = if *name == "forward_thrust" { 3.0 } else { 20.0 };
        let toml = format!(
            "model = \"maarco_kirchhoff\"\n{}",
            file.replace("integrator = \"adams\"", "integrator = \"dop853\"")
                .replace("rtol = 3e-9", "rtol = 1e-12")
                .replace("atol = 3e-12", "atol = 1e-14")
                .replace("duration = 20.0", &format!("duration = {until:.1}"))
        );
        assert!(
            toml.contains("rtol = 1e-12") && toml.contains(&format!("duration = {until:.1}")),
            "{name}"
        );
        let mut s = RefScenario::paper(name, DragLaw::Kirchhoff).expect("a paper case");
        s.duration = until;
        let run = simulate(&s);
        assert_eq!(run.failure, None, "{name}");
        let rt = runtime_run(&toml);
        assert_eq!(run.samples.len(), rt.len(), "{name}: sample counts");
        let mut g = [0.0f64; 3];
        for (x, (t, q, u)) in run.samples.iter().zip(&rt) {
            assert!(
                (x.t - t).abs() <= 1e-12 * t.max(1.0),
                "{name}: times {} vs {t}",
                x.t
            );
            for i in 0..3 {
                g[0] = g[0].max((x.q[i] - q[i]).abs());
                g[1] = g[1].max((x.q[3 + i] - q[3 + i]).abs());
            }
            g[2] = (0..6).fold(g[2], |m, i| m.max((x.u[i] - u[i]).abs()));
        }
        eprintln!(
            "{name} (maarco_kirchhoff, {until} s): reference vs runtime: position {:e} m, angle {:e} rad, speed {:e}",
            g[0], g[1], g[2]
        );
        assert!(g.iter().all(|&x| x <= 1e-7), "{name}: {g:?}");
    }
}
