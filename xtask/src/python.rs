//! The one Python virtualenv every Python step of the xtask uses (the `maarco` package's
//! tests and example, FMPy for the FMUs): `target/python-venv`, made with the machine's
//! `python3` (or `$PYTHON`), its packages from one pinned requirements file,
//! [`REQUIREMENTS`]. Made once and reused while the requirements and the interpreter are
//! unchanged (a stamp in the virtualenv records both); a change reinstalls.

use crate::model_change::target_dir;
use crate::run;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The requirements file, relative to the workspace root: every package any Python step
/// needs, pinned.
pub const REQUIREMENTS: &str = "xtask/python-requirements.txt";

/// The stamp file in the virtualenv: the interpreter's version and the requirements text
/// it was made from.
const STAMP: &str = ".maarco-requirements";

/// A virtualenv ready to use.
pub struct Venv {
    dir: PathBuf,
}

impl Venv {
    /// A program of its `bin/` (`python`, `pip`, `pytest`), to run.
    pub fn command(&self, program: &str) -> Command {
        let bin = self.dir.join("bin");
        let mut c = Command::new(bin.join(program));
        // Its programs first on the PATH: the build backend runs `maturin` by name.
        let path = std::env::var_os("PATH").unwrap_or_default();
        let mut paths = vec![bin];
        paths.extend(std::env::split_paths(&path));
        if let Ok(joined) = std::env::join_paths(paths) {
            c.env("PATH", joined);
        }
        c.env("VIRTUAL_ENV", &self.dir);
        c
    }

    /// Its `python`.
    pub fn python(&self) -> Command {
        self.command("python")
    }
}

/// The interpreter that makes the virtualenv.
fn base_python() -> String {
    std::env::var("PYTHON").unwrap_or_else(|_| "python3".into())
}

/// What `program` prints for `--version`, or an error saying it is missing.
fn version(program: &str) -> Result<String, String> {
    let out = Command::new(program)
        .arg("--version")
        .output()
        .map_err(|e| {
            format!(
                "cannot run `{program} --version`: {e} (install Python 3.9 or later, or set PYTHON)"
            )
        })?;
    Ok(format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout).trim(),
        String::from_utf8_lossy(&out.stderr).trim()
    ))
}

/// The virtualenv of the workspace at `root`, made or brought up to date.
pub fn venv(root: &Path) -> Result<Venv, String> {
    let dir = target_dir(root).join("python-venv");
    let requirements = root.join(REQUIREMENTS);
    let wanted = std::fs::read_to_string(&requirements)
        .map_err(|e| format!("{}: {e}", requirements.display()))?;
    let python = base_python();
    let stamp = format!("{}\n{wanted}", version(&python)?);
    let venv = Venv { dir };
    let stamp_path = venv.dir.join(STAMP);
    if std::fs::read_to_string(&stamp_path).ok().as_deref() == Some(stamp.as_str())
        && venv.dir.join("bin/python").exists()
    {
        eprintln!(
            "python: reusing {} (requirements unchanged)",
            venv.dir.display()
        );
        return Ok(venv);
    }
    if !venv.dir.join("bin/python").exists() {
        let mut c = Command::new(&python);
        c.args(["-m", "venv"]).arg(&venv.dir);
        if let Err(e) = run(&mut c) {
            // Debian's python3 keeps `venv` in a package of its own.
            crate::apt_install("python3-venv", "the virtualenv needs it")?;
            let _ = std::fs::remove_dir_all(&venv.dir);
            run(&mut c).map_err(|again| format!("{e}; after installing python3-venv: {again}"))?;
        }
    }
    let mut pip = venv.python();
    pip.args([
        "-m",
        "pip",
        "install",
        "--disable-pip-version-check",
        "--quiet",
        "-r",
    ])
    .arg(&requirements);
    run(&mut pip)?;
    std::fs::write(&stamp_path, stamp).map_err(|e| format!("{}: {e}", stamp_path.display()))?;
    Ok(venv)
}

/// Build and install the `maarco` package (`bindings/python`) into `venv` with pip, as a
/// user does (`pip install ./bindings/python`), but without build isolation (maturin
/// comes from the requirements) and in the `dev` profile with the workspace's target
/// directory, so the crates `cargo test` built are reused (a release build compiles
/// every dependency again; `cargo xtask test` tests the package, it does not time it).
/// `env` is passed to the build (the clippy wrapper that lints the workspace's crates).
pub fn install_package(root: &Path, venv: &Venv, env: &[(String, String)]) -> Result<(), String> {
    let mut c = venv.python();
    c.current_dir(root)
        .args([
            "-m",
            "pip",
            "install",
            "--disable-pip-version-check",
            "--quiet",
            "--no-build-isolation",
            "--no-deps",
            "--force-reinstall",
            "./bindings/python",
        ])
        .env("MATURIN_PEP517_ARGS", "--profile dev")
        .env("CARGO_TARGET_DIR", target_dir(root));
    for (k, v) in env {
        c.env(k, v);
    }
    run(&mut c)
}
