//! Energy checks of the reference: the inertia terms do no work when the
//! translational dyadics are isotropic, and long integrations conserve
//! kinetic (plus potential) energy.

use maarco_tests::integrate::rk4_step;
use maarco_tests::linalg::solve_spd;
use maarco_tests::reference::energy::{kinetic_energy, momentum, potential_energy};
use maarco_tests::reference::kane::generalized_inertia_forces;
use maarco_tests::reference::kinematics::qdot;
use maarco_tests::reference::{RefInputs, RefParams, forcing, mass_matrix};
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state};

/// No drag; isotropic translational dyadics (k_add = 0, equal chassis
/// coefficients) so Kane's F* is exact Newton-Euler and energy is conserved.
fn conservative(p: &RefParams, c: f64) -> RefParams {
    RefParams {
        CD_basic: 0.0,
        CA0: 0.0,
        Cdn: 0.0,
        k_add: 0.0,
        cm_x: c,
        cm_y: c,
        cm_z: c,
        ..*p
    }
}

#[test]
fn gyroscopic_terms_do_no_work() {
    let mut rng = Rng::new(61);
    for _ in 0..50 {
        let p = conservative(&perturbed_params(&mut rng, 0.3), rng.range(0.0, 1.0));
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng).frozen();
        let fs = generalized_inertia_forces(&p, &q, &u, &[0.0; 6], &inp);
        let power: f64 = (0..6).map(|r| u[r] * fs[r]).sum();
        let scale: f64 = (0..6).map(|r| (u[r] * fs[r]).abs()).sum();
        assert!(
            power.abs() <= 1e-12 * scale.max(1e-300),
            "u.F*(0) = {power} (scale {scale})"
        );
    }
}

#[test]
fn anisotropic_added_mass_does_work_as_model_md_warns() {
    // MODEL.md section 9: body-fixed anisotropic Mt times inertial
    // acceleration is not energy-conserving; the reference must keep that.
    let p = RefParams::default();
    let u = [0.5, 0.2, -0.3, 0.1, 0.4, 0.3];
    let fs = generalized_inertia_forces(&p, &[0.0; 6], &u, &[0.0; 6], &RefInputs::default());
    let power: f64 = (0..6).map(|r| u[r] * fs[r]).sum();
    assert!(power.abs() > 1e-3, "u.F*(0) = {power}");
}

/// Integrate `M u' = f`, `q' = W u` for `t_end` seconds with RK4 step `h`,
/// returning the largest drift of `energy` relative to the largest kinetic
/// energy met (a potential has an arbitrary zero, so it cannot be the scale),
/// the largest |pitch| and the final state.
fn drift(
    p: &RefParams,
    inp: &RefInputs,
    q0: [f64; 6],
    u0: [f64; 6],
    h: f64,
    t_end: f64,
    energy: &dyn Fn(&[f64; 6], &[f64; 6]) -> f64,
) -> (f64, f64, [f64; 6], [f64; 6]) {
    let m = mass_matrix(p, &q0, inp); // configuration is frozen: M is constant
    let mut rhs = |x: &[f64; 12]| -> [f64; 12] {
        let (q, u): ([f64; 6], [f64; 6]) = (
            core::array::from_fn(|i| x[i]),
            core::array::from_fn(|i| x[6 + i]),
        );
        let ud = solve_spd(&m, &forcing(p, &q, &u, inp)).expect("M positive definite");
        let qd = qdot(&q, &u);
        core::array::from_fn(|i| if i < 6 { qd[i] } else { ud[i - 6] })
    };
    let mut x: [f64; 12] = core::array::from_fn(|i| if i < 6 { q0[i] } else { u0[i - 6] });
    let e0 = energy(&q0, &u0);
    let (mut worst, mut pitch) = (0.0f64, 0.0f64);
    let mut t_max = kinetic_energy(p, &q0, &u0, inp);
    for _ in 0..(t_end / h).round() as usize {
        x = rk4_step(&x, h, &mut rhs);
        let (q, u) = (
            core::array::from_fn(|i| x[i]),
            core::array::from_fn(|i| x[6 + i]),
        );
        worst = worst.max((energy(&q, &u) - e0).abs());
        t_max = t_max.max(kinetic_energy(p, &q, &u, inp));
        pitch = pitch.max(x[4].abs());
    }
    let (q, u) = (
        core::array::from_fn(|i| x[i]),
        core::array::from_fn(|i| x[6 + i]),
    );
    (worst / t_max, pitch, q, u)
}

#[test]
fn kinetic_energy_is_conserved_without_forces() {
    let mut rng = Rng::new(62);
    for _ in 0..1 {
        let p = RefParams {
            g: 0.0,
            ..conservative(&perturbed_params(&mut rng, 0.3), rng.range(0.0, 1.0))
        };
        let mut inp = random_inputs(&mut rng).frozen();
        (inp.T2, inp.T5, inp.B2, inp.B5, inp.vF, inp.aF) = (0.0, 0.0, 0.0, 0.0, [0.0; 3], [0.0; 3]);
        let (mut q, u) = random_state(&mut rng);
        q[4] = 0.0;
        let u0 = [u[0], u[1], u[2], 0.3 * u[3], 0.3 * u[4], 0.3 * u[5]];
        let ke = |q: &[f64; 6], u: &[f64; 6]| kinetic_energy(&p, q, u, &inp);
        let (d, pitch, q1, u1) = drift(&p, &inp, q, u0, 2e-3, 10.0, &ke);
        eprintln!("T drift {d:e}, max pitch {pitch}");
        assert!(
            pitch < 1.45,
            "pitch reached {pitch}: Euler kinematics near singular"
        );
        assert!(d <= 1e-8, "kinetic energy relative drift {d:e} over 10 s");
        // Energy cannot see the gyroscopic term (it does no work); momentum can.
        let ((l0, h0), (l1, h1)) = (momentum(&p, &q, &u0, &inp), momentum(&p, &q1, &u1, &inp));
        let dl = (0..3).map(|i| (l1[i] - l0[i]).abs()).fold(0.0, f64::max);
        let dh = (0..3).map(|i| (h1[i] - h0[i]).abs()).fold(0.0, f64::max);
        let (sl, sh) = (
            l0.iter().map(|x| x.abs()).sum::<f64>(),
            h0.iter().map(|x| x.abs()).sum::<f64>(),
        );
        assert!(
            dl <= 1e-8 * sl && dh <= 1e-8 * sh,
            "momentum drift {dl:e} / {sl}, {dh:e} / {sh}"
        );
    }
}

#[test]
fn energy_with_gravity_ballast_and_flow_acceleration_is_conserved() {
    // Weight, buoyancy, ballast and rho V aF are constant vectors in O, so
    // T + V is conserved; this checks their points of application and signs.
    let p = conservative(&RefParams::default(), 0.3);
    // Arms level and x_p = 0 keep every lever in the R x-y plane over x = 0,
    // so pitch stays moderate and the Euler kinematics regular.
    let inp = RefInputs {
        B2: 2.0,
        B5: 1.0,
        y_p: -0.03,
        aF: [0.05, -0.1, 0.02],
        ..RefInputs::default()
    };
    let q0 = [0.0; 6];
    let u0 = [0.1, -0.05, 0.02, 0.1, 0.05, -0.08];
    let e =
        |q: &[f64; 6], u: &[f64; 6]| kinetic_energy(&p, q, u, &inp) + potential_energy(&p, q, &inp);
    let (d, pitch, _, _) = drift(&p, &inp, q0, u0, 2e-3, 10.0, &e);
    assert!(pitch < 1.45, "pitch reached {pitch}");
    eprintln!("T + V drift {d:e}, max pitch {pitch}");
    assert!(d <= 1e-8, "energy relative drift {d:e} over 10 s");
}
