//! The command line (clap): the global flags and the subcommands, whose own arguments
//! are their modules' (`commands::paper::Args`, ...).

// The doc comments here are also the `--help` text, where units read `[s]`: not links.
#![allow(rustdoc::broken_intra_doc_links)]

use crate::commands;
use clap::{Parser, Subcommand};
use maarco_sim::AttitudeMode;
use serde::Deserialize;

/// MAARCO rover simulator (Kane's-method equations of docs/model.md).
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

/// Subcommands: each one module of [`crate::commands`], with its own arguments.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run the six paper cases (docs/model.md section 10): CSV, SVG figures and index.html.
    Paper(commands::paper::Args),
    /// Run a scenario file (format: runtime/cli/SCENARIOS.md).
    Simulate(commands::simulate::Args),
    /// Evaluate M, f and q' for JSON cases (stdin when no file); see the `eval` module docs.
    Eval(commands::eval::Args),
    /// The linearization x' = A x + B w of a scenario at time T of its run (A 12x12,
    /// B 12 x inputs) and its modes: a table on stdout, everything as JSON with --out.
    Linearize(commands::linearize::Args),
    /// The trim point u* (u' = 0) at the scenario's initial q with its inputs held at
    /// their t = 0 values, from its initial u, and the modes there.
    Trim(commands::trim::Args),
    /// Fit parameters of a scenario (its `[params]` the first guess) to a measured run
    /// (CSV of t and state columns): estimates, standard errors, correlations,
    /// identifiability; a table, and the JSON and a figure with --out.
    Fit(commands::fit::Args),
    /// List every model with its parameters and inputs: units, defaults, domains.
    Models,
}

/// How the attitude is integrated, as `--attitude` and the scenario key `attitude` spell it
/// ([`AttitudeMode`] of the simulator, which knows no formats).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Attitude {
    /// Unit quaternion, renormalized after each accepted step (no singularity). Default.
    #[default]
    Quaternion,
    /// The Euler angles of docs/model.md section 2 literally, `q' = W(q) u` (singular at |theta| = pi/2).
    Euler,
}

impl From<Attitude> for AttitudeMode {
    fn from(a: Attitude) -> AttitudeMode {
        match a {
            Attitude::Quaternion => AttitudeMode::Quaternion,
            Attitude::Euler => AttitudeMode::Euler,
        }
    }
}
