//! An initial value problem as a value: a system, where it starts, where it ends, and
//! the integrator settings; [`Problem::solve`] integrates it in one call.

use crate::{IntegrationError, Integrator, Observe, OdeSystem, Options, Stats};
use nalgebra::SVector;

/// `y' = f(t, y)`, `y(t0) = y0`, on `[t0, t_end]`, with integrator settings. `system` may
/// be a value or a `&mut` borrow of one.
///
/// ```
/// use maarco_ode::{OdeSystem, Problem};
/// use nalgebra::SVector;
///
/// struct Decay;
/// impl OdeSystem<1> for Decay {
///     fn rhs(&mut self, _t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
///         -y
///     }
/// }
///
/// let solution = Problem::new(Decay, 0.0, SVector::from([1.0]), 2.0).solve(()).unwrap();
/// assert!((solution.y[0] - (-2f64).exp()).abs() < 1e-8);
/// assert!(solution.stats.accepted > 0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Problem<const N: usize, S> {
    /// The right-hand side (and projection).
    pub system: S,
    /// Start time.
    pub t0: f64,
    /// State at `t0`.
    pub y0: SVector<f64, N>,
    /// End time (`>= t0`).
    pub t_end: f64,
    /// Integrator settings.
    pub options: Options,
}

/// The end of a solved [`Problem`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<const N: usize> {
    /// The state at `t_end`.
    pub y: SVector<f64, N>,
    /// What it took.
    pub stats: Stats,
}

impl<const N: usize, S: OdeSystem<N>> Problem<N, S> {
    /// The problem with the default [`Options`].
    pub fn new(system: S, t0: f64, y0: SVector<f64, N>, t_end: f64) -> Self {
        Problem {
            system,
            t0,
            y0,
            t_end,
            options: Options::default(),
        }
    }

    /// The same problem with `options`.
    pub fn with_options(self, options: Options) -> Self {
        Problem { options, ..self }
    }

    /// An integrator at the start, for stepping through the problem by hand.
    pub fn integrator(&self) -> Integrator<N> {
        Integrator::new(self.t0, self.y0, self.options)
    }

    /// Integrate from `t0` to `t_end`, reporting to `obs` (see
    /// [`Integrator::advance_to`]; `()` for nothing).
    pub fn solve(&mut self, obs: impl Observe<N>) -> Result<Solution<N>, IntegrationError> {
        let mut run = self.integrator();
        let y = run.advance_to(&mut self.system, self.t_end, obs)?;
        Ok(Solution {
            y,
            stats: run.stats(),
        })
    }
}
