//! Output directories that never clobber user files.
//!
//! A directory maarco creates gets a marker file [`MARKER`] listing the files maarco wrote
//! into it. maarco writes into an existing directory only if it has the marker, or with
//! `--force`; and it never replaces a file that the marker does not list (a user's file),
//! not even with `--force`. All targets are checked before anything is written.

use crate::Error;
use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// Name of the marker file.
pub const MARKER: &str = ".maarco-output";

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// An output directory ready for writing.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
    ours: BTreeSet<String>,
}

impl OutDir {
    /// Check (and create) `dir` for writing the files `targets` (names inside `dir`).
    pub fn prepare(dir: &Path, force: bool, targets: &[String]) -> Result<OutDir, Error> {
        let marker = dir.join(MARKER);
        let ours: BTreeSet<String> = if !dir.exists() {
            fs::create_dir_all(dir).map_err(io(dir))?;
            BTreeSet::new()
        } else if !dir.is_dir() {
            return Err(Error::NotADirectory(dir.to_path_buf()));
        } else if marker.is_file() {
            let text = fs::read_to_string(&marker).map_err(io(&marker))?;
            text.lines().skip(1).map(str::to_string).collect()
        } else if force {
            BTreeSet::new()
        } else {
            return Err(Error::NotOurs(dir.to_path_buf()));
        };
        for t in targets {
            let p = dir.join(t);
            if p.exists() && !ours.contains(t) {
                return Err(Error::UserFile(p));
            }
        }
        let d = OutDir {
            path: dir.to_path_buf(),
            ours,
        };
        d.save_marker()?;
        Ok(d)
    }

    fn save_marker(&self) -> Result<(), Error> {
        let mut s = String::from("# written by maarco; files it owns here:\n");
        for f in &self.ours {
            s.push_str(f);
            s.push('\n');
        }
        let m = self.path.join(MARKER);
        fs::write(&m, s).map_err(io(&m))
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Create `name` for writing as a stream (recorded in the marker first, like
    /// [`OutDir::write`]).
    pub fn create(&mut self, name: &str) -> Result<(PathBuf, fs::File), Error> {
        let p = self.path.join(name);
        if p.exists() && !self.ours.contains(name) {
            return Err(Error::UserFile(p));
        }
        if self.ours.insert(name.to_string()) {
            self.save_marker()?;
        }
        let f = fs::File::create(&p).map_err(io(&p))?;
        Ok((p, f))
    }

    /// Write `name` (recorded in the marker first, so a crash never leaves an unlisted file).
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<PathBuf, Error> {
        let p = self.path.join(name);
        if p.exists() && !self.ours.contains(name) {
            return Err(Error::UserFile(p));
        }
        if self.ours.insert(name.to_string()) {
            self.save_marker()?;
        }
        fs::write(&p, contents).map_err(io(&p))?;
        Ok(p)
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

    #[test]
    fn creates_marks_and_reuses() {
        let d = tmp("new");
        let mut o = OutDir::prepare(&d, false, &["a.csv".into()]).unwrap();
        o.write("a.csv", b"1").unwrap();
        assert!(d.join(MARKER).is_file());
        // Second run into our own directory is fine and overwrites our file.
        let mut o = OutDir::prepare(&d, false, &["a.csv".into()]).unwrap();
        o.write("a.csv", b"2").unwrap();
        assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"2");
        // A user file in our directory is never replaced.
        fs::write(d.join("notes.csv"), b"mine").unwrap();
        let e = OutDir::prepare(&d, true, &["notes.csv".into()]).unwrap_err();
        assert!(
            e.to_string().contains("notes.csv") && e.to_string().contains("not written by maarco"),
            "{e}"
        );
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn foreign_directory_needs_force() {
        let d = tmp("foreign");
        fs::create_dir_all(&d).unwrap();
        fs::write(d.join("a.csv"), b"user").unwrap();
        let e = OutDir::prepare(&d, false, &["b.csv".into()]).unwrap_err();
        assert!(e.to_string().contains("--force"), "{e}");
        assert!(!d.join(MARKER).exists());
        let e = OutDir::prepare(&d, true, &["a.csv".into()]).unwrap_err();
        assert!(matches!(e, Error::UserFile(_)));
        assert_eq!(fs::read(d.join("a.csv")).unwrap(), b"user");
        let mut o = OutDir::prepare(&d, true, &["b.csv".into()]).unwrap();
        o.write("b.csv", b"x").unwrap();
        fs::remove_dir_all(&d).unwrap();
    }
}
