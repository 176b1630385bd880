//! `cargo xtask`: the project's automation, in the rust-analyzer style.
//!
//! - `cargo xtask regenerate [--check]`: run the generator (Symbolica) to
//!   rewrite `generated/` and the equation snapshots, or, with `--check`, write
//!   nothing and fail naming every stale file.
//! - `cargo xtask check-deps`: the crate graph (`cargo metadata`) against the invariants
//!   of ARCHITECTURE.md; fails naming every forbidden dependency chain ([`deps`]).
//! - `cargo xtask test`: every check CI runs (README's test command): the crate graph,
//!   formatting, clippy, all tests (the generator's serially: Symbolica allows one
//!   thread), the browser test, `regenerate --check` and the model-change check; at the
//!   end a table of the time each step took. Installs `m4` (needed to build GMP) and
//!   `chromium` (the browser test) when missing.
//! - `cargo xtask model-change-check`: a parameter and an input added to the model file
//!   of a scratch copy of the workspace, and nothing else edited, reach `maarco models`,
//!   `maarco eval` and `maarco simulate` ([`model_change`]).
//! - `cargo xtask browser-test`: what `test` runs ([`browser::ci`]): a `maarco paper` and a
//!   `maarco simulate` report in headless Chromium, and a faulty copy that must fail.
//!   `cargo xtask browser-test [--out DIR] PAGE_DIR`: the page `PAGE_DIR/index.html`;
//!   pictures to `DIR` (default `target/browser-test/shots/page`).
//!
//! The xtask itself never links Symbolica: it runs the generator as a separate
//! process, so `cargo build` of the workspace never compiles it.

mod browser;
mod deps;
mod json;
mod model_change;
mod steps;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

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

fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(root());
    c.env("SYMBOLICA_HIDE_BANNER", "1");
    c
}

/// `cargo` with clippy as the workspace crates' compiler and warnings denied: a build
/// that lints as it compiles (what `cargo clippy` does, in check mode only, sets the
/// same two variables). Dependencies compile as in any build and are shared with it.
fn linted() -> Result<Command, String> {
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
    let mut c = cargo();
    c.env("RUSTC_WORKSPACE_WRAPPER", driver).env(
        "CLIPPY_ARGS",
        "-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__",
    );
    Ok(c)
}

fn have(program: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {program}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Install Debian package `pkg` with apt-get (through sudo when not root), if apt-get exists.
fn apt_install(pkg: &str, why: &str) -> Result<(), String> {
    if have("apt-get") {
        eprintln!("{pkg} is missing ({why}): installing it with apt-get");
        let sudo = if have("id")
            && String::from_utf8_lossy(
                &Command::new("id")
                    .arg("-u")
                    .output()
                    .map(|o| o.stdout)
                    .unwrap_or_default(),
            )
            .trim()
                != "0"
        {
            "sudo "
        } else {
            ""
        };
        run(Command::new("sh").args([
            "-c",
            &format!("{sudo}apt-get update -qq && {sudo}apt-get install -y -qq {pkg}"),
        ]))?;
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
cargo xtask model-change-check | cargo xtask browser-test [[--out DIR] PAGE_DIR]";

fn regenerate(check: bool) -> Result<(), String> {
    regenerate_with(check, generator_cargo(cargo()))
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

/// [`regenerate`] through the cargo command `c` (in `test`: the linted one, so the
/// generator built for its tests is reused).
fn regenerate_with(check: bool, mut c: Command) -> Result<(), String> {
    ensure_m4()?;
    c.args([
        "run",
        "--quiet",
        "--release",
        "-p",
        "maarco-generator",
        "--bin",
        "maarco-generate",
        "--",
        "--root",
    ]);
    c.arg(root());
    if check {
        c.arg("--check");
    }
    run(&mut c)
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
            Ok(())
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

fn test() -> Result<(), String> {
    let mut steps = steps::Steps::new("cargo xtask test");
    let result = test_steps(&mut steps);
    eprint!("{}", steps.table());
    result
}

/// The generator's tests, built with clippy as the compiler ([`linted`]).
const GENERATOR_TEST: [&str; 5] = [
    "test",
    "--release",
    "-p",
    "maarco-generator",
    "--all-targets",
];

/// A build running beside the steps, its output in a log file.
struct Background {
    child: Option<std::process::Child>,
    log: PathBuf,
    what: String,
}

impl Background {
    fn start(mut c: Command, log: PathBuf) -> Result<Background, String> {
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
        // A step failed first: the build is not needed any more.
        if let Some(mut child) = self.child.take() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

fn test_steps(s: &mut steps::Steps) -> Result<(), String> {
    s.run("check-deps (crate graph)", check_deps)?;
    s.run("m4 (GMP's build needs it)", ensure_m4)?;
    // Symbolica is the longest build and nothing else needs it: the generator's test
    // build starts now, in its own target directory, beside the steps below.
    let mut background = Background::start(
        {
            let mut c = generator_cargo(linted()?);
            c.args(GENERATOR_TEST).arg("--no-run");
            c
        },
        generator_target().join("xtask-test-build.log"),
    )?;
    s.run("cargo fmt --check", || {
        run(cargo().args(["fmt", "--all", "--check"]))
    })?;
    // The generator is linted while it is built for its tests (below): `cargo clippy`
    // would check Symbolica once more, minutes on a fresh machine.
    s.run(
        "cargo clippy (workspace but the generator, all targets)",
        || {
            run(cargo().args([
                "clippy",
                "--workspace",
                "--exclude",
                "maarco-generator",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ]))
        },
    )?;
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
                "maarco-tests",
            ])
            .env("RUSTDOCFLAGS", "-D warnings"))
    })?;
    s.run("cargo test (all but the generator)", || {
        run(cargo().args(["test", "--workspace", "--exclude", "maarco-generator"]))
    })?;
    // Bare metal: no `std`, the `libm` feature; the library as a user builds it, then its
    // tests of the math against the standard library's.
    s.run("maarco-generated, bare metal (libm)", || {
        let bare = [
            "-p",
            "maarco-generated",
            "--no-default-features",
            "--features",
            "libm",
        ];
        run(cargo().arg("build").args(bare))?;
        run(cargo().arg("test").args(bare).arg("--lib"))
    })?;
    s.run("browser test", || browser_test(&[]))?;
    // One Symbolica thread per machine without a licence: run its tests serially, and
    // every other generator run after them, one at a time.
    s.run("cargo test maarco-generator (clippy, serial)", || {
        background.wait()?;
        run(generator_cargo(linted()?)
            .args(GENERATOR_TEST)
            .args(["--", "--test-threads=1"]))
    })?;
    s.run("regenerate --check", || {
        regenerate_with(true, generator_cargo(linted()?))
    })?;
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
        ["test"] => test(),
        ["model-change-check"] => ensure_m4().and_then(|()| model_change::check(&root())),
        ["browser-test", rest @ ..] => browser_test(rest),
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
