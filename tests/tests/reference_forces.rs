//! Forcing vector of the reference: hand-checkable static cases, the drag
//! guard, and invariances.

use maarco_tests::linalg::rel_err;
use maarco_tests::reference::forces::drag;
use maarco_tests::reference::frames::{mtv, mv, rz};
use maarco_tests::reference::geometry::{Config, cm_in_r};
use maarco_tests::reference::{RefInputs, RefParams, attitude, forcing};
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state};

/// Half the sliding masses' weight: the paper's neutral ballast per drive.
fn w_half(p: &RefParams) -> f64 {
    (p.m_px + p.m_py) * p.g / 2.0
}

fn no_drag(p: &RefParams) -> RefParams {
    RefParams {
        CD_basic: 0.0,
        CA0: 0.0,
        Cdn: 0.0,
        ..*p
    }
}

fn assert_close(got: &[f64; 6], want: &[f64; 6], tol: f64, what: &str) {
    for i in 0..6 {
        assert!(
            (got[i] - want[i]).abs() <= tol,
            "{what}: f = {got:?}, by hand {want:?}"
        );
    }
}

#[test]
fn at_rest_with_arms_down_thrust_gives_surge_and_pitch() {
    // All inputs zero except ballast and thrust: arms at 0, drives hang a
    // distance l1 (l6) below R. Buoyancy cancels weight (m_k = rho V_k),
    // ballast cancels the sliding masses; thrust at z = -l gives pitch -l T.
    let p = RefParams::default();
    let zero = RefInputs {
        theta_A: 0.0,
        theta_C: 0.0,
        ..RefInputs::default()
    };
    let inp = RefInputs {
        B2: w_half(&p),
        B5: w_half(&p),
        T2: 10.0,
        T5: 10.0,
        ..zero
    };
    let f = forcing(&p, &[0.0; 6], &[0.0; 6], &inp);
    let want = [20.0, 0.0, 0.0, 0.0, -p.l1 * 10.0 - p.l6 * 10.0, 0.0];
    assert_close(&f, &want, 1e-12, "arms down, 5.1 inputs");
}

#[test]
fn paper_cases_at_rest_by_hand() {
    let p = RefParams::default();
    let w = w_half(&p);
    let base = RefInputs {
        B2: w,
        B5: w,
        ..RefInputs::default()
    };
    // Drives at y = +l1 and y = -l6 (arms pi/2): thrust yaws by -y T,
    // ballast rolls by +y B; sliding masses weigh on their lever arms.
    let cases = [
        (
            "5.1",
            RefInputs {
                T2: 10.0,
                T5: 10.0,
                ..base
            },
            [20.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
        (
            "5.2",
            RefInputs {
                B2: w + 10.0,
                B5: w + 10.0,
                ..base
            },
            [0.0, 0.0, 20.0, 0.0, 0.0, 0.0],
        ),
        (
            "5.3",
            RefInputs {
                T2: 10.0,
                T5: 5.0,
                ..base
            },
            [15.0, 0.0, 0.0, 0.0, 0.0, -10.0 * p.l1 + 5.0 * p.l6],
        ),
        (
            "5.4.1",
            RefInputs {
                B2: w + 10.0,
                ..base
            },
            [0.0, 0.0, 10.0, 10.0 * p.l1, 0.0, 0.0],
        ),
        (
            "5.4.2",
            RefInputs {
                y_p: 0.0762,
                ..base
            },
            [0.0, 0.0, 0.0, -0.0762 * p.m_py * p.g, 0.0, 0.0],
        ),
        (
            "5.5",
            RefInputs {
                T2: 10.0,
                T5: 10.0,
                x_p: -0.0762,
                ..base
            },
            [20.0, 0.0, 0.0, 0.0, -0.0762 * p.m_px * p.g, 0.0],
        ),
    ];
    for (name, inp, want) in cases {
        let f = forcing(&p, &[0.0; 6], &[0.0; 6], &inp);
        assert_close(&f, &want, 1e-12, name);
    }
    // MODEL.md signs: weight on +j_R rolls to negative phi, weight aft pitches
    // the nose up (negative theta).
    let f = forcing(&p, &[0.0; 6], &[0.0; 6], &RefInputs { y_p: 0.05, ..base });
    assert!(f[3] < 0.0);
    let f = forcing(&p, &[0.0; 6], &[0.0; 6], &RefInputs { x_p: -0.05, ..base });
    assert!(f[4] < 0.0);
}

#[test]
fn static_forces_follow_attitude_and_levers() {
    // At rest (u = 0, frozen inputs, still water) f is the resultant and the
    // moment about R of the static forces, all by hand from the positions.
    let mut rng = Rng::new(41);
    for _ in 0..50 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, _) = random_state(&mut rng);
        let mut inp = random_inputs(&mut rng).frozen();
        inp.vF = [0.0; 3];
        let c = attitude(&q);
        let cfg = Config {
            theta_a: inp.theta_A,
            theta_c: inp.theta_C,
            x_p: inp.x_p,
            y_p: inp.y_p,
        };
        let cm = cm_in_r(&p, &cfg);
        let k_r = mv(&c, &[0.0, 0.0, 1.0]);
        let af_r = mv(&c, &inp.aF);
        let vol = |k: usize| {
            if k == 0 {
                p.rov_volume()
            } else {
                p.cyl_volume(k)
            }
        };
        let mass = |k: usize| if k == 0 { p.m_rov } else { p.m(k) };
        let mut want = [0.0; 6];
        let mut push = |r: [f64; 3], f: [f64; 3]| {
            let m = [
                r[1] * f[2] - r[2] * f[1],
                r[2] * f[0] - r[0] * f[2],
                r[0] * f[1] - r[1] * f[0],
            ];
            for i in 0..3 {
                want[i] += f[i];
                want[3 + i] += m[i];
            }
        };
        for (k, &r) in cm.iter().enumerate() {
            let up = (p.rho * vol(k) - mass(k)) * p.g;
            let fk: [f64; 3] = core::array::from_fn(|i| up * k_r[i] + p.rho * vol(k) * af_r[i]);
            push(r, fk);
        }
        push(
            cm[2],
            core::array::from_fn(|i| inp.B2 * k_r[i] + if i == 0 { inp.T2 } else { 0.0 }),
        );
        push(
            cm[5],
            core::array::from_fn(|i| inp.B5 * k_r[i] + if i == 0 { inp.T5 } else { 0.0 }),
        );
        push(
            [inp.x_p, 0.0, 0.0],
            core::array::from_fn(|i| -p.m_px * p.g * k_r[i]),
        );
        push(
            [0.0, inp.y_p, 0.0],
            core::array::from_fn(|i| -p.m_py * p.g * k_r[i]),
        );
        let f = forcing(&p, &q, &[0.0; 6], &inp);
        assert!(
            rel_err(&f, &want) < 1e-12,
            "static f {f:?} vs hand {want:?}"
        );
    }
}

#[test]
fn drag_is_exactly_zero_at_rest_in_still_water() {
    let mut rng = Rng::new(42);
    let p = RefParams::default();
    for k in 0..7 {
        assert_eq!(drag(&p, k, &[0.0; 3]), [0.0; 3]);
        // A relative velocity along a cylinder's axis has no cross-flow.
        let along = if k == 0 {
            None
        } else if k == 2 || k == 5 {
            Some(0)
        } else {
            Some(1)
        };
        if let Some(ax) = along {
            let mut dv = [0.0; 3];
            dv[ax] = 0.7;
            assert_eq!(drag(&p, k, &dv), [0.0; 3]);
        }
    }
    for _ in 0..100 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, _) = random_state(&mut rng);
        let mut inp = random_inputs(&mut rng).frozen();
        inp.vF = [0.0; 3];
        let f = forcing(&p, &q, &[0.0; 6], &inp);
        assert!(f.iter().all(|x| x.is_finite()), "non-finite f {f:?}");
        assert_eq!(
            f,
            forcing(&no_drag(&p), &q, &[0.0; 6], &inp),
            "drag not exactly zero"
        );
    }
}

#[test]
fn drag_vanishes_when_drifting_with_the_flow() {
    // u_lin = R[C]O vF, no rotation, frozen arms: every dv_k = 0.
    let mut rng = Rng::new(43);
    for _ in 0..50 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, _) = random_state(&mut rng);
        let inp = random_inputs(&mut rng).frozen();
        let v = mv(&attitude(&q), &inp.vF);
        let u = [v[0], v[1], v[2], 0.0, 0.0, 0.0];
        let f = forcing(&p, &q, &u, &inp);
        assert!(rel_err(&f, &forcing(&no_drag(&p), &q, &u, &inp)) < 1e-13);
    }
}

#[test]
fn single_axis_drag_by_hand() {
    // Arms at pi/2, g = 0: surge at speed v meets the chassis axial term and
    // the four links' full cross-flow; heave meets chassis cross-flow and all
    // six cylinders. Nothing else acts, and the layout gives no moment.
    let p = RefParams {
        g: 0.0,
        ..RefParams::default()
    };
    let pi = core::f64::consts::PI;
    let links = p.d1 / 2.0 * p.l1 + p.d3 / 2.0 * p.l3 + p.d4 / 2.0 * p.l4 + p.d6 / 2.0 * p.l6;
    let drives = p.d2 / 2.0 * p.l2 + p.d5 / 2.0 * p.l5;
    let v = 0.8;
    let inp = RefInputs::default();
    let f = forcing(&p, &[0.0; 6], &[v, 0.0, 0.0, 0.0, 0.0, 0.0], &inp);
    let fx = -0.5 * p.rho * v * v * (p.CA0 * pi * p.a * p.a + p.CD_basic * links);
    assert_close(&f, &[fx, 0.0, 0.0, 0.0, 0.0, 0.0], 1e-12, "surge drag");
    let f = forcing(&p, &[0.0; 6], &[0.0, 0.0, -v, 0.0, 0.0, 0.0], &inp);
    let fz = 0.5 * p.rho * v * v * (p.Cdn * pi * p.a * p.b + p.CD_basic * (links + drives));
    assert_close(&f, &[0.0, 0.0, fz, 0.0, 0.0, 0.0], 1e-12, "heave drag");
    // Oblique flow past a link: only the normal part, scaled by sin^2 sigma.
    let dv = [0.3, 0.4, 0.0];
    let s = p.d1 / 2.0 * p.l1;
    let want = -0.5 * p.rho * p.CD_basic * s * (0.09 / 0.25) * 0.3 * 0.3;
    let got = drag(&p, 1, &dv);
    assert!(
        (got[0] - want).abs() < 1e-15 && got[1] == 0.0 && got[2] == 0.0,
        "{got:?}"
    );
}

#[test]
fn forcing_is_invariant_under_yaw_and_translation_of_the_world() {
    let mut rng = Rng::new(44);
    for _ in 0..50 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        let beta = rng.sym(3.0);
        // Rotating every O-vector by Rz(beta)^T turns psi into psi + beta.
        let rot = |v: &[f64; 3]| mtv(&rz(beta), v);
        let pos = rot(&[q[0], q[1], q[2]]);
        let q2 = [
            pos[0] + 3.0,
            pos[1] - 2.0,
            pos[2] + 1.0,
            q[3],
            q[4],
            q[5] + beta,
        ];
        let inp2 = RefInputs {
            vF: rot(&inp.vF),
            aF: rot(&inp.aF),
            ..inp
        };
        let f = forcing(&p, &q, &u, &inp);
        let f2 = forcing(&p, &q2, &u, &inp2);
        assert!(rel_err(&f, &f2) < 1e-12, "{f:?} vs {f2:?}");
    }
}

#[test]
fn prescribed_motion_reactions_by_hand() {
    // g = 0, no drag, chassis held (u = 0): f = F* only, from the prescribed
    // arm and sliding-mass motion. Arms at pi/2, so arm A-B lies along +j_R.
    let mut rng = Rng::new(45);
    for _ in 0..10 {
        let p = RefParams {
            g: 0.0,
            ..no_drag(&perturbed_params(&mut rng, 0.3))
        };
        let (om, beta) = (rng.sym(2.0), rng.sym(3.0));
        let inp = RefInputs {
            theta_A_d: om,
            theta_A_dd: beta,
            ..RefInputs::default()
        };
        let f = forcing(&p, &[0.0; 6], &[0.0; 6], &inp);
        let big = |k: usize| p.m(k) + p.k_add * p.rho * p.cyl_volume(k);
        // Distances from the hinge axis (i_R through A) of cm1, cm2, cm3.
        let y = [p.l1 / 2.0, p.l1, p.l1 - p.l3 / 2.0];
        // Along j_R (radial): links resist with m_k, the drive with M_2.
        let mj = [p.m1, big(2), p.m3];
        // Along k_R (tangential): all normal to the long axes, M_k.
        let mk = [big(1), big(2), big(3)];
        let j = |k: usize| big(k) * p.l(k) * p.l(k) / 12.0;
        let fy: f64 = (0..3).map(|i| om * om * mj[i] * y[i]).sum();
        let fz: f64 = (0..3).map(|i| -beta * mk[i] * y[i]).sum();
        let mx: f64 =
            (0..3).map(|i| -beta * mk[i] * y[i] * y[i]).sum::<f64>() - beta * (j(1) + j(3));
        for (got, want, what) in [
            (f[0], 0.0, "f0"),
            (f[1], fy, "f1"),
            (f[2], fz, "f2"),
            (f[3], mx, "f3"),
        ] {
            assert!(
                (got - want).abs() < 1e-12 * (1.0 + want.abs()),
                "{what}: {got} vs hand {want}"
            );
        }
    }
    // Coriolis on the sliding mass: yawing at w while x_p moves at v (x_p = 0)
    // adds -2 m_px w v along j_R and nothing else.
    let p = RefParams {
        g: 0.0,
        ..no_drag(&RefParams::default())
    };
    let (w, v) = (0.7, 0.3);
    let u = [0.0, 0.0, 0.0, 0.0, 0.0, w];
    let still = forcing(&p, &[0.0; 6], &u, &RefInputs::default());
    let moving = forcing(
        &p,
        &[0.0; 6],
        &u,
        &RefInputs {
            x_p_d: v,
            ..RefInputs::default()
        },
    );
    let want = [0.0, -2.0 * p.m_px * w * v, 0.0, 0.0, 0.0, 0.0];
    for i in 0..6 {
        assert!(
            (moving[i] - still[i] - want[i]).abs() < 1e-13,
            "{moving:?} - {still:?}"
        );
    }
}
