//! `maarco-sim`: the simulator core around the generated vehicle models (both MAARCO
//! variants). No I/O and no
//! file formats: a scenario comes in as values, samples go out as values.
//!
//! - [`model`]: [`RoverModel`], the interface the simulator needs from a model, and the
//!   types it speaks in (vectors, matrices, [`model::Jacobians`]).
//! - [`params`]: a model's parameters given, defaulted or derived from their formulas,
//!   each checked against its domain ([`params::Given`], [`ParamError`]).
//! - [`rover`]: [`Rover`], that interface on any generated vehicle model
//!   (`maarco_generated::model::Vehicle`), parameters checked against their domains.
//! - [`attitude`]: Euler angles and unit quaternions; [`AttitudeMode`].
//! - [`dynamics`]: `M u' = f` with a cached factorization, plus the kinematics, as an
//!   [`maarco_ode::OdeSystem`] for each state layout; [`InputSchedule`].
//! - [`spd6`]: the 6x6 symmetric positive definite solve by 3x3 blocks.
//! - [`mass`]: the rule that `M` is symmetric positive definite, and the error naming
//!   the configuration inputs and parameters where it is not.
//! - [`linear`]: the linearization `x' = A x + B w` at a point (Euler-angle or local
//!   attitude coordinates), its modes, and trim points (`u' = 0`).
//! - [`grid`]: [`OutputGrid`], the output times of a run, generated as needed.
//! - [`profiles`]: [`Profile`] (one input over time) and [`InputProfiles`] (all of them).
//! - [`scenario`]: [`Scenario`], one complete simulation setup.
//! - [`fit`]: parameters of a run fitted to measured states (weighted, bounded
//!   Levenberg-Marquardt on the exact sensitivities), their uncertainties and
//!   identifiability.
//! - [`sensitivity`]: forward sensitivities of a run, `dy/dp` integrated with the state
//!   from the generated parameter sensitivities ([`simulate_sensitivities`]).
//! - [`sim`]: [`simulate_with`] (one run, rows streamed to an [`Observer`] as they are
//!   produced) and [`simulate()`](simulate()) (rows kept in memory).
//! - [`batch`]: independent runs side by side on several threads.
//! - [`control`]: a digital [`control::Controller`] in the loop of a run
//!   ([`simulate_controlled`]): inputs held between its samples.
//! - [`summary`]: the summary numbers of a run.
//! - [`track`]: [`Track`], a bounded, evenly decimated record of a run for figures and views.
//! - [`vehicles`]: the value-in/value-out core every front door uses (the CLI's `eval`,
//!   the C library, the FMU, Python): the vehicle models by name, parameters resolved and
//!   checked, and a [`vehicles::Workspace`] that evaluates `M`, `f`, `q'`, their
//!   Jacobians and the state derivative, errors as values.
#![warn(missing_docs)]

pub mod attitude;
pub mod batch;
pub mod control;
pub mod dynamics;
pub mod fit;
pub mod grid;
pub mod linear;
pub mod mass;
pub mod model;
pub mod params;
pub mod profiles;
pub mod rover;
pub mod scenario;
pub mod sensitivity;
pub mod sim;
pub mod spd6;
pub mod summary;
pub mod track;
pub mod vehicles;

pub use attitude::AttitudeMode;
pub use batch::{Job, simulate_all, simulate_all_with};
pub use dynamics::{Constant, InputSchedule};
pub use grid::OutputGrid;
pub use mass::MassMatrixError;
pub use model::RoverModel;
pub use profiles::{InputProfile, InputProfiles, Profile};
pub use rover::{ParamError, Rover};
pub use scenario::Scenario;
pub use sensitivity::{SensitivityRun, SensitivitySample, simulate_sensitivities};
pub use sim::{
    ControlError, Observer, RunReport, Sample, SimConfig, SimFailure, SimOutcome, simulate,
    simulate_controlled, simulate_with,
};
pub use summary::{Summary, summarize, summarize_track};
pub use track::Track;
