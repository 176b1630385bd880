//! The one virtualenv for every Python step of the xtask: `target/venv`, its packages
//! from [`REQUIREMENTS`] (versions pinned), installed when the virtualenv is made and
//! again only when that file changes (the virtualenv keeps a copy of the file it was
//! installed from). Steps that need Python call [`Venv::ensure`] and run
//! [`Venv::python`].

use crate::{apt_install, describe, root, run};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The requirements file, relative to the workspace root.
pub const REQUIREMENTS: &str = "xtask/python-requirements.txt";

/// A virtualenv with the requirements installed.
pub struct Venv {
    dir: PathBuf,
}

impl Venv {
    /// The virtualenv under the target directory, made or updated as needed.
    pub fn ensure() -> Result<Venv, String> {
        let root = root();
        let dir = crate::model_change::target_dir(&root).join("venv");
        let venv = Venv { dir };
        let wanted = root.join(REQUIREMENTS);
        let wanted_text =
            std::fs::read_to_string(&wanted).map_err(|e| format!("{}: {e}", wanted.display()))?;
        let stamp = venv.dir.join("installed-requirements.txt");
        if !venv.python().exists() {
            venv.create()?;
        }
        if std::fs::read_to_string(&stamp).ok().as_deref() != Some(wanted_text.as_str()) {
            run(Command::new(venv.python())
                .args([
                    "-m",
                    "pip",
                    "install",
                    "--quiet",
                    "--disable-pip-version-check",
                    "-r",
                ])
                .arg(&wanted))?;
            std::fs::write(&stamp, &wanted_text)
                .map_err(|e| format!("{}: {e}", stamp.display()))?;
        }
        Ok(venv)
    }

    /// `python3 -m venv`, installing Debian's `python3-venv` first if it is missing.
    fn create(&self) -> Result<(), String> {
        let make = |dir: &Path| {
            let mut c = Command::new("python3");
            c.args(["-m", "venv", "--clear"]).arg(dir);
            c
        };
        let mut c = make(&self.dir);
        eprintln!("$ {}", describe(&c));
        let ok = c.status().map(|s| s.success()).unwrap_or(false);
        if ok {
            return Ok(());
        }
        apt_install("python3-venv", "the Python tests need a virtualenv")?;
        run(&mut make(&self.dir)).map_err(|e| {
            format!("{e}: Python 3 with its venv module is needed (Debian: `apt-get install python3-venv`)")
        })
    }

    /// Its interpreter.
    pub fn python(&self) -> PathBuf {
        self.dir.join("bin/python")
    }

    /// The directory of an installed package's files (`import NAME; NAME.__file__`).
    pub fn package_dir(&self, name: &str) -> Result<PathBuf, String> {
        let out = Command::new(self.python())
            .args([
                "-c",
                &format!("import os, {name}; print(os.path.dirname({name}.__file__))"),
            ])
            .output()
            .map_err(|e| format!("{}: {e}", self.python().display()))?;
        if !out.status.success() {
            return Err(format!(
                "the virtualenv has no package {name}: {}",
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        Ok(PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()))
    }
}
