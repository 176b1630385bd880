//! Everything a command writes, and the one way it is written: nothing maarco did not
//! write is ever replaced, no link is followed, no half-written file is ever seen, and a
//! run's rows stream to disk as they are computed, so an interrupted run keeps them.
//!
//! The places:
//! - [`atomic`]: a file written beside its target and renamed into place ([`Pending`]),
//!   what a path may be to be replaced, the temporary files of killed runs ([`Stale`]).
//! - [`folder`]: an output folder ([`OutDir`]): locked per command, a marker listing the
//!   files maarco wrote there, a command's files put in place together.
//! - [`mod@file`]: one `--out FILE` ([`OutFile`]), replaced only if maarco wrote it.
//!
//! The formats of a folder of runs, each a [`Format`] making a [`RunSink`] per run
//! ([`sink`]: the traits, the per-run observer, how a run ended), written in the order
//! [`runs`] keeps ([`Folder`]):
//! - [`csv`]: `NAME.csv`, every row, streamed.
//! - [`json`]: `NAME.json`, the run's metadata; also every other JSON document maarco
//!   writes (`eval`'s results, linearizations).
//! - [`report`]: the SVG figures, the 3-D view and the folder's `index.html`.
//!
//! And the rest: [`point`] (`linearize` and `trim`: a table, the JSON to `--out`),
//! [`progress`] (a bar per run).

pub mod atomic;
pub mod csv;
pub mod file;
pub mod folder;
pub mod json;
pub mod point;
pub mod progress;
pub mod report;
pub mod runs;
pub mod sink;

pub use atomic::{MAX_FILE_NAME, Pending, Stale, check_file_name};
pub use file::{OutFile, WRITTEN_BY, signature};
pub use folder::{MARKER, OutDir};
pub use runs::Folder;
pub use sink::{Broken, Ending, Finished, Format, RunOutput, RunSink, Staging};

#[cfg(test)]
mod tests;
