//! `maarco-ode`: adaptive integrators for a first-order system `y' = f(t, y)` with a
//! fixed-size `nalgebra` state, no heap allocation per step, dense output at given
//! output times, a projection hook after each accepted step, and failures that carry
//! the time and the last good state. Depends on nalgebra only.
//!
//! - [`system`]: the [`OdeSystem`] an integrator integrates.
//! - [`options`]: [`Method`] and [`Options`] (tolerances, step limits).
//! - [`output`]: [`OutputTimes`] (the times to sample, possibly generated lazily) and
//!   [`StepControl`] (a step callback may stop the integration).
//! - [`integrate()`](integrate()): the entry point, dispatching on the method (AVX2 copy
//!   where available); [`Stats`].
//! - [`adams`]: Shampine & Gordon's variable-order Adams method (the default).
//! - [`dop853`]: Dormand-Prince 8(5,3), Hairer's DOP853.
//! - [`dopri5`]: Dormand-Prince 5(4), Hairer's DOPRI5.
//! - [`error`]: [`IntegrationError`], the crate's error type.
#![warn(missing_docs)]

pub mod adams;
mod common;
pub mod dop853;
pub mod dopri5;
pub mod error;
mod integrate;
pub mod options;
pub mod output;
pub mod system;

pub use error::{FailureKind, IntegrationError};
pub use integrate::{Stats, integrate, integrate_portable};
pub use options::{Method, Options};
pub use output::{OutputTimes, StepControl};
pub use system::{OdeSystem, Projected};
