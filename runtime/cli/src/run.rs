//! The command line into a command: parse the arguments, dispatch to the subcommand's
//! module ([`crate::commands`]), and turn what stopped it into its message and exit code.
//!
//! Exit codes: 0 success; 1 a run failed (an integration, or writing its output; what was
//! written is marked incomplete); 2 bad usage or bad input (nothing simulated or
//! written); 130 interrupted by SIGINT or SIGTERM (the rows so far written, marked
//! incomplete).

use crate::Error;
use crate::args::{Cli, Command};
use crate::commands::{self, Streams};
use crate::interrupt::Interrupt;
use clap::Parser;
use std::ffi::OsString;
use std::io::{Read, Write};

/// Run the CLI. Returns the exit code; never panics on bad input. Signals are left alone
/// (see [`run_with`]).
pub fn run(
    args: impl IntoIterator<Item = impl Into<OsString> + Clone>,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
) -> i32 {
    run_with(args, stdin, stdout, stderr, &Interrupt::manual())
}

/// [`run`] with `interrupt` saying when to stop: the binary passes
/// [`Interrupt::signals`] (SIGINT, SIGTERM), a test may set a manual flag.
///
/// Exit codes: 0 success; 1 a run failed (integration, or writing its output: what was
/// written is marked incomplete); 2 bad usage or bad input (nothing simulated or
/// written); 130 interrupted (the rows so far are written, marked incomplete).
pub fn run_with(
    args: impl IntoIterator<Item = impl Into<OsString> + Clone>,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
    interrupt: &Interrupt,
) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = e.exit_code();
            let text = e.render().to_string();
            let _ = if code == 0 {
                write!(stdout, "{text}")
            } else {
                write!(stderr, "{text}")
            };
            return code;
        }
    };
    let io = Streams {
        stdin,
        stdout,
        stderr: &mut *stderr,
        interrupt,
        quiet: cli.quiet,
    };
    match dispatch(cli, io) {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(stderr, "error: {e}");
            e.exit_code()
        }
    }
}

/// `Ok(exit code)` after running, `Err` for bad input (exit code 2) or an interruption
/// before anything was written (130).
fn dispatch(cli: Cli, io: Streams<'_>) -> Result<i32, Error> {
    match &cli.command {
        Command::Paper(args) => commands::paper::run(args, io),
        Command::Simulate(args) => commands::simulate::run(args, io),
        Command::Eval(args) => commands::eval::run(args, io),
        Command::Linearize(args) => commands::linearize::run(args, io),
        Command::Trim(args) => commands::trim::run(args, io),
        Command::Fit(args) => commands::fit::run(args, io),
        Command::Models => commands::models::run(io),
    }
}
