//! The generated strip-drag model (`maarco_strip`, docs/model.md section 11) beside the
//! generated point-drag model (`maarco`): they agree when nothing rotates, and the strip
//! model's drag torque on a spinning drive is the hand-derived quadrature value.
//! (`cross_check.rs` compares both with the independent reference at 252 points.)

use maarco_generated::{maarco as point, maarco_strip as strip};
use maarco_tests::linalg::rel_err;
use maarco_tests::reference::frames::{cross, scale};
use maarco_tests::reference::geometry::{Config, cm_in_r};
use maarco_tests::reference::quadrature::gauss_legendre;
use maarco_tests::reference::{RefInputs, RefParams};
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state};

/// The reference's values as both generated models' structs (the two models have the
/// same parameters and inputs, in the same order; checked here by name).
fn structs(p: &RefParams, i: &RefInputs) -> (point::Params, point::Inputs, strip::Inputs) {
    let names: Vec<&str> = point::INFO.params.iter().map(|p| p.name).collect();
    let strip_names: Vec<&str> = strip::INFO.params.iter().map(|p| p.name).collect();
    assert_eq!(names, strip_names);
    assert_eq!(names, RefParams::NAMES);
    let params = point::Params::from_array(&p.to_array());
    let v = i.to_array();
    let (mut a, mut b) = (point::Inputs::default(), strip::Inputs::default());
    for (k, s) in point::INFO.input_scalars.iter().enumerate() {
        let j = maarco_tests::reference::inputs::INPUT_NAMES
            .iter()
            .position(|n| *n == s.name)
            .expect("a reference input");
        assert_eq!(strip::INFO.input_scalars[k].name, s.name);
        a.set(k, v[j]);
        b.set(k, v[j]);
    }
    (params, a, b)
}

fn strip_params(p: &point::Params) -> strip::Params {
    strip::Params::from_array(&p.to_array())
}

/// Proves docs/model.md section 11's "reduces exactly to the paper model when nothing
/// rotates" for the generated code: with every body's angular velocity zero (u4..u6 = 0,
/// arm rates 0; everything else random: attitude, velocities, sliding masses and their
/// rates, flow) the two generated models' `f` agree to 1e-14 relative, at 300 points.
/// The only difference allowed is the rounding of the six-term quadrature sums. A
/// rotating control point shows the comparison is not empty.
#[test]
fn strip_and_point_models_agree_when_nothing_rotates() {
    let mut rng = Rng::new(0x2602);
    let mut worst = 0.0f64;
    for n in 0..300 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, mut u) = random_state(&mut rng);
        u[3..].fill(0.0);
        let mut inp = random_inputs(&mut rng);
        (inp.theta_A_d, inp.theta_C_d) = (0.0, 0.0);
        let (gp, gi, si) = structs(&p, &inp);
        let fp = point::forcing(&q, &u, &gi, &gp);
        let fs = strip::forcing(&q, &u, &si, &strip_params(&gp));
        let e = rel_err(&fs, &fp);
        assert!(
            e <= 1e-14,
            "point {n}: strip {fs:?} vs point {fp:?} ({e:e})"
        );
        worst = worst.max(e);
        // M is the same model's: bit for bit the same expressions.
        assert_eq!(
            point::mass_matrix(&q, &gi, &gp),
            strip::mass_matrix(&q, &si, &strip_params(&gp))
        );
    }
    eprintln!("generated strip vs point at w = 0: worst relative difference {worst:e}");
    let p = RefParams::default();
    let (gp, gi, si) = structs(&p, &RefInputs::default());
    let u = [0.5, -0.2, 0.1, 0.8, -0.6, 1.5];
    let e = rel_err(
        &strip::forcing(&[0.0; 6], &u, &si, &strip_params(&gp)),
        &point::forcing(&[0.0; 6], &u, &gi, &gp),
    );
    assert!(e > 1e-6, "rotating: strip and point agree ({e:e})");
}

/// Proves the generated strip model's drag torque on a spinning cylinder against a
/// derivation by hand (the derivation is in `reference_strip.rs`,
/// `spinning_cylinder_torque_by_hand`): a cylinder of radius `r`, length `l` spinning at
/// `omega` about a normal axis, centre at rest in still water, feels the torque
/// `-1/2 rho CD r omega |omega| (l/2)^4 sum_i w_i |x_i|^3` along the spin axis from the
/// 6-point Gauss-Legendre rule `(x_i, w_i)` (computed by the reference itself, not taken
/// from the generator). Set-up: every other drag off (links and drive 5 of zero
/// diameter, `CA0 = Cdn = 0`), arms at `pi/2`, the chassis yawing at `omega` with its
/// centre moving so that drive 2's centre is at rest (`v = -omega k_R x r_2`, `r_2` from
/// the reference's geometry). Drive 2 then spins about `k_R`, normal to its axis, and
/// its torque enters the yaw equation through its partial angular velocity: the
/// generated `f_strip - f_point = (0, 0, 0, 0, 0, F_6)` with
/// `F_6 = -1/2 rho CD r omega |omega| (l/2)^4 sum_i w_i |x_i|^3` (to 1e-12 of `|F_6|`).
#[test]
fn a_spinning_drive_feels_the_hand_derived_drag_torque() {
    let p = RefParams {
        d1: 0.0,
        d3: 0.0,
        d4: 0.0,
        d5: 0.0,
        d6: 0.0,
        CA0: 0.0,
        Cdn: 0.0,
        ..RefParams::default()
    };
    let inp = RefInputs::default();
    let (gp, gi, si) = structs(&p, &inp);
    let cfg = Config {
        theta_a: inp.theta_A,
        theta_c: inp.theta_C,
        x_p: 0.0,
        y_p: 0.0,
    };
    let r2 = cm_in_r(&p, &cfg)[2];
    let rule = gauss_legendre();
    let abs_cube: f64 = rule
        .nodes
        .iter()
        .zip(&rule.weights)
        .map(|(x, w)| w * x.abs().powi(3))
        .sum();
    for omega in [2.0, -5.0, 0.3] {
        let v = scale(-omega, &cross(&[0.0, 0.0, 1.0], &r2));
        let u = [v[0], v[1], v[2], 0.0, 0.0, omega];
        let (r, l) = (p.d2 / 2.0, p.l2);
        let f6 = -0.5 * p.rho * p.CD_basic * r * omega * omega.abs() * (l / 2.0).powi(4) * abs_cube;
        let fs = strip::forcing(&[0.0; 6], &u, &si, &strip_params(&gp));
        let fp = point::forcing(&[0.0; 6], &u, &gi, &gp);
        let d: [f64; 6] = core::array::from_fn(|j| fs[j] - fp[j]);
        for (i, di) in d.iter().enumerate() {
            let want = if i == 5 { f6 } else { 0.0 };
            assert!(
                (di - want).abs() <= 1e-12 * f6.abs(),
                "omega {omega}: f_strip - f_point = {d:?}, want F_6 = {f6}"
            );
        }
    }
}
