//! `maarco-cli`: the `maarco` command-line tool around the simulator (`maarco-sim`), and the
//! only crate of the runtime that reads or writes files and knows their formats.
//!
//! - [`run()`](run()), [`run_with`]: parse the command line and carry out a command; the
//!   exit code. The binary only wires in the process's streams and signals.
//! - [`args`]: the command line (clap).
//! - [`commands`]: one module per subcommand (`paper`, `simulate`, `eval`, `linearize`,
//!   `trim`, `models`), each over the shared input and output modules.
//! - [`input`]: everything a command reads: scenario files, the paper's cases, `eval`'s
//!   JSON cases.
//! - [`output`]: everything a command writes: output folders and files that never
//!   clobber what maarco did not write, and the formats (CSV, JSON, the SVG/HTML report).
//! - [`linear`]: the analysis behind `linearize` and `trim` (and Python's).
//! - [`models`]: the vehicle models by name.
//! - [`interrupt`]: SIGINT and SIGTERM as a flag a run polls (a clean stop, exit code 130).
//! - [`text`]: user text in messages cut, in figures and pages made printable.
//! - [`error`]: [`Error`], the crate's error type.
#![warn(missing_docs)]

pub mod args;
pub mod commands;
pub mod error;
pub mod input;
pub mod interrupt;
pub mod linear;
pub mod models;
pub mod output;
mod run;
pub mod text;

pub use error::Error;
pub use run::{run, run_with};
