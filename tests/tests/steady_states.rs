//! The hand-derived steady states of `steady` (terminal speeds, the steady turn)
//! are equilibria of the reference equations of motion.

use maarco_tests::reference::{RefInputs, RefParams, forcing};
use maarco_tests::sampling::{Rng, perturbed_params};
use maarco_tests::steady::{
    forward_terminal_speed, net_lift, rise_terminal_speed, yaw_steady_state,
};

fn ballast(p: &RefParams) -> f64 {
    (p.m_px + p.m_py) * p.g / 2.0
}

/// Thrusts `t2`, `t5` with the ballast that carries the sliding masses (5.1, 5.3).
fn thrusting(p: &RefParams, t2: f64, t5: f64) -> RefInputs {
    let w = ballast(p);
    RefInputs {
        T2: t2,
        T5: t5,
        B2: w,
        B5: w,
        ..RefInputs::default()
    }
}

#[test]
fn case_5_1_forward_speed_is_an_equilibrium() {
    let p = RefParams::default();
    let inp = thrusting(&p, 10.0, 10.0);
    let v = forward_terminal_speed(&p, 10.0, 10.0);
    assert!(v > 0.5 && v < 5.0, "implausible forward speed {v}");
    let f = forcing(&p, &[0.0; 6], &[v, 0.0, 0.0, 0.0, 0.0, 0.0], &inp);
    assert!(
        f.iter().all(|x| x.abs() < 1e-12 * 20.0),
        "residual at v = {v}: {f:?}"
    );
    // 1% faster must decelerate: it is the drag that balances.
    let f = forcing(&p, &[0.0; 6], &[1.01 * v, 0.0, 0.0, 0.0, 0.0, 0.0], &inp);
    assert!(f[0] < -0.1);
}

#[test]
fn forward_speed_balances_surge_at_any_arm_angle() {
    // Link axes stay in the j_R-k_R plane, so surge drag is arm-independent.
    let mut rng = Rng::new(51);
    for _ in 0..20 {
        let p = RefParams {
            CA0: rng.range(0.1, 0.4),
            ..perturbed_params(&mut rng, 0.3)
        };
        let inp = RefInputs {
            T2: rng.range(1.0, 10.0),
            T5: rng.range(1.0, 10.0),
            theta_A: rng.range(0.0, core::f64::consts::TAU),
            theta_C: rng.range(0.0, core::f64::consts::TAU),
            ..RefInputs::default()
        };
        let v = forward_terminal_speed(&p, inp.T2, inp.T5);
        let f = forcing(&p, &[0.0; 6], &[v, 0.0, 0.0, 0.0, 0.0, 0.0], &inp);
        assert!(
            f[0].abs() < 1e-12 * (inp.T2 + inp.T5),
            "surge residual {}",
            f[0]
        );
    }
}

#[test]
fn case_5_2_rise_speed_is_an_equilibrium() {
    let p = RefParams::default();
    let w = ballast(&p);
    let (b2, b5) = (w + 10.0, w + 10.0);
    assert!((net_lift(&p, b2, b5) - 20.0).abs() < 1e-12);
    let inp = RefInputs {
        B2: b2,
        B5: b5,
        ..RefInputs::default()
    };
    let v = rise_terminal_speed(&p, b2, b5);
    assert!(v > 0.1 && v < 5.0, "implausible rise speed {v}");
    let f = forcing(&p, &[0.0; 6], &[0.0, 0.0, v, 0.0, 0.0, 0.0], &inp);
    assert!(
        f.iter().all(|x| x.abs() < 1e-12 * 20.0),
        "residual at w = {v}: {f:?}"
    );
    let f = forcing(&p, &[0.0; 6], &[0.0, 0.0, 1.01 * v, 0.0, 0.0, 0.0], &inp);
    assert!(f[2] < -0.1);
}

#[test]
fn case_5_3_steady_turn_is_an_equilibrium() {
    let p = RefParams::default();
    let inp = thrusting(&p, 10.0, 5.0);
    let [u1, u2, u6] = yaw_steady_state(&p, 10.0, 5.0);
    println!("5.3 by hand: u1 = {u1}, u2 = {u2}, u6 = {u6}");
    // A fast spin to starboard (T2 > T5 at +y: negative yaw), drifting slowly sideways.
    assert!(
        u6 < -10.0 && u2.abs() < 0.5 && u1.abs() < 0.5,
        "{u1} {u2} {u6}"
    );
    let u = [u1, u2, 0.0, 0.0, 0.0, u6];
    let f = forcing(&p, &[0.0; 6], &u, &inp);
    assert!(
        f.iter().all(|x| x.abs() < 1e-10),
        "the reference's f at the hand-derived turn: {f:?}"
    );
    // Spinning 1% faster must slow down: it is the links' drag that balances the thrust.
    let f = forcing(&p, &[0.0; 6], &[u1, u2, 0.0, 0.0, 0.0, 1.01 * u6], &inp);
    assert!(f[5] > 0.01, "{f:?}");
}
