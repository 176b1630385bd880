//! The analysis behind `maarco linearize` and `maarco trim` (and Python's `linearize` and
//! `trim`): a scenario's point (its initial state, the state at time `T` of its run, or
//! its trim point) and the linearization there, with the table and JSON they report.
//!
//! - [`linearized`]: [`Linearized`], one point's linearization and its modes by name.
//! - [`ringing`]: the period of an angle's oscillation in a run, to set beside the
//!   linearized one.
//!
//! The numbers come from `maarco_sim::linear` (no I/O there); the scenario is read by
//! [`crate::input`] and the results written by [`crate::output`].

pub mod linearized;
pub mod ringing;

pub use linearized::{Linearized, linearize};

use crate::Error;
use crate::input::scenario::{knot_times, unresolved};
use crate::output::json::{linearize_document, trim_document};
use crate::output::point::{linearize_title, trim_title};
use maarco_generated::model::{Vehicle, VehicleVisitor};
use maarco_sim::dynamics::InputSchedule;
use maarco_sim::linear::{TrimOptions, trim};
use maarco_sim::mass::short;
use maarco_sim::model::Vec6;
use maarco_sim::sim::{Observer, simulate_with};
use maarco_sim::{Rover, RoverModel, Sample, Scenario};
use serde_json::Value;
use std::ops::ControlFlow;

/// What to do with a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Task {
    /// Linearize at time `at` of its run.
    Linearize {
        /// The time \[s\].
        at: f64,
    },
    /// Find the trim point at its initial `q` and `t = 0` inputs.
    Trim,
}

/// A linearization or trim point of a scenario, as `maarco linearize` and `maarco trim`
/// report it.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The table's title (the point, and for a trim the iterations and `u*`).
    pub title: String,
    /// The linearization at the point.
    pub linearized: Linearized,
    /// Everything as the JSON of `--out` (runtime/cli/SCENARIOS.md, "Linearization and
    /// trim"), with `scenario` and, for a trim, `trim`.
    pub json: Value,
}

/// Why a scenario could not be linearized or trimmed.
#[derive(Debug)]
pub enum TaskError {
    /// Bad input: the scenario's parameters, `--at` (exit code 2).
    Input(Error),
    /// The run to `at` failed, the point could not be linearized, or no trim point was
    /// found: what happened (exit code 1).
    Failed(String),
    /// `stop` ended the run to `at` at time `t`.
    Interrupted {
        /// When it stopped \[s\].
        t: f64,
        /// Where it was going \[s\].
        at: f64,
    },
}

/// The linearization `task` asks for of the scenario `s`, as `maarco linearize` and
/// `maarco trim` compute it (for `Task::Linearize { at }` with `at > 0`, after a run to
/// `at` that `stop` may end): the entry point for the other front doors (Python).
pub fn analyse(s: &Scenario, task: Task, stop: &dyn Fn() -> bool) -> Result<Analysis, TaskError> {
    let task = match task {
        Task::Linearize { at } => Task::Linearize {
            at: check_at(at, s).map_err(TaskError::Input)?,
        },
        t => t,
    };
    maarco_generated::with_vehicle(
        s.model,
        TaskVisitor {
            scenario: s,
            task,
            stop,
        },
    )
    .unwrap_or_else(|| {
        Err(TaskError::Input(Error::message(format!(
            "unknown model {}",
            s.model
        ))))
    })
}

/// `--at T` as a time of the run of `s`: in `[0, duration]`, `-0` read as 0, and either 0
/// (the initial state) or a time the run resolves, not closer to a knot of the inputs (or
/// to the start) than [`crate::input::scenario::resolution`].
fn check_at(at: f64, s: &Scenario) -> Result<f64, Error> {
    let duration = s.config.duration;
    if !(at.is_finite() && at >= 0.0 && at <= duration) {
        return Err(Error::message(format!(
            "--at: must be a time of the run, between 0 and the scenario's duration {duration:?} \
             s, found {at:?}"
        )));
    }
    if at == 0.0 {
        return Ok(0.0);
    }
    let info = crate::models::vehicle(s.model).expect("a parsed scenario's model");
    let (last, key, _) = knot_times(info, &s.inputs, at)
        .into_iter()
        .rfind(|k| k.0 < at)
        .expect("the start of the run is before --at");
    if let Some(why) = unresolved("its distance from the last knot before it", at - last, at) {
        return Err(Error::message(format!(
            "--at {at:?}: {why}: give 0 for the initial state, or a time further from {key}"
        )));
    }
    Ok(at)
}

struct TaskVisitor<'s> {
    scenario: &'s Scenario,
    task: Task,
    stop: &'s dyn Fn() -> bool,
}

impl VehicleVisitor for TaskVisitor<'_> {
    type Output = Result<Analysis, TaskError>;
    fn visit<V: Vehicle>(self) -> Self::Output {
        let TaskVisitor {
            scenario: s,
            task,
            stop,
        } = self;
        let model = Rover::<V>::new(&s.params)
            .map_err(|e| TaskError::Input(Error::message(format!("scenario {}: {e}", s.name))))?;
        match task {
            Task::Linearize { at } => linearize_at(&model, s, at, stop),
            Task::Trim => trim_point(&model, s),
        }
    }
}

/// The linearization of the run of `s` at time `at` (0: its initial state; else after a
/// run to `at` that `stop` may end).
fn linearize_at<M: RoverModel>(
    model: &M,
    s: &Scenario,
    at: f64,
    stop: &dyn Fn() -> bool,
) -> Result<Analysis, TaskError> {
    let (q, u, inputs) = if at == 0.0 {
        let inputs: M::Inputs = InputSchedule::<M>::at(&s.inputs, 0.0);
        (Vec6::from(s.config.q0), Vec6::from(s.config.u0), inputs)
    } else {
        match state_at(model, s, at, stop) {
            Ok(smp) => (Vec6::from(smp.q), Vec6::from(smp.u), smp.inputs),
            Err(RunEnd::Interrupted(t)) => return Err(TaskError::Interrupted { t, at }),
            Err(RunEnd::Failed(f)) => {
                return Err(TaskError::Failed(format!(
                    "the run to t = {} failed: {f}",
                    short(at)
                )));
            }
        }
    };
    let lin = linearize(model, at, &q, &u, &inputs)
        .map_err(|e| TaskError::Failed(format!("at t = {}: {e}", short(at))))?;
    Ok(Analysis {
        title: linearize_title(&s.name, M::INFO.name, at),
        json: linearize_document(&lin, &s.name),
        linearized: lin,
    })
}

/// The trim point of `s` at its initial `q` with its inputs at `t = 0`, from its initial
/// `u`, and the linearization there.
fn trim_point<M: RoverModel>(model: &M, s: &Scenario) -> Result<Analysis, TaskError> {
    let q0 = Vec6::from(s.config.q0);
    let u0 = Vec6::from(s.config.u0);
    let inputs0: M::Inputs = InputSchedule::<M>::at(&s.inputs, 0.0);
    let t = trim(model, &q0, &u0, &inputs0, &TrimOptions::default())
        .map_err(|e| TaskError::Failed(e.to_string()))?;
    let lin = linearize(model, 0.0, &q0, &t.u, &inputs0)
        .map_err(|e| TaskError::Failed(format!("at the trim point: {e}")))?;
    Ok(Analysis {
        title: trim_title::<M>(&s.name, &t),
        json: trim_document(&lin, &s.name, &t, &u0),
        linearized: lin,
    })
}

/// How a run to `--at` ended without reaching it.
enum RunEnd {
    Interrupted(f64),
    Failed(String),
}

/// The state at time `at` of the run of `s`, with its settings (the last row of a run of
/// duration `at` sampled at `0` and `at`).
fn state_at<M: RoverModel>(
    model: &M,
    s: &Scenario,
    at: f64,
    stop: &dyn Fn() -> bool,
) -> Result<Sample<M::Inputs>, RunEnd> {
    struct Last<'a, I> {
        last: Option<Sample<I>>,
        stop: &'a dyn Fn() -> bool,
    }
    impl<I: Copy> Observer<I> for Last<'_, I> {
        fn sample(&mut self, s: &Sample<I>) {
            self.last = Some(*s);
        }
        fn progress(&mut self, _t: f64) -> ControlFlow<()> {
            if (self.stop)() {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        }
    }
    let mut cfg = s.config.clone();
    cfg.duration = at;
    cfg.output_interval = at;
    let mut obs = Last { last: None, stop };
    let report = simulate_with(model, &s.inputs, &cfg, &mut obs);
    if let Some(f) = report.failure {
        return Err(RunEnd::Failed(f.to_string()));
    }
    if let Some(t) = report.stopped_at {
        return Err(RunEnd::Interrupted(t));
    }
    match obs.last {
        Some(smp) if smp.t == at => Ok(smp),
        _ => Err(RunEnd::Failed(format!(
            "the run did not reach t = {}",
            short(at)
        ))),
    }
}
