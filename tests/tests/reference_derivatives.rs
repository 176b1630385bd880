//! The dual-number derivatives of the reference against central finite
//! differences of the plain-f64 positions along the same trajectory.

use maarco_tests::reference::frames::{M3, V3, mm, tr};
use maarco_tests::reference::geometry::{Config, Layout, NB, layout};
use maarco_tests::reference::kinematics::qdot;
use maarco_tests::reference::motion::{motion, q_jets};
use maarco_tests::reference::params::RefParams;
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state};

/// The trajectory the duals differentiate, evaluated in plain f64 at time `t`:
/// second-order Taylor polynomials of `q` and the inputs (exact derivatives
/// at `t = 0` up to order two, which is all a central difference probes
/// to O(h^2)).
fn layout_at(
    p: &RefParams,
    q: &[f64; 6],
    qd: &[f64; 6],
    qdd: &[f64; 6],
    inp: &maarco_tests::reference::RefInputs,
    t: f64,
) -> Layout<f64> {
    let poly = |x: f64, xd: f64, xdd: f64| x + xd * t + 0.5 * xdd * t * t;
    let qt: [f64; 6] = core::array::from_fn(|i| poly(q[i], qd[i], qdd[i]));
    let cfg = Config {
        theta_a: poly(inp.theta_A, inp.theta_A_d, inp.theta_A_dd),
        theta_c: poly(inp.theta_C, inp.theta_C_d, inp.theta_C_dd),
        x_p: poly(inp.x_p, inp.x_p_d, inp.x_p_dd),
        y_p: poly(inp.y_p, inp.y_p_d, inp.y_p_dd),
    };
    layout(p, &qt, &cfg)
}

fn fd1(m: &V3<f64>, p: &V3<f64>, h: f64) -> V3<f64> {
    core::array::from_fn(|i| (p[i] - m[i]) / (2.0 * h))
}
fn fd2(m: &V3<f64>, c: &V3<f64>, p: &V3<f64>, h: f64) -> V3<f64> {
    core::array::from_fn(|i| (p[i] - 2.0 * c[i] + m[i]) / (h * h))
}
fn check(what: &str, got: &V3<f64>, want: &V3<f64>, tol: f64) {
    for i in 0..3 {
        assert!(
            (got[i] - want[i]).abs() <= tol * (1.0 + want[i].abs()),
            "{what}: dual {got:?} vs finite difference {want:?}"
        );
    }
}

#[test]
fn velocities_accelerations_and_rates_match_finite_differences() {
    let mut rng = Rng::new(21);
    let h = 1e-4;
    for _ in 0..40 {
        let p = perturbed_params(&mut rng, 0.3);
        let (mut q, u) = random_state(&mut rng);
        // Small translation keeps the finite differences' round-off small.
        q[0] *= 0.01;
        q[1] *= 0.01;
        q[2] *= 0.01;
        let udot = core::array::from_fn(|_| rng.sym(2.0));
        let inp = random_inputs(&mut rng);
        let mo = motion(&p, &q, &u, &udot, &inp);
        let jets = q_jets(&q, &u, &udot);
        let qd: [f64; 6] = jets.map(|j| j.d1());
        let qdd: [f64; 6] = jets.map(|j| j.d2());
        let (lm, l0, lp) = (
            layout_at(&p, &q, &qd, &qdd, &inp, -h),
            layout_at(&p, &q, &qd, &qdd, &inp, 0.0),
            layout_at(&p, &q, &qd, &qdd, &inp, h),
        );
        let tol = 2e-6;
        for k in 0..NB {
            let b = &mo.bodies[k];
            check("velocity", &b.v, &fd1(&lm.cm[k], &lp.cm[k], h), tol);
            check(
                "acceleration",
                &b.a,
                &fd2(&lm.cm[k], &l0.cm[k], &lp.cm[k], h),
                tol,
            );
            // w~ = -C' C^T and its derivative -(C'' C^T + C' C'^T), with C', C''
            // from differences of the f64 DCMs.
            let d1: M3<f64> = core::array::from_fn(|i| fd1(&lm.c_o[k][i], &lp.c_o[k][i], h));
            let d2: M3<f64> =
                core::array::from_fn(|i| fd2(&lm.c_o[k][i], &l0.c_o[k][i], &lp.c_o[k][i], h));
            let wt = mm(&d1, &tr(&l0.c_o[k]));
            check(
                "angular velocity",
                &b.w,
                &[-wt[2][1], -wt[0][2], -wt[1][0]],
                tol,
            );
            let a1 = mm(&d2, &tr(&l0.c_o[k]));
            let a2 = mm(&d1, &tr(&d1));
            let at: M3<f64> =
                core::array::from_fn(|i| core::array::from_fn(|j| -a1[i][j] - a2[i][j]));
            check(
                "angular acceleration",
                &b.alpha,
                &[at[2][1], at[0][2], at[1][0]],
                tol,
            );
        }
        for l in 0..2 {
            let pm = &mo.particles[l];
            check(
                "particle velocity",
                &pm.v,
                &fd1(&lm.particles[l], &lp.particles[l], h),
                tol,
            );
            check(
                "particle acceleration",
                &pm.a,
                &fd2(&lm.particles[l], &l0.particles[l], &lp.particles[l], h),
                tol,
            );
        }
    }
}

#[test]
fn second_derivative_of_q_matches_finite_difference_of_w_u() {
    let mut rng = Rng::new(22);
    let h = 1e-5;
    for _ in 0..100 {
        let (q, u) = random_state(&mut rng);
        let udot: [f64; 6] = core::array::from_fn(|_| rng.sym(2.0));
        let qd = qdot(&q, &u);
        let shift = |s: f64| {
            let qs: [f64; 6] = core::array::from_fn(|i| q[i] + s * qd[i]);
            let us: [f64; 6] = core::array::from_fn(|i| u[i] + s * udot[i]);
            qdot(&qs, &us)
        };
        let (m, pl) = (shift(-h), shift(h));
        let jets = q_jets(&q, &u, &udot);
        for i in 0..6 {
            let fd = (pl[i] - m[i]) / (2.0 * h);
            assert!(
                (jets[i].d2() - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                "q''[{i}] dual {} vs fd {fd}",
                jets[i].d2()
            );
            assert_eq!(jets[i].d1(), qd[i]);
        }
    }
}
