//! Why an integration stopped early, with the time and the last good state.

use std::fmt;

/// Why an integration stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum FailureKind {
    /// More than `max_steps` attempted steps.
    MaxSteps(usize),
    /// The step size fell below what the time's floating-point resolution allows.
    StepSizeUnderflow(f64),
    /// The state or its derivative became NaN or infinite (and shrinking the step did not help).
    NonFinite,
    /// The caller's step callback asked to stop (an interruption, not a failure of the
    /// method): the time and state are those of the last accepted step.
    Stopped,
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
            FailureKind::Stopped => write!(f, "stopped on request")?,
        }
        write!(f, " at t = {:?}; state = [", self.t)?;
        for (i, v) in self.state.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{v:?}")?;
        }
        write!(f, "]")
    }
}

impl std::error::Error for IntegrationError {}
