//! The generated pendulum models, `maarco_generated::pendulum2` and
//! `maarco_generated::pendulum4` (planar chains of uniform rods on relative hinges),
//! against an independent Lagrangian derivation written for any number of links `N`.
//!
//! Model: link k at angle `q_k` from link k-1, absolute angles
//! `theta_k = q_1 + ... + q_k`; rod k hangs along `-j` of its own frame, so its centre of
//! mass is the previous hinge `+ l_k/2 (sin theta_k, -cos theta_k)` and the next hinge is
//! at `l_k`; gravity `-g j_N`; mass `m_k`, central inertia `m_k l_k^2 / 12`; `u_k = q_k'`.
//!
//! Reference: with `e(theta) = (sin theta, -cos theta)`, the centre of mass of rod k is
//! `c_k = sum_{i<k} l_i e(theta_i) + l_k/2 e(theta_k)`, so its Jacobian and Hessian are
//! sums of `e'` and `e''` over the rods at or after the hinges differentiated by.
//! `M(q) = sum_k m_k J_k^T J_k + I_k (dtheta_k/dq)^T (dtheta_k/dq)`, and
//! `f = -(C(q, u) u) - dV/dq`, `(C u)_i = sum_jk Gamma_ijk u_j u_k`,
//! `Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2`. Everything is analytic
//! (`dM/dq` from the second derivatives of the positions by the product rule), so the
//! comparison tolerance is 1e-12 relative; finite differences are used only to check the
//! reference's own Jacobians, Hessians and `dV/dq`, and the double pendulum's closed form
//! checks its `M`. Nothing here comes from the generator.

use maarco_tests::sampling::Rng;

/// Relative tolerance of generated vs reference (analytic reference, so rounding only).
const TOL: f64 = 1e-12;

/// The parameters of an `N`-link chain, in the reference's own layout.
#[derive(Clone, Debug)]
struct Chain {
    /// Gravitational acceleration.
    g: f64,
    /// Rod lengths `l_1..l_N`.
    l: Vec<f64>,
    /// Rod masses `m_1..m_N`.
    m: Vec<f64>,
}

type Mat = Vec<Vec<f64>>;

impl Chain {
    /// Number of links.
    fn n(&self) -> usize {
        self.l.len()
    }

    /// Absolute rod angles `theta_k = q_1 + ... + q_k`.
    fn thetas(&self, q: &[f64]) -> Vec<f64> {
        q.iter()
            .scan(0.0, |t, &qk| {
                *t += qk;
                Some(*t)
            })
            .collect()
    }

    /// `w(k, i)`: how far along `e(theta_i)` the centre of mass of rod `k` lies
    /// (`l_i` for an earlier rod, `l_k / 2` for its own, 0 for a later one).
    fn w(&self, k: usize, i: usize) -> f64 {
        match i.cmp(&k) {
            core::cmp::Ordering::Less => self.l[i],
            core::cmp::Ordering::Equal => 0.5 * self.l[k],
            core::cmp::Ordering::Greater => 0.0,
        }
    }

    /// Centre-of-mass positions of the rods in N, from the hinges one by one.
    fn cm_positions(&self, q: &[f64]) -> Vec<[f64; 2]> {
        let mut hinge = [0.0, 0.0];
        let mut out = Vec::new();
        for (k, t) in self.thetas(q).into_iter().enumerate() {
            let (s, c) = t.sin_cos();
            out.push([
                hinge[0] + 0.5 * self.l[k] * s,
                hinge[1] - 0.5 * self.l[k] * c,
            ]);
            hinge = [hinge[0] + self.l[k] * s, hinge[1] - self.l[k] * c];
        }
        out
    }

    /// `jac[k][a][j] = d(c_k)_a / dq_j = sum_{j <= i <= k} w(k, i) e'(theta_i)_a`,
    /// `e' = (cos, sin)`.
    fn jacobians(&self, q: &[f64]) -> Vec<Mat> {
        let (n, t) = (self.n(), self.thetas(q));
        (0..n)
            .map(|k| {
                let row = |a: usize| -> Vec<f64> {
                    (0..n)
                        .map(|j| {
                            (j..=k)
                                .map(|i| {
                                    let d = if a == 0 { t[i].cos() } else { t[i].sin() };
                                    self.w(k, i) * d
                                })
                                .sum()
                        })
                        .collect()
                };
                vec![row(0), row(1)]
            })
            .collect()
    }

    /// `hess[k][a][j][l] = d^2(c_k)_a / dq_j dq_l
    /// = sum_{max(j, l) <= i <= k} w(k, i) e''(theta_i)_a`, `e'' = (-sin, cos)`.
    fn hessians(&self, q: &[f64]) -> Vec<Vec<Mat>> {
        let (n, t) = (self.n(), self.thetas(q));
        (0..n)
            .map(|k| {
                (0..2)
                    .map(|a| {
                        (0..n)
                            .map(|j| {
                                (0..n)
                                    .map(|l| {
                                        (j.max(l)..=k)
                                            .map(|i| {
                                                let d =
                                                    if a == 0 { -t[i].sin() } else { t[i].cos() };
                                                self.w(k, i) * d
                                            })
                                            .sum()
                                    })
                                    .collect()
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect()
    }

    /// `dtheta_k / dq_j`: 1 for `j <= k`.
    fn dtheta(k: usize, j: usize) -> f64 {
        if j <= k { 1.0 } else { 0.0 }
    }

    /// Central moments of inertia `m_k l_k^2 / 12`.
    fn inertias(&self) -> Vec<f64> {
        self.m
            .iter()
            .zip(&self.l)
            .map(|(m, l)| m * l * l / 12.0)
            .collect()
    }

    /// `M(q)` of the Lagrangian.
    fn mass(&self, q: &[f64]) -> Mat {
        let (n, jac, inertia) = (self.n(), self.jacobians(q), self.inertias());
        let mut out = vec![vec![0.0; n]; n];
        for k in 0..n {
            for (i, row) in out.iter_mut().enumerate() {
                for (j, x) in row.iter_mut().enumerate() {
                    let jtj: f64 = (0..2).map(|a| jac[k][a][i] * jac[k][a][j]).sum();
                    *x += self.m[k] * jtj + inertia[k] * Self::dtheta(k, i) * Self::dtheta(k, j);
                }
            }
        }
        out
    }

    /// `dm[l][i][j] = dM_ij / dq_l`, analytic (the rotational term is constant).
    fn mass_derivative(&self, q: &[f64]) -> Vec<Mat> {
        let (n, jac, hess) = (self.n(), self.jacobians(q), self.hessians(q));
        let mut out = vec![vec![vec![0.0; n]; n]; n];
        for (l, dl) in out.iter_mut().enumerate() {
            for k in 0..n {
                for (i, row) in dl.iter_mut().enumerate() {
                    for (j, x) in row.iter_mut().enumerate() {
                        let d: f64 = (0..2)
                            .map(|a| {
                                hess[k][a][i][l] * jac[k][a][j] + jac[k][a][i] * hess[k][a][j][l]
                            })
                            .sum();
                        *x += self.m[k] * d;
                    }
                }
            }
        }
        out
    }

    /// Potential energy `V = sum_k m_k g y_k`.
    fn potential(&self, q: &[f64]) -> f64 {
        let c = self.cm_positions(q);
        self.g * (0..self.n()).map(|k| self.m[k] * c[k][1]).sum::<f64>()
    }

    /// `dV/dq = sum_k m_k g (J_k row y)`.
    fn dv(&self, q: &[f64]) -> Vec<f64> {
        let jac = self.jacobians(q);
        (0..self.n())
            .map(|j| self.g * (0..self.n()).map(|k| self.m[k] * jac[k][1][j]).sum::<f64>())
            .collect()
    }

    /// `C(q, u) u` from the Christoffel symbols of the first kind.
    fn coriolis(&self, q: &[f64], u: &[f64]) -> Vec<f64> {
        let (n, dm) = (self.n(), self.mass_derivative(q));
        (0..n)
            .map(|i| {
                let mut s = 0.0;
                for j in 0..n {
                    for k in 0..n {
                        let gamma = 0.5 * (dm[k][i][j] + dm[j][i][k] - dm[i][j][k]);
                        s += gamma * u[j] * u[k];
                    }
                }
                s
            })
            .collect()
    }

    /// `f = -(C u) - dV/dq`, with the scale of its parts (for a relative error that does
    /// not blow up when the parts cancel).
    fn forcing(&self, q: &[f64], u: &[f64]) -> (Vec<f64>, f64) {
        let (cu, dv) = (self.coriolis(q, u), self.dv(q));
        let scale = cu.iter().chain(&dv).fold(0.0f64, |a, x| a.max(x.abs()));
        (cu.iter().zip(&dv).map(|(c, d)| -c - d).collect(), scale)
    }

    /// Random parameters: every one perturbed well away from the (all-equal) defaults, so
    /// a swapped length or mass cannot hide.
    fn random(rng: &mut Rng, n: usize, g_default: f64) -> Chain {
        Chain {
            g: g_default * rng.range(0.5, 1.5),
            l: (0..n).map(|_| rng.range(0.2, 2.0)).collect(),
            m: (0..n).map(|_| rng.range(0.1, 5.0)).collect(),
        }
    }
}

/// A random state: angles in `[-pi, pi)`, rates in `[-4, 4)`.
fn random_state(rng: &mut Rng, n: usize) -> (Vec<f64>, Vec<f64>) {
    let pi = core::f64::consts::PI;
    let q = (0..n).map(|_| rng.sym(pi)).collect();
    let u = (0..n).map(|_| rng.sym(4.0)).collect();
    (q, u)
}

fn max_abs(m: &[Vec<f64>]) -> f64 {
    m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// Largest entry-wise difference of two matrices, over every entry.
fn max_diff_m<const N: usize>(a: &[[f64; N]; N], b: &[Vec<f64>]) -> f64 {
    assert_eq!(b.len(), N);
    (0..N)
        .flat_map(|i| (0..N).map(move |j| (i, j)))
        .map(|(i, j)| (a[i][j] - b[i][j]).abs())
        .fold(0.0, f64::max)
}

/// Largest entry-wise difference of two vectors.
fn max_diff_v<const N: usize>(a: &[f64; N], b: &[f64]) -> f64 {
    assert_eq!(b.len(), N);
    (0..N).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

/// The reference's hand-written Jacobians, Hessians and `dV/dq` are the derivatives of
/// its positions (central differences, step 1e-5: truncation ~1e-10, rounding ~1e-11),
/// for chains of 1 to 6 links.
#[test]
fn reference_derivatives_match_finite_differences() {
    let mut rng = Rng::new(0x9e4d);
    let h = 1e-5;
    for n in 1..=6 {
        for _ in 0..30 {
            let c = Chain::random(&mut rng, n, 9.81);
            let (q, _) = random_state(&mut rng, n);
            let (jac, hess, dv) = (c.jacobians(&q), c.hessians(&q), c.dv(&q));
            let scale: f64 = c.l.iter().sum();
            for j in 0..n {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[j] += h;
                qm[j] -= h;
                let (cp, cm) = (c.cm_positions(&qp), c.cm_positions(&qm));
                let (jp, jm) = (c.jacobians(&qp), c.jacobians(&qm));
                for k in 0..n {
                    for a in 0..2 {
                        let fd = (cp[k][a] - cm[k][a]) / (2.0 * h);
                        assert!(
                            (fd - jac[k][a][j]).abs() < 1e-8 * scale,
                            "N = {n}: J{k}[{a}][{j}]"
                        );
                        for i in 0..n {
                            let fd2 = (jp[k][a][i] - jm[k][a][i]) / (2.0 * h);
                            assert!(
                                (fd2 - hess[k][a][i][j]).abs() < 1e-8 * scale,
                                "N = {n}: H{k}[{a}][{i}][{j}]"
                            );
                        }
                    }
                }
                let fd = (c.potential(&qp) - c.potential(&qm)) / (2.0 * h);
                let vs = c.g * c.m.iter().sum::<f64>() * scale;
                assert!((fd - dv[j]).abs() < 1e-8 * vs, "N = {n}: dV/dq{j}");
            }
        }
    }
}

/// The reference's `M` for two links is the textbook double pendulum of uniform rods:
/// `M11 = m1 l1^2/3 + m2 (l1^2 + l2^2/3 + l1 l2 cos q2)`,
/// `M12 = m2 (l2^2/3 + l1 l2 cos q2 / 2)`, `M22 = m2 l2^2/3`; and for any `N` the last
/// diagonal entry is the last rod about its hinge, `m_N l_N^2 / 3`, and `M` is symmetric.
#[test]
fn reference_mass_matches_closed_forms() {
    let mut rng = Rng::new(0x9e4e);
    for _ in 0..50 {
        let c = Chain::random(&mut rng, 2, 9.81);
        let (q, _) = random_state(&mut rng, 2);
        let (l1, l2, m1, m2) = (c.l[0], c.l[1], c.m[0], c.m[1]);
        let cq = q[1].cos();
        let m11 = m1 * l1 * l1 / 3.0 + m2 * (l1 * l1 + l2 * l2 / 3.0 + l1 * l2 * cq);
        let m12 = m2 * (l2 * l2 / 3.0 + 0.5 * l1 * l2 * cq);
        let m22 = m2 * l2 * l2 / 3.0;
        let r = c.mass(&q);
        let want = [[m11, m12], [m12, m22]];
        assert!(
            max_diff_m(&want, &r) <= 1e-14 * max_abs(&r),
            "{r:?} vs {want:?}"
        );
    }
    for n in 1..=6 {
        let c = Chain::random(&mut rng, n, 9.81);
        let (q, _) = random_state(&mut rng, n);
        let r = c.mass(&q);
        let last = c.m[n - 1] * c.l[n - 1] * c.l[n - 1] / 3.0;
        assert!((r[n - 1][n - 1] - last).abs() <= 1e-14 * last, "N = {n}");
        for (i, row) in r.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                assert_eq!(*x, r[j][i], "N = {n}: M[{i}][{j}]");
            }
        }
    }
}

/// The checks of one generated pendulum module, `$module` with `$n` links and the
/// parameter fields `$l` (lengths) and `$m` (masses) in order: the parameters are read
/// and written by field name, so a wrong field order in the generated code cannot hide.
macro_rules! pendulum_checks {
    ($module:ident, $n:literal, [$($l:ident),+], [$($m:ident),+]) => {
        mod $module {
            use super::*;
            use maarco_generated::$module::{self as generated, Coefficients, Inputs, NQ, NU, Params};

            const N: usize = $n;

            /// The generated `Params` of a reference chain.
            fn params(c: &Chain) -> Params {
                let mut l = c.l.iter().copied();
                let mut m = c.m.iter().copied();
                let p = Params {
                    g: c.g,
                    $($l: l.next().unwrap(),)+
                    $($m: m.next().unwrap(),)+
                };
                assert!(l.next().is_none() && m.next().is_none());
                p
            }

            /// Random parameters, as the reference chain and as the generated `Params`.
            fn random_params(rng: &mut Rng) -> (Chain, Params) {
                let c = Chain::random(rng, N, Params::default().g);
                let p = params(&c);
                (c, p)
            }

            /// A random state as the generated functions take it.
            fn random_state(rng: &mut Rng) -> ([f64; N], [f64; N]) {
                let (q, u) = super::random_state(rng, N);
                (q.try_into().unwrap(), u.try_into().unwrap())
            }

            #[test]
            fn layout_and_parameter_names() {
                assert_eq!((NQ, NU), (N, N));
                let mut names = vec!["g".to_string()];
                names.extend((1..=N).map(|k| format!("l{k}")));
                names.extend((1..=N).map(|k| format!("m{k}")));
                assert_eq!(Params::NAMES.to_vec(), names);
                let values: Vec<f64> = (1..=2 * N + 1).map(|k| k as f64).collect();
                let p = Params::from_array(&values.clone().try_into().unwrap());
                assert_eq!(p.g, 1.0);
                assert_eq!([$(p.$l),+].to_vec(), values[1..=N].to_vec());
                assert_eq!([$(p.$m),+].to_vec(), values[N + 1..].to_vec());
                assert_eq!(p.to_array().to_vec(), values);
                let d = Params::default();
                assert_eq!(d.g, 9.81);
                assert!([$(d.$l),+].iter().chain(&[$(d.$m),+]).all(|&x| x == 1.0));
            }

            /// `M` of the generated code equals the Lagrangian `M(q)`, every entry, at 200
            /// random states and parameter sets; `Coefficients::mass_matrix` (precomputed
            /// coefficients) gives the same bits.
            #[test]
            fn mass_matrix_matches_lagrangian() {
                let mut rng = Rng::new(0x5eed_0001 + N as u64);
                let mut worst: f64 = 0.0;
                for _ in 0..200 {
                    let (c, p) = random_params(&mut rng);
                    let (q, _) = random_state(&mut rng);
                    let m = generated::mass_matrix(&q, &Inputs::default(), &p);
                    let r = c.mass(&q);
                    let err = max_diff_m(&m, &r) / max_abs(&r);
                    worst = worst.max(err);
                    assert!(
                        err <= TOL,
                        "M rel err {err:e} at q = {q:?}, {p:?}: {m:?} vs {r:?}"
                    );
                    let k = Coefficients::new(&p);
                    assert_eq!(k.mass_matrix(&q, &Inputs::default()), m);
                }
                println!("{} M: worst rel err {worst:e}", stringify!($module));
            }

            /// `f` of the generated code equals `-(C u) - dV/dq`, every entry, at 200
            /// random states and parameter sets; `Coefficients::forcing` gives the same bits.
            #[test]
            fn forcing_matches_lagrangian() {
                let mut rng = Rng::new(0x5eed_0002 + N as u64);
                let mut worst: f64 = 0.0;
                for _ in 0..200 {
                    let (c, p) = random_params(&mut rng);
                    let (q, u) = random_state(&mut rng);
                    let f = generated::forcing(&q, &u, &Inputs::default(), &p);
                    let (r, scale) = c.forcing(&q, &u);
                    let err = max_diff_v(&f, &r) / scale;
                    worst = worst.max(err);
                    assert!(
                        err <= TOL,
                        "f rel err {err:e} at q = {q:?}, u = {u:?}, {p:?}: {f:?} vs {r:?}"
                    );
                    let k = Coefficients::new(&p);
                    assert_eq!(k.forcing(&q, &u, &Inputs::default()), f);
                }
                println!("{} f: worst rel err {worst:e}", stringify!($module));
            }

            /// `mass_matrix_and_forcing` (one program from `Params`, nothing staged)
            /// against the Lagrangian at 200 random states and parameter sets, every entry
            /// of `M` and `f`: it is other code than `mass_matrix` and `forcing`, so it
            /// gets its own check.
            #[test]
            fn one_program_matches_lagrangian() {
                let mut rng = Rng::new(0x5eed_0005 + N as u64);
                let mut worst: f64 = 0.0;
                for _ in 0..200 {
                    let (c, p) = random_params(&mut rng);
                    let (q, u) = random_state(&mut rng);
                    let (m, f) = generated::mass_matrix_and_forcing(&q, &u, &Inputs::default(), &p);
                    let rm = c.mass(&q);
                    let err_m = max_diff_m(&m, &rm) / max_abs(&rm);
                    let (rf, scale) = c.forcing(&q, &u);
                    let err_f = max_diff_v(&f, &rf) / scale;
                    worst = worst.max(err_m).max(err_f);
                    assert!(
                        err_m <= TOL && err_f <= TOL,
                        "rel err M {err_m:e}, f {err_f:e} at q = {q:?}, u = {u:?}, {p:?}: \
                         {m:?} vs {rm:?}, {f:?} vs {rf:?}"
                    );
                }
                println!("{} one program: worst rel err {worst:e}", stringify!($module));
            }

            /// The velocity-dependent and the gravity parts of `f` separately: at `u = 0`
            /// only `-dV/dq` remains, and with `g = 0` only `-(C u) u`. A compensating pair
            /// of errors in the two parts could not pass both.
            #[test]
            fn forcing_parts_separately() {
                let mut rng = Rng::new(0x5eed_0003 + N as u64);
                for _ in 0..100 {
                    let (c, p) = random_params(&mut rng);
                    let (q, u) = random_state(&mut rng);
                    let f = generated::forcing(&q, &[0.0; N], &Inputs::default(), &p);
                    let dv: Vec<f64> = c.dv(&q).iter().map(|x| -x).collect();
                    let s = dv.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    assert!(max_diff_v(&f, &dv) <= TOL * s, "{f:?} vs {dv:?}");
                    let c0 = Chain { g: 0.0, ..c };
                    let p0 = Params { g: 0.0, ..p };
                    let f = generated::forcing(&q, &u, &Inputs::default(), &p0);
                    let cu: Vec<f64> = c0.coriolis(&q, &u).iter().map(|x| -x).collect();
                    let s = cu.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    assert!(max_diff_v(&f, &cu) <= TOL * s, "{f:?} vs {cu:?}");
                }
            }

            /// `layout` (for drawing) puts each rod's centre of mass where the reference
            /// does, turns it by its absolute angle about `k`, and sizes it as a cylinder
            /// of radius 0 and length `l_k` along its `j` axis.
            #[test]
            fn layout_matches_reference() {
                let mut rng = Rng::new(0x5eed_0006 + N as u64);
                for _ in 0..100 {
                    let (c, p) = random_params(&mut rng);
                    let (q, _) = random_state(&mut rng);
                    let (bodies, particles) = generated::layout(&q, &Inputs::default(), &p);
                    assert!(particles.is_empty());
                    let (cm, theta) = (c.cm_positions(&q), c.thetas(&q));
                    let scale: f64 = c.l.iter().sum();
                    for (k, b) in bodies.iter().enumerate() {
                        let want = [cm[k][0], cm[k][1], 0.0];
                        let err = max_diff_v(&b.position, &want);
                        assert!(err <= TOL * scale, "rod {k}: {:?} vs {want:?}", b.position);
                        let (s, co) = theta[k].sin_cos();
                        let rot = [[co, s, 0.0], [-s, co, 0.0], [0.0, 0.0, 1.0]];
                        let rot: Vec<Vec<f64>> = rot.iter().map(|r| r.to_vec()).collect();
                        assert!(max_diff_m(&b.rotation, &rot) <= TOL, "rod {k}: {:?}", b.rotation);
                        assert_eq!(b.size, [0.0, c.l[k], 0.0], "rod {k}");
                    }
                }
            }

            /// `q' = u` (generalized speeds are the hinge rates), exactly.
            #[test]
            fn kinematics_is_u() {
                let mut rng = Rng::new(0x5eed_0004 + N as u64);
                for _ in 0..100 {
                    let (q, u) = random_state(&mut rng);
                    assert_eq!(generated::kinematics(&q, &u), u);
                }
            }
        }
    };
}

pendulum_checks!(pendulum2, 2, [l1, l2], [m1, m2]);
pendulum_checks!(pendulum4, 4, [l1, l2, l3, l4], [m1, m2, m3, m4]);
