//! Weighted, bounded Levenberg-Marquardt on exact Jacobians: what [`super::fit`] runs.
//!
//! Our own rather than the `levenberg-marquardt` crate (0.15, on nalgebra 0.34): that is
//! MINPACK's unbounded `lmder`, and the fit needs the parameters' domains as bounds (a
//! drag coefficient below zero makes no model). Here a step is projected onto the box
//! and the damping adapts to the gain ratio of the projected step (Nielsen's rule). The
//! problems are tiny (a few parameters, a few thousand residuals), and every evaluation
//! is a whole simulation with its sensitivities: the linear algebra costs nothing next
//! to it, the number of evaluations is what counts.

use nalgebra::{DMatrix, DVector};

/// The residuals and their Jacobian at a point, or `None` where they cannot be
/// evaluated (a failed simulation): the step is then rejected.
pub trait Problem {
    /// `r(x)` and `dr/dx` (rows = residuals, columns = parameters).
    fn eval(&mut self, x: &[f64]) -> Option<(DVector<f64>, DMatrix<f64>)>;
}

/// Settings of a minimization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Most evaluations of the problem.
    pub max_evaluations: usize,
    /// Converged when a step changes the cost by less than this fraction of it.
    pub ftol: f64,
    /// Converged when every parameter moves by less than this fraction of its size.
    pub xtol: f64,
    /// Converged when the scaled gradient `max_j |g_j| / (|J_j| |r|)` is below this.
    pub gtol: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_evaluations: 60,
            ftol: 1e-10,
            xtol: 1e-9,
            gtol: 1e-10,
        }
    }
}

/// The end of a minimization.
#[derive(Clone, Debug, PartialEq)]
pub struct Minimum {
    /// The best point found.
    pub x: Vec<f64>,
    /// The residuals there.
    pub r: DVector<f64>,
    /// Their Jacobian there.
    pub j: DMatrix<f64>,
    /// `|r|^2 / 2` there.
    pub cost: f64,
    /// Accepted steps.
    pub iterations: usize,
    /// Evaluations of the problem (accepted and rejected steps, and the start).
    pub evaluations: usize,
    /// True when a convergence test was met (not the evaluation limit).
    pub converged: bool,
}

/// Minimize `|r(x)|^2 / 2` from `x0` within `lower <= x <= upper`.
pub fn minimize(
    problem: &mut dyn Problem,
    x0: &[f64],
    lower: &[f64],
    upper: &[f64],
    settings: &Settings,
) -> Option<Minimum> {
    let n = x0.len();
    let clamp = |x: &mut [f64]| {
        for i in 0..n {
            x[i] = x[i].clamp(lower[i], upper[i]);
        }
    };
    let mut x = x0.to_vec();
    clamp(&mut x);
    let (mut r, mut j) = problem.eval(&x)?;
    let mut evaluations = 1;
    let mut cost = 0.5 * r.norm_squared();
    let mut iterations = 0;
    let mut converged = false;
    let mut lambda: Option<f64> = None;
    let mut nu = 2.0;
    while evaluations < settings.max_evaluations {
        let a = j.transpose() * &j;
        let g = j.transpose() * &r;
        // A parameter on a bound that the descent direction -g pushes out of the box is
        // held there (an active bound); the step is solved for the others.
        let held: Vec<bool> = (0..n)
            .map(|i| (x[i] <= lower[i] && g[i] > 0.0) || (x[i] >= upper[i] && g[i] < 0.0))
            .collect();
        // Gradient test, scale-free, over the parameters free to move.
        let rn = r.norm();
        let gmax = (0..n)
            .filter(|&c| !held[c])
            .map(|c| {
                let jn = j.column(c).norm();
                if jn > 0.0 && rn > 0.0 {
                    (g[c] / (jn * rn)).abs()
                } else {
                    0.0
                }
            })
            .fold(0.0f64, f64::max);
        if gmax <= settings.gtol || cost == 0.0 {
            converged = true;
            break;
        }
        let diag: Vec<f64> = (0..n).map(|i| a[(i, i)].max(1e-300)).collect();
        let lam = *lambda.get_or_insert(1e-3);
        let mut m = a.clone();
        let mut rhs = -&g;
        for i in 0..n {
            m[(i, i)] += lam * diag[i];
            if held[i] {
                for k in 0..n {
                    m[(i, k)] = 0.0;
                    m[(k, i)] = 0.0;
                }
                m[(i, i)] = 1.0;
                rhs[i] = 0.0;
            }
        }
        let Some(chol) = m.cholesky() else {
            lambda = Some(lam * nu);
            nu *= 2.0;
            continue;
        };
        let step = chol.solve(&rhs);
        let mut xn: Vec<f64> = (0..n).map(|i| x[i] + step[i]).collect();
        clamp(&mut xn);
        let d = DVector::from_iterator(n, (0..n).map(|i| xn[i] - x[i]));
        let small = (0..n).all(|i| d[i].abs() <= settings.xtol * (x[i].abs() + settings.xtol));
        if small {
            converged = true;
            break;
        }
        // Predicted decrease of the linear model for the projected step.
        let jd = &j * &d;
        let predicted = -(g.dot(&d)) - 0.5 * jd.norm_squared();
        let trial = problem.eval(&xn);
        evaluations += 1;
        match trial {
            Some((rn_, jn_)) if 0.5 * rn_.norm_squared() < cost => {
                let new_cost = 0.5 * rn_.norm_squared();
                let rho = if predicted > 0.0 {
                    (cost - new_cost) / predicted
                } else {
                    0.5
                };
                let done = cost - new_cost <= settings.ftol * cost;
                x = xn;
                r = rn_;
                j = jn_;
                cost = new_cost;
                iterations += 1;
                lambda = Some(lam * (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3)));
                nu = 2.0;
                if done {
                    converged = true;
                    break;
                }
            }
            _ => {
                lambda = Some(lam * nu);
                nu *= 2.0;
            }
        }
    }
    Some(Minimum {
        x,
        r,
        j,
        cost,
        iterations,
        evaluations,
        converged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's function as residuals `(10 (y - x^2), 1 - x)`.
    struct Rosenbrock;
    impl Problem for Rosenbrock {
        fn eval(&mut self, x: &[f64]) -> Option<(DVector<f64>, DMatrix<f64>)> {
            let r = DVector::from_vec(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]);
            let j = DMatrix::from_row_slice(2, 2, &[-20.0 * x[0], 10.0, -1.0, 0.0]);
            Some((r, j))
        }
    }

    #[test]
    fn finds_rosenbrocks_minimum() {
        let inf = f64::INFINITY;
        let m = minimize(
            &mut Rosenbrock,
            &[-1.2, 1.0],
            &[-inf; 2],
            &[inf; 2],
            &Settings::default(),
        )
        .expect("evaluates");
        assert!(m.converged);
        assert!(
            (m.x[0] - 1.0).abs() < 1e-8 && (m.x[1] - 1.0).abs() < 1e-8,
            "{:?}",
            m.x
        );
    }

    #[test]
    fn keeps_to_the_bounds() {
        // The minimum (1, 1) is outside x <= 0.5: the bounded minimum is on the bound.
        let inf = f64::INFINITY;
        let m = minimize(
            &mut Rosenbrock,
            &[-1.2, 1.0],
            &[-inf; 2],
            &[0.5, inf],
            &Settings::default(),
        )
        .expect("evaluates");
        assert!(m.x[0] <= 0.5);
        assert!((m.x[0] - 0.5).abs() < 1e-6, "{:?}", m.x);
        assert!((m.x[1] - 0.25).abs() < 1e-6, "{:?}", m.x);
    }
}
