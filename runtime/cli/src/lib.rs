//! `maarco-cli`: the `maarco` command-line tool around the simulator (`maarco-sim`), and the
//! only crate of the runtime that reads or writes files and knows their formats.
//!
//! - [`args`]: the command line (clap): `paper`, `simulate`, `eval`, `linearize`, `trim`,
//!   `models`.
//! - [`models`]: the vehicle models by name, and `maarco models`.
//! - [`run()`](run()), [`run_with`]: parse the arguments and carry out a command; the exit code.
//!   [`read_scenario`]: a scenario file's text, refused when it is not one.
//! - [`interrupt`]: SIGINT and SIGTERM as a flag a run polls (a clean stop, exit code 130).
//! - [`scenario`]: scenario TOML files (`runtime/cli/SCENARIOS.md`) into [`maarco_sim::Scenario`] values.
//! - [`paper`]: the six paper cases, embedded scenario files.
//! - [`eval`]: `maarco eval`, `M`, `f` and `q'` (and their Jacobians) for JSON cases.
//! - [`linear`]: `maarco linearize` and `maarco trim`, and the modes on the index page.
//! - [`csv`]: one CSV file per run.
//! - [`plot`]: an SVG figure per run and the HTML index page.
//! - [`outdir`]: output directories that never clobber user files or follow links, locked
//!   per run, every file written to a temporary file and renamed into place.
//! - [`error`]: [`Error`], the crate's error type.
#![warn(missing_docs)]

pub mod args;
pub mod csv;
pub mod error;
pub mod eval;
pub mod interrupt;
pub mod linear;
pub mod models;
pub mod outdir;
pub mod paper;
pub mod plot;
mod progress;
mod run;
pub mod scenario;
pub mod text;

pub use error::Error;
pub use run::{read_scenario, run, run_with};
