//! The second generated model, `maarco_generated::pendulum2` (a planar double pendulum
//! of uniform rods on relative hinges), against an independent Lagrangian derivation.
//!
//! Model: link k at angle `q_k` from link k-1, absolute angles `theta_1 = q1`,
//! `theta_2 = q1 + q2`; rod k hangs along `-j` of its own frame, so its centre of mass is
//! the previous hinge `+ l_k/2 (sin theta_k, -cos theta_k)` and the next hinge is at
//! `l_k`; gravity `-g j_N`; mass `m_k`, central inertia `m_k l_k^2 / 12`; `u_k = q_k'`.
//!
//! Reference: `M(q) = sum_k m_k J_k^T J_k + I_k (dtheta_k/dq)^T (dtheta_k/dq)` with `J_k`
//! the Jacobian of the centre-of-mass position, and
//! `f = -(C(q, u) u) - dV/dq`, `(C u)_i = sum_jk Gamma_ijk u_j u_k`,
//! `Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2`. Everything is analytic
//! (`dM/dq` from the second derivatives of the positions by the product rule), so the
//! comparison tolerance is 1e-12 relative; finite differences are used only to check the
//! reference's own Jacobians.

use maarco_generated::pendulum2::{self as pendulum, Coefficients, Inputs, NQ, NU, Params};
use maarco_tests::sampling::Rng;

/// Relative tolerance of generated vs reference (analytic reference, so rounding only).
const TOL: f64 = 1e-12;

type V2 = [f64; 2];
type M2 = [[f64; 2]; 2];

/// Centre-of-mass positions of rods 1 and 2 in N.
fn cm_positions(p: &Params, q: &V2) -> [V2; 2] {
    let (t1, t2) = (q[0], q[0] + q[1]);
    let c1 = [0.5 * p.l1 * t1.sin(), -0.5 * p.l1 * t1.cos()];
    let hinge = [p.l1 * t1.sin(), -p.l1 * t1.cos()];
    let c2 = [
        hinge[0] + 0.5 * p.l2 * t2.sin(),
        hinge[1] - 0.5 * p.l2 * t2.cos(),
    ];
    [c1, c2]
}

/// `jac[k][a][j] = d(cm_k)_a / dq_j`, by hand.
fn jacobians(p: &Params, q: &V2) -> [M2; 2] {
    let (t1, t2) = (q[0], q[0] + q[1]);
    let (h1, h2) = (0.5 * p.l1, 0.5 * p.l2);
    let j1 = [[h1 * t1.cos(), 0.0], [h1 * t1.sin(), 0.0]];
    let j2 = [
        [p.l1 * t1.cos() + h2 * t2.cos(), h2 * t2.cos()],
        [p.l1 * t1.sin() + h2 * t2.sin(), h2 * t2.sin()],
    ];
    [j1, j2]
}

/// `hess[k][a][j][l] = d^2(cm_k)_a / dq_j dq_l`, by hand.
fn hessians(p: &Params, q: &V2) -> [[M2; 2]; 2] {
    let (t1, t2) = (q[0], q[0] + q[1]);
    let (h1, h2) = (0.5 * p.l1, 0.5 * p.l2);
    // d/dtheta of (cos, sin) is (-sin, cos); every angle derivative of theta_2 is 1.
    let x1 = -h1 * t1.sin();
    let y1 = h1 * t1.cos();
    let h_1 = [[[x1, 0.0], [0.0, 0.0]], [[y1, 0.0], [0.0, 0.0]]];
    let (x2, y2) = (-h2 * t2.sin(), h2 * t2.cos());
    let (x11, y11) = (-p.l1 * t1.sin() + x2, p.l1 * t1.cos() + y2);
    let h_2 = [[[x11, x2], [x2, x2]], [[y11, y2], [y2, y2]]];
    [h_1, h_2]
}

/// `dtheta_k / dq` of the absolute rod angles.
const DTHETA: [V2; 2] = [[1.0, 0.0], [1.0, 1.0]];

fn masses(p: &Params) -> [f64; 2] {
    [p.m1, p.m2]
}

fn inertias(p: &Params) -> [f64; 2] {
    [p.m1 * p.l1 * p.l1 / 12.0, p.m2 * p.l2 * p.l2 / 12.0]
}

/// `M(q)` of the Lagrangian.
fn ref_mass(p: &Params, q: &V2) -> M2 {
    let jac = jacobians(p, q);
    let (m, inertia) = (masses(p), inertias(p));
    let mut out = [[0.0; 2]; 2];
    for k in 0..2 {
        for i in 0..2 {
            for j in 0..2 {
                let jtj: f64 = (0..2).map(|a| jac[k][a][i] * jac[k][a][j]).sum();
                out[i][j] += m[k] * jtj + inertia[k] * DTHETA[k][i] * DTHETA[k][j];
            }
        }
    }
    out
}

/// `dm[l][i][j] = dM_ij / dq_l`, analytic (the rotational term is constant).
fn ref_mass_derivative(p: &Params, q: &V2) -> [M2; 2] {
    let (jac, hess, m) = (jacobians(p, q), hessians(p, q), masses(p));
    let mut out = [[[0.0; 2]; 2]; 2];
    for (l, dl) in out.iter_mut().enumerate() {
        for k in 0..2 {
            for i in 0..2 {
                for j in 0..2 {
                    let d: f64 = (0..2)
                        .map(|a| hess[k][a][i][l] * jac[k][a][j] + jac[k][a][i] * hess[k][a][j][l])
                        .sum();
                    dl[i][j] += m[k] * d;
                }
            }
        }
    }
    out
}

/// Potential energy `V = sum_k m_k g y_k`.
fn potential(p: &Params, q: &V2) -> f64 {
    let c = cm_positions(p, q);
    p.g * (p.m1 * c[0][1] + p.m2 * c[1][1])
}

/// `dV/dq = sum_k m_k g (J_k row y)`.
fn ref_dv(p: &Params, q: &V2) -> V2 {
    let (jac, m) = (jacobians(p, q), masses(p));
    std::array::from_fn(|j| p.g * (0..2).map(|k| m[k] * jac[k][1][j]).sum::<f64>())
}

/// `C(q, u) u` from the Christoffel symbols of the first kind.
fn ref_coriolis(p: &Params, q: &V2, u: &V2) -> V2 {
    let dm = ref_mass_derivative(p, q);
    std::array::from_fn(|i| {
        let mut s = 0.0;
        for j in 0..2 {
            for k in 0..2 {
                let gamma = 0.5 * (dm[k][i][j] + dm[j][i][k] - dm[i][j][k]);
                s += gamma * u[j] * u[k];
            }
        }
        s
    })
}

/// `f = -(C u) - dV/dq`, with the scale of its parts (for a relative error that does not
/// blow up when the parts cancel).
fn ref_forcing(p: &Params, q: &V2, u: &V2) -> (V2, f64) {
    let (cu, dv) = (ref_coriolis(p, q, u), ref_dv(p, q));
    let scale = cu.iter().chain(&dv).fold(0.0f64, |a, x| a.max(x.abs()));
    ([-cu[0] - dv[0], -cu[1] - dv[1]], scale)
}

/// Random parameters: every one perturbed well away from the (all-equal) defaults, so a
/// swapped l1/l2 or m1/m2 cannot hide.
fn random_params(rng: &mut Rng) -> Params {
    let d = Params::default();
    Params {
        g: d.g * rng.range(0.5, 1.5),
        l1: rng.range(0.2, 2.0),
        l2: rng.range(0.2, 2.0),
        m1: rng.range(0.1, 5.0),
        m2: rng.range(0.1, 5.0),
    }
}

fn random_state(rng: &mut Rng) -> (V2, V2) {
    let pi = core::f64::consts::PI;
    ([rng.sym(pi), rng.sym(pi)], [rng.sym(4.0), rng.sym(4.0)])
}

fn max_abs(m: &M2) -> f64 {
    m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()))
}

#[test]
fn layout_and_parameter_names() {
    assert_eq!((NQ, NU), (2, 2));
    assert_eq!(Params::NAMES, ["g", "l1", "l2", "m1", "m2"]);
    let p = Params::from_array(&[1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!((p.g, p.l1, p.l2, p.m1, p.m2), (1.0, 2.0, 3.0, 4.0, 5.0));
    assert_eq!(p.to_array(), [1.0, 2.0, 3.0, 4.0, 5.0]);
}

/// The reference's hand-written Jacobians, Hessians and `dV/dq` are the derivatives of
/// its positions (central differences, step 1e-5: truncation ~1e-10, rounding ~1e-11).
#[test]
fn reference_derivatives_match_finite_differences() {
    let mut rng = Rng::new(0x9e4d);
    let h = 1e-5;
    for _ in 0..50 {
        let p = random_params(&mut rng);
        let (q, _) = random_state(&mut rng);
        let (jac, hess, dv) = (jacobians(&p, &q), hessians(&p, &q), ref_dv(&p, &q));
        let scale = p.l1 + p.l2;
        for j in 0..2 {
            let mut qp = q;
            let mut qm = q;
            qp[j] += h;
            qm[j] -= h;
            let (cp, cm) = (cm_positions(&p, &qp), cm_positions(&p, &qm));
            let (jp, jm) = (jacobians(&p, &qp), jacobians(&p, &qm));
            for k in 0..2 {
                for a in 0..2 {
                    let fd = (cp[k][a] - cm[k][a]) / (2.0 * h);
                    assert!((fd - jac[k][a][j]).abs() < 1e-8 * scale, "J{k}[{a}][{j}]");
                    for i in 0..2 {
                        let fd2 = (jp[k][a][i] - jm[k][a][i]) / (2.0 * h);
                        assert!(
                            (fd2 - hess[k][a][i][j]).abs() < 1e-8 * scale,
                            "H{k}[{a}][{i}][{j}]"
                        );
                    }
                }
            }
            let fd = (potential(&p, &qp) - potential(&p, &qm)) / (2.0 * h);
            let vs = p.g * (p.m1 + p.m2) * scale;
            assert!((fd - dv[j]).abs() < 1e-8 * vs, "dV/dq{j}");
        }
    }
}

/// `M` of the generated code equals the Lagrangian `M(q)` at 200 random states and
/// parameter sets; the `_with` variant (precomputed coefficients) gives the same bits.
#[test]
fn mass_matrix_matches_lagrangian() {
    let mut rng = Rng::new(0x5eed_0001);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let p = random_params(&mut rng);
        let (q, _) = random_state(&mut rng);
        let m = pendulum::mass_matrix(&q, &Inputs::default(), &p);
        let r = ref_mass(&p, &q);
        let err = (0..2)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| (m[i][j] - r[i][j]).abs())
            .fold(0.0, f64::max)
            / max_abs(&r);
        worst = worst.max(err);
        assert!(
            err <= TOL,
            "M rel err {err:e} at q = {q:?}, {p:?}: {m:?} vs {r:?}"
        );
        let k = Coefficients::new(&p);
        assert_eq!(pendulum::mass_matrix_with(&q, &Inputs::default(), &k), m);
    }
    println!("pendulum2 M: worst rel err {worst:e}");
}

/// `f` of the generated code equals `-(C u) - dV/dq` at 200 random states and
/// parameter sets; the `_with` variant gives the same bits.
#[test]
fn forcing_matches_lagrangian() {
    let mut rng = Rng::new(0x5eed_0002);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let p = random_params(&mut rng);
        let (q, u) = random_state(&mut rng);
        let f = pendulum::forcing(&q, &u, &Inputs::default(), &p);
        let (r, scale) = ref_forcing(&p, &q, &u);
        let err = (f[0] - r[0]).abs().max((f[1] - r[1]).abs()) / scale;
        worst = worst.max(err);
        assert!(
            err <= TOL,
            "f rel err {err:e} at q = {q:?}, u = {u:?}, {p:?}: {f:?} vs {r:?}"
        );
        let k = Coefficients::new(&p);
        assert_eq!(pendulum::forcing_with(&q, &u, &Inputs::default(), &k), f);
    }
    println!("pendulum2 f: worst rel err {worst:e}");
}

/// `mass_matrix_and_forcing` (one program from `Params`, nothing staged) against
/// the Lagrangian at 200 random states and parameter sets: it is other code than
/// `mass_matrix` and `forcing`, so it gets its own check.
#[test]
fn one_program_matches_lagrangian() {
    let mut rng = Rng::new(0x5eed_0005);
    for _ in 0..200 {
        let p = random_params(&mut rng);
        let (q, u) = random_state(&mut rng);
        let (m, f) = pendulum::mass_matrix_and_forcing(&q, &u, &Inputs::default(), &p);
        let rm = ref_mass(&p, &q);
        let err_m = (0..2)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| (m[i][j] - rm[i][j]).abs())
            .fold(0.0, f64::max)
            / max_abs(&rm);
        let (rf, scale) = ref_forcing(&p, &q, &u);
        let err_f = (f[0] - rf[0]).abs().max((f[1] - rf[1]).abs()) / scale;
        assert!(
            err_m <= TOL && err_f <= TOL,
            "rel err M {err_m:e}, f {err_f:e} at q = {q:?}, u = {u:?}, {p:?}"
        );
    }
}

/// The velocity-dependent and the gravity parts of `f` separately: at `u = 0` only
/// `-dV/dq` remains, and with `g = 0` only `-(C u) u`. A compensating pair of errors in
/// the two parts could not pass both.
#[test]
fn forcing_parts_separately() {
    let mut rng = Rng::new(0x5eed_0003);
    for _ in 0..100 {
        let p = random_params(&mut rng);
        let (q, u) = random_state(&mut rng);
        let f = pendulum::forcing(&q, &[0.0; 2], &Inputs::default(), &p);
        let dv = ref_dv(&p, &q);
        let s = dv[0].abs().max(dv[1].abs());
        assert!((f[0] + dv[0]).abs().max((f[1] + dv[1]).abs()) <= TOL * s);
        let p0 = Params { g: 0.0, ..p };
        let f = pendulum::forcing(&q, &u, &Inputs::default(), &p0);
        let cu = ref_coriolis(&p0, &q, &u);
        let s = cu[0].abs().max(cu[1].abs());
        assert!((f[0] + cu[0]).abs().max((f[1] + cu[1]).abs()) <= TOL * s);
    }
}

/// `q' = u` (generalized speeds are the hinge rates), exactly.
#[test]
fn kinematics_is_u() {
    let mut rng = Rng::new(0x5eed_0004);
    for _ in 0..100 {
        let (q, u) = random_state(&mut rng);
        assert_eq!(pendulum::kinematics(&q, &u), u);
    }
}
