//! Frame conventions and kinematics of the reference (MODEL.md sections 1-3).

use core::f64::consts::{FRAC_PI_2, PI};
use maarco_tests::reference::RefParams;
use maarco_tests::reference::frames::{M3, l1_c_r, l4_c_r, mm, mv, r_c_o, rx, ry, rz, tr};
use maarco_tests::reference::geometry::{Config, cm_in_r};
use maarco_tests::reference::kinematics::qdot;
use maarco_tests::reference::motion::motion;
use maarco_tests::sampling::{Rng, random_inputs, random_state};

fn close_m(a: &M3<f64>, b: &M3<f64>, tol: f64) -> bool {
    (0..3).all(|i| (0..3).all(|j| (a[i][j] - b[i][j]).abs() <= tol))
}

fn diag(a: f64, b: f64, c: f64) -> M3<f64> {
    [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]]
}

#[test]
fn elementary_dcms_match_model_md() {
    let (c, s) = (0.3f64.cos(), 0.3f64.sin());
    assert_eq!(rx(0.3), [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]]);
    assert_eq!(ry(0.3), [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]]);
    assert_eq!(rz(0.3), [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]);
    assert_eq!(r_c_o(0.1, 0.2, 0.3), mm(&mm(&rx(0.1), &ry(0.2)), &rz(0.3)));
}

#[test]
fn arm_dcm_sign_sanity_at_half_pi() {
    // MODEL.md section 1 check values.
    assert!(close_m(&l1_c_r(FRAC_PI_2), &diag(1.0, -1.0, -1.0), 1e-15));
    assert!(close_m(&l4_c_r(FRAC_PI_2), &diag(-1.0, 1.0, -1.0), 1e-15));
}

#[test]
fn drive_axes_stay_parallel_to_chassis_axis() {
    let mut rng = Rng::new(11);
    for _ in 0..50 {
        let (ta, tc) = (rng.range(0.0, 2.0 * PI), rng.range(0.0, 2.0 * PI));
        // Row 0 of Lk[C]R is i_Lk in R.
        let i2 = l1_c_r(ta)[0];
        let i5 = l4_c_r(tc)[0];
        for j in 0..3 {
            let e = if j == 0 { 1.0 } else { 0.0 };
            assert!((i2[j] - e).abs() < 1e-15, "i_L2 != +i_R: {i2:?}");
            assert!((i5[j] + e).abs() < 1e-15, "i_L5 != -i_R: {i5:?}");
        }
    }
}

#[test]
fn drives_out_to_the_sides_at_half_pi_and_below_at_zero() {
    let p = RefParams::default();
    let cfg = |t: f64| Config {
        theta_a: t,
        theta_c: t,
        x_p: 0.0,
        y_p: 0.0,
    };
    let cm = cm_in_r(&p, &cfg(FRAC_PI_2));
    let tol = 1e-15;
    // Hand positions (Appendix B worked by hand): drive 2 at +l1 j_R, drive 5
    // at -l6 j_R, both centred in x for the default b; links at the hinges.
    let expect = [
        [-p.b, p.l1 / 2.0, 0.0],
        [-p.b + p.d1 / 2.0 + p.l2 / 2.0, p.l1, 0.0],
        [p.b, p.l1 - p.l3 / 2.0, 0.0],
        [-p.b, -p.l6 + p.l4 / 2.0, 0.0],
        [p.b - p.d6 / 2.0 - p.l5 / 2.0, -p.l6, 0.0],
        [p.b, -p.l6 / 2.0, 0.0],
    ];
    for k in 1..=6 {
        for j in 0..3 {
            assert!(
                (cm[k][j] - expect[k - 1][j]).abs() < tol,
                "cm{k} {:?}",
                cm[k]
            );
        }
    }
    assert!(cm[2][0].abs() < 1e-15 && cm[5][0].abs() < 1e-15);
    let low = cm_in_r(&p, &cfg(0.0));
    assert!(
        (low[2][2] + p.l1).abs() < tol && low[2][1].abs() < tol,
        "cm2 {:?}",
        low[2]
    );
    assert!(
        (low[5][2] + p.l6).abs() < tol && low[5][1].abs() < tol,
        "cm5 {:?}",
        low[5]
    );
}

#[test]
fn dcm_derivative_reproduces_u_and_model_body_rates() {
    // The angular velocity differentiated out of R[C]O(q(t)) with q' = W u must
    // be u4..u6, and the chassis velocity in R must be u1..u3: W and the DCM
    // are independent statements of MODEL.md that have to agree.
    let p = RefParams::default();
    let mut rng = Rng::new(12);
    for _ in 0..100 {
        let (q, u) = random_state(&mut rng);
        let udot = rng.sym3(1.0);
        let ud = [udot[0], udot[1], udot[2], udot[2], udot[0], udot[1]];
        let inp = random_inputs(&mut rng);
        let mo = motion(&p, &q, &u, &ud, &inp);
        let ch = &mo.bodies[0];
        let v_r = mv(&ch.c_o, &ch.v);
        for i in 0..3 {
            assert!((v_r[i] - u[i]).abs() < 1e-12, "v_R {v_r:?} vs u {u:?}");
            assert!(
                (ch.w[i] - u[3 + i]).abs() < 1e-12,
                "w {:?} vs u {u:?}",
                ch.w
            );
            assert!(
                (ch.alpha[i] - ud[3 + i]).abs() < 1e-11,
                "alpha {:?}",
                ch.alpha
            );
        }
        // MODEL.md's explicit body-rate formula from the Euler rates.
        let qd = qdot(&q, &u);
        let (sp, cp, st, ct) = (q[3].sin(), q[3].cos(), q[4].sin(), q[4].cos());
        let w = [
            qd[3] - qd[5] * st,
            qd[4] * cp + qd[5] * sp * ct,
            -qd[4] * sp + qd[5] * cp * ct,
        ];
        for i in 0..3 {
            assert!((w[i] - u[3 + i]).abs() < 1e-11, "body rates {w:?} vs {u:?}");
        }
        // Chassis acceleration: a_R = u' + w x v (transport theorem).
        let a_r = mv(&ch.c_o, &ch.a);
        let wxv = [
            u[4] * u[2] - u[5] * u[1],
            u[5] * u[0] - u[3] * u[2],
            u[3] * u[1] - u[4] * u[0],
        ];
        for i in 0..3 {
            assert!((a_r[i] - ud[i] - wxv[i]).abs() < 1e-11, "a_R {a_r:?}");
        }
    }
}

#[test]
fn attitude_is_orthonormal() {
    let mut rng = Rng::new(13);
    for _ in 0..20 {
        let c = r_c_o(rng.sym(PI), rng.sym(1.5), rng.sym(PI));
        assert!(close_m(&mm(&c, &tr(&c)), &diag(1.0, 1.0, 1.0), 1e-15));
    }
}
