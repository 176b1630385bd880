//! The subcommands, one module each with its arguments, over the shared input
//! ([`crate::input`]) and output ([`crate::output`]) modules; [`crate::run`] only parses
//! the command line and dispatches here.
//!
//! - [`paper`], [`simulate`]: runs into an output folder (both through `runs`).
//! - [`eval`]: `M`, `f`, `q'` (and the Jacobians) of JSON cases.
//! - [`linearize`], [`trim`]: a scenario's point, its linearization and modes.
//! - [`models`]: every model's parameters and inputs.
//! - [`sweep`]: `maarco sweep` (many runs of a scenario into Parquet tables) and
//!   `maarco sweep merge` (a job array's shards).
//! - [`fit`]: parameters of a scenario fitted to a measured run.
//!
//! Each returns `Ok(exit code)` after running (0, 1 when a run failed or its output could
//! not be written, 130 when interrupted) or `Err` for what stopped it before it had done
//! anything (bad input: exit code 2).

pub mod eval;
pub mod fit;
pub mod linearize;
pub mod models;
pub mod paper;
mod runs;
pub mod simulate;
pub mod sweep;
pub mod trim;

use crate::Error;
use crate::interrupt::Interrupt;
use crate::linear::{Analysis, TaskError};
use crate::output::point::{Destination, emit};
use maarco_sim::mass::short;
use std::io::{Read, Write};

/// `--model NAME` of the commands that run a scenario file (`simulate`, `linearize`,
/// `trim`, `fit`): the model in place of the file's `model` key.
#[derive(clap::Args, Debug, Default)]
pub struct ModelChoice {
    /// Run with this model instead of the scenario's `model` key (`maarco models` lists
    /// them); the file's parameters and inputs are checked against it.
    #[arg(long)]
    pub model: Option<String>,
}

impl ModelChoice {
    /// The model given, if any.
    pub fn name(&self) -> Option<&str> {
        self.model.as_deref()
    }
}

/// What every command runs with: the process's streams, the stop flag, `--quiet`.
pub struct Streams<'a> {
    /// Standard input.
    pub stdin: &'a mut dyn Read,
    /// Standard output.
    pub stdout: &'a mut dyn Write,
    /// Standard error.
    pub stderr: &'a mut dyn Write,
    /// SIGINT and SIGTERM, as a flag a run polls.
    pub interrupt: &'a Interrupt,
    /// No progress bar or progress messages on stderr.
    pub quiet: bool,
}

/// What `linearize` and `trim` report of the analysis `result` of the scenario `name`:
/// its table and JSON where `dest` says (exit code 0), the failure on stderr (1), or
/// the error.
fn report_point(
    result: Result<Analysis, TaskError>,
    name: &str,
    dest: &Destination,
    io: Streams<'_>,
) -> Result<i32, Error> {
    match result {
        Ok(a) => emit(&a.title, &a.linearized, &a.json, dest, io.stdout, io.stderr).map(|()| 0),
        Err(TaskError::Input(e)) => Err(e),
        Err(TaskError::Failed(what)) => {
            let _ = writeln!(io.stderr, "error: {name}: {what}");
            Ok(1)
        }
        Err(TaskError::Interrupted { t, at }) => Err(Error::Interrupted(format!(
            "at t = {} while simulating to --at {}",
            short(t),
            short(at)
        ))),
    }
}
