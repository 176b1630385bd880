//! Time integration: the ODE interface and an adaptive Dormand-Prince 5(4) integrator.

pub mod dopri5;

use nalgebra::SVector;
use std::fmt;

/// A first-order system `y' = f(t, y)` with a fixed-size state.
pub trait OdeSystem<const N: usize> {
    /// The right-hand side. `&mut self` so a system can cache work (e.g. a factorization).
    fn rhs(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;
    /// Called on the state after each accepted step; may project it back onto a manifold
    /// (e.g. renormalize a quaternion). Returns true if `y` was changed.
    fn project(&mut self, _y: &mut SVector<f64, N>) -> bool {
        false
    }
}

/// Integrator settings. Defaults: `rtol = 1e-8`, `atol = 1e-10`, `max_steps = 1_000_000`,
/// no step-size limit, automatic initial step.
///
/// The default tolerances are the loosest that keep all six paper cases' positions within
/// 1e-7 of a run at rtol 1e-12 / atol 1e-14 (worst measured: 4e-8, yaw_thrust), a factor 10
/// inside the 1e-6 requirement; `runtime/examples/tolerance_ladder.rs` measures it
/// (BENCHMARKS.md, "Default tolerances").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Relative tolerance (per component, Hairer's error norm).
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Maximum number of attempted steps (accepted + rejected) per call.
    pub max_steps: usize,
    /// Largest step allowed.
    pub h_max: f64,
    /// Initial step; `None` = Hairer's automatic choice.
    pub h_init: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-8,
            atol: 1e-10,
            max_steps: 1_000_000,
            h_max: f64::INFINITY,
            h_init: None,
        }
    }
}

/// Why an integration stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum FailureKind {
    /// More than `max_steps` attempted steps.
    MaxSteps(usize),
    /// The step size fell below what the time's floating-point resolution allows.
    StepSizeUnderflow(f64),
    /// The state or its derivative became NaN or infinite (and shrinking the step did not help).
    NonFinite,
}

/// An integration failure: what went wrong, at which time, and the last good state.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegrationError {
    /// What went wrong.
    pub kind: FailureKind,
    /// Time of the last accepted state.
    pub t: f64,
    /// The last accepted state.
    pub state: Vec<f64>,
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            FailureKind::MaxSteps(n) => write!(f, "more than {n} steps")?,
            FailureKind::StepSizeUnderflow(h) => write!(f, "step size underflow (h = {h:e})")?,
            FailureKind::NonFinite => write!(f, "non-finite state or derivative")?,
        }
        write!(f, " at t = {}; state = [", self.t)?;
        for (i, v) in self.state.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{v}")?;
        }
        write!(f, "]")
    }
}

impl std::error::Error for IntegrationError {}

/// Counters of one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}
