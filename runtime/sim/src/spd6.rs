//! `M x = f` for a 6x6 symmetric positive definite `M`, by its 3x3 blocks.
//!
//! Why not a Cholesky factor: its six square roots and divisions form one long
//! dependency chain, and so do its two triangular substitutions. With
//!
//! ```text
//! M = [A B; B^T D],  P = A^-1 B,  S = D - B^T P  (the Schur complement)
//! x2 = S^-1 (f2 - P^T f1),  x1 = A^-1 f1 - P x2
//! ```
//!
//! the factorization is two 3x3 inverses (one division each) and independent
//! products, and a solve is four 3x3 matrix-vector products. For the rover's `M`
//! (body-frame speeds, `A` the translational block) both `A` and `S` are well
//! conditioned.

/// A 6x6 matrix as rows.
pub type M6 = [[f64; 6]; 6];
type M3 = [[f64; 3]; 3];

/// The adjugate and the determinant of a symmetric 3x3 `a`, or `None` unless `a` is
/// positive definite (all leading minors positive, the test that decides Cholesky's
/// success).
fn adjugate3_spd(a: &M3) -> Option<(M3, f64)> {
    let c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    let c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    let c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    let det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    let minor2 = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    // `!(x > 0)` also refuses NaN.
    if !(a[0][0] > 0.0 && minor2 > 0.0 && det > 0.0 && det.is_finite()) {
        return None;
    }
    let c11 = a[0][0] * a[2][2] - a[0][2] * a[2][0];
    let c12 = a[0][2] * a[1][0] - a[0][0] * a[1][2];
    // Symmetric: the adjugate's (i, j) cofactor equals its (j, i).
    Some(([[c00, c01, c02], [c01, c11, c12], [c02, c12, minor2]], det))
}

fn scaled(a: &M3, k: f64) -> M3 {
    core::array::from_fn(|i| core::array::from_fn(|j| a[i][j] * k))
}

#[inline]
fn mul3(a: &M3, x: &[f64; 3]) -> [f64; 3] {
    core::array::from_fn(|i| a[i][0] * x[0] + a[i][1] * x[1] + a[i][2] * x[2])
}

/// The block factorization of a symmetric positive definite 6x6 matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spd6 {
    a_inv: M3,
    p: M3,
    s_inv: M3,
}

impl Spd6 {
    /// The factorization of a symmetric `m`, or `None` unless `m` is positive definite
    /// (the same decision as a Cholesky factorization, up to rounding at the boundary; a
    /// condition so bad that the scaled determinants underflow is refused too, for the
    /// caller's general fallback).
    pub fn new(m: &M6) -> Option<Spd6> {
        // Work on m / sigma (sigma its largest diagonal entry): the determinants below grow
        // with the 15th power of the scale, so unscaled they would leave the float range
        // for entries beyond about 1e+-20. P is scale-free, A^-1 and S^-1 scale by 1/sigma.
        let sigma = (0..6).map(|i| m[i][i]).fold(0.0, f64::max);
        if !(sigma > 0.0 && sigma.is_finite()) {
            return None;
        }
        let k = 1.0 / sigma;
        let a: M3 = core::array::from_fn(|i| core::array::from_fn(|j| m[i][j] * k));
        let b: M3 = core::array::from_fn(|i| core::array::from_fn(|j| m[i][3 + j] * k));
        // Division-free up to one reciprocal at the end (divisions were the dependency
        // chain): Q = adj(A) B = det(A) P and S' = det(A) D - B^T Q = det(A) S.
        let (adj_a, det_a) = adjugate3_spd(&a)?;
        let q: M3 = core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                adj_a[i][0] * b[0][j] + adj_a[i][1] * b[1][j] + adj_a[i][2] * b[2][j]
            })
        });
        // Symmetric in exact arithmetic: each pair computed once.
        let mut s: M3 = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                let btq = b[0][i] * q[0][j] + b[1][i] * q[1][j] + b[2][i] * q[2][j];
                let v = det_a * (0.5 * k * (m[3 + i][3 + j] + m[3 + j][3 + i])) - btq;
                s[i][j] = v;
                s[j][i] = v;
            }
        }
        // M is positive definite exactly when A and its Schur complement S are, and S'
        // has the signs of S's minors (det(A) > 0).
        let (adj_s, det_s) = adjugate3_spd(&s)?;
        let det_both = det_a * det_s;
        if !det_both.is_normal() {
            return None;
        }
        let r = 1.0 / det_both;
        let inv_det_a = det_s * r;
        Some(Spd6 {
            a_inv: scaled(&adj_a, inv_det_a * k),
            p: scaled(&q, inv_det_a),
            // S^-1 = det(A) S'^-1 = adj(S') det(A) / det(S'), then the 1/sigma.
            s_inv: scaled(&adj_s, det_a * det_a * r * k),
        })
    }

    /// `M^-1` itself, exactly symmetric: `[A^-1 + Q P^T, -Q; -Q^T, S^-1]` with `Q = P S^-1`.
    /// About 80 operations more than the factorization, repaid after a few solves: a
    /// product with it has no dependency chain, unlike [`Spd6::solve`].
    pub fn inverse(&self) -> M6 {
        let (ai, p, si) = (&self.a_inv, &self.p, &self.s_inv);
        let q: M3 = core::array::from_fn(|i| {
            core::array::from_fn(|j| p[i][0] * si[0][j] + p[i][1] * si[1][j] + p[i][2] * si[2][j])
        });
        let mut out = [[0.0; 6]; 6];
        for i in 0..3 {
            for j in i..3 {
                let v = ai[i][j] + q[i][0] * p[j][0] + q[i][1] * p[j][1] + q[i][2] * p[j][2];
                out[i][j] = v;
                out[j][i] = v;
            }
            for j in 0..3 {
                out[i][3 + j] = -q[i][j];
                out[3 + j][i] = -q[i][j];
                out[3 + i][3 + j] = si[i][j];
            }
        }
        out
    }

    /// `x` with `M x = f`.
    #[inline]
    pub fn solve(&self, f: &[f64; 6]) -> [f64; 6] {
        let f1 = [f[0], f[1], f[2]];
        let p = &self.p;
        // P^T f1, and A^-1 f1 alongside (independent).
        let g: [f64; 3] =
            core::array::from_fn(|j| p[0][j] * f1[0] + p[1][j] * f1[1] + p[2][j] * f1[2]);
        let w = mul3(&self.a_inv, &f1);
        let x2 = mul3(&self.s_inv, &[f[3] - g[0], f[4] - g[1], f[5] - g[2]]);
        let px2 = mul3(p, &x2);
        [
            w[0] - px2[0],
            w[1] - px2[1],
            w[2] - px2[2],
            x2[0],
            x2[1],
            x2[2],
        ]
    }
}

/// `m_inv f`: six independent dot products.
#[inline]
pub fn mul(m_inv: &M6, f: &[f64; 6]) -> [f64; 6] {
    core::array::from_fn(|i| {
        let r = &m_inv[i];
        // Two partial sums: shorter dependency chains than one running sum.
        (r[0] * f[0] + r[1] * f[1] + r[2] * f[2]) + (r[3] * f[3] + r[4] * f[4] + r[5] * f[5])
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix6;

    fn rows(m: &Matrix6<f64>) -> M6 {
        core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
    }

    /// SPD test matrices: A^T A + c I from fixed non-symmetric A, down to condition ~1e6.
    fn spd_matrices() -> Vec<Matrix6<f64>> {
        let mut out = Vec::new();
        for (seed, shift) in [(1usize, 2.0), (3, 0.5), (5, 1e-3), (7, 1e-5)] {
            let a = Matrix6::from_fn(|i, j| {
                (((i * 7 + j * 3 + seed * 11) % 13) as f64 - 6.0) / 3.0
                    + if i == j { 1.0 } else { 0.0 }
            });
            out.push(a.transpose() * a + Matrix6::identity() * shift);
        }
        out
    }

    #[test]
    fn solves_like_lu() {
        for m in spd_matrices() {
            let cond = {
                let e = m.symmetric_eigenvalues();
                e.max() / e.min()
            };
            let fac = Spd6::new(&rows(&m)).expect("SPD");
            let lu = m.lu();
            for f in [
                [1.0, -2.0, 0.5, 3.0, -0.25, 1.5],
                [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
                [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ] {
                let x = fac.solve(&f);
                let y = lu.solve(&nalgebra::Vector6::from(f)).expect("regular");
                let scale = y.norm();
                for i in 0..6 {
                    assert!(
                        (x[i] - y[i]).abs() <= 1e-15 * cond * scale,
                        "cond {cond:e}: x[{i}] {} vs LU {}",
                        x[i],
                        y[i]
                    );
                }
                let fx = m * nalgebra::Vector6::from(x);
                for i in 0..6 {
                    assert!((fx[i] - f[i]).abs() <= 1e-14 * cond * 4.0, "residual {i}");
                }
                let xi = mul(&fac.inverse(), &f);
                for i in 0..6 {
                    assert!(
                        (xi[i] - y[i]).abs() <= 1e-15 * cond * scale,
                        "cond {cond:e}: inverse x[{i}] {} vs LU {}",
                        xi[i],
                        y[i]
                    );
                }
            }
            let inv = fac.inverse();
            for (i, row) in inv.iter().enumerate() {
                for (j, v) in row.iter().enumerate() {
                    assert_eq!(*v, inv[j][i], "symmetric");
                }
            }
        }
    }

    #[test]
    fn extreme_magnitudes_are_handled() {
        // Unscaled, det(A) det(S') would overflow or underflow here.
        let m = spd_matrices().remove(0);
        for scale in [1e150, 1e20, 1e-20, 1e-150] {
            let x = Spd6::new(&rows(&(m * scale)))
                .expect("moderate scale")
                .solve(&[1.0; 6]);
            let y = (m * scale)
                .lu()
                .solve(&nalgebra::Vector6::repeat(1.0))
                .expect("regular");
            for i in 0..6 {
                assert!((x[i] - y[i]).abs() <= 1e-12 * y.norm(), "scale {scale:e}");
            }
        }
    }

    #[test]
    fn not_positive_definite_is_refused() {
        let m = spd_matrices().remove(0);
        // Indefinite in the translational block, in the Schur complement, singular, NaN.
        for (i, v) in [(0, -1.0), (4, -1.0), (5, -50.0)] {
            let mut bad = m;
            bad[(i, i)] = v;
            assert!(
                bad.cholesky().is_none(),
                "test matrix {i} must be indefinite"
            );
            assert!(Spd6::new(&rows(&bad)).is_none(), "diagonal {i} = {v}");
        }
        assert!(Spd6::new(&[[0.0; 6]; 6]).is_none());
        let mut nan = rows(&m);
        nan[3][3] = f64::NAN;
        assert!(Spd6::new(&nan).is_none());
    }

    /// Matrices with a positive determinant but a negative leading minor, in the
    /// translational block and in the Schur complement: only the minor checks refuse
    /// them (deleting any one of them accepts one of these). Made as `L D L^T`, `L` unit
    /// lower triangular with every entry below the diagonal set, so the leading minors are
    /// the products of `D`'s first entries while no entry is zero.
    #[test]
    fn a_positive_determinant_with_a_negative_leading_minor_is_refused() {
        let l = Matrix6::from_fn(|i, j| match i.cmp(&j) {
            std::cmp::Ordering::Equal => 1.0,
            std::cmp::Ordering::Greater => 0.3 + 0.1 * (i + 2 * j) as f64,
            std::cmp::Ordering::Less => 0.0,
        });
        for d in [
            [-1.0, -2.0, 3.0, 1.0, 2.0, 1.5], // A: first minor negative, det(A) > 0
            [1.0, -2.0, -3.0, 1.0, 2.0, 1.5], // A: second minor negative, det(A) > 0
            [1.0, 2.0, 3.0, -1.0, -2.0, 1.5], // S: first minor negative, det(S) > 0
            [1.0, 2.0, 3.0, 1.0, -2.0, -1.5], // S: second minor negative, det(S) > 0
        ] {
            let m = l * Matrix6::from_diagonal(&nalgebra::Vector6::from(d)) * l.transpose();
            assert!(m.determinant() > 0.0, "{d:?}: the determinant is positive");
            assert!(m.cholesky().is_none(), "{d:?}: not positive definite");
            assert!(Spd6::new(&rows(&m)).is_none(), "{d:?} accepted");
        }
    }

    #[test]
    fn positive_definite_is_accepted_like_cholesky() {
        // Every matrix on a path from SPD to indefinite: accepted exactly while Cholesky works.
        let m = spd_matrices().remove(1);
        for k in 0..200 {
            let mut x = m;
            x[(4, 4)] = m[(4, 4)] * (1.0 - k as f64 / 100.0);
            let chol = x.cholesky().is_some();
            let ours = Spd6::new(&rows(&x)).is_some();
            // Near the boundary either may round the other way; away from it they agree.
            let e = x.symmetric_eigenvalues();
            if e.min().abs() > 1e-9 * e.max() {
                assert_eq!(chol, ours, "k = {k}, eigenvalues {e}");
            }
        }
    }
}
