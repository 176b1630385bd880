//! An explicit embedded Runge-Kutta method as data: its stages (nodes and rows of the
//! Butcher matrix), weights, error estimator, continuous extension and step-size
//! controller. [`super::driver`] runs any of them; [`super::dopri5`] and
//! [`super::dop853`] fill them in.
//!
//! Stage derivatives are numbered from 0: `k[0]` is the derivative at the start of the
//! step, `k[1..s]` the stages of `Tableau::stages`, `k[s]` the derivative at the new
//! solution (first same as last), then the extra stages of the continuous extension.

/// The most stage derivatives a method here keeps (DOP853: 12 + FSAL + 3 for dense output).
pub(crate) const MAX_STAGES: usize = 16;

/// A linear combination `sum a_j k[j]`, summed in the order written (which fixes the
/// rounding: the order of the pinned Fortran codes).
pub(crate) type Terms = &'static [(usize, f64)];

/// Where a stage is evaluated.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Node {
    /// At `t + c h`.
    At(f64),
    /// At the step's end, which on the last step of a run is the end time itself (not
    /// `t + h`, which may miss it by a rounding).
    End,
}

/// One stage: evaluated at `node` on `y + h sum a_j k[j]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stage {
    pub node: Node,
    pub a: Terms,
}

/// How the local error is estimated from the stages.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Estimate {
    /// One embedded solution: the error is `h sum e_j k[j]` (which may use the FSAL stage,
    /// evaluated before the error test), in Hairer's RMS norm (DOPRI5).
    Embedded(Terms),
    /// Two embedded solutions of orders 5 and 3 combined, Hairer's DOP853 estimate:
    /// `err = |h| err5^2 / sqrt(N (err5^2 + 0.01 err3^2))`, where `err5` is the norm of
    /// `sum e5_j k[j]` and `err3` that of the weights' combination minus `sum bhh_j k[j]`.
    /// The FSAL stage is evaluated only for a step that passes the test.
    Combined { e5: Terms, bhh: Terms },
}

impl Estimate {
    /// Whether the derivative at the new solution enters the estimate (and so is
    /// evaluated on every trial, not only on accepted steps).
    pub fn uses_fsal(&self) -> bool {
        matches!(self, Estimate::Embedded(_))
    }
}

/// The continuous extension: `c0 + s (c1 + s1 (c2 + s (c3 + s1 (c4 + ...))))` with
/// `s = (t - t0) / h`, `s1 = 1 - s`, `c0 = y0`, `c1 = y1 - y0`, `c2 = h k[0] - c1`,
/// `c3 = c1 - h k[s] - c2` (Hermite's cubic) and `c4.. = h sum d_j k[j]`, one row each.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dense {
    /// Extra stages, evaluated on accepted steps with an output time strictly inside.
    pub stages: &'static [Stage],
    /// The rows `d` of the coefficients from `c4` on.
    pub rows: &'static [Terms],
}

/// The step-size controller (Hairer's, with the Lund stabilization `facold^beta`):
/// `h_new = h / clamp(err^expo1 / facold^beta / safe, 1 / grow, 1 / shrink)`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Control {
    /// Safety factor.
    pub safe: f64,
    /// `1 / fac_min`: a step shrinks to no less than `fac_min h` ...
    pub shrink: f64,
    /// ... and grows to at most `fac_max h`; this is `1 / fac_max`.
    pub grow: f64,
    /// The Lund stabilization's exponent (0: none).
    pub beta: f64,
    /// The exponent of the error, `1 / (q + 1) - beta * (Hairer's factor)`.
    pub expo1: f64,
}

/// A one-term stage `y + h a k` can round two ways; each method keeps the one it was
/// pinned with (DOPRI5: Hairer's `(h a) k`; DOP853: `(a k) h`, whose bit-for-bit test
/// against Hairer's code passes either way on its problem).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum OneTerm {
    /// `k * (h * a)`.
    StepFirst,
    /// `(k * a) * h`, like every longer row.
    Combined,
}

/// An explicit embedded Runge-Kutta method with dense output.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tableau {
    /// The order HINIT assumes for the first step.
    pub order: i32,
    /// Stages `k[1..s]` (`k[0]` is the derivative at the start of the step).
    pub stages: &'static [Stage],
    /// The weights of the solution.
    pub b: Terms,
    /// The error estimator.
    pub estimate: Estimate,
    /// The continuous extension.
    pub dense: Dense,
    /// The step-size controller.
    pub control: Control,
    /// How a one-term stage rounds.
    pub one_term: OneTerm,
}

impl Tableau {
    /// The index of the derivative at the new solution (FSAL).
    pub const fn fsal(&self) -> usize {
        self.stages.len() + 1
    }
}
