//! The `maarco` command line: `paper`, `simulate`, `eval`.
//!
//! Exit codes: 0 success; 1 an integration failed (outputs written, marked incomplete);
//! 2 bad usage or bad input (nothing simulated or written).

// The doc comments here are also the `--help` text, where units read `[s]`: not links.
#![allow(rustdoc::broken_intra_doc_links)]

mod progress;
mod run;

use crate::attitude::AttitudeMode;
use crate::model::RoverModel;
use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::io::{Read, Write};
use std::path::PathBuf;

/// MAARCO rover simulator (Kane's-method equations of MODEL.md).
#[derive(Parser, Debug)]
#[command(name = "maarco", version, about)]
pub struct Cli {
    /// No progress bar or progress messages on stderr.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run the six paper cases (MODEL.md section 10): CSV, SVG figures and index.html.
    Paper {
        /// Output directory.
        #[arg(long, default_value = "paper-out")]
        out: PathBuf,
        /// Simulated time per case [s].
        #[arg(long, default_value_t = 20.0)]
        duration: f64,
        /// Output interval [s].
        #[arg(long, default_value_t = 0.05)]
        dt: f64,
        /// Attitude integration.
        #[arg(long, value_enum, default_value_t = AttitudeMode::Quaternion)]
        attitude: AttitudeMode,
        /// Write into an existing directory that maarco did not create (user files are
        /// still never overwritten).
        #[arg(long)]
        force: bool,
    },
    /// Run a scenario file (format: runtime/SCENARIOS.md).
    Simulate {
        /// The scenario TOML file.
        file: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "sim-out")]
        out: PathBuf,
        /// Override the scenario's duration [s].
        #[arg(long)]
        duration: Option<f64>,
        /// Override the scenario's output interval [s].
        #[arg(long)]
        dt: Option<f64>,
        /// Write into an existing directory that maarco did not create.
        #[arg(long)]
        force: bool,
    },
    /// Evaluate M, f and q' for JSON cases (stdin when no file); see the `eval` module docs.
    Eval {
        /// JSON file; stdin when left out.
        file: Option<PathBuf>,
    },
}

/// Run the CLI with model `M`. Returns the exit code; never panics on bad input.
pub fn run<M: RoverModel>(
    args: impl IntoIterator<Item = impl Into<OsString> + Clone>,
    stdin: &mut dyn Read,
    stdout: &mut dyn Write,
    stderr: &mut dyn Write,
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
    match run::dispatch::<M>(cli, stdin, stdout, stderr) {
        Ok(code) => code,
        Err(msg) => {
            let _ = writeln!(stderr, "error: {msg}");
            2
        }
    }
}
