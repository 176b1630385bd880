//! The command-line arguments (clap): `paper`, `simulate`, `eval`, `linearize`, `trim`,
//! `models`.

// The doc comments here are also the `--help` text, where units read `[s]`: not links.
#![allow(rustdoc::broken_intra_doc_links)]

use clap::{Parser, Subcommand};
use maarco_sim::AttitudeMode;
use serde::Deserialize;
use std::path::PathBuf;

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

/// Subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run the six paper cases (docs/model.md section 10): CSV, SVG figures and index.html.
    Paper {
        /// The model to run them with (`maarco models` lists them).
        #[arg(long, default_value = crate::models::DEFAULT_MODEL)]
        model: String,
        /// Output directory.
        #[arg(long, default_value = "paper-out")]
        out: PathBuf,
        /// Simulated time per case [s].
        #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
        duration: f64,
        /// Output interval [s]; default the cases' 0.05, at most the duration.
        #[arg(long, allow_negative_numbers = true)]
        dt: Option<f64>,
        /// Attitude integration.
        #[arg(long, value_enum, default_value_t = Attitude::Quaternion)]
        attitude: Attitude,
        /// Write into an existing directory that maarco did not create (user files are
        /// still never overwritten).
        #[arg(long)]
        force: bool,
    },
    /// Run a scenario file (format: runtime/cli/SCENARIOS.md).
    Simulate {
        /// The scenario TOML file.
        file: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "sim-out")]
        out: PathBuf,
        /// Override the scenario's duration [s].
        #[arg(long, allow_negative_numbers = true)]
        duration: Option<f64>,
        /// Override the scenario's output interval [s].
        #[arg(long, allow_negative_numbers = true)]
        dt: Option<f64>,
        /// Write into an existing directory that maarco did not create.
        #[arg(long)]
        force: bool,
    },
    /// Evaluate M, f and q' for JSON cases (stdin when no file); see the `eval` module docs.
    Eval {
        /// JSON file; stdin when left out.
        file: Option<PathBuf>,
        /// Also the first derivatives: df_dq, df_du, dqdot_dq, dqdot_du, df_dinputs,
        /// dM_dinputs.
        #[arg(long)]
        jacobians: bool,
    },
    /// The linearization x' = A x + B w of a scenario at time T of its run (A 12x12,
    /// B 12 x inputs) and its modes: a table on stdout, everything as JSON with --out.
    Linearize {
        /// The scenario TOML file.
        file: PathBuf,
        /// The time of the scenario's run to linearize at [s] (simulated with the
        /// scenario's settings; 0, the default, is the initial state).
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        at: f64,
        /// Write the JSON here (replaced atomically; `-` for stdout, the table then goes
        /// to stderr).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The trim point u* (u' = 0) at the scenario's initial q with its inputs held at
    /// their t = 0 values, from its initial u, and the modes there.
    Trim {
        /// The scenario TOML file.
        file: PathBuf,
        /// Write the JSON here (replaced atomically; `-` for stdout, the table then goes
        /// to stderr).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// List every model with its parameters and inputs: units, defaults, domains.
    Models,
    /// Many runs of a scenario, its [sweep] table's parameters and constant inputs drawn
    /// from laws or over a grid, into DIR/runs.parquet and DIR/index.html
    /// (runtime/cli/SCENARIOS.md, "Sweeps"); `maarco sweep merge DIR` joins a job array's
    /// shards.
    Sweep(crate::sweep::SweepCli),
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
