//! Mass matrix of the reference: structure and hand-derived entries.

use core::f64::consts::PI;
use maarco_tests::linalg::{asymmetry, cholesky, flat, rel_err};
use maarco_tests::reference::energy::kinetic_energy;
use maarco_tests::reference::kane::generalized_inertia_forces;
use maarco_tests::reference::{RefInputs, RefParams, mass_matrix};
use maarco_tests::sampling::{Rng, perturbed_params, random_inputs, random_state};

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let mut rng = Rng::new(31);
    for i in 0..200 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, _) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        let m = mass_matrix(&p, &q, &inp);
        assert!(asymmetry(&m) < 1e-14, "point {i}: M not symmetric {m:?}");
        assert!(
            cholesky(&m).is_some(),
            "point {i}: M not positive definite {m:?}"
        );
    }
}

#[test]
fn mass_matrix_depends_only_on_configuration() {
    // Section 8: u in the body frame makes M independent of q, u and rates.
    let mut rng = Rng::new(32);
    let p = perturbed_params(&mut rng, 0.3);
    let inp = random_inputs(&mut rng);
    let m0 = mass_matrix(&p, &[0.0; 6], &inp.frozen());
    for _ in 0..20 {
        let (q, _) = random_state(&mut rng);
        let mut other = random_inputs(&mut rng);
        (other.theta_A, other.theta_C, other.x_p, other.y_p) =
            (inp.theta_A, inp.theta_C, inp.x_p, inp.y_p);
        let m = mass_matrix(&p, &q, &other);
        assert!(rel_err(&flat(&m), &flat(&m0)) < 1e-13);
    }
}

#[test]
fn inertia_forces_are_affine_in_udot() {
    let mut rng = Rng::new(33);
    for _ in 0..20 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng);
        let ud: [f64; 6] = core::array::from_fn(|_| rng.sym(3.0));
        let m = mass_matrix(&p, &q, &inp);
        let f0 = generalized_inertia_forces(&p, &q, &u, &[0.0; 6], &inp);
        let f1 = generalized_inertia_forces(&p, &q, &u, &ud, &inp);
        let pred: [f64; 6] =
            core::array::from_fn(|r| f0[r] - (0..6).map(|s| m[r][s] * ud[s]).sum::<f64>());
        assert!(
            rel_err(&f1, &pred) < 1e-12,
            "F* not affine: {f1:?} vs {pred:?}"
        );
    }
}

#[test]
fn kinetic_energy_is_half_u_m_u() {
    // With frozen inputs v = sum v_r u_r, so 1/2 sum v.Mt.v = 1/2 u^T M u for
    // any dyadics: ties the independent energy code to M.
    let mut rng = Rng::new(34);
    for _ in 0..50 {
        let p = perturbed_params(&mut rng, 0.3);
        let (q, u) = random_state(&mut rng);
        let inp = random_inputs(&mut rng).frozen();
        let m = mass_matrix(&p, &q, &inp);
        let umu: f64 = (0..6)
            .map(|r| (0..6).map(|s| u[r] * m[r][s] * u[s]).sum::<f64>())
            .sum();
        let t = kinetic_energy(&p, &q, &u, &inp);
        assert!(
            (t - 0.5 * umu).abs() < 1e-12 * t,
            "T {t} vs 1/2 uMu {}",
            0.5 * umu
        );
    }
}

/// Hand-worked mass properties for the default geometry with arms at pi/2,
/// where every body frame is R up to axis signs (diagonal dyadics unchanged).
struct Hand {
    mt: [[f64; 3]; 7],
    inertia: [[f64; 3]; 7],
    pos: [[f64; 3]; 7],
}

fn hand(p: &RefParams) -> Hand {
    let vrov = 4.0 / 3.0 * PI * p.a * p.a * p.b;
    let mut h = Hand {
        mt: [[0.0; 3]; 7],
        inertia: [[0.0; 3]; 7],
        pos: [[0.0; 3]; 7],
    };
    h.mt[0] = [
        p.m_rov + p.rho * vrov * p.cm_x,
        p.m_rov + p.rho * vrov * p.cm_y,
        p.m_rov + p.rho * vrov * p.cm_z,
    ];
    let jr = (p.m_rov + p.rho * vrov * p.cI) * (p.a * p.a + p.b * p.b) / 5.0;
    h.inertia[0] = [p.m_rov * 2.0 * p.a * p.a / 5.0, jr, jr];
    for k in 1..=6 {
        let r = p.d(k) / 2.0;
        let big = p.m(k) + p.k_add * p.rho * PI * r * r * p.l(k);
        let j = big * p.l(k) * p.l(k) / 12.0;
        let link = k != 2 && k != 5;
        h.mt[k] = if link {
            [big, p.m(k), big]
        } else {
            [p.m(k), big, big]
        };
        h.inertia[k] = if link { [j, 0.0, j] } else { [0.0, j, j] };
    }
    let x2 = -p.b + p.d1 / 2.0 + p.l2 / 2.0;
    let x5 = p.b - p.d6 / 2.0 - p.l5 / 2.0;
    h.pos[1] = [-p.b, p.l1 / 2.0, 0.0];
    h.pos[2] = [x2, p.l1, 0.0];
    // Section 3 chains cm3 from cm2 (not from hinge B): with b perturbed away
    // from its formula the chain does not close at B, and the chain is what counts.
    h.pos[3] = [x2 + p.d3 / 2.0 + p.l2 / 2.0, p.l1 - p.l3 / 2.0, 0.0];
    h.pos[4] = [x5 - p.d4 / 2.0 - p.l5 / 2.0, -p.l6 + p.l4 / 2.0, 0.0];
    h.pos[5] = [x5, -p.l6, 0.0];
    h.pos[6] = [p.b, -p.l6 / 2.0, 0.0];
    h
}

#[test]
fn mass_matrix_entries_by_hand_at_half_pi() {
    let mut rng = Rng::new(35);
    for _ in 0..10 {
        let p = perturbed_params(&mut rng, 0.3);
        let inp = RefInputs {
            x_p: rng.sym(0.1),
            y_p: rng.sym(0.1),
            ..RefInputs::default()
        };
        let m = mass_matrix(&p, &[0.0; 6], &inp);
        let h = hand(&p);
        let mp = p.m_px + p.m_py;
        let sum = |f: &dyn Fn(usize) -> f64| (0..7).map(f).sum::<f64>();
        let want = [
            (0, 0, sum(&|k| h.mt[k][0]) + mp),
            (1, 1, sum(&|k| h.mt[k][1]) + mp),
            (2, 2, sum(&|k| h.mt[k][2]) + mp),
            // Roll: v = i x r = (0, -z, y) with z = 0, plus I_xx.
            (
                3,
                3,
                sum(&|k| h.inertia[k][0] + h.mt[k][2] * h.pos[k][1].powi(2))
                    + p.m_py * inp.y_p.powi(2),
            ),
            // Pitch: v = j x r = (z, 0, -x).
            (
                4,
                4,
                sum(&|k| h.inertia[k][1] + h.mt[k][2] * h.pos[k][0].powi(2))
                    + p.m_px * inp.x_p.powi(2),
            ),
            // Yaw: v = k x r = (-y, x, 0).
            (
                5,
                5,
                sum(&|k| {
                    h.inertia[k][2]
                        + h.mt[k][0] * h.pos[k][1].powi(2)
                        + h.mt[k][1] * h.pos[k][0].powi(2)
                }) + p.m_px * inp.x_p.powi(2)
                    + p.m_py * inp.y_p.powi(2),
            ),
            // Surge-yaw coupling: i . Mt (k x r) = -Mt_xx y.
            (0, 5, -sum(&|k| h.mt[k][0] * h.pos[k][1]) - p.m_py * inp.y_p),
            (1, 5, sum(&|k| h.mt[k][1] * h.pos[k][0]) + p.m_px * inp.x_p),
            (2, 3, sum(&|k| h.mt[k][2] * h.pos[k][1]) + p.m_py * inp.y_p),
            (2, 4, -sum(&|k| h.mt[k][2] * h.pos[k][0]) - p.m_px * inp.x_p),
            // Planar layout: no heave-surge, roll-pitch... couplings out of plane.
            (0, 3, 0.0),
            (0, 4, 0.0),
            (3, 5, 0.0),
        ];
        for (r, s, w) in want {
            assert!(
                (m[r][s] - w).abs() < 1e-13 * (1.0 + w.abs()),
                "M[{r}][{s}] = {} but by hand {w}",
                m[r][s]
            );
        }
    }
}
