//! State derivatives: `M u' = f` solved with a cached fixed-size factorization, plus the
//! kinematics, for the quaternion and the Euler-angle state layouts.

use crate::attitude::quaternion;
use crate::integrator::OdeSystem;
use crate::model::{InputValues, Mat6, RoverModel, Vec6};
use nalgebra::{Const, LU, SVector};

/// The time-varying inputs of a simulation.
pub trait InputSchedule {
    /// All inputs at time `t` (prescribed motions with their analytic derivatives).
    fn at(&self, t: f64) -> InputValues;
    /// Times in `(t0, t1)` where an input is not smooth (steps, table knots); the
    /// integrator is restarted there instead of stepping across a discontinuity.
    fn breakpoints(&self, _t0: f64, _t1: f64) -> Vec<f64> {
        Vec::new()
    }
}

/// Inputs that never change.
impl InputSchedule for InputValues {
    fn at(&self, _t: f64) -> InputValues {
        *self
    }
}

enum Factor {
    Cholesky(Cholesky6),
    Lu(LU<f64, Const<6>, Const<6>>),
}

/// The Cholesky factor `L` of a 6x6 `M = L L^T`, with the reciprocals of its
/// diagonal, and a substitution written out for the fixed size: nalgebra's
/// generic triangular solves took about a third of a right-hand side.
struct Cholesky6 {
    l: [[f64; 6]; 6],
    inv_diag: [f64; 6],
}

impl Cholesky6 {
    /// Factor `m`; `None` when it is not (numerically) positive definite.
    #[allow(clippy::needless_range_loop)] // (i, j, k) are matrix indices
    fn factor(m: &Mat6) -> Option<Cholesky6> {
        let mut l = [[0.0; 6]; 6];
        let mut inv_diag = [0.0; 6];
        for j in 0..6 {
            let mut d = m[(j, j)];
            for k in 0..j {
                d -= l[j][k] * l[j][k];
            }
            // Not positive (or NaN): not positive definite.
            if !d.is_finite() || d <= 0.0 {
                return None;
            }
            let ljj = d.sqrt();
            l[j][j] = ljj;
            inv_diag[j] = 1.0 / ljj;
            for i in j + 1..6 {
                let mut s = m[(i, j)];
                for k in 0..j {
                    s -= l[i][k] * l[j][k];
                }
                l[i][j] = s * inv_diag[j];
            }
        }
        Some(Cholesky6 { l, inv_diag })
    }

    #[allow(clippy::needless_range_loop)] // (i, j) are matrix indices
    fn solve(&self, f: &Vec6) -> Vec6 {
        let (l, d) = (&self.l, &self.inv_diag);
        let mut y = [0.0; 6];
        for i in 0..6 {
            let mut s = f[i];
            for j in 0..i {
                s -= l[i][j] * y[j];
            }
            y[i] = s * d[i];
        }
        let mut x = [0.0; 6];
        for i in (0..6).rev() {
            let mut s = y[i];
            for j in i + 1..6 {
                s -= l[j][i] * x[j];
            }
            x[i] = s * d[i];
        }
        Vec6::from(x)
    }
}

/// Solves `M u' = f`, refactorizing `M` only when the inputs it depends on
/// (theta_A, theta_C, x_p, y_p) change; the parameters are fixed per model value,
/// so one solver belongs to one model. Stack-only (fixed-size nalgebra types).
pub struct MassSolver {
    key: Option<[u64; 4]>,
    factor: Option<Factor>,
    m: Mat6,
    /// Number of factorizations done (for tests and statistics).
    pub factorizations: usize,
}

impl Default for MassSolver {
    fn default() -> Self {
        MassSolver {
            key: None,
            factor: None,
            m: Mat6::zeros(),
            factorizations: 0,
        }
    }
}

impl MassSolver {
    /// The mass matrix for `inputs` (from the cache when unchanged).
    pub fn mass_matrix<M: RoverModel>(&mut self, model: &M, inputs: &InputValues) -> &Mat6 {
        self.update(model, inputs);
        &self.m
    }

    /// Drop the cached factorization so the next [`solve`](Self::solve) or
    /// [`mass_matrix`](Self::mass_matrix) rebuilds and refactors `M`. The simulator never
    /// calls it; it lets benchmarks measure the right-hand side without the cache.
    pub fn invalidate(&mut self) {
        self.key = None;
    }

    fn update<M: RoverModel>(&mut self, model: &M, inputs: &InputValues) {
        // Bitwise key: exact reuse only, no tolerance games.
        let key = inputs.mass_key().map(f64::to_bits);
        if self.key == Some(key) {
            return;
        }
        self.m = model.mass_matrix(inputs);
        // Cholesky for the symmetric positive definite M; LU if round-off or a bad
        // parameter set breaks definiteness.
        self.factor = Some(match Cholesky6::factor(&self.m) {
            Some(c) => Factor::Cholesky(c),
            None => Factor::Lu(self.m.lu()),
        });
        self.key = Some(key);
        self.factorizations += 1;
    }

    /// `u' = M^-1 f`; NaN if `M` is singular (the integrator reports that as non-finite).
    pub fn solve<M: RoverModel>(&mut self, model: &M, inputs: &InputValues, f: &Vec6) -> Vec6 {
        self.update(model, inputs);
        match self.factor.as_ref() {
            Some(Factor::Cholesky(c)) => c.solve(f),
            Some(Factor::Lu(lu)) => lu.solve(f).unwrap_or_else(|| Vec6::repeat(f64::NAN)),
            None => Vec6::repeat(f64::NAN),
        }
    }
}

/// Quaternion state `[x, y, z, qw, qx, qy, qz, u1..u6]` (13).
pub struct QuaternionSystem<'a, M: RoverModel, S: InputSchedule> {
    /// The rover model.
    pub model: &'a M,
    /// The inputs.
    pub inputs: &'a S,
    /// The cached factorization.
    pub solver: MassSolver,
}

impl<M: RoverModel, S: InputSchedule> OdeSystem<13> for QuaternionSystem<'_, M, S> {
    fn rhs(&mut self, t: f64, y: &SVector<f64, 13>) -> SVector<f64, 13> {
        let inp = self.inputs.at(t);
        let q = [y[3], y[4], y[5], y[6]];
        let c = quaternion::to_dcm(&q);
        let u: Vec6 = y.fixed_rows::<6>(7).into_owned();
        let pos = c.transpose() * u.fixed_rows::<3>(0);
        let qd = quaternion::derivative(&q, &[u[3], u[4], u[5]]);
        let f = self.model.forcing_at_attitude(&c, &u, &inp);
        let ud = self.solver.solve(self.model, &inp, &f);
        let mut d = SVector::<f64, 13>::zeros();
        d.fixed_rows_mut::<3>(0).copy_from(&pos);
        for i in 0..4 {
            d[3 + i] = qd[i];
        }
        d.fixed_rows_mut::<6>(7).copy_from(&ud);
        d
    }

    /// Renormalize the quaternion after every accepted step.
    fn project(&mut self, y: &mut SVector<f64, 13>) -> bool {
        let n = quaternion::normalize(&[y[3], y[4], y[5], y[6]]);
        let changed = (0..4).any(|i| y[3 + i] != n[i]);
        for i in 0..4 {
            y[3 + i] = n[i];
        }
        changed
    }
}

/// Euler state `[x, y, z, phi, theta, psi, u1..u6]` (12): MODEL.md section 2 literally.
pub struct EulerSystem<'a, M: RoverModel, S: InputSchedule> {
    /// The rover model.
    pub model: &'a M,
    /// The inputs.
    pub inputs: &'a S,
    /// The cached factorization.
    pub solver: MassSolver,
}

impl<M: RoverModel, S: InputSchedule> OdeSystem<12> for EulerSystem<'_, M, S> {
    fn rhs(&mut self, t: f64, y: &SVector<f64, 12>) -> SVector<f64, 12> {
        let inp = self.inputs.at(t);
        let q: Vec6 = y.fixed_rows::<6>(0).into_owned();
        let u: Vec6 = y.fixed_rows::<6>(6).into_owned();
        let qd = self.model.kinematics(&q, &u);
        let f = self.model.forcing(&q, &u, &inp);
        let ud = self.solver.solve(self.model, &inp, &f);
        let mut d = SVector::<f64, 12>::zeros();
        d.fixed_rows_mut::<6>(0).copy_from(&qd);
        d.fixed_rows_mut::<6>(6).copy_from(&ud);
        d
    }
}

/// `T = u^T M u / 2` (includes the added-mass terms of M).
pub fn kinetic_energy(m: &Mat6, u: &Vec6) -> f64 {
    0.5 * u.dot(&(m * u))
}

#[cfg(test)]
mod tests {
    #[test]
    fn cholesky6_solves_like_lu() {
        use super::{Cholesky6, Mat6, Vec6};
        // A fixed SPD matrix: A^T A + I from a non-symmetric A.
        let a = Mat6::from_fn(|i, j| {
            ((i * 7 + j * 3) % 5) as f64 - 1.5 + if i == j { 2.0 } else { 0.0 }
        });
        let m = a.transpose() * a + Mat6::identity();
        let f = Vec6::from_fn(|i, _| i as f64 - 2.5);
        let x = Cholesky6::factor(&m).expect("SPD").solve(&f);
        let y = m.lu().solve(&f).expect("regular");
        assert!((x - y).norm() <= 1e-12 * y.norm(), "{x} vs {y}");
        assert!((m * x - f).norm() <= 1e-12 * f.norm());
        // The factor is nalgebra's, and an indefinite matrix is refused (LU then).
        let l = m.cholesky().expect("SPD").l();
        let c = Cholesky6::factor(&m).expect("SPD");
        for i in 0..6 {
            for j in 0..6 {
                assert!(
                    (c.l[i][j] - l[(i, j)]).abs() <= 1e-13 * l[(i, i)].abs(),
                    "L[{i}][{j}]"
                );
            }
        }
        let mut indefinite = m;
        indefinite[(3, 3)] = -1.0;
        assert!(Cholesky6::factor(&indefinite).is_none());
    }
}
