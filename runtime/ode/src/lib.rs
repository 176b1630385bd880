//! `maarco-ode`: adaptive integrators for a first-order system `y' = f(t, y)` with a
//! fixed-size `nalgebra` state (a const generic), no heap allocation per step, dense output
//! at given output times, a projection hook after each accepted step, a step callback
//! that may stop a run, and failures that carry the time and the last good state.
//! Depends on nalgebra only.
//!
//! A [`Problem`] (system, start, end, [`Options`]) is solved in one call; an
//! [`Integrator`] is the integration as a value: advanced to a time or by one step,
//! resumed, restarted after a discontinuity, cloned to save its state.
//!
//! - [`system`]: the [`OdeSystem`] an integrator integrates.
//! - [`options`]: [`Method`] and [`Options`] (tolerances, step limits).
//! - [`output`]: what a run reports to ([`Observe`]; [`Sampled`], [`OnStep`]), the output
//!   times ([`OutputTimes`], possibly generated lazily) and [`StepControl`].
//! - [`problem`]: [`Problem`] and its [`Solution`].
//! - [`integrator`]: [`Integrator`], [`Stats`], [`StepInfo`], [`CodePath`] (an AVX2 copy
//!   where the processor has it, bit for bit the portable one).
//! - [`error`]: [`IntegrationError`], the crate's error type.
//!
//! The methods, behind the one interface (their modules document them; what they hold is
//! internal):
//! - [`adams`]: Shampine & Gordon's variable-order Adams method (the default).
//! - [`rk`]: the explicit Runge-Kutta methods, one step driver ([`rk::driver`]) for
//!   methods written as tables ([`rk::tableau`]): Hairer's DOP853 ([`rk::dop853`]) and
//!   DOPRI5 ([`rk::dopri5`]).
//! - `common`: what they share (first step, HINIT, guards, retries, projection).
#![warn(missing_docs)]

pub mod adams;
mod common;
pub mod error;
pub mod integrator;
pub mod options;
pub mod output;
pub mod problem;
pub mod rk;
pub mod system;

pub use error::{FailureKind, IntegrationError};
pub use integrator::{CodePath, Integrator, Stats, StepInfo};
pub use options::{Method, Options};
pub use output::{Observe, OnStep, OutputTimes, Sampled, StepControl};
pub use problem::{Problem, Solution};
pub use system::{OdeSystem, Projected};
