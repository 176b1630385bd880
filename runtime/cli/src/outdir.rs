//! Output paths that never replace what maarco did not write, never follow a link, and
//! never show a half-written file.
//!
//! Two kinds of output, one policy:
//!
//! - An output folder ([`OutDir`], `simulate` and `paper`): it holds a marker file
//!   [`MARKER`] listing the files maarco wrote there. maarco writes into an existing
//!   folder only if it has the marker, is empty, or with `--force`; it never replaces a
//!   file the marker does not list (a user's file), not even with `--force`.
//! - One file ([`OutFile`], `--out FILE` of `linearize` and `trim`): replaced only if it is
//!   a regular file maarco wrote (a JSON document whose [`WRITTEN_BY`] key says so).
//!
//! In both, a path maarco would replace must be a regular file maarco wrote: a FIFO, a
//! device node, a socket, a directory, the scenario being read or a folder's marker is
//! refused, naming it. A symbolic link where maarco writes (the output folder itself, a
//! file in it, the marker, `--out FILE`; dangling or not) is refused; the folders above
//! `--out` are the user's to choose and are followed like any path.
//!
//! Every file is written to a temporary file beside it (`.NAME.XXXXXX.tmp`, held under an
//! advisory lock while it is written), synced to disk and then renamed into place: a
//! reader sees the old file or the new one. An output folder's files are put in place
//! together ([`OutDir::commit_all`]): when one of them cannot be written (a full disk),
//! none is, and the folder keeps the previous run's. A run that dies (SIGKILL) leaves its
//! temporary files; the next run into the folder (or to the same `--out FILE`) removes
//! them and says so ([`Stale`]).
//!
//! While a run holds an [`OutDir`] it holds an exclusive lock on the folder (the
//! operating system's advisory lock on the directory itself, `File::lock`: no lock file),
//! so runs into one folder are serialised and the marker is read and merged under the
//! lock, never lost. The marker is written when the folder is opened, so a folder a run
//! created is maarco's even if that run is killed before its first file.

use crate::Error;
use std::collections::BTreeSet;
use std::fmt;
use std::fs::{self, File};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;
use tempfile::NamedTempFile;

/// Name of the marker file.
pub const MARKER: &str = ".maarco-output";

/// The longest output file name maarco writes, in bytes: with the temporary file's
/// prefix and suffix it stays within the 255 bytes of common file systems.
pub const MAX_FILE_NAME: usize = 200;

/// The key of every JSON document maarco writes that says so: `"written_by": "maarco
/// VERSION (COMMAND)"` ([`signature`]). [`OutFile`] replaces a file only if it has it.
pub const WRITTEN_BY: &str = "written_by";

/// The value of [`WRITTEN_BY`] for a document written by `command`.
pub fn signature(command: &str) -> String {
    format!("maarco {} ({command})", env!("CARGO_PKG_VERSION"))
}

/// The largest file read to see whether maarco wrote it (its JSON is far smaller).
const MAX_SIGNED: u64 = 16 << 20;

/// The name of the marker's own temporary files and of the writability probe, as
/// [`temp_name_of`] reads them.
const OWN_TEMPS: [&str; 2] = ["maarco-output", "maarco-probe"];

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A write failure after the work was done: nothing was replaced.
pub(crate) fn write_error(path: &Path, source: std::io::Error) -> Error {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    let kept = match dir {
        Some(d) => format!(
            "nothing in {} was replaced (its files are those it had before)",
            d.display()
        ),
        None => "nothing was replaced".to_string(),
    };
    Error::Write {
        path: path.to_path_buf(),
        source,
        kept,
    }
}

/// A temporary file maarco left behind when a run died, removed by a later run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stale {
    /// Where it was.
    pub path: PathBuf,
    /// Its size in bytes.
    pub bytes: u64,
}

impl fmt::Display for Stale {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "removed {} ({}), a temporary file left by a maarco run that did not finish \
             (killed before it could rename it into place)",
            self.path.display(),
            human_bytes(self.bytes)
        )
    }
}

fn human_bytes(n: u64) -> String {
    match n {
        n if n >= 1 << 30 => format!("{:.1} GiB", n as f64 / (1u64 << 30) as f64),
        n if n >= 1 << 20 => format!("{:.1} MiB", n as f64 / (1u64 << 20) as f64),
        n if n >= 1 << 10 => format!("{:.1} KiB", n as f64 / 1024.0),
        n => format!("{n} bytes"),
    }
}

/// A file being written: a temporary file beside its target, locked while it exists,
/// put in place by [`OutDir::commit_all`] or [`OutFile::write`] (dropped without that,
/// it is removed).
pub struct Pending {
    name: String,
    file: NamedTempFile,
}

impl Pending {
    /// The temporary file, for writing.
    pub fn file(&mut self) -> &mut File {
        self.file.as_file_mut()
    }

    /// The name it will have.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Flush and sync it to disk: a file system that reports a full disk only when the
    /// data is written out reports it here, before anything is renamed.
    fn sync(&mut self) -> std::io::Result<()> {
        self.file.flush()?;
        self.file.as_file().sync_data()
    }
}

impl Write for Pending {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// A file name maarco may write: a plain name, not too long, no separators.
pub fn check_file_name(name: &str) -> Result<(), String> {
    if name.is_empty() || name == "." || name == ".." {
        return Err(format!("`{name}` is not a file name"));
    }
    if name.contains(['/', '\\', '\0']) {
        return Err(format!(
            "`{}` is not a plain file name",
            crate::text::clip(name)
        ));
    }
    if name.len() > MAX_FILE_NAME {
        return Err(format!(
            "the file name `{}...` is {} bytes long, more than the {MAX_FILE_NAME} maarco writes",
            &name[..name.floor_char_boundary(40)],
            name.len()
        ));
    }
    Ok(())
}

/// The metadata of `path` without following a link; a link (dangling or not) refused.
fn refuse_link(path: &Path) -> Result<Option<fs::Metadata>, Error> {
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => Err(Error::Symlink(path.to_path_buf())),
        Ok(m) => Ok(Some(m)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(Error::Io {
            path: path.to_path_buf(),
            source: e,
        }),
    }
}

/// What a path that is not a regular file is, in words.
fn kind_of(m: &fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = m.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a FIFO (named pipe)"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Refuse `path` (metadata `m`, not a link) unless it is a regular file.
fn regular(path: &Path, m: &fs::Metadata) -> Result<(), Error> {
    if m.is_file() {
        return Ok(());
    }
    Err(Error::Refused {
        path: path.to_path_buf(),
        why: format!(
            "it is {}, not a regular file maarco wrote (maarco replaces nothing else)",
            kind_of(m)
        ),
    })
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

/// The target name of a temporary file maarco makes (`.NAME.XXXXXX.tmp`), if `file` is one.
fn temp_name_of(file: &str) -> Option<&str> {
    let inner = file.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (name, random) = inner.rsplit_once('.')?;
    (random.len() == 6 && random.bytes().all(|b| b.is_ascii_alphanumeric()) && !name.is_empty())
        .then_some(name)
}

/// Remove the temporary files in `dir` of the targets `is_target` accepts that no live
/// process holds (each is locked while it is written): what a killed run left.
fn remove_stale(dir: &Path, is_target: &dyn Fn(&str) -> bool) -> Result<Vec<Stale>, Error> {
    let mut removed = Vec::new();
    for entry in fs::read_dir(dir).map_err(io(dir))? {
        let entry = entry.map_err(io(dir))?;
        let file = entry.file_name();
        let Some(name) = file.to_str().and_then(temp_name_of) else {
            continue;
        };
        if !is_target(name) {
            continue;
        }
        let path = entry.path();
        let Ok(m) = fs::symlink_metadata(&path) else {
            continue;
        };
        if !m.is_file() {
            continue;
        }
        // A live writer holds the lock; only an abandoned file can be locked here.
        let Ok(handle) = File::open(&path) else {
            continue;
        };
        if handle.try_lock().is_err() {
            continue;
        }
        if fs::remove_file(&path).is_ok() {
            removed.push(Stale {
                path,
                bytes: m.len(),
            });
        }
    }
    removed.sort_by(|a, b| a.path.cmp(&b.path));
    Ok(removed)
}

/// A new temporary file `<prefix>XXXXXX.tmp` in `dir`, locked.
fn temp_in(dir: &Path, prefix: &str) -> std::io::Result<NamedTempFile> {
    let file = temp_builder(prefix).tempfile_in(dir)?;
    // Advisory, so a later run can tell a live temporary file from an abandoned one; a
    // file system without locks only loses that distinction.
    let _ = file.as_file().try_lock();
    Ok(file)
}

/// Temporary files named `<prefix>XXXXXX.tmp`, created with the permissions any new file
/// gets (`0o666` less the umask), not the private `0o600` of a temporary file: they
/// become the outputs.
fn temp_builder(prefix: &str) -> tempfile::Builder<'_, 'static> {
    let mut b = tempfile::Builder::new();
    b.prefix(prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(fs::Permissions::from_mode(0o666));
    }
    b
}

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
        let file = temp_in(&self.path, &format!(".{name}."))
            .map_err(|e| write_error(&self.path.join(name), e))?;
        Ok(Pending {
            name: name.to_string(),
            file,
        })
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
            let path = self.path.join(&p.name);
            p.sync().map_err(|e| write_error(&path, e))?;
            if let Some(m) = refuse_link(&path)? {
                regular(&path, &m)?;
                if !self.ours.contains(&p.name) {
                    return Err(Error::UserFile(path));
                }
            }
        }
        let before = self.ours.len();
        self.ours.extend(pending.iter().map(|p| p.name.clone()));
        if self.ours.len() != before {
            self.save_marker()?;
        }
        let mut written = Vec::with_capacity(pending.len());
        for p in pending {
            let path = self.path.join(&p.name);
            if let Err(e) = p.file.persist(&path) {
                // A rename fails only on a broken file system: say what is in place.
                let done: Vec<String> = written
                    .iter()
                    .map(|w: &PathBuf| w.display().to_string())
                    .collect();
                return Err(Error::Write {
                    path,
                    source: e.error,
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
        let mut pending = Pending {
            name: MARKER.to_string(),
            file: temp_in(&self.path, &format!("{MARKER}."))
                .map_err(|e| write_error(&marker, e))?,
        };
        pending
            .write_all(text.as_bytes())
            .and_then(|()| pending.sync())
            .map_err(|e| write_error(&marker, e))?;
        refuse_link(&marker)?;
        pending
            .file
            .persist(&marker)
            .map_err(|e| write_error(&marker, e.error))?;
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
        let mut pending = Pending {
            name: self.name.clone(),
            file: temp_in(&self.parent, &format!(".{}.", self.name))
                .map_err(|e| write_error(&self.path, e))?,
        };
        pending
            .write_all(contents)
            .and_then(|()| pending.sync())
            .map_err(|e| write_error(&self.path, e))?;
        self.replaceable()?;
        pending
            .file
            .persist(&self.path)
            .map_err(|e| write_error(&self.path, e.error))?;
        Ok(stale)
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

#[cfg(test)]
mod tests;
