//! What `paper` and `simulate` share: scenarios of one model, validated before anything
//! touches the disk, simulated side by side on the machine's cores (they share nothing;
//! each result is what a run on its own gives) into one output folder, written by the
//! run formats: the CSV, its metadata and the report ([`crate::output`]).

use super::Streams;
use crate::Error;
use crate::output::Format;
use crate::output::csv::Csv;
use crate::output::json::Metadata;
use crate::output::progress::Progress;
use crate::output::report::Report;
use maarco_generated::model::{Vehicle, VehicleVisitor};
use maarco_sim::batch::{default_threads, scenario_jobs, simulate_all_with};
use maarco_sim::{Rover, RunReport, Scenario};
use std::path::Path;

/// Where and how a set of scenarios is run.
pub(super) struct Job<'a> {
    /// `simulate` or `paper`, for the files' `written_by`.
    pub command: &'static str,
    /// The output folder.
    pub out: &'a Path,
    /// Write into a folder maarco did not create.
    pub force: bool,
    /// The page's title.
    pub title: String,
}

/// Simulate each scenario (all of one model) and write their files and `index.html`
/// into `job.out`.
pub(super) fn run_scenarios(
    scenarios: &[Scenario],
    job: Job<'_>,
    io: Streams<'_>,
) -> Result<i32, Error> {
    let model = scenarios
        .first()
        .map_or(crate::models::DEFAULT_MODEL, |s| s.model);
    if let Some(s) = scenarios.iter().find(|s| s.model != model) {
        return Err(Error::message(format!(
            "scenario {} is for model {}, the others for {model}: run them separately",
            s.name, s.model
        )));
    }
    maarco_generated::with_vehicle(model, RunScenarios { scenarios, job, io })
        .ok_or_else(|| Error::message(format!("unknown model {model}")))?
}

/// [`run_scenarios`] with its model chosen.
struct RunScenarios<'a, 'io> {
    scenarios: &'a [Scenario],
    job: Job<'a>,
    io: Streams<'io>,
}

impl VehicleVisitor for RunScenarios<'_, '_> {
    type Output = Result<i32, Error>;
    fn visit<V: Vehicle>(self) -> Self::Output {
        let RunScenarios { scenarios, job, io } = self;
        // Validate everything (including derived parameters) before touching the disk.
        let models = scenarios
            .iter()
            .map(|s| {
                Rover::<V>::new(&s.params)
                    .map_err(|e| Error::message(format!("scenario {}: {e}", s.name)))
            })
            .collect::<Result<Vec<_>, Error>>()?;
        let (csv, metadata, report) = (
            Csv,
            Metadata {
                command: job.command,
            },
            Report::new(job.title),
        );
        let formats: [&dyn Format<Rover<V>>; 3] = [&csv, &metadata, &report];
        // From here on a signal stops the work cleanly instead of killing the process.
        io.interrupt.arm();
        let folder = crate::output::Folder::open(
            job.out,
            job.force,
            scenarios,
            &formats,
            io.interrupt,
            io.stderr,
        )?;
        let outputs = folder.outputs(scenarios, io.interrupt)?;
        let runs: Vec<(&str, f64)> = scenarios
            .iter()
            .map(|s| (s.name.as_str(), s.config.duration))
            .collect();
        let progress = Progress::new(&runs, io.quiet);
        let mut outputs: Vec<_> = outputs
            .into_iter()
            .enumerate()
            .map(|(k, o)| o.with_bar(progress.bar(k)))
            .collect();
        // One scenario runs on this thread.
        let reports: Vec<RunReport> = simulate_all_with(
            &scenario_jobs(scenarios, &models),
            default_threads(),
            &mut outputs,
        );
        progress.finish();
        Ok(folder.finish(scenarios, &models, reports, outputs, io.quiet, io.stderr))
    }
}
