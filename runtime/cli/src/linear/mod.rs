//! `maarco linearize` and `maarco trim`, and the modes section of a run on the index page.
//!
//! - [`report`]: a linearization at one point as JSON, a table and HTML.
//! - [`ringing`]: the period of an angle's oscillation in a run beside the linearized one.
//!
//! The numbers come from `maarco_sim::linear` (no I/O there); this module reads the
//! scenario, finds the point (its initial state, the state at `--at T` of its run, or the
//! trim point), and writes the results.

pub mod report;
pub mod ringing;

use crate::Error;
use crate::interrupt::Interrupt;
use crate::outdir::{OutFile, WRITTEN_BY, signature};
use crate::paper::key_coordinate;
use crate::plot::Section;
use crate::plot::index::esc;
use crate::scenario::{Overrides, knot_times, parse_scenario_with, unresolved};
use maarco_generated::model::{Vehicle, VehicleVisitor};
use maarco_sim::dynamics::InputSchedule;
use maarco_sim::linear::{TrimOptions, trim};
use maarco_sim::mass::short;
use maarco_sim::model::Vec6;
use maarco_sim::sim::{Observer, simulate_with};
use maarco_sim::{Rover, RoverModel, Sample, Scenario};
use report::{Linearized, linearize};
use serde_json::{Value, json};
use std::io::Write;
use std::ops::ControlFlow;
use std::path::Path;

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

/// Where the results go.
pub struct Outputs<'a> {
    /// `--out`: a JSON file (`-`: stdout).
    pub out: Option<&'a Path>,
    /// Standard output.
    pub stdout: &'a mut dyn Write,
    /// Standard error.
    pub stderr: &'a mut dyn Write,
    /// The stop flag (SIGINT, SIGTERM) a run to `--at` polls.
    pub interrupt: &'a Interrupt,
}

/// `maarco linearize FILE --at T` or `maarco trim FILE`: the exit code (1 when the run to
/// `T` failed or no trim point was found), or the error for bad input.
pub fn run_task(file: &Path, task: Task, outputs: Outputs<'_>) -> Result<i32, Error> {
    let shown = file.display().to_string();
    // Where the JSON goes is checked before any work: a path maarco may not replace is
    // refused with nothing computed.
    let target = match outputs.out {
        Some(p) if p != Path::new("-") => Some(OutFile::check(p, &[file])?),
        _ => None,
    };
    let src = crate::run::read_scenario(file)?;
    let s = parse_scenario_with(&shown, &src, None, &Overrides::default())?;
    if let Task::Linearize { at } = task
        && at > 0.0
        && at <= s.config.duration
    {
        outputs.interrupt.arm();
    }
    let interrupt = outputs.interrupt;
    match analyse(&s, task, &|| interrupt.is_set()) {
        Ok(a) => emit(&a.title, &a.linearized, a.json, outputs, target.as_ref()),
        Err(TaskError::Input(e)) => Err(e),
        Err(TaskError::Failed(what)) => {
            let _ = writeln!(outputs.stderr, "error: {}: {what}", s.name);
            Ok(1)
        }
        Err(TaskError::Interrupted { t, at }) => Err(Error::Interrupted(format!(
            "at t = {} while simulating to --at {}",
            short(t),
            short(at)
        ))),
    }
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
/// to the start) than [`crate::scenario::resolution`].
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
        let q0 = Vec6::from(s.config.q0);
        let u0 = Vec6::from(s.config.u0);
        let inputs0: V::Inputs = InputSchedule::<Rover<V>>::at(&s.inputs, 0.0);
        match task {
            Task::Linearize { at } => {
                let (q, u, inputs) = if at == 0.0 {
                    (q0, u0, inputs0)
                } else {
                    match state_at(&model, s, at, stop) {
                        Ok(smp) => (Vec6::from(smp.q), Vec6::from(smp.u), smp.inputs),
                        Err(RunEnd::Interrupted(t)) => {
                            return Err(TaskError::Interrupted { t, at });
                        }
                        Err(RunEnd::Failed(f)) => {
                            return Err(TaskError::Failed(format!(
                                "the run to t = {} failed: {f}",
                                short(at)
                            )));
                        }
                    }
                };
                let lin = linearize(&model, at, &q, &u, &inputs)
                    .map_err(|e| TaskError::Failed(format!("at t = {}: {e}", short(at))))?;
                let title = format!(
                    "{} (model {}): linearized at t = {} s",
                    s.name,
                    V::INFO.name,
                    short(at)
                );
                let mut doc = lin.to_json();
                let obj = doc.as_object_mut().expect("an object");
                obj.insert("scenario".into(), json!(s.name));
                obj.insert(WRITTEN_BY.into(), json!(signature("linearize")));
                Ok(Analysis {
                    title,
                    linearized: lin,
                    json: doc,
                })
            }
            Task::Trim => {
                let t = trim(&model, &q0, &u0, &inputs0, &TrimOptions::default())
                    .map_err(|e| TaskError::Failed(e.to_string()))?;
                let lin = linearize(&model, 0.0, &q0, &t.u, &inputs0)
                    .map_err(|e| TaskError::Failed(format!("at the trim point: {e}")))?;
                let mut doc = lin.to_json();
                let obj = doc.as_object_mut().expect("an object");
                obj.insert("scenario".into(), json!(s.name));
                obj.insert(WRITTEN_BY.into(), json!(signature("trim")));
                obj.insert(
                    "trim".into(),
                    json!({
                        "u": t.u.as_slice(),
                        "u0": u0.as_slice(),
                        "residual": t.residual.as_slice(),
                        "residual_norm": t.residual.norm(),
                        "scale": t.scale,
                        "iterations": t.iterations,
                        "newton_steps": t.newton_steps,
                        "continuation_steps": t.continuation_steps,
                    }),
                );
                let names: Vec<&str> = V::INFO.speeds.iter().map(|x| x.name).collect();
                let units: Vec<&str> = V::INFO.speeds.iter().map(|x| x.unit).collect();
                let mut title = format!(
                    "{} (model {}): trim point at the initial q with the t = 0 inputs, from u0 \
                     ({} iterations: {} Newton, {} pseudo-time)\n  u*:",
                    s.name,
                    V::INFO.name,
                    t.iterations,
                    t.newton_steps,
                    t.continuation_steps
                );
                for ((n, unit), x) in names.iter().zip(&units).zip(t.u.iter()) {
                    title.push_str(&format!(" {n} = {x:?} {unit};"));
                }
                title.pop();
                title.push_str(&format!(
                    "\n  residual |f(u*)| = {:.3e} (force scale {:.3e})",
                    t.residual.norm(),
                    t.scale
                ));
                Ok(Analysis {
                    title,
                    linearized: lin,
                    json: doc,
                })
            }
        }
    }
}

/// Write the table and the JSON where they go (`target`: the checked `--out FILE`).
fn emit(
    title: &str,
    lin: &Linearized,
    doc: Value,
    o: Outputs<'_>,
    target: Option<&OutFile>,
) -> Result<i32, Error> {
    let table = lin.table(title);
    let text = serde_json::to_string_pretty(&doc).expect("JSON of numbers and names") + "\n";
    match target {
        Some(t) => {
            for stale in t.write(text.as_bytes())? {
                let _ = writeln!(o.stderr, "note: {stale}");
            }
            o.stdout
                .write_all(table.as_bytes())
                .and_then(|()| writeln!(o.stdout, "  A, B and the modes: {}", t.path().display()))
                .and_then(|()| o.stdout.flush())
                .map_err(Error::Stdout)?;
        }
        None if o.out.is_some() => {
            o.stdout
                .write_all(text.as_bytes())
                .and_then(|()| o.stdout.flush())
                .map_err(Error::Stdout)?;
            let _ = o.stderr.write_all(table.as_bytes());
        }
        None => o
            .stdout
            .write_all(table.as_bytes())
            .and_then(|()| o.stdout.flush())
            .map_err(Error::Stdout)?,
    }
    Ok(0)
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

/// The index page's section on the modes of a run at its last row: a table of the modes,
/// and for a run whose key angle (the paper's figure's coordinate) rings, the measured
/// period beside the linearized one.
pub fn modes_section<M: RoverModel>(
    model: &M,
    case: &str,
    samples: &[Sample<M::Inputs>],
) -> Option<Section> {
    let last = samples.last()?;
    let q = Vec6::from(last.q);
    let u = Vec6::from(last.u);
    let heading = format!(
        "Modes at the final state (t = {} s; linearized in local attitude coordinates)",
        short(last.t)
    );
    let lin = match linearize(model, last.t, &q, &u, &last.inputs) {
        Ok(l) => l,
        Err(e) => {
            return Some(Section {
                heading,
                html: format!(
                    "<p class=\"bad\">No linearization: {}</p>",
                    esc(&e.to_string())
                ),
            });
        }
    };
    let mut html = format!(
        "<p class=\"note\">Eigenvalues of A at the last row (|u'| = {} there{}). rot_1..rot_3 are \
         small rotations about the chassis axes of {}; a mode's shape compares positions in m, \
         angles at {} m per rad, speeds as the displacement they make in 1/|lambda|. \
         <code>maarco linearize --at</code> gives A and B.</p>\n",
        short(lin.local.udot.norm()),
        if lin.local.udot.norm() < 1e-6 {
            ": a trim point"
        } else {
            ": not a trim point"
        },
        lin.speed_names[3..6].join(", "),
        short(lin.length),
    );
    html.push_str(&lin.modes_html());
    let (_, label, k) = key_coordinate(case);
    if (3..6).contains(&k)
        && let Some(r) = ringing_html(&lin, samples, k, label)
    {
        html.push_str(&r);
    }
    Some(Section { heading, html })
}

/// Below this swing \[rad\] a ringing is called small (linear to a part in 1e6 or so).
const SMALL_SWING: f64 = 1e-3;

/// The ringing comparison of coordinate `k` (named `label`), or `None` when it does not
/// ring in the second half of the run.
fn ringing_html<I>(
    lin: &Linearized,
    samples: &[Sample<I>],
    k: usize,
    label: &str,
) -> Option<String> {
    let m = ringing::measure(samples, k)?;
    let mode = ringing::mode_of_angle(lin, k)?;
    let lin_period = mode.period?;
    let diff = (lin_period - m.period) / m.period;
    let n = m.extremes.len();
    let mut h = format!(
        "<p><b>Ringing of {label}:</b> period {} s from the linearization at the last row \
         (mode {}, damping ratio {}) against {} s measured in the run: {:+.3} %. Measured as \
         the mean spacing of successive maxima and of successive minima of {label} over \
         [{}, {}] s ({n} extremes; the mean spacing of the peaks of a damped linear \
         oscillation is its damped period 2 pi / Im lambda, whatever its centre). ",
        short(lin_period),
        esc(&Linearized::eigenvalue_text(mode)),
        Linearized::damping_text(mode).unwrap_or_default(),
        short(m.period),
        100.0 * diff,
        short(m.window.0),
        short(m.window.1),
    );
    let (a0, a1) = m.amplitude;
    if a0.max(a1) < SMALL_SWING {
        h.push_str(&format!(
            "The swing is small there ({} to {} rad), the motion linear: the two differ by \
             the sampling's resolution of the peaks.</p>\n",
            short(a0),
            short(a1)
        ));
    } else {
        // The centre of the last swing, from its two extremes.
        let centre = 0.5 * (m.extremes[n - 1].1 + m.extremes[n - 2].1);
        let offset = lin.q[k] - centre;
        // The angle's rate there: q' = W(q) u is linear in u.
        let w = &lin.local.jacobians.dqdot_du;
        let rate: f64 = (0..6).map(|j| w[(k, j)] * lin.u[j]).sum();
        h.push_str(&format!(
            "The swing is not small ({} to {} rad): the restoring moment and the quadratic \
             drag are not linear over it, and the run's period is an average over swings of \
             that size. The linearization is at the last row, {} rad from the centre of the \
             last swing and turning at {} rad/s: its stiffness is the one at that angle and its \
             damping that of the drag at that speed (at rest the drag's derivative is zero and \
             the mode undamped).</p>\n",
            short(a0),
            short(a1),
            short(offset),
            short(rate),
        ));
    }
    Some(h)
}
