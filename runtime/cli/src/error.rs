//! The crate's one error type: everything that stops a command before it has simulated or
//! written anything (exit code 2; [`Error::Interrupted`] 130), and an output that could
//! not be written after the work was done ([`Error::Write`], [`Error::Stdout`]: exit code
//! 1, in every command). An integration failure is not one of them: its run's output is
//! written, marked incomplete (exit code 1).

use crate::output::MARKER;
use std::path::PathBuf;

/// Bad input, an unusable output directory, or an I/O failure; the message names the
/// file, the key and the line (or the case) where there is one.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario file error.
    #[error("{file}:{line}:{column}: key `{key}`: {message}")]
    Scenario {
        /// The file (as given).
        file: String,
        /// 1-based line (0 when unknown).
        line: usize,
        /// 1-based column (0 when unknown).
        column: usize,
        /// Dotted key path, e.g. `inputs.T2`.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// `maarco eval` input that is not JSON, or not a case or a list of cases.
    #[error("invalid JSON: {0}")]
    Json(String),
    /// A problem in one `maarco eval` case (or in a scenario's parameter set).
    #[error("case {case}: key `{key}`: {message}")]
    Case {
        /// Index of the case (0 for a single object).
        case: usize,
        /// Key path, e.g. `params.rho` or `inputs.vF[2]`.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The output directory exists, has no marker and `--force` was not given.
    #[error(
        "output directory {0} exists and was not created by maarco (no {MARKER} marker); use --force to write into it"
    )]
    NotOurs(PathBuf),
    /// A file maarco would write exists and was not written by maarco.
    #[error("refusing to overwrite {0}: it was not written by maarco")]
    UserFile(PathBuf),
    /// A symbolic link where maarco would write (maarco never follows one).
    #[error(
        "refusing to write through {0}: it is a symbolic link (maarco never follows links where it writes; remove it or choose another --out)"
    )]
    Symlink(PathBuf),
    /// The command was interrupted (SIGINT, SIGTERM) before it had written anything.
    #[error("interrupted {0}; nothing written")]
    Interrupted(String),
    /// Something maarco must not replace where it would write: a FIFO, a device, the
    /// scenario being read, a folder's marker (`why` says which).
    #[error("refusing to write {path}: {why}")]
    Refused {
        /// The path.
        path: PathBuf,
        /// What it is, and why it stays.
        why: String,
    },
    /// The output path exists but is not a directory.
    #[error("output path {0} exists and is not a directory")]
    NotADirectory(PathBuf),
    /// Writing an output file failed after the work was done (a full disk, a file too
    /// large): exit code 1. `kept` says what is on disk instead.
    #[error("writing {path} failed: {source}; {kept}")]
    Write {
        /// The file that could not be written.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
        /// What is on disk now (the previous files, nothing replaced).
        kept: String,
    },
    /// Writing to standard output failed (closed, or a reader that went away): exit
    /// code 1.
    #[error("{}", stdout_message(.0))]
    Stdout(std::io::Error),
    /// Reading a file (or preparing an output folder) failed.
    #[error("{path}: {source}")]
    Io {
        /// The path involved.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// Anything else, said in words (bad command-line values, unreadable input, a failed
    /// write to a stream).
    #[error("{0}")]
    Message(String),
}

impl Error {
    /// The exit code for this error: 130 for an interruption, 1 for an output that could
    /// not be written after the work was done, 2 otherwise (nothing was done).
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Interrupted(_) => 130,
            Error::Write { .. } | Error::Stdout(_) => 1,
            _ => 2,
        }
    }

    /// A [`Error::Message`].
    pub fn message(text: impl Into<String>) -> Error {
        Error::Message(text.into())
    }
}

/// What a failed write to standard output says: a reader that went away (`| head`) in
/// words, anything else as the operating system put it.
fn stdout_message(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::BrokenPipe => {
            "standard output was closed by its reader (broken pipe): the output is incomplete"
                .to_string()
        }
        _ => format!("writing to standard output failed: {e}: the output is incomplete"),
    }
}
