//! The reference's `maarco_kirchhoff` (MODEL.md section 13, `DragLaw::Kirchhoff`) against
//! the consequences section 13 lists, each checked without generated code:
//!
//! - its `M`, built from its own `F*` (the bodies' own mass and inertia plus the fluid's
//!   `A_k`, `J_k`), equals `maarco`'s, built from section 6's totals;
//! - `f_kirchhoff - f_maarco` equals section 13's closed-form difference, written out
//!   here term by term;
//! - pure translation along a principal axis (still flow acceleration) gives `maarco`'s
//!   `f`; at an angle of attack the chassis feels Munk's moment, whose closed form and
//!   sign (it turns a prolate body broadside) are checked;
//! - the fluid's inertia does no work: `u . F*(u' = 0) = 0` in still water, pointwise;
//! - over 60 s in the still, weightless, drag-free fluid the kinetic energy
//!   `u^T M u / 2` stays constant to 1e-8 relative (the reference's own integrator),
//!   where `maarco`'s wanders by about 26 %.

use maarco_tests::linalg::{flat, rel_err};
use maarco_tests::reference::frames::{V3, add, cross, diag_mul, dot, mv, sub};
use maarco_tests::reference::geometry::NB;
use maarco_tests::reference::kane::{generalized_inertia_forces_with, partials};
use maarco_tests::reference::mass::mass_props;
use maarco_tests::reference::motion::motion;
use maarco_tests::reference::{
    DragLaw, RefInputs, RefParams, forcing_with, mass_matrix, mass_matrix_with,
};
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state};
use maarco_tests::simulate::{RefScenario, simulate};

const K: DragLaw = DragLaw::Kirchhoff;

#[test]
fn section_13_split_adds_up_to_section_6() {
    let mut rng = Rng::new(0x13_01);
    for n in 0..50 {
        let p = perturbed_params(&mut rng, 0.3);
        let mp = mass_props(&p);
        for k in 0..NB {
            for i in 0..3 {
                let own = mp.mass[k];
                let (mt, split) = (mp.mt[k][i], own + mp.added_mass[k][i]);
                assert!(
                    (mt - split).abs() <= 1e-14 * mt,
                    "{n} body {k} axis {i}: {mt} vs {split}"
                );
                let (ii, parts) = (
                    mp.inertia[k][i],
                    mp.rigid_inertia[k][i] + mp.added_inertia[k][i],
                );
                assert!(
                    (ii - parts).abs() <= 1e-14 * ii.max(1e-300),
                    "{n} body {k} axis {i}: {ii} vs {parts}"
                );
            }
        }
    }
}

#[test]
fn mass_matrix_equals_maarcos() {
    let mut rng = Rng::new(0x13_02);
    let mut worst = 0.0f64;
    for _ in 0..100 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, _) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        let (mk, mm) = (mass_matrix_with(K, &p, &q, &inp), mass_matrix(&p, &q, &inp));
        worst = worst.max(rel_err(&flat(&mk), &flat(&mm)));
    }
    eprintln!("M kirchhoff vs maarco: worst relative difference {worst:e}");
    assert!(worst <= 1e-13, "{worst:e}");
}

/// `F*` is affine in `u'` with the coefficient `-M`, also when the current and its
/// acceleration are not zero (they must not multiply `u'`).
#[test]
fn inertia_forces_are_affine_in_udot_with_the_mass_matrix() {
    let mut rng = Rng::new(0x13_03);
    for n in 0..30 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        let ud: [f64; 6] = core::array::from_fn(|_| rng.sym(3.0));
        let m = mass_matrix_with(K, &p, &q, &inp);
        let f0 = generalized_inertia_forces_with(K, &p, &q, &u, &[0.0; 6], &inp);
        let f1 = generalized_inertia_forces_with(K, &p, &q, &u, &ud, &inp);
        let pred: [f64; 6] =
            core::array::from_fn(|r| f0[r] - (0..6).map(|s| m[r][s] * ud[s]).sum::<f64>());
        assert!(
            rel_err(&f1, &pred) <= 1e-12,
            "point {n}: {f1:?} vs {pred:?}"
        );
    }
}

/// Section 13's `sum_k [(A_k (aF + w_k x dv_k) - w_k x P_k) . v_k,r - (dv_k x P_k) . w_k,r]`,
/// everything in body `k`'s frame.
fn closed_form_difference(p: &RefParams, q: &[f64; 6], u: &[f64; 6], inp: &RefInputs) -> [f64; 6] {
    let mp = mass_props(p);
    let mo = motion(p, q, u, &[0.0; 6], inp);
    let pv = partials(p, q, inp);
    core::array::from_fn(|r| {
        (0..NB)
            .map(|k| {
                let b = &mo.bodies[k];
                let a: &V3<f64> = &mp.added_mass[k];
                let dv = mv(&b.c_o, &sub(&b.v, &inp.vF));
                let impulse = diag_mul(a, &dv);
                let a_f = mv(&b.c_o, &inp.aF);
                let force = sub(
                    &diag_mul(a, &add(&a_f, &cross(&b.w, &dv))),
                    &cross(&b.w, &impulse),
                );
                dot(&force, &mv(&b.c_o, &pv.v[r][k])) - dot(&cross(&dv, &impulse), &pv.w[r][k])
            })
            .sum()
    })
}

#[test]
fn forcing_differs_from_maarcos_by_the_closed_form() {
    let mut rng = Rng::new(0x13_04);
    let mut worst = 0.0f64;
    for n in 0..100 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        let (fk, fm) = (
            forcing_with(K, &p, &q, &u, &inp),
            forcing_with(DragLaw::Point, &p, &q, &u, &inp),
        );
        let diff: [f64; 6] = core::array::from_fn(|r| fk[r] - fm[r]);
        let want = closed_form_difference(&p, &q, &u, &inp);
        // The difference is a small part of f: measure against f itself.
        let scale = fk.iter().chain(&fm).fold(0.0f64, |m, x| m.max(x.abs()));
        let gap = (0..6)
            .map(|r| (diff[r] - want[r]).abs())
            .fold(0.0, f64::max);
        let size = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(
            size > 1e-6 * scale,
            "point {n}: no difference to check ({size:e})"
        );
        worst = worst.max(gap / scale);
    }
    eprintln!("f_kirchhoff - f_maarco vs closed form: worst {worst:e} of |f|");
    assert!(worst <= 1e-12, "{worst:e}");
}

/// Pure translation (no body rotates: `u4..u6 = 0`, arm rates zero) with every arm at a
/// multiple of pi/2, so that every body's frame is the chassis' up to signs and the
/// relative velocity, along one chassis axis, lies along a principal axis of every
/// dyadic; still flow acceleration. The current may be anything: `u` is chosen so
/// that `dv` is along the axis. Gravity, drag, thrust, ballast and moving sliding masses
/// stay on.
#[test]
fn translation_along_a_principal_axis_gives_maarcos_forcing() {
    let mut rng = Rng::new(0x13_05);
    for n in 0..60 {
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
        let axis = n % 3;
        let vf_r = mv(&maarco_tests::reference::attitude(&q), &inp.vF);
        let mut u = [0.0; 6];
        u[..3].copy_from_slice(&vf_r);
        u[axis] += rng.sym(2.0);
        let fk = forcing_with(K, &p, &q, &u, &inp);
        let fm = forcing_with(DragLaw::Point, &p, &q, &u, &inp);
        assert!(
            rel_err(&fk, &fm) <= 1e-13,
            "point {n} axis {axis}: {fk:?} vs {fm:?}"
        );
    }
}

/// The chassis alone carrying added mass (`k_add = 0`) at an angle of attack `alpha` in
/// its `i-k` plane, not rotating: the one difference from `maarco` is Munk's moment
/// `-dv x A dv` about `j_R`, `rho V U^2 sin(alpha) cos(alpha) (cm_z - cm_x)`, derived by
/// hand. It is positive for `0 < alpha < pi/2` with `cm_z > cm_x`, and a positive turn
/// about `j_R` raises the angle of attack: the prolate body is turned broadside.
#[test]
fn munks_moment_turns_the_chassis_broadside() {
    let p = RefParams {
        k_add: 0.0,
        ..RefParams::default()
    };
    assert!(p.cm_z > p.cm_x);
    let inp = RefInputs::default();
    let v = p.rov_volume();
    for (speed, alpha) in [(0.5, 0.1), (1.0, 0.7), (2.0, 1.2), (1.5, -0.4)] {
        let (s, c) = f64::sin_cos(alpha);
        let u = [speed * c, 0.0, speed * s, 0.0, 0.0, 0.0];
        let q = [0.1, 0.2, 0.3, 0.2, -0.3, 0.5];
        let fk = forcing_with(K, &p, &q, &u, &inp);
        let fm = forcing_with(DragLaw::Point, &p, &q, &u, &inp);
        let munk = p.rho * v * speed * speed * s * c * (p.cm_z - p.cm_x);
        let diff: [f64; 6] = core::array::from_fn(|r| fk[r] - fm[r]);
        let want = [0.0, 0.0, 0.0, 0.0, munk, 0.0];
        let gap = (0..6)
            .map(|r| (diff[r] - want[r]).abs())
            .fold(0.0, f64::max);
        assert!(
            gap <= 1e-12 * munk.abs(),
            "alpha {alpha}: {diff:?} vs {want:?}"
        );
        assert_eq!(munk > 0.0, alpha > 0.0);
    }
}

/// In still water with the configuration frozen, the velocity terms of `F*` do no work
/// under section 13, for any body rates and any (anisotropic) dyadics: `u . F*(u' = 0)`
/// vanishes to rounding, which is why `u^T M u / 2` is conserved. Section 8's does not
/// (`anisotropic_added_mass_does_work_as_model_md_warns` in reference_energy.rs).
#[test]
fn the_fluid_inertia_does_no_work() {
    let mut rng = Rng::new(0x13_06);
    for n in 0..100 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let inp = RefInputs {
            vF: [0.0; 3],
            aF: [0.0; 3],
            ..random_inputs(&mut rng).frozen()
        };
        let power = |law| {
            let fs = generalized_inertia_forces_with(law, &p, &q, &u, &[0.0; 6], &inp);
            let terms: Vec<f64> = (0..6).map(|r| u[r] * fs[r]).collect();
            (
                terms.iter().sum::<f64>(),
                terms.iter().map(|x| x.abs()).sum::<f64>(),
            )
        };
        let (pk, sk) = power(K);
        assert!(pk.abs() <= 1e-13 * sk, "point {n}: u.F* = {pk:e} of {sk:e}");
        let (pm, sm) = power(DragLaw::Point);
        assert!(
            pm.abs() > 1e-6 * sm,
            "point {n}: maarco's u.F* = {pm:e} of {sm:e}"
        );
    }
}

/// MODEL.md section 13's ideal-fluid run ([`RefScenario::ideal_fluid`]), 60 s at
/// `rtol = 1e-12` with the reference's extrapolation integrator: the kinetic energy
/// over every accepted step stays within 1e-8 of its start under section 13 (MODEL.md
/// reports 5e-11), while the paper's added mass takes it from 0.5038 J up to 0.6226 J
/// and down to 0.4922 J, about 26 % of spread.
#[test]
fn kinetic_energy_is_conserved_in_the_ideal_fluid() {
    let spread = |law| {
        let run = simulate(&RefScenario::ideal_fluid(law));
        assert_eq!(run.failure, None, "{law:?}");
        assert_eq!(run.samples.len(), 61, "{law:?}");
        let e0 = run.samples[0].kinetic_energy;
        let [lo, hi] = run.kinetic_energy_range;
        let turned = run.samples.iter().map(|s| s.q[4].abs()).fold(0.0, f64::max);
        eprintln!(
            "{law:?}: T(0) = {e0} J, range [{lo}, {hi}] J, spread {:e} of T(0), \
             max |theta| {turned:.2} rad, {:?}",
            (hi - lo) / e0,
            run.stats
        );
        ((hi - lo) / e0, e0, lo, hi, turned)
    };
    let (sk, _, _, _, turned) = spread(K);
    assert!(sk <= 1e-8, "Kirchhoff: kinetic energy spread {sk:e}");
    // The motion is not trivial: the rover tumbles (Munk's moment).
    assert!(turned > core::f64::consts::PI, "max |theta| {turned}");
    let (sm, e0, lo, hi, _) = spread(DragLaw::Point);
    assert!((0.24..0.28).contains(&sm), "maarco: spread {sm}");
    assert!((e0 - 0.5038).abs() < 1e-4 && (hi - 0.6226).abs() < 1e-4 && (lo - 0.4922).abs() < 1e-4);
}
