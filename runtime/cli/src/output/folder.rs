//! An output folder (`simulate`, `paper`): locked while a command writes into it, never
//! holding a file it did not write replaced.
//!
//! The folder holds a marker file [`MARKER`] listing the files maarco wrote there. maarco
//! writes into an existing folder only if it has the marker, is empty, or with `--force`;
//! it never replaces a file the marker does not list (a user's file), not even with
//! `--force`. A symbolic link where maarco writes (the folder itself, a file in it, the
//! marker) is refused; the folders above it are the user's to choose and are followed
//! like any path.
//!
//! A command's files are put in place together ([`OutDir::commit_all`]): when one of them
//! cannot be written (a full disk), none is, and the folder keeps the previous command's.
//!
//! While a command holds an [`OutDir`] it holds an exclusive lock on the folder (the
//! operating system's advisory lock on the directory itself, `File::lock`: no lock file),
//! so commands into one folder are serialised and the marker is read and merged under the
//! lock, never lost. The marker is written when the folder is opened, so a folder a
//! command created is maarco's even if it is killed before its first file.

use super::atomic::{
    Pending, Stale, check_file_name, io, refuse_link, regular, remove_stale, temp_in, write_error,
};
use crate::Error;
use std::collections::BTreeSet;
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Name of the marker file.
pub const MARKER: &str = ".maarco-output";

/// The name of the marker's own temporary files and of the writability probe, as
/// [`temp_name_of`] reads them.
const OWN_TEMPS: [&str; 2] = ["maarco-output", "maarco-probe"];

/// An output folder, locked and checked for writing.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
    ours: BTreeSet<String>,
    stale: Vec<Stale>,
    /// Held for the life of the value: the directory's exclusive lock.
    _lock: File,
}

impl OutDir {
    /// Lock and check (creating it if need be) `dir` for writing the files `targets`
    /// (names inside `dir`). When another maarco run holds the directory, say so through
    /// `waiting` and wait for it, polling `interrupted` (true ends the wait with
    /// [`Error::Interrupted`]). Writes the marker (the folder is maarco's from here on)
    /// and removes the temporary files earlier runs left ([`OutDir::stale`]); no output
    /// is written here.
    pub fn open(
        dir: &Path,
        force: bool,
        targets: &[String],
        interrupted: &dyn Fn() -> bool,
        waiting: &mut dyn FnMut(&Path),
    ) -> Result<OutDir, Error> {
        if dir.as_os_str().is_empty() {
            return Err(Error::message(
                "the output directory is empty: give --out DIR",
            ));
        }
        for t in targets {
            check_file_name(t).map_err(|m| Error::message(format!("output file: {m}")))?;
        }
        match refuse_link(dir)? {
            None => fs::create_dir_all(dir).map_err(io(dir))?,
            Some(m) if !m.is_dir() => return Err(Error::NotADirectory(dir.to_path_buf())),
            Some(_) => {}
        }
        let lock = lock(dir, interrupted, waiting)?;
        let mut ours = read_marker(dir, force)?;
        for t in targets {
            let p = dir.join(t);
            if let Some(m) = refuse_link(&p)? {
                regular(&p, &m)?;
                if !ours.contains(t) {
                    return Err(Error::UserFile(p));
                }
            }
        }
        // Writable? A temporary file says so (and is removed again).
        temp_in(dir, ".maarco-probe.").map_err(io(dir))?;
        // Under the lock every temporary file of ours is abandoned.
        let names: BTreeSet<&str> = ours
            .iter()
            .chain(targets)
            .map(String::as_str)
            .chain(OWN_TEMPS)
            .collect();
        let stale = remove_stale(dir, &|n| names.contains(n))?;
        ours.extend(targets.iter().cloned());
        let out = OutDir {
            path: dir.to_path_buf(),
            ours,
            stale,
            _lock: lock,
        };
        out.save_marker().map_err(|e| match e {
            Error::Write { path, source, .. } => Error::Io { path, source },
            e => e,
        })?;
        Ok(out)
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary files of earlier, killed runs that [`OutDir::open`] removed.
    pub fn stale(&self) -> &[Stale] {
        &self.stale
    }

    /// Start writing `name`: a temporary file in the directory.
    pub fn stream(&self, name: &str) -> Result<Pending, Error> {
        check_file_name(name).map_err(Error::message)?;
        Pending::new(&self.path, name, &format!(".{name}."))
            .map_err(|e| write_error(&self.path.join(name), e))
    }

    /// [`OutDir::stream`] with `contents` written: ready for [`OutDir::commit_all`].
    pub fn stage(&self, name: &str, contents: &[u8]) -> Result<Pending, Error> {
        let mut pending = self.stream(name)?;
        pending
            .write_all(contents)
            .map_err(|e| write_error(&self.path.join(name), e))?;
        Ok(pending)
    }

    /// The text of `name` if it is a regular file of ours (listed in the marker) of at
    /// most `max` bytes: what an earlier run wrote, for merging.
    pub fn read_ours(&self, name: &str, max: u64) -> Option<String> {
        if !self.ours.contains(name) {
            return None;
        }
        let p = self.path.join(name);
        let m = fs::symlink_metadata(&p).ok()?;
        if !m.is_file() || m.len() > max {
            return None;
        }
        fs::read_to_string(&p).ok()
    }

    /// The files the marker lists (those of this run included).
    pub fn listed(&self) -> impl Iterator<Item = &str> {
        self.ours.iter().map(String::as_str)
    }

    /// True when `name` is listed in the marker and is a regular file in the folder.
    pub fn has(&self, name: &str) -> bool {
        self.ours.contains(name)
            && fs::symlink_metadata(self.path.join(name)).is_ok_and(|m| m.is_file())
    }

    /// Put every file of `pending` in place, all or none: each is synced to disk and its
    /// target checked again first (a failure there leaves the folder as it was, and
    /// says so), then they are recorded in the marker and renamed over the old ones (a
    /// rename replaces a link itself, never what it points to; links were refused).
    /// The paths written.
    pub fn commit_all(&mut self, pending: Vec<Pending>) -> Result<Vec<PathBuf>, Error> {
        let mut pending = pending;
        for p in &mut pending {
            let path = self.path.join(p.name());
            p.sync().map_err(|e| write_error(&path, e))?;
            if let Some(m) = refuse_link(&path)? {
                regular(&path, &m)?;
                if !self.ours.contains(p.name()) {
                    return Err(Error::UserFile(path));
                }
            }
        }
        let before = self.ours.len();
        self.ours
            .extend(pending.iter().map(|p| p.name().to_string()));
        if self.ours.len() != before {
            self.save_marker()?;
        }
        let mut written = Vec::with_capacity(pending.len());
        for p in pending {
            let path = self.path.join(p.name());
            if let Err(source) = p.persist(&path) {
                // A rename fails only on a broken file system: say what is in place.
                let done: Vec<String> = written
                    .iter()
                    .map(|w: &PathBuf| w.display().to_string())
                    .collect();
                return Err(Error::Write {
                    path,
                    source,
                    kept: if done.is_empty() {
                        "nothing was replaced".into()
                    } else {
                        format!("only these were replaced: {}", done.join(", "))
                    },
                });
            }
            written.push(path);
        }
        Ok(written)
    }

    fn save_marker(&self) -> Result<(), Error> {
        let marker = self.path.join(MARKER);
        let mut text = String::from("# written by maarco; files it owns here:\n");
        for f in &self.ours {
            text.push_str(f);
            text.push('\n');
        }
        let mut pending = Pending::new(&self.path, MARKER, &format!("{MARKER}."))
            .map_err(|e| write_error(&marker, e))?;
        pending
            .write_all(text.as_bytes())
            .and_then(|()| pending.sync())
            .map_err(|e| write_error(&marker, e))?;
        refuse_link(&marker)?;
        pending
            .persist(&marker)
            .map_err(|e| write_error(&marker, e))?;
        Ok(())
    }
}

/// The names the marker of `dir` lists (none for a new folder: empty, or `force`).
fn read_marker(dir: &Path, force: bool) -> Result<BTreeSet<String>, Error> {
    let marker = dir.join(MARKER);
    match refuse_link(&marker)? {
        Some(m) if m.is_file() => {
            let text = fs::read_to_string(&marker).map_err(io(&marker))?;
            Ok(text
                .lines()
                .skip(1)
                .filter(|l| check_file_name(l).is_ok() && *l != MARKER)
                .map(str::to_string)
                .collect())
        }
        Some(_) => Err(Error::message(format!(
            "{}: the marker is not a regular file",
            marker.display()
        ))),
        None if force || is_empty(dir)? => Ok(BTreeSet::new()),
        None => Err(Error::NotOurs(dir.to_path_buf())),
    }
}

fn is_empty(dir: &Path) -> Result<bool, Error> {
    Ok(fs::read_dir(dir).map_err(io(dir))?.next().is_none())
}

/// The directory's exclusive lock, waiting for another holder (polling, so an interrupt
/// ends the wait).
fn lock(
    dir: &Path,
    interrupted: &dyn Fn() -> bool,
    waiting: &mut dyn FnMut(&Path),
) -> Result<File, Error> {
    let handle = File::open(dir).map_err(io(dir))?;
    let mut said = false;
    loop {
        match handle.try_lock() {
            Ok(()) => return Ok(handle),
            Err(fs::TryLockError::WouldBlock) => {
                if !said {
                    waiting(dir);
                    said = true;
                }
                if interrupted() {
                    return Err(Error::Interrupted(format!(
                        "while waiting for another maarco run writing into {}",
                        dir.display()
                    )));
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            Err(fs::TryLockError::Error(e)) => return Err(io(dir)(e)),
        }
    }
}
