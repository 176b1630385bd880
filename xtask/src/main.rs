//! `cargo xtask`: the project's automation, in the rust-analyzer style.
//!
//! - `cargo xtask regenerate [--check]`: run the generator (Symbolica) to
//!   rewrite `generated/` and the equation snapshots, then the C library's header
//!   (`bindings/c/include/maarco.h`, by its own program), or, with `--check`, write
//!   nothing and fail naming every stale file.
//! - `cargo xtask check-deps`: the crate graph (`cargo metadata`) against the invariants
//!   of ARCHITECTURE.md; fails naming every forbidden dependency chain ([`deps`]); then
//!   the generator's modules: layers, no cycles, no function over 120 lines ([`layers`]);
//!   and no function over 120 lines in the runtime crates, the bindings and the xtask
//!   either ([`layers::LENGTH_CHECKED`]).
//! - `cargo xtask test`: every check CI runs (README's test command): the crate graph,
//!   formatting, docs, all tests, each crate linted by clippy as it builds (the
//!   generator's serially: Symbolica allows one thread), the browser test, `regenerate
//!   --check` and the model-change check; at the end a table of the time each step took. Installs `m4` (needed to build GMP) and
//!   `chromium` (the browser test) when missing.
//!   The Python package (`bindings/python`) is built into the one virtualenv of the xtask
//!   ([`python`]) and its pytest suite and example run, with the CLI's Python checks
//!   (`runtime/cli/tests/python`: a run's CSV read by NumPy and pandas, a sweep's Parquet
//!   files by pyarrow).
//! - `cargo xtask model-change-check`: `docs/writing-a-model.md` run in a scratch copy of
//!   the workspace (its commands, its one edit of the model file, which adds a parameter
//!   and an input), and the change checked to reach `maarco models`, `maarco eval` and
//!   `maarco simulate` with nothing else edited ([`model_change`], [`tutorial`]).
//! - `cargo xtask vendored-check`: `generated/` copied out of the workspace builds there with
//!   `std` and with `libm` ([`vendored`]; part of `test`).
//! - `cargo xtask fmu [--model NAME] [--dev]`: the FMI 3.0 FMUs, `target/fmu/NAME.fmu`,
//!   one per vehicle model by default ([`fmu`]).
//! - `cargo xtask browser-test`: what `test` runs ([`browser::ci`]): a `maarco paper` and a
//!   `maarco simulate` report in headless Chromium, and a faulty copy that must fail.
//!   `cargo xtask browser-test [--out DIR] PAGE_DIR`: the page `PAGE_DIR/index.html`;
//!   pictures to `DIR` (default `target/browser-test/shots/page`).
//!
//! The xtask itself never links Symbolica: it runs the generator as a separate
//! process, so `cargo build` of the workspace never compiles it.

mod browser;
mod deps;
mod fmu;
mod json;
mod layers;
mod model_change;
mod python;
mod reach;
mod steps;
mod tutorial;
mod vendored;
mod zip;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::sync::OnceLock;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn run(cmd: &mut Command) -> Result<(), String> {
    eprintln!("$ {}", describe(cmd));
    let status = cmd
        .status()
        .map_err(|e| format!("cannot start `{}`: {e}", describe(cmd)))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{}` failed ({status})", describe(cmd)))
    }
}

fn describe(cmd: &Command) -> String {
    let mut s = cmd.get_program().to_string_lossy().to_string();
    for a in cmd.get_args() {
        s.push(' ');
        s.push_str(&a.to_string_lossy());
    }
    s
}

/// Clippy's driver, once [`lint_every_build`] chose it: every [`cargo`] from then on
/// compiles the workspace crates with it.
static CLIPPY_DRIVER: OnceLock<PathBuf> = OnceLock::new();

/// The Python package's crate: a PyO3 extension module that maturin builds (pip install),
/// not `cargo test` (its library links against the interpreter only inside Python).
const PYTHON_CRATE: &str = "maarco-python";

/// The environment [`cargo`] adds for the clippy wrapper, for builds that other tools
/// start (maturin, through pip).
fn lint_env() -> Vec<(String, String)> {
    let c = cargo();
    c.get_envs()
        .filter(|(k, _)| *k == "RUSTC_WORKSPACE_WRAPPER" || *k == "CLIPPY_ARGS")
        .filter_map(|(k, v)| Some((k.to_str()?.to_string(), v?.to_str()?.to_string())))
        .collect()
}

fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(root());
    c.env("SYMBOLICA_HIDE_BANNER", "1");
    if let Some(driver) = CLIPPY_DRIVER.get() {
        c.env("RUSTC_WORKSPACE_WRAPPER", driver).env(
            "CLIPPY_ARGS",
            "-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__",
        );
    }
    c
}

/// From now on every [`cargo`] builds with clippy as the workspace crates' compiler and
/// warnings denied: a build that lints as it compiles (`cargo clippy` sets the same two
/// variables, in check mode only). So `cargo xtask test` lints and tests in one build
/// instead of checking every crate once more; dependencies compile as in any build. The
/// wrapper is part of the workspace crates' fingerprints, hence all builds or none.
fn lint_every_build() -> Result<(), String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(&rustc)
        .args(["--print", "sysroot"])
        .output()
        .map_err(|e| format!("cannot run `{rustc} --print sysroot`: {e}"))?;
    let sysroot = String::from_utf8_lossy(&out.stdout).trim().to_string();
    let driver = Path::new(&sysroot).join("bin/clippy-driver");
    if !driver.exists() {
        return Err(format!(
            "{} is missing: install clippy (`rustup component add clippy`)",
            driver.display()
        ));
    }
    let _ = CLIPPY_DRIVER.set(driver);
    Ok(())
}

fn have(program: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {program}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// The shell command that installs Debian package `pkg` with apt-get (through sudo when
/// not root), if apt-get exists.
fn apt_command(pkg: &str) -> Option<Command> {
    if !have("apt-get") {
        return None;
    }
    let root = String::from_utf8_lossy(
        &Command::new("id")
            .arg("-u")
            .output()
            .map(|o| o.stdout)
            .unwrap_or_default(),
    )
    .trim()
        == "0";
    let sudo = if root || !have("sudo") { "" } else { "sudo " };
    let mut c = Command::new("sh");
    c.args([
        "-c",
        // Waiting for the dpkg lock: another install of this run may hold it (Chromium's
        // runs in the background).
        &format!(
            "{sudo}apt-get -o DPkg::Lock::Timeout=600 update -qq && \
             {sudo}apt-get -o DPkg::Lock::Timeout=600 install -y -qq {pkg}"
        ),
    ]);
    Some(c)
}

/// Install Debian package `pkg` with apt-get, if apt-get exists.
fn apt_install(pkg: &str, why: &str) -> Result<(), String> {
    if let Some(mut c) = apt_command(pkg) {
        eprintln!("{pkg} is missing ({why}): installing it with apt-get");
        run(&mut c)?;
    }
    Ok(())
}

/// GMP's build needs m4; install it with apt-get where we can, else say so.
fn ensure_m4() -> Result<(), String> {
    if !have("m4") {
        apt_install("m4", "GMP's build needs it")?;
    }
    if have("m4") {
        return Ok(());
    }
    Err("m4 is missing: install it (Debian/Ubuntu: `apt-get install m4`); building GMP for Symbolica needs it".into())
}

/// The browser test needs Chromium; install Debian's package where we can, else say so.
fn ensure_chromium() -> Result<browser::Chromium, String> {
    if browser::Chromium::find().is_none() {
        apt_install("chromium", "the browser test needs it")?;
    }
    browser::Chromium::find().ok_or_else(|| {
        "chromium is missing: install it (Debian: `apt-get install chromium`); the browser test needs it".into()
    })
}

fn browser_test(args: &[&str]) -> Result<(), String> {
    let chromium = ensure_chromium()?;
    match args {
        [] => browser::ci(&chromium, &root()),
        ["--out", out, dir] => {
            browser::browser_test(&chromium, Path::new(dir), Path::new(out), true)
        }
        [dir] => browser::browser_test(
            &chromium,
            Path::new(dir),
            &root().join("target/browser-test/shots/page"),
            true,
        ),
        _ => Err(USAGE.into()),
    }
}

const USAGE: &str = "usage: cargo xtask regenerate [--check] | cargo xtask check-deps | cargo xtask test | \
cargo xtask model-change-check | cargo xtask vendored-check | cargo xtask browser-test [[--out DIR] PAGE_DIR] | \
cargo xtask fmu [--model NAME] [--dev]";

/// `cargo xtask fmu [--model NAME] [--dev]`.
fn fmu_command(args: &[&str]) -> Result<(), String> {
    let (mut model, mut dev) = (None, false);
    let mut rest = args.iter();
    while let Some(a) = rest.next() {
        match *a {
            "--model" => model = Some(*rest.next().ok_or("--model needs a model name")?),
            "--dev" => dev = true,
            other => {
                return Err(format!(
                    "cargo xtask fmu: unknown argument `{other}`\n{USAGE}"
                ));
            }
        }
    }
    fmu::pack(model, dev).map(|_| ())
}

/// The generator's own target directory (`generator/` below the workspace's): only the
/// generator and Symbolica build there, so `cargo xtask test` can build them beside the
/// rest of the workspace (cargo locks a target directory per build).
fn generator_target() -> PathBuf {
    model_change::target_dir(&root()).join("generator")
}

/// `c` building into [`generator_target`].
fn generator_cargo(mut c: Command) -> Command {
    c.env("CARGO_TARGET_DIR", generator_target());
    c
}

/// Symbolica without a licence key allows one thread per user on the whole machine and
/// aborts a second process: every step that runs Symbolica holds this machine-wide lock
/// (`flock(2)` on a file in the temporary directory, the lock `flock(1)` takes, so a
/// hand-run `flock /tmp/maarco-symbolica.lock cargo test -p maarco-generator` waits too).
/// Building is not running: builds never take it.
pub fn symbolica_lock() -> Result<std::fs::File, String> {
    let path = std::env::temp_dir().join("maarco-symbolica.lock");
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            eprintln!(
                "waiting for another Symbolica process to finish (lock {})",
                path.display()
            );
            file.lock()
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        Err(std::fs::TryLockError::Error(e)) => {
            return Err(format!("{}: {e}", path.display()));
        }
    }
    Ok(file)
}

/// Run the generator, built in [`generator_target`] (in `test`: linted, so the build for
/// its tests is reused).
fn regenerate(check: bool) -> Result<(), String> {
    ensure_m4()?;
    let profile = generator_profile();
    // Built before the lock is taken: a first build of Symbolica takes minutes, and the
    // lock is for running it (other worktrees' generators wait on it).
    run(generator_cargo(cargo()).args([
        "build",
        "--quiet",
        "--profile",
        profile,
        "-p",
        "maarco-generator",
        "--bin",
        "maarco-generate",
    ]))?;
    let mut c = Command::new(generator_target().join(profile).join("maarco-generate"));
    c.arg("--root").arg(root());
    if check {
        c.arg("--check");
    }
    let lock = symbolica_lock()?;
    let ran = run(&mut c);
    drop(lock);
    ran?;
    c_header(check)
}

/// Write (or with `check`, compare) the C library's header, `bindings/c/include/maarco.h`,
/// with the library's own program (`maarco-c-header`): it follows the generated models,
/// so it runs after the generator.
fn c_header(check: bool) -> Result<(), String> {
    let mut c = cargo();
    c.args([
        "run",
        "--quiet",
        "-p",
        "maarco-c",
        "--bin",
        "maarco-c-header",
        "--",
    ]);
    if check {
        c.arg("--check");
    }
    c.arg(root().join("bindings/c/include/maarco.h"));
    run(&mut c)
}

fn vendored_check() -> Result<(), String> {
    let cargo = PathBuf::from(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    vendored::check(&root(), &cargo)
}

fn check_deps() -> Result<(), String> {
    let mut c = cargo();
    c.args(["metadata", "--format-version", "1"]);
    eprintln!("$ {}", describe(&c));
    let out = c
        .output()
        .map_err(|e| format!("cannot start `{}`: {e}", describe(&c)))?;
    if !out.status.success() {
        return Err(format!(
            "`{}` failed ({}): {}",
            describe(&c),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let text =
        String::from_utf8(out.stdout).map_err(|_| "cargo metadata: not UTF-8".to_string())?;
    let meta = json::parse(&text)?;
    match deps::check(&meta) {
        Ok(c) => {
            eprintln!(
                "check-deps: {} workspace crates, {} packages: the crate graph matches ARCHITECTURE.md",
                c.crates, c.packages
            );
            generator_layers()?;
            crate_lengths()
        }
        Err(errors) => {
            for e in &errors {
                eprintln!("forbidden: {e}");
            }
            Err(format!(
                "{} forbidden dependency edge(s); see ARCHITECTURE.md, Invariants",
                errors.len()
            ))
        }
    }
}

/// The generator's module layering, cycles and function lengths ([`layers`]).
fn generator_layers() -> Result<(), String> {
    let sources = layers::read_sources(&root().join("generator/src"))?;
    match layers::check(&sources, layers::GENERATOR_LAYERS) {
        Ok(c) => {
            eprintln!(
                "check-deps: the generator's {} modules keep their layers ({} uses of other modules, no cycle); none of its {} functions is over {} lines",
                c.modules,
                c.uses,
                c.functions,
                layers::MAX_FN_LINES
            );
            Ok(())
        }
        Err(errors) => {
            for e in &errors {
                eprintln!("generator: {e}");
            }
            Err(format!(
                "{} problem(s) in the generator's modules; see xtask/src/layers.rs",
                errors.len()
            ))
        }
    }
}

/// The function lengths of the [`layers::LENGTH_CHECKED`] crates outside their `tests.rs`
/// modules ([`layers::check_lengths`]).
fn crate_lengths() -> Result<(), String> {
    let sources = layers::read_length_checked(&root())?;
    match layers::check_lengths(&sources) {
        Ok(functions) => {
            eprintln!(
                "check-deps: none of the {functions} functions of the runtime, the bindings \
                 and the xtask is over {} lines",
                layers::MAX_FN_LINES
            );
            Ok(())
        }
        Err(errors) => {
            for e in &errors {
                eprintln!("long function: {e}");
            }
            Err(format!(
                "{} long function(s) in the runtime, the bindings or the xtask; see \
                 xtask/src/layers.rs",
                errors.len()
            ))
        }
    }
}

fn test() -> Result<(), String> {
    let mut steps = steps::Steps::new("cargo xtask test");
    let result = test_steps(&mut steps);
    eprint!("{}", steps.table());
    result
}

/// The generator's tests, built with clippy as the compiler ([`lint_every_build`]).
/// `--bins` too: `maarco-review`, which no other step builds, is compiled and linted.
const GENERATOR_TEST: [&str; 7] = [
    "test",
    "--profile",
    GENERATOR_TESTS_PROFILE,
    "-p",
    "maarco-generator",
    "--tests",
    "--bins",
];

/// The profile `cargo xtask test` builds the generator in (Cargo.toml: Symbolica
/// unoptimized, minutes less to compile, seconds more to run).
pub const GENERATOR_TESTS_PROFILE: &str = "generator-tests";

/// The environment variable that names the profile the generator is built in, for a
/// scratch copy's `cargo xtask regenerate` run by the model-change check: the profile of
/// the Symbolica build it reuses.
pub const GENERATOR_PROFILE_VAR: &str = "MAARCO_GENERATOR_PROFILE";

/// The profile the generator is built in: [`GENERATOR_TESTS_PROFILE`] in `cargo xtask
/// test`, else the one [`GENERATOR_PROFILE_VAR`] names (`release` or
/// [`GENERATOR_TESTS_PROFILE`]), else `release` (regeneration in seconds).
pub fn generator_profile() -> &'static str {
    if CLIPPY_DRIVER.get().is_some() {
        return GENERATOR_TESTS_PROFILE;
    }
    match std::env::var(GENERATOR_PROFILE_VAR).as_deref() {
        Ok(GENERATOR_TESTS_PROFILE) => GENERATOR_TESTS_PROFILE,
        _ => "release",
    }
}

/// A build running beside the steps, its output in a log file.
struct Background {
    child: Option<std::process::Child>,
    log: PathBuf,
    what: String,
    /// Whether a failure elsewhere may stop it (a build) or it must finish (an install).
    stoppable: bool,
}

impl Background {
    fn start(c: Command, log: PathBuf) -> Result<Background, String> {
        Background::spawn(c, log, true)
    }

    /// An install, which is never stopped halfway (dpkg would be left to repair).
    fn install(c: Command, log: PathBuf) -> Result<Background, String> {
        Background::spawn(c, log, false)
    }

    fn spawn(mut c: Command, log: PathBuf, stoppable: bool) -> Result<Background, String> {
        let what = describe(&c);
        if let Some(dir) = log.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        let file = std::fs::File::create(&log).map_err(|e| format!("{}: {e}", log.display()))?;
        let err = file
            .try_clone()
            .map_err(|e| format!("{}: {e}", log.display()))?;
        eprintln!("$ {what} (in the background, output in {})", log.display());
        let child = c
            .stdout(file)
            .stderr(err)
            .spawn()
            .map_err(|e| format!("cannot start `{what}`: {e}"))?;
        Ok(Background {
            child: Some(child),
            log,
            what,
            stoppable,
        })
    }

    /// Wait for it; on failure, its log goes to stderr.
    fn wait(&mut self) -> Result<(), String> {
        let Some(mut child) = self.child.take() else {
            return Ok(());
        };
        let status = child.wait().map_err(|e| format!("`{}`: {e}", self.what))?;
        if status.success() {
            return Ok(());
        }
        eprint!("{}", std::fs::read_to_string(&self.log).unwrap_or_default());
        Err(format!(
            "`{}` failed ({status}); its output: {}",
            self.what,
            self.log.display()
        ))
    }
}

impl Drop for Background {
    fn drop(&mut self) {
        // A step failed first: a build is not needed any more; an install finishes.
        if let Some(mut child) = self.child.take() {
            if self.stoppable {
                let _ = child.kill();
            }
            let _ = child.wait();
        }
    }
}

/// The Python package as a user installs it (pip, maturin), linted as it builds, its
/// tests against the `maarco` binary the workspace's test build made, its example.
/// The Python steps, with the virtualenv being made by `venv` (beside the builds).
fn python_steps(
    s: &mut steps::Steps,
    venv: std::thread::JoinHandle<Result<python::Venv, String>>,
) -> Result<(), String> {
    let venv = s.run("python: virtualenv (made beside the builds)", || {
        venv.join()
            .unwrap_or_else(|_| Err("the virtualenv's thread panicked".into()))
    })?;
    s.run("python: pip install ./bindings/python", || {
        python::install_package(&root(), &venv, &lint_env())
    })?;
    // With the CLI's own Python checks: a run's CSV read by NumPy and pandas as
    // SCENARIOS.md says.
    s.run("python: pytest (with the example, the CSV readers)", || {
        run(venv
            .python()
            .current_dir(root())
            .args([
                "-m",
                "pytest",
                "-q",
                "bindings/python/tests",
                "runtime/cli/tests/python",
            ])
            .env(
                "MAARCO_BIN",
                model_change::target_dir(&root()).join("debug/maarco"),
            ))
    })?;
    Ok(())
}

fn test_steps(s: &mut steps::Steps) -> Result<(), String> {
    s.run("check-deps (crate graph, generator layers)", check_deps)?;
    s.run("m4 (GMP's build needs it)", ensure_m4)?;
    // A fresh machine downloads Chromium (the browser test's) while the builds run.
    let mut chromium = match (browser::Chromium::find(), apt_command("chromium")) {
        (None, Some(c)) => Some(Background::install(
            c,
            model_change::target_dir(&root()).join("xtask-install-chromium.log"),
        )?),
        _ => None,
    };
    lint_every_build()?;
    // The virtualenv's downloads and installs (I/O, mostly) run beside the builds.
    let venv = std::thread::spawn(|| python::venv(&root()));
    // Symbolica is the longest build and nothing else needs it: the generator's test
    // build starts now, in its own target directory, beside the steps below.
    let mut background = Background::start(
        {
            let mut c = generator_cargo(cargo());
            c.args(GENERATOR_TEST).arg("--no-run");
            c
        },
        generator_target().join("xtask-test-build.log"),
    )?;
    s.run("cargo fmt --check", || {
        run(cargo().args(["fmt", "--all", "--check"]))
    })?;
    // Broken doc links (a unit written `[m]`) fail too; the generator is left out so that
    // this step never builds Symbolica's docs.
    s.run("cargo doc (broken links fail)", || {
        run(cargo()
            .args([
                "doc",
                "--no-deps",
                "-p",
                "maarco-generated",
                "-p",
                "maarco-ode",
                "-p",
                "maarco-sim",
                "-p",
                "maarco-cli",
                "-p",
                "maarco-c",
                "-p",
                "maarco-fmi",
                "-p",
                "maarco-tests",
                "-p",
                PYTHON_CRATE,
            ])
            .env("RUSTDOCFLAGS", "-D warnings"))
    })?;
    // Every target (benches and examples too) built once, linted as it compiles: what
    // `cargo clippy --all-targets` would check in a build of its own. The run below
    // reuses it and adds the doc tests.
    s.run(
        "cargo build, clippy-linted (all but the generator, all targets)",
        || {
            run(cargo().args([
                "test",
                "--workspace",
                "--exclude",
                "maarco-generator",
                "--exclude",
                PYTHON_CRATE,
                "--all-targets",
                "--no-run",
            ]))
        },
    )?;
    s.run("cargo test (all but the generator)", || {
        run(cargo().args([
            "test",
            "--workspace",
            "--exclude",
            "maarco-generator",
            "--exclude",
            PYTHON_CRATE,
        ]))
    })?;
    python_steps(s, venv)?;
    s.run("FMUs: FMPy and a C importer (dev build)", fmu::check)?;
    // The generated crate as a user vendors it: copied out of the workspace, built with
    // `std` and on bare metal (`libm`), the bare-metal math tested against `std`'s, and
    // refused with neither feature.
    s.run(
        "maarco-generated vendored (std, libm, neither)",
        vendored_check,
    )?;
    s.run("browser test", || {
        if let Some(install) = chromium.as_mut() {
            install.wait()?;
        }
        browser_test(&[])
    })?;
    // One Symbolica thread per machine without a licence: run its tests serially, and
    // every other generator run after them, one at a time.
    s.run("cargo test maarco-generator (clippy, serial)", || {
        background.wait()?;
        let _lock = symbolica_lock()?;
        run(generator_cargo(cargo())
            .args(GENERATOR_TEST)
            .args(["--", "--test-threads=1"]))
    })?;
    s.run("regenerate --check", || regenerate(true))?;
    s.run("model-change check", || model_change::check(&root()))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args
        .iter()
        .map(|s| s.as_str())
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["regenerate"] => regenerate(false),
        ["regenerate", "--check"] => regenerate(true),
        ["check-deps"] => check_deps(),
        ["vendored-check"] => vendored_check(),
        ["test"] => test(),
        ["model-change-check"] => ensure_m4().and_then(|()| model_change::check(&root())),
        ["browser-test", rest @ ..] => browser_test(rest),
        ["fmu", rest @ ..] => fmu_command(rest),
        _ => Err(USAGE.into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
