//! One file a command writes (`--out FILE` of `linearize` and `trim`): replaced only if it
//! is a regular file maarco wrote (a JSON document whose [`WRITTEN_BY`] key says so), never
//! the scenario being read, a folder's marker or anything through a link; the folder it
//! is in is the user's to choose and is followed like any path.

use super::atomic::{
    Pending, Stale, check_file_name, refuse_link, regular, remove_stale, write_error,
};
use super::folder::MARKER;
use crate::Error;
use std::fs::{self, File};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// The key of every JSON document maarco writes that says so: `"written_by": "maarco
/// VERSION (COMMAND)"` ([`signature`]). [`OutFile`] replaces a file only if it has it.
pub const WRITTEN_BY: &str = "written_by";

/// The value of [`WRITTEN_BY`] for a document written by `command`.
pub fn signature(command: &str) -> String {
    format!("maarco {} ({command})", env!("CARGO_PKG_VERSION"))
}

/// The largest file read to see whether maarco wrote it (its JSON is far smaller).
const MAX_SIGNED: u64 = 16 << 20;

/// One file a command's `--out FILE` writes, checked before the work starts and written
/// when it is done ([`OutFile::write`]).
#[derive(Debug)]
pub struct OutFile {
    path: PathBuf,
    parent: PathBuf,
    name: String,
    inputs: Vec<(u64, u64)>,
}

impl OutFile {
    /// Check that `path` may be written: its folder exists, and `path` is absent or a
    /// regular file maarco wrote, not a link and none of `inputs` (the files the command
    /// reads).
    pub fn check(path: &Path, inputs: &[&Path]) -> Result<OutFile, Error> {
        use std::os::unix::fs::MetadataExt;
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| Error::message(format!("{}: not a file name", path.display())))?;
        check_file_name(name).map_err(|e| Error::message(format!("{}: {e}", path.display())))?;
        let parent = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        // The folder is the user's choice: a link to one is followed, like any path.
        match fs::metadata(&parent) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => return Err(Error::NotADirectory(parent)),
            Err(source) => {
                return Err(Error::Io {
                    path: parent,
                    source,
                });
            }
        }
        let inputs = inputs
            .iter()
            .filter_map(|p| fs::metadata(p).ok())
            .map(|m| (m.dev(), m.ino()))
            .collect();
        let out = OutFile {
            path: path.to_path_buf(),
            parent,
            name: name.to_string(),
            inputs,
        };
        out.replaceable()?;
        Ok(out)
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Refuse the target unless it is absent or a regular file maarco wrote.
    fn replaceable(&self) -> Result<(), Error> {
        use std::os::unix::fs::MetadataExt;
        let Some(m) = refuse_link(&self.path)? else {
            return Ok(());
        };
        regular(&self.path, &m)?;
        let refused = |why: &str| Error::Refused {
            path: self.path.clone(),
            why: why.to_string(),
        };
        if self.inputs.contains(&(m.dev(), m.ino())) {
            return Err(refused("it is the scenario file being read"));
        }
        if self.name == MARKER {
            return Err(refused(
                "it is the marker of a maarco output folder (maarco never replaces it with \
                 anything else)",
            ));
        }
        if !written_by_maarco(&self.path) {
            return Err(Error::UserFile(self.path.clone()));
        }
        Ok(())
    }

    /// Write `contents` (a JSON document with the [`WRITTEN_BY`] key): to a temporary
    /// file beside the target, synced, the target checked again, renamed into place.
    /// Removes the temporary files of earlier runs to this path that were killed; the
    /// ones removed.
    pub fn write(&self, contents: &[u8]) -> Result<Vec<Stale>, Error> {
        let stale = remove_stale(&self.parent, &|n| n == self.name)?;
        let mut pending = Pending::new(&self.parent, &self.name, &format!(".{}.", self.name))
            .map_err(|e| write_error(&self.path, e))?;
        pending
            .write_all(contents)
            .and_then(|()| pending.sync())
            .map_err(|e| write_error(&self.path, e))?;
        self.replaceable()?;
        pending
            .persist(&self.path)
            .map_err(|e| write_error(&self.path, e))?;
        Ok(stale)
    }
}

/// True when the JSON document at `path` (a regular file) says maarco wrote it.
fn written_by_maarco(path: &Path) -> bool {
    let Ok(f) = File::open(path) else {
        return false;
    };
    let mut bytes = Vec::new();
    if f.take(MAX_SIGNED + 1).read_to_end(&mut bytes).is_err() || bytes.len() as u64 > MAX_SIGNED {
        return false;
    }
    serde_json::from_slice::<serde_json::Value>(&bytes).is_ok_and(|v| {
        v.get(WRITTEN_BY)
            .and_then(|s| s.as_str())
            .is_some_and(|s| s.starts_with("maarco "))
    })
}
