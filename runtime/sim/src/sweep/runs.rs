//! Running a sweep's runs: one ([`run_one`]) or a range of them side by side on threads
//! ([`run_range`]), each to its [`RunRow`] of values and metrics (and, on request, its
//! rows). A run that cannot start or fails is a row with its failure as the status: it
//! never stops the others.

use super::metrics::{Metrics, MetricsBuilder};
use super::plan::Plan;
use crate::batch::in_parallel;
use crate::dynamics::InputSchedule;
use crate::profiles::InputProfiles;
use crate::rover::Rover;
use crate::scenario::Scenario;
use crate::sim::{Observer, Sample, simulate_with};
use maarco_generated::model::Vehicle;
use std::ops::{ControlFlow, Range};
use std::sync::atomic::{AtomicBool, Ordering};

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// It reached its end.
    Ok(Metrics),
    /// It could not start (a parameter outside its domain, `M` not positive definite)
    /// or its integration failed: why, in one line.
    Failed(String),
}

/// One run's row of the sweep's table.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRow {
    /// Its global index.
    pub run: u64,
    /// Its draw index (the stream of its random values; the same at every grid point).
    pub draw: u64,
    /// The swept values, in the plan's order (empty when no draw was found for one).
    pub values: Vec<f64>,
    /// How it ended, with its metrics.
    pub status: Status,
    /// The integrator's accepted steps.
    pub steps: u64,
}

/// A run's row, and its output rows when they were asked for.
#[derive(Clone, Debug)]
pub struct RunOutput<I> {
    /// The row.
    pub row: RunRow,
    /// Every output row of the run (empty unless asked for).
    pub samples: Vec<Sample<I>>,
}

/// What a running sweep run reports to: metrics, the rows if kept, and the stop flag.
struct Watch<'a, I> {
    metrics: MetricsBuilder,
    samples: Option<Vec<Sample<I>>>,
    stop: &'a AtomicBool,
}

impl<I: Copy> Observer<I> for Watch<'_, I> {
    fn sample(&mut self, s: &Sample<I>) {
        self.metrics.push(s);
        if let Some(rows) = &mut self.samples {
            rows.push(*s);
        }
    }
    fn progress(&mut self, _t: f64) -> ControlFlow<()> {
        if self.stop.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

/// Run `run` of `plan` over the scenario `base` (of model `V`), keeping its rows if
/// `keep`. `None` when `stop` was set before it ended (it is not done).
pub fn run_one<V: Vehicle>(
    base: &Scenario,
    plan: &Plan,
    run: u64,
    stop: &AtomicBool,
    keep: bool,
) -> Option<RunOutput<V::Inputs>> {
    let info = &V::INFO;
    let mut values = Vec::with_capacity(plan.swept().len());
    let draw = plan.draw_of(run);
    let failed = |values: Vec<f64>, why: String| {
        Some(RunOutput {
            row: RunRow {
                run,
                draw,
                values,
                status: Status::Failed(why),
                steps: 0,
            },
            samples: Vec::new(),
        })
    };
    if let Err(name) = plan.values(run, &mut values) {
        return failed(
            Vec::new(),
            format!(
                "no draw of {name} in its domain in {} tries",
                super::law::MAX_REDRAWS
            ),
        );
    }
    let (params, inputs) = plan.apply(info, base, &values);
    let rover = match Rover::<V>::new(&params) {
        Ok(r) => r,
        Err(e) => return failed(values, e.to_string()),
    };
    // M where the inputs start and at every breakpoint, as `maarco simulate` checks it.
    let mut times =
        <InputProfiles as InputSchedule<Rover<V>>>::breakpoints(&inputs, 0.0, base.config.duration);
    times.insert(0, 0.0);
    for t in times {
        let at = <InputProfiles as InputSchedule<Rover<V>>>::at(&inputs, t);
        if let Err(e) = crate::mass::check(&rover, &at) {
            return failed(values, format!("at t = {t:?}: {e}"));
        }
    }
    let mut watch = Watch {
        metrics: MetricsBuilder::new(base.config.duration),
        samples: keep.then(Vec::new),
        stop,
    };
    let report = simulate_with(&rover, &inputs, &base.config, &mut watch);
    if report.stopped_at.is_some() && report.failure.is_none() {
        return None;
    }
    let status = match (&report.failure, watch.metrics.finish()) {
        (Some(f), _) => Status::Failed(f.to_string()),
        (None, Some(m)) => Status::Ok(m),
        (None, None) => Status::Failed("the run gave no output row".into()),
    };
    Some(RunOutput {
        row: RunRow {
            run,
            draw,
            values,
            status,
            steps: report.stats.accepted as u64,
        },
        samples: watch.samples.unwrap_or_default(),
    })
}

/// Runs `runs` of `plan` on up to `threads` threads (each result what [`run_one`]
/// gives alone), in run order; `None` for a run `stop` interrupted.
pub fn run_range<V: Vehicle>(
    base: &Scenario,
    plan: &Plan,
    runs: Range<u64>,
    threads: usize,
    stop: &AtomicBool,
    keep: bool,
) -> Vec<Option<RunOutput<V::Inputs>>> {
    let n = (runs.end - runs.start) as usize;
    in_parallel(n, threads, |k| {
        if stop.load(Ordering::Relaxed) {
            return None;
        }
        run_one::<V>(base, plan, runs.start + k as u64, stop, keep)
    })
}
