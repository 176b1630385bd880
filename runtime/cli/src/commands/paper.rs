//! `maarco paper`: the six paper cases (docs/model.md section 10, the embedded scenario
//! files of [`crate::input::paper`]) run side by side into an output folder: CSV,
//! metadata, SVG figures and the folder's `index.html`.

use super::Streams;
use super::runs::{Job, run_scenarios};
use crate::Error;
use crate::args::Attitude;
use crate::input::paper::paper_cases_for;
use std::path::PathBuf;

/// `maarco paper`'s arguments.
#[derive(clap::Args, Debug)]
#[allow(rustdoc::broken_intra_doc_links)] // units read `[s]` in the --help text
pub struct Args {
    /// The model to run them with (`maarco models` lists them).
    #[arg(long, default_value = crate::models::DEFAULT_MODEL)]
    pub model: String,
    /// Output directory.
    #[arg(long, default_value = "paper-out")]
    pub out: PathBuf,
    /// Simulated time per case [s].
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub duration: f64,
    /// Output interval [s]; default the cases' 0.05, at most the duration.
    #[arg(long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Attitude integration.
    #[arg(long, value_enum, default_value_t = Attitude::Quaternion)]
    pub attitude: Attitude,
    /// Write into an existing directory that maarco did not create (user files are
    /// still never overwritten).
    #[arg(long)]
    pub force: bool,
}

/// Run it: the exit code of the runs ([`super`]), or the error for bad input.
pub fn run(args: &Args, io: Streams<'_>) -> Result<i32, Error> {
    let mut cases = paper_cases_for(Some(&args.model), Some(args.duration), args.dt)?;
    for c in &mut cases {
        c.config.attitude = args.attitude.into();
    }
    let title = format!(
        "MAARCO paper cases (docs/model.md section 10), model {}",
        args.model
    );
    let job = Job {
        command: "paper",
        out: &args.out,
        force: args.force,
        title,
    };
    run_scenarios(&cases, job, io)
}
