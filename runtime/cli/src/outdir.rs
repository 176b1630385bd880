//! Output directories that never clobber user files, never follow a link, and never show a
//! half-written file.
//!
//! A directory maarco writes into holds a marker file [`MARKER`] listing the files maarco
//! wrote there. maarco writes into an existing directory only if it has the marker, is
//! empty, or with `--force`; and it never replaces a file that the marker does not list (a
//! user's file), not even with `--force`. A symbolic link where maarco would write (the
//! directory itself, the marker, an output file; dangling or not) is refused, naming it.
//!
//! While a run holds an [`OutDir`] it holds an exclusive lock on the directory (the
//! operating system's advisory lock on the directory itself, `File::lock`: no lock file),
//! so runs into one directory are serialised and the marker is read and merged under the
//! lock, never lost. Every file is written to a temporary file in the directory and
//! renamed into place ([`OutDir::commit`]): a reader sees the old file or the new one,
//! and a run that dies leaves the old one (and its temporary file, `.NAME.XXXXXX.tmp`,
//! with what it had written). All targets are checked before anything is written.

use crate::Error;
use std::collections::BTreeSet;
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;
use tempfile::NamedTempFile;

/// Name of the marker file.
pub const MARKER: &str = ".maarco-output";

/// The longest output file name maarco writes, in bytes: with the temporary file's
/// prefix and suffix it stays within the 255 bytes of common file systems.
pub const MAX_FILE_NAME: usize = 200;

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A file being written into an [`OutDir`]: a temporary file in the directory, put in
/// place by [`OutDir::commit`] (dropped without it, it is removed).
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
}

impl Write for Pending {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// An output directory, locked and checked for writing.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
    ours: BTreeSet<String>,
    /// Held for the life of the value: the directory's exclusive lock.
    _lock: File,
}

/// A file name maarco may write: a plain name, not too long, no separators.
pub fn check_file_name(name: &str) -> Result<(), String> {
    if name.is_empty() || name == "." || name == ".." {
        return Err(format!("`{name}` is not a file name"));
    }
    if name.contains(['/', '\\', '\0']) {
        return Err(format!("`{name}` is not a plain file name"));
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

/// `path` if it is a symbolic link (dangling or not).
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

impl OutDir {
    /// Lock and check (creating it if need be) `dir` for writing the files `targets`
    /// (names inside `dir`). When another maarco run holds the directory, say so through
    /// `waiting` and wait for it, polling `interrupted` (true ends the wait with
    /// [`Error::Interrupted`]). Nothing is written here.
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

        // Under the lock: what the marker says is what every earlier run left.
        let marker = dir.join(MARKER);
        let ours: BTreeSet<String> = match refuse_link(&marker)? {
            Some(m) if m.is_file() => {
                let text = fs::read_to_string(&marker).map_err(io(&marker))?;
                text.lines()
                    .skip(1)
                    .filter(|l| check_file_name(l).is_ok())
                    .map(str::to_string)
                    .collect()
            }
            Some(_) => {
                return Err(Error::message(format!(
                    "{}: the marker is not a regular file",
                    marker.display()
                )));
            }
            None if force || is_empty(dir)? => BTreeSet::new(),
            None => return Err(Error::NotOurs(dir.to_path_buf())),
        };
        for t in targets {
            let p = dir.join(t);
            match refuse_link(&p)? {
                Some(m) if m.is_dir() => {
                    return Err(Error::message(format!(
                        "refusing to write {}: it is a directory",
                        p.display()
                    )));
                }
                Some(_) if !ours.contains(t) => return Err(Error::UserFile(p)),
                _ => {}
            }
        }
        // Writable? A temporary file says so (and is removed again).
        tempfile::Builder::new()
            .prefix(".maarco-probe.")
            .tempfile_in(dir)
            .map_err(|source| Error::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        Ok(OutDir {
            path: dir.to_path_buf(),
            ours,
            _lock: lock,
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Start writing `name`: a temporary file in the directory.
    pub fn stream(&self, name: &str) -> Result<Pending, Error> {
        check_file_name(name).map_err(Error::message)?;
        let file = temp_builder(&format!(".{name}."))
            .tempfile_in(&self.path)
            .map_err(io(&self.path))?;
        Ok(Pending {
            name: name.to_string(),
            file,
        })
    }

    /// Put `pending` in place: recorded in the marker first (so no file of ours is ever
    /// unlisted), then renamed over the old one (a rename replaces a link itself, never
    /// what it points to; the check in [`OutDir::open`] refused links anyway).
    pub fn commit(&mut self, pending: Pending) -> Result<PathBuf, Error> {
        let p = self.path.join(&pending.name);
        if let Some(m) = refuse_link(&p)?
            && (m.is_dir() || !self.ours.contains(&pending.name))
        {
            return Err(Error::UserFile(p));
        }
        if self.ours.insert(pending.name.clone()) {
            self.save_marker()?;
        }
        pending.file.persist(&p).map_err(|e| Error::Io {
            path: p.clone(),
            source: e.error,
        })?;
        Ok(p)
    }

    /// Write `name` whole: [`OutDir::stream`], the contents, [`OutDir::commit`].
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<PathBuf, Error> {
        let mut pending = self.stream(name)?;
        let path = self.path.join(name);
        pending.write_all(contents).map_err(io(&path))?;
        self.commit(pending)
    }

    fn save_marker(&self) -> Result<(), Error> {
        let marker = self.path.join(MARKER);
        let mut pending = temp_builder(&format!("{MARKER}."))
            .tempfile_in(&self.path)
            .map_err(io(&self.path))?;
        let mut w = BufWriter::new(&mut pending);
        let mut text = String::from("# written by maarco; files it owns here:\n");
        for f in &self.ours {
            text.push_str(f);
            text.push('\n');
        }
        w.write_all(text.as_bytes())
            .and_then(|()| w.flush())
            .map_err(io(&marker))?;
        drop(w);
        refuse_link(&marker)?;
        pending.persist(&marker).map_err(|e| Error::Io {
            path: marker.clone(),
            source: e.error,
        })?;
        Ok(())
    }
}

/// Write one file `path` whole, as a command's `--out FILE` asks: to a temporary file
/// beside it (`.NAME.XXXXXX.tmp`), renamed into place, so a reader sees the old file or
/// the new one. An existing regular file is replaced; a symbolic link (dangling too) or a
/// directory at `path`, or a link as its folder, is refused: nothing is written through a
/// link.
pub fn write_file(path: &Path, contents: &[u8]) -> Result<PathBuf, Error> {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| Error::message(format!("{}: not a file name", path.display())))?;
    check_file_name(name).map_err(|e| Error::message(format!("{}: {e}", path.display())))?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match refuse_link(&parent)? {
        Some(m) if m.is_dir() => {}
        Some(_) => return Err(Error::NotADirectory(parent)),
        None => {
            return Err(Error::Io {
                path: parent,
                source: std::io::Error::from(std::io::ErrorKind::NotFound),
            });
        }
    }
    if let Some(m) = refuse_link(path)?
        && m.is_dir()
    {
        return Err(Error::message(format!(
            "{}: is a directory, not a file to write",
            path.display()
        )));
    }
    let mut pending = temp_builder(&format!(".{name}."))
        .tempfile_in(&parent)
        .map_err(io(&parent))?;
    pending
        .write_all(contents)
        .and_then(|()| pending.flush())
        .map_err(io(path))?;
    // Checked again just before the rename (which replaces a link itself, never its target).
    refuse_link(path)?;
    pending.persist(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        source: e.error,
    })?;
    Ok(path.to_path_buf())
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
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("maarco-outdir-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        d
    }

    fn open(d: &Path, force: bool, targets: &[&str]) -> Result<OutDir, Error> {
        let t: Vec<String> = targets.iter().map(|s| s.to_string()).collect();
        OutDir::open(d, force, &t, &|| false, &mut |_| {})
    }

    #[test]
    fn creates_marks_and_reuses() {
        let d = tmp("new");
        let mut o = open(&d, false, &["a.csv"]).unwrap();
        assert!(!d.join(MARKER).exists(), "nothing written before a commit");
        o.write("a.csv", b"1").unwrap();
        drop(o);
        assert!(d.join(MARKER).is_file());
        // Second run into our own directory is fine and replaces our file.
        let mut o = open(&d, false, &["a.csv"]).unwrap();
        o.write("a.csv", b"2").unwrap();
        assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"2");
        drop(o);
        // A user file in our directory is never replaced.
        fs::write(d.join("notes.csv"), b"mine").unwrap();
        let e = open(&d, true, &["notes.csv"]).unwrap_err();
        assert!(
            e.to_string().contains("notes.csv") && e.to_string().contains("not written by maarco"),
            "{e}"
        );
        // No temporary file is left behind.
        let names: Vec<String> = fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn foreign_directory_needs_force() {
        let d = tmp("foreign");
        fs::create_dir_all(&d).unwrap();
        fs::write(d.join("a.csv"), b"user").unwrap();
        let e = open(&d, false, &["b.csv"]).unwrap_err();
        assert!(e.to_string().contains("--force"), "{e}");
        assert!(!d.join(MARKER).exists());
        let e = open(&d, true, &["a.csv"]).unwrap_err();
        assert!(matches!(e, Error::UserFile(_)));
        assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"user");
        let mut o = open(&d, true, &["b.csv"]).unwrap();
        o.write("b.csv", b"x").unwrap();
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn links_are_refused_by_name() {
        let d = tmp("links");
        fs::create_dir_all(&d).unwrap();
        let outside = tmp("links-outside");
        fs::create_dir_all(&outside).unwrap();
        fs::write(outside.join("thesis.csv"), b"precious").unwrap();
        let mut o = open(&d, false, &["a.csv"]).unwrap();
        o.write("a.csv", b"1").unwrap();
        drop(o);
        fs::remove_file(d.join("a.csv")).unwrap();
        std::os::unix::fs::symlink(outside.join("thesis.csv"), d.join("a.csv")).unwrap();
        let e = open(&d, false, &["a.csv"]).unwrap_err();
        assert!(
            matches!(&e, Error::Symlink(p) if p.ends_with("a.csv")),
            "{e}"
        );
        fs::remove_file(d.join("a.csv")).unwrap();
        std::os::unix::fs::symlink(outside.join("nothing.csv"), d.join("a.csv")).unwrap();
        let e = open(&d, false, &["a.csv"]).unwrap_err();
        assert!(e.to_string().contains("symbolic link"), "{e}");
        assert_eq!(fs::read(outside.join("thesis.csv")).unwrap(), b"precious");
        assert!(!outside.join("nothing.csv").exists());
        let link = tmp("links-dir");
        std::os::unix::fs::symlink(&d, &link).unwrap();
        let e = open(&link, false, &["b.csv"]).unwrap_err();
        assert!(matches!(&e, Error::Symlink(_)), "{e}");
        for p in [&d, &outside] {
            fs::remove_dir_all(p).unwrap();
        }
        fs::remove_file(&link).unwrap();
    }

    #[test]
    fn a_second_holder_waits_and_the_marker_is_merged() {
        let d = tmp("lock");
        let mut first = open(&d, false, &["a.csv"]).unwrap();
        let waited = std::sync::atomic::AtomicBool::new(false);
        std::thread::scope(|s| {
            let second = s.spawn(|| {
                let t = vec!["b.csv".to_string()];
                let mut o = OutDir::open(&d, false, &t, &|| false, &mut |_| {
                    waited.store(true, std::sync::atomic::Ordering::SeqCst)
                })
                .unwrap();
                o.write("b.csv", b"b").unwrap();
            });
            while !waited.load(std::sync::atomic::Ordering::SeqCst) {
                std::thread::sleep(Duration::from_millis(5));
            }
            first.write("a.csv", b"a").unwrap();
            drop(first);
            second.join().unwrap();
        });
        let marker = fs::read_to_string(d.join(MARKER)).unwrap();
        assert!(
            marker.contains("a.csv\n") && marker.contains("b.csv\n"),
            "{marker}"
        );
        // Interrupted while waiting: refused, nothing written.
        let _held = open(&d, false, &["c.csv"]).unwrap();
        let t = vec!["c.csv".to_string()];
        let e = OutDir::open(&d, false, &t, &|| true, &mut |_| {}).unwrap_err();
        assert!(matches!(e, Error::Interrupted(_)), "{e}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn names_are_checked() {
        assert!(check_file_name("a.csv").is_ok());
        for bad in ["", "..", "a/b.csv", &"x".repeat(300)] {
            assert!(check_file_name(bad).is_err(), "{bad}");
        }
    }
}
