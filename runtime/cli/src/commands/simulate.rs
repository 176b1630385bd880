//! `maarco simulate FILE`: one scenario file (format: runtime/cli/SCENARIOS.md) run into
//! an output folder: its CSV, metadata and SVG figures, and the folder's `index.html`.

use super::runs::{Job, run_scenarios};
use super::{ModelChoice, Streams};
use crate::Error;
use crate::input::{scenario::Overrides, scenario_file};
use std::path::PathBuf;

/// `maarco simulate`'s arguments.
#[derive(clap::Args, Debug)]
#[allow(rustdoc::broken_intra_doc_links)] // units read `[s]` in the --help text
pub struct Args {
    /// The scenario TOML file.
    pub file: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "sim-out")]
    pub out: PathBuf,
    /// Override the scenario's duration [s].
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Override the scenario's output interval [s].
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// The model in place of the file's (`--model`).
    #[command(flatten)]
    pub model: ModelChoice,
    /// Write into an existing directory that maarco did not create.
    #[arg(long)]
    pub force: bool,
}

/// Run it: the exit code of the run ([`super`]), or the error for bad input.
pub fn run(args: &Args, io: Streams<'_>) -> Result<i32, Error> {
    let overrides = Overrides {
        duration: args.duration,
        output_interval: args.dt,
        interval_is_default: false,
    };
    let s = scenario_file(&args.file, args.model.name(), &overrides)?;
    let title = format!("MAARCO scenario {} (model {})", s.name, s.model);
    let job = Job {
        command: "simulate",
        out: &args.out,
        force: args.force,
        title,
    };
    run_scenarios(&[s], job, io)
}
