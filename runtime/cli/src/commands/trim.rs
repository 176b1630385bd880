//! `maarco trim FILE`: the trim point `u*` (`u' = 0`) at the scenario's initial `q` with
//! its inputs held at their `t = 0` values, from its initial `u`, and the modes there
//! ([`crate::linear`]): a table on stdout, everything as JSON with `--out`.

use super::{ModelChoice, Streams, report_point};
use crate::Error;
use crate::input::{scenario::Overrides, scenario_file};
use crate::linear::{Task, analyse};
use crate::output::point::Destination;
use std::path::PathBuf;

/// `maarco trim`'s arguments.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario TOML file.
    pub file: PathBuf,
    /// The model in place of the file's (`--model`).
    #[command(flatten)]
    pub model: ModelChoice,
    /// Write the JSON here (replaced atomically; `-` for stdout, the table then goes
    /// to stderr).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Run it: exit code 0, or 1 when no trim point was found; the error for bad input.
pub fn run(args: &Args, io: Streams<'_>) -> Result<i32, Error> {
    // Where the JSON goes is checked before any work.
    let dest = Destination::check(args.out.as_deref(), &[&args.file])?;
    let s = scenario_file(&args.file, args.model.name(), &Overrides::default())?;
    let interrupt = io.interrupt;
    let result = analyse(&s, Task::Trim, &|| interrupt.is_set());
    report_point(result, &s.name, &dest, io)
}
