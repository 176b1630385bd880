//! `maarco linearize FILE --at T`: the linearization `x' = A x + B w` of a scenario at
//! time `T` of its run, and its modes ([`crate::linear`]): a table on stdout, everything
//! as JSON with `--out`.

use super::{ModelChoice, Streams, report_point};
use crate::Error;
use crate::input::{scenario::Overrides, scenario_file};
use crate::linear::{Task, analyse};
use crate::output::point::Destination;
use std::path::PathBuf;

/// `maarco linearize`'s arguments.
#[derive(clap::Args, Debug)]
#[allow(rustdoc::broken_intra_doc_links)] // units read `[s]` in the --help text
pub struct Args {
    /// The scenario TOML file.
    pub file: PathBuf,
    /// The time of the scenario's run to linearize at [s] (simulated with the
    /// scenario's settings; 0, the default, is the initial state).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub at: f64,
    /// The model in place of the file's (`--model`).
    #[command(flatten)]
    pub model: ModelChoice,
    /// Write the JSON here (replaced atomically; `-` for stdout, the table then goes
    /// to stderr).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Run it: exit code 0, or 1 when the run to `T` failed or the point could not be
/// linearized; the error for bad input.
pub fn run(args: &Args, io: Streams<'_>) -> Result<i32, Error> {
    // Where the JSON goes is checked before any work: a path maarco may not replace is
    // refused with nothing computed.
    let dest = Destination::check(args.out.as_deref(), &[&args.file])?;
    let s = scenario_file(&args.file, args.model.name(), &Overrides::default())?;
    if args.at > 0.0 && args.at <= s.config.duration {
        io.interrupt.arm();
    }
    let interrupt = io.interrupt;
    let result = analyse(&s, Task::Linearize { at: args.at }, &|| interrupt.is_set());
    report_point(result, &s.name, &dest, io)
}
