//! `cargo xtask fmu [--model NAME] [--dev]`: the FMI 3.0 FMUs, `target/fmu/NAME.fmu`
//! (with `--dev`, from the dev profile, `target/fmu/dev/NAME.fmu`), one per vehicle model
//! by default (the list comes from the models' registry through `maarco-fmu models`).
//! Each holds `modelDescription.xml` (written by `maarco-fmu describe NAME` from the
//! model's metadata) and `binaries/<platform>/NAME.<so|dylib|dll>`, the `maarco-fmi`
//! library, which serves every model (the instantiation token says which).
//!
//! And the step of `cargo xtask test` that checks them ([`check`]): the FMUs packed from
//! the dev build, a C importer built (`bindings/fmi/tests/importer.c`, against FMPy's copy
//! of the standard's headers), and the Python tests (`bindings/fmi/tests/test_fmu.py`:
//! FMPy's validation, the six paper cases in both interface types against `maarco
//! paper` and against the independent reference's own run of them
//! (`tests/examples/paper_reference.rs`), derivatives, states, bad calls, the C importer).

use crate::python::{self, Venv};
use crate::{cargo, describe, root, run};
use std::path::{Path, PathBuf};
use std::process::Command;

/// FMI's name of this machine's platform (`binaries/<platform>`), and the library's file
/// name there.
fn platform() -> Result<(String, &'static str), String> {
    use std::env::consts::{ARCH, OS};
    let arch = match ARCH {
        "x86_64" | "aarch64" => ARCH,
        "x86" => "x86",
        a => return Err(format!("no FMI platform name for the architecture {a}")),
    };
    let (os, lib) = match OS {
        "linux" => ("linux", "libmaarco_fmi.so"),
        "macos" => ("darwin", "libmaarco_fmi.dylib"),
        "windows" => ("windows", "maarco_fmi.dll"),
        o => return Err(format!("no FMI platform name for the operating system {o}")),
    };
    Ok((format!("{arch}-{os}"), lib))
}

/// The extension of a shared library here.
fn extension(lib: &str) -> &str {
    lib.rsplit('.').next().unwrap_or("so")
}

/// Run `c` and return its standard output.
fn output(c: &mut Command) -> Result<String, String> {
    let out = c
        .output()
        .map_err(|e| format!("cannot start `{}`: {e}", describe(c)))?;
    if !out.status.success() {
        return Err(format!(
            "`{}` failed ({}): {}",
            describe(c),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    String::from_utf8(out.stdout).map_err(|_| format!("`{}`: not UTF-8", describe(c)))
}

/// Write `bytes` to `path` through a temporary file renamed into place (a reader never
/// sees half an FMU; a link at `path` is replaced, never followed).
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let tmp = path.with_extension(format!("fmu.tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{}: {e}", path.display())
    })
}

/// Build and pack the FMUs of `model` (all by default) from the `dev` or `release`
/// profile; their paths.
pub fn pack(model: Option<&str>, dev: bool) -> Result<Vec<PathBuf>, String> {
    let (profile, profile_dir) = if dev {
        ("dev", "debug")
    } else {
        ("release", "release")
    };
    run(cargo().args(["build", "--profile", profile, "-p", "maarco-fmi"]))?;
    let target = crate::model_change::target_dir(&root());
    let built = target.join(profile_dir);
    let describer = built.join("maarco-fmu");
    let (platform, lib_name) = platform()?;
    let lib = std::fs::read(built.join(lib_name))
        .map_err(|e| format!("{}: {e}", built.join(lib_name).display()))?;
    let all: Vec<String> = output(Command::new(&describer).arg("models"))?
        .lines()
        .map(str::to_string)
        .collect();
    let names: Vec<&String> = match model {
        None => all.iter().collect(),
        Some(m) => match all.iter().find(|n| *n == m) {
            Some(n) => vec![n],
            None => {
                return Err(format!(
                    "--model {m}: no such vehicle model (the models: {})",
                    all.join(", ")
                ));
            }
        },
    };
    let dir = if dev {
        target.join("fmu/dev")
    } else {
        target.join("fmu")
    };
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut written = Vec::new();
    for name in names {
        let xml = output(Command::new(&describer).args(["describe", name]))?;
        let binary = format!("binaries/{platform}/{name}.{}", extension(lib_name));
        let zip =
            crate::zip::archive(&[("modelDescription.xml", xml.as_bytes()), (&binary, &lib)])?;
        let path = dir.join(format!("{name}.fmu"));
        write_atomically(&path, &zip)?;
        eprintln!("{}: {} bytes", path.display(), zip.len());
        written.push(path);
    }
    Ok(written)
}

/// The directory of the installed Python package `name` in `venv`.
fn package_dir(venv: &Venv, name: &str) -> Result<PathBuf, String> {
    let dir = output(venv.python().args([
        "-c",
        &format!("import os, {name}; print(os.path.dirname({name}.__file__))"),
    ]))?;
    Ok(PathBuf::from(dir.trim()))
}

/// `cargo xtask test`'s FMU step: pack from the dev build, build the C importer, run the
/// Python tests (in the xtask's one virtualenv, [`python::venv`]).
pub fn check() -> Result<(), String> {
    let fmus = pack(None, true)?;
    run(cargo().args(["build", "-p", "maarco-cli", "--bin", "maarco"]))?;
    run(cargo().args([
        "build",
        "-p",
        "maarco-tests",
        "--example",
        "paper_reference",
    ]))?;
    let root = root();
    let venv = python::venv(&root)?;
    let target = crate::model_change::target_dir(&root);
    let dir = target.join("fmu/dev");
    let headers = package_dir(&venv, "fmpy")?.join("c-code");
    let importer = dir.join("importer");
    run(Command::new("cc")
        .args([
            "-std=c99",
            "-O1",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
        ])
        .arg("-I")
        .arg(&headers)
        .arg(root.join("bindings/fmi/tests/importer.c"))
        .arg("-o")
        .arg(&importer)
        .args(["-ldl", "-lm"]))?;
    let fmu_list: Vec<String> = fmus.iter().map(|p| p.display().to_string()).collect();
    run(venv
        .python()
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(root.join("bindings/fmi/tests/test_fmu.py"))
        .env("MAARCO_FMUS", fmu_list.join(":"))
        .env("MAARCO_CLI", target.join("debug/maarco"))
        .env(
            "MAARCO_PAPER_REFERENCE",
            target.join("debug/examples/paper_reference"),
        )
        .env("MAARCO_FMU_IMPORTER", &importer)
        .env("MAARCO_FMU_WORK", dir.join("work")))
}
