//! Files written beside their target and renamed into place, and the checks of what a
//! path maarco writes may be: what the output folder ([`super::folder`]) and the single
//! `--out FILE` ([`super::file`]) share.
//!
//! Every file is written to a temporary file beside it (`.NAME.XXXXXX.tmp`, held under an
//! advisory lock while it is written: [`Pending`]), synced to disk and then renamed into
//! place, so a reader sees the old file or the new one. A run that dies (SIGKILL) leaves
//! its temporary files; the next run to the same place removes those no live process
//! holds and says so ([`Stale`]). A path maarco would replace must be a regular file (a
//! FIFO, a device node, a socket or a directory is refused, naming it), and a symbolic
//! link where maarco writes is refused, dangling or not.

use crate::Error;
use std::fmt;
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;

/// The longest output file name maarco writes, in bytes: with the temporary file's
/// prefix and suffix it stays within the 255 bytes of common file systems.
pub const MAX_FILE_NAME: usize = 200;

pub(super) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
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
/// put in place by [`super::OutDir::commit_all`] or [`super::OutFile::write`] (dropped
/// without that,
/// it is removed).
pub struct Pending {
    name: String,
    file: NamedTempFile,
}

impl Pending {
    /// A new temporary file for `name` in `dir`, named `<prefix>XXXXXX.tmp`.
    pub(super) fn new(dir: &Path, name: &str, prefix: &str) -> std::io::Result<Pending> {
        Ok(Pending {
            name: name.to_string(),
            file: temp_in(dir, prefix)?,
        })
    }

    /// Rename it to `path`: in place (a rename replaces a link itself, never what it
    /// points to).
    pub(super) fn persist(self, path: &Path) -> std::io::Result<()> {
        self.file.persist(path).map(drop).map_err(|e| e.error)
    }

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
    pub(super) fn sync(&mut self) -> std::io::Result<()> {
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
pub(super) fn refuse_link(path: &Path) -> Result<Option<fs::Metadata>, Error> {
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
pub(super) fn regular(path: &Path, m: &fs::Metadata) -> Result<(), Error> {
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

/// The target name of a temporary file maarco makes (`.NAME.XXXXXX.tmp`), if `file` is one.
pub(super) fn temp_name_of(file: &str) -> Option<&str> {
    let inner = file.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (name, random) = inner.rsplit_once('.')?;
    (random.len() == 6 && random.bytes().all(|b| b.is_ascii_alphanumeric()) && !name.is_empty())
        .then_some(name)
}

/// Remove the temporary files in `dir` of the targets `is_target` accepts that no live
/// process holds (each is locked while it is written): what a killed run left.
pub(super) fn remove_stale(
    dir: &Path,
    is_target: &dyn Fn(&str) -> bool,
) -> Result<Vec<Stale>, Error> {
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
pub(super) fn temp_in(dir: &Path, prefix: &str) -> std::io::Result<NamedTempFile> {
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
