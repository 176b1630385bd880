//! `maarco-sim`: the simulator core around the generated MAARCO equations. No I/O and no
//! file formats: a scenario comes in as values, samples go out as values.
//!
//! - [`model`]: [`RoverModel`], the interface the simulator needs from a model, and the
//!   MODEL.md parameter list.
//! - [`rover`]: [`Rover`], that interface on the generated equations (`maarco-generated`).
//! - [`attitude`]: Euler angles and unit quaternions; [`AttitudeMode`].
//! - [`dynamics`]: `M u' = f` with a cached factorization, plus the kinematics, as an
//!   [`maarco_ode::OdeSystem`] for each state layout; [`InputSchedule`].
//! - [`spd6`]: the 6x6 symmetric positive definite solve by 3x3 blocks.
//! - [`profiles`]: [`Profile`] (one input over time) and [`InputProfiles`] (all of them).
//! - [`scenario`]: [`Scenario`], one complete simulation setup.
//! - [`sim`]: [`simulate()`](simulate()), one run sampled at fixed output times.
//! - [`batch`]: independent runs side by side on several threads.
//! - [`summary`]: the summary numbers of a run.
#![warn(missing_docs)]

pub mod attitude;
pub mod batch;
pub mod dynamics;
pub mod model;
pub mod profiles;
pub mod rover;
pub mod scenario;
pub mod sim;
pub mod spd6;
pub mod summary;

pub use attitude::AttitudeMode;
pub use batch::{Job, simulate_all};
pub use dynamics::InputSchedule;
pub use model::{InputValues, PartialParams, RoverModel};
pub use profiles::{InputProfiles, Profile};
pub use rover::Rover;
pub use scenario::Scenario;
pub use sim::{Sample, SimConfig, SimFailure, SimOutcome, simulate};
pub use summary::{Summary, summarize};
