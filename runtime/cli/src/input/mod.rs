//! Everything a command reads, read one way: scenario files (TOML, [`scenario`]), the
//! paper's cases (scenario files embedded in the binary, [`paper`]) and `maarco eval`'s
//! JSON cases ([`cases`]).
//!
//! A file is refused when it is not one (unreadable, a directory, not UTF-8, far too
//! large for what it claims to be), naming it; a byte-order mark is no part of the text
//! (in TOML and JSON alike).

pub mod cases;
pub mod paper;
pub mod scenario;

use crate::Error;
use maarco_sim::Scenario;
use scenario::{Overrides, parse_scenario_with};
use std::io::Read;
use std::path::Path;

/// The largest scenario file read (a bigger one is not a scenario).
const MAX_SCENARIO_BYTES: u64 = 16 << 20;

/// The UTF-8 byte-order mark.
pub(crate) const BOM: [u8; 3] = [0xef, 0xbb, 0xbf];

/// The text of a scenario file, refused when it is not one (unreadable, not UTF-8, far
/// too large).
pub fn read_scenario(file: &Path) -> Result<String, Error> {
    let io = |source| Error::Io {
        path: file.to_path_buf(),
        source,
    };
    let f = std::fs::File::open(file).map_err(io)?;
    if f.metadata().map_err(io)?.is_dir() {
        return Err(Error::message(format!(
            "{}: is a directory, not a scenario file",
            file.display()
        )));
    }
    let mut bytes = Vec::new();
    f.take(MAX_SCENARIO_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_SCENARIO_BYTES {
        return Err(Error::message(format!(
            "{}: larger than {} MiB, not a scenario file",
            file.display(),
            MAX_SCENARIO_BYTES >> 20
        )));
    }
    if bytes.starts_with(&BOM) {
        bytes.drain(..3);
    }
    String::from_utf8(bytes).map_err(|e| {
        Error::message(format!(
            "{}: not UTF-8 text (invalid byte at offset {}), not a scenario file",
            file.display(),
            e.utf8_error().valid_up_to()
        ))
    })
}

/// The scenario file `file` read and parsed, with `model` (the command line's
/// `--model`) and `overrides` (its `--duration` and `--dt`) in place of the file's
/// values; messages name it as given.
pub fn scenario_file(
    file: &Path,
    model: Option<&str>,
    overrides: &Overrides,
) -> Result<Scenario, Error> {
    let src = read_scenario(file)?;
    parse_scenario_with(&file.display().to_string(), &src, model, overrides)
}

/// `maarco eval`'s input: the file `file`, or `stdin` when there is none; read as a
/// stream ([`cases::read_cases`]), so it may be larger than memory would hold as text.
pub fn cases_source<'a>(
    file: Option<&Path>,
    stdin: &'a mut dyn Read,
) -> Result<Box<dyn Read + 'a>, Error> {
    Ok(match file {
        Some(f) => Box::new(std::fs::File::open(f).map_err(|source| Error::Io {
            path: f.to_path_buf(),
            source,
        })?),
        None => Box::new(stdin),
    })
}
