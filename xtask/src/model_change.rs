//! `cargo xtask model-change-check`: the promise that a model change is one edit of the
//! model file, checked end to end, by the tutorial that teaches it.
//!
//! In a scratch copy of the workspace ([`SCRATCH`]: the sources, without `.git` and
//! `target/`) the check does what `docs/writing-a-model.md` ([`TUTORIAL`]) tells a reader
//! to do, step by step ([`crate::tutorial`]): its commands, each of which must print what
//! the page shows, and its one edit of `generator/src/models/maarco.rs`, which adds a
//! parameter (`CD_axial`, an axial drag coefficient of the helical drives, used in a drag
//! force on each drive) and an input (`F_ext`, an extra force on the chassis, a 3-vector in
//! `O`). The page regenerates with the scratch copy's generator and builds the scratch
//! copy's `maarco`; then the check compares it with the unchanged workspace's `maarco`:
//!
//! - `maarco models` lists both new names with their unit, default and domain;
//! - `maarco eval` with the new names set gives the change the physics says, and nothing
//!   else: `F_ext` adds itself (rotated into `R`) to `f[0..3]`; `CD_axial` adds
//!   `-1/2 rho CD_axial pi d l |dv_a| dv_a` per drive to `f[0]` when the drives move along
//!   their axis, nothing when they move across it; at `CD_axial = 0`, `F_ext = 0` the
//!   changed model is the unchanged one; a negative `CD_axial` is refused by its domain;
//! - `maarco simulate` with a scenario setting both runs, writes the new input's columns,
//!   and moves the rover as expected (more slowly with axial drag, further with a forward
//!   `F_ext`, exactly as before with both neutral);
//! - no file of the scratch copy but the model file and what `cargo xtask regenerate`
//!   writes ([`MAY_DIFFER`]) differs from the workspace;
//! - the diff reads as the edit: no generated module or snapshot of a model
//!   of another model file changed, and in the edited models' snapshots only lines the
//!   edit reaches ([`crate::reach`]: the new forces, the sums they join, the entries of
//!   `f` and of the Jacobians that read them); the changed-line count of every changed
//!   file is printed.
//!
//! Nothing else is edited, so the check fails if anything else would have needed an edit;
//! and the page fails it if it no longer says what the code does.
//!
//! The scratch copy builds into a target directory of its own ([`seed_target`]): cargo
//! names a workspace crate's build by its path relative to the workspace root, so in a
//! shared target directory the scratch copy's builds would replace the workspace's, and
//! cargo would take them as up to date for the workspace. Every dependency's build is
//! hard-linked from the workspace's target directory instead, so Symbolica and the rest
//! are not rebuilt: only the generator (the model file is compiled into it), the xtask
//! and the runtime crates are, each run.
//!
//! The page's `cargo xtask regenerate` takes the Symbolica lock itself; the check takes it
//! only to list the models with the scratch generator.

use crate::json::{self, Value};
use crate::steps::Steps;
use crate::tutorial::{self, Step};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Where the check works, relative to the target directory.
const SCRATCH: &str = "model-change";
/// The model file, relative to the workspace root: the only file the check edits.
const MODEL_FILE: &str = "generator/src/models/maarco.rs";
/// The tutorial the check runs, relative to the workspace root.
const TUTORIAL: &str = "docs/writing-a-model.md";
/// What may differ between the scratch copy and the workspace after the tutorial: the
/// model file and what `cargo xtask regenerate` writes (the generated crate, the
/// snapshots, the generated region of `docs/generated-api.md` listing the inputs and
/// derived parameters, the C header listing the parameters and inputs).
const MAY_DIFFER: &[&str] = &[
    MODEL_FILE,
    "generated/src/",
    "generator/tests/snapshots/",
    "docs/generated-api.md",
    "bindings/c/include/maarco.h",
];

/// The check's stages, timed ([`Steps`]): each announced, its error prefixed with its name.
struct Clock(Steps);

impl Clock {
    fn stage<T>(
        &mut self,
        name: &'static str,
        f: impl FnOnce() -> Result<T, String>,
    ) -> Result<T, String> {
        eprintln!("model-change-check: {name}");
        self.0
            .run(name, f)
            .map_err(|e| format!("model-change-check, {name}: {e}"))
    }
}

/// The target directory the xtask's cargo builds into.
pub fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|p| if p.is_absolute() { p } else { root.join(p) })
        .unwrap_or_else(|| root.join("target"))
}

/// Run the whole check in `root`'s workspace.
pub fn check(root: &Path) -> Result<(), String> {
    let mut clock = Clock(Steps::new("model-change-check"));
    let r = check_timed(root, &mut clock);
    eprint!("{}", clock.0.table());
    if r.is_ok() {
        eprintln!("model-change-check: passed (one edit of {MODEL_FILE}, nothing else)");
    }
    r
}

fn check_timed(root: &Path, clock: &mut Clock) -> Result<(), String> {
    let target = target_dir(root);
    let base = target.join(SCRATCH);
    let ws = base.join("ws");
    let bin = base.join("bin");
    let runs = base.join("runs");
    let steps = clock.stage("read the tutorial", || tutorial_steps(root))?;
    clock.stage("copy the workspace", || {
        for d in [&ws, &runs, &bin] {
            if d.exists() {
                fs::remove_dir_all(d).map_err(|e| format!("cannot remove {}: {e}", d.display()))?;
            }
        }
        copy_tree(root, &ws, &target)?;
        fs::create_dir_all(&bin).map_err(|e| format!("{}: {e}", bin.display()))?;
        fs::create_dir_all(&runs).map_err(|e| format!("{}: {e}", runs.display()))
    })?;
    let scratch_target = base.join("target");
    let generator_target = scratch_target.join("generator");
    clock.stage("link the dependencies' builds", || {
        // The runtime's from the workspace's target directory, Symbolica's from the
        // generator's own (`crate::generator_target`), where the scratch copy's xtask
        // builds the generator.
        seed_target(&target, &scratch_target)?;
        seed_target(&crate::generator_target(), &generator_target).map(|_| ())
    })?;
    let profile = crate::generator_profile();
    clock.stage("run the tutorial's commands and edit", || {
        let env = [
            ("CARGO_TARGET_DIR", scratch_target.as_path()),
            (crate::GENERATOR_PROFILE_VAR, Path::new(profile)),
        ];
        for step in &steps {
            tutorial::apply(step, &ws, &env).map_err(|e| format!("{TUTORIAL}: {e}"))?;
        }
        copy_bin(
            &scratch_target.join("debug/maarco"),
            &bin.join("maarco-changed"),
        )
        .map_err(|e| format!("{e} (the tutorial must run the changed `maarco`)"))
    })?;
    let (models, others) = clock.stage("list the models of the model file", || {
        models_of_the_model_file(&generator_target.join(profile).join("maarco-generate"))
    })?;
    clock.stage("compare the files", || {
        let changed = differing(root, &ws, &target)?;
        let unexpected: Vec<&String> = changed
            .iter()
            .filter(|p| !MAY_DIFFER.iter().any(|m| p.starts_with(m)))
            .collect();
        if !unexpected.is_empty() {
            return Err(format!(
                "files other than the model file and the generated ones differ: {unexpected:?}"
            ));
        }
        for m in &models {
            let p = format!("generated/src/{m}.rs");
            if !changed.contains(&p) {
                return Err(format!("the generator did not change {p}"));
            }
        }
        review_diff(root, &ws, &changed, &models, &others)
    })?;
    clock.stage("build the workspace's maarco (dev)", || {
        build(root, &target, &["-p", "maarco-cli", "--bin", "maarco"])?;
        copy_bin(&target.join("debug/maarco"), &bin.join("maarco-base"))?;
        let (a, b) = (bin.join("maarco-base"), bin.join("maarco-changed"));
        if fs::read(&a).ok() == fs::read(&b).ok() {
            return Err(format!(
                "{} and {} are the same binary: the scratch copy's build is the workspace's",
                a.display(),
                b.display()
            ));
        }
        Ok(())
    })?;
    let tools = Tools {
        base: bin.join("maarco-base"),
        changed: bin.join("maarco-changed"),
        runs,
        models,
    };
    clock.stage("maarco models", || tools.models())?;
    clock.stage("maarco eval", || {
        for m in &tools.models {
            tools.eval(m)?;
        }
        Ok(())
    })?;
    clock.stage("maarco simulate", || tools.simulate())?;
    Ok(())
}

/// The edit's diff as a reviewer reads it: the changed-line count of
/// every changed file; no file of a model the edit does not touch changed; and
/// in the edited models' snapshots only the lines the edit reaches
/// ([`crate::reach`]).
fn review_diff(
    root: &Path,
    ws: &Path,
    changed: &[String],
    models: &[String],
    others: &[String],
) -> Result<(), String> {
    let of_model = |p: &str, m: &str| {
        p == format!("generated/src/{m}.rs")
            || p.strip_prefix(&format!("generator/tests/snapshots/equations__{m}_"))
                .is_some_and(|f| SNAPSHOT_FUNCTIONS.iter().any(|s| f == format!("{s}.snap")))
    };
    eprintln!("model-change-check: changed lines (added + removed) per file:");
    for p in changed {
        let (added, removed) = line_diff(&root.join(p), &ws.join(p))?;
        eprintln!("  {:>6} +{added} -{removed}  {p}", added + removed);
    }
    let untouched: Vec<&String> = changed
        .iter()
        .filter(|p| others.iter().any(|m| of_model(p, m)))
        .collect();
    if !untouched.is_empty() {
        return Err(format!(
            "files of models the edit does not touch changed: {untouched:?} (a model's files must depend on its model file alone)"
        ));
    }
    let mut problems = Vec::new();
    for m in models {
        let read = |dir: &Path| -> Result<BTreeMap<String, String>, String> {
            let mut out = BTreeMap::new();
            for f in SNAPSHOT_FUNCTIONS {
                let p = format!("generator/tests/snapshots/equations__{m}_{f}.snap");
                if let Ok(t) = fs::read_to_string(dir.join(&p)) {
                    out.insert(p, t);
                }
            }
            Ok(out)
        };
        problems.extend(crate::reach::unreachable(&read(root)?, &read(ws)?));
    }
    if problems.is_empty() {
        return Ok(());
    }
    let n = problems.len();
    problems.truncate(20);
    Err(format!(
        "{n} snapshot lines changed that the edit cannot reach (noise a reviewer must read past), first {}:\n  {}",
        problems.len(),
        problems.join("\n  ")
    ))
}

/// The functions a model's snapshots are of (`equations__MODEL_FUNCTION.snap`).
const SNAPSHOT_FUNCTIONS: [&str; 5] = [
    "mass_matrix",
    "forcing",
    "kinematics",
    "jacobians",
    "param_sensitivities",
];

/// Lines added and removed from `a` to `b`, as `git diff --numstat` counts them.
fn line_diff(a: &Path, b: &Path) -> Result<(u64, u64), String> {
    let null = Path::new("/dev/null");
    let side = |p: &Path| {
        if p.exists() {
            p.to_path_buf()
        } else {
            null.to_path_buf()
        }
    };
    let mut c = Command::new("git");
    c.args(["diff", "--no-index", "--numstat", "--"])
        .arg(side(a))
        .arg(side(b));
    let out = c
        .output()
        .map_err(|e| format!("cannot run git diff: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let mut it = text.split_whitespace();
    match (it.next().map(str::parse), it.next().map(str::parse)) {
        (Some(Ok(x)), Some(Ok(y))) => Ok((x, y)),
        _ if text.is_empty() && out.status.success() => Ok((0, 0)),
        _ => Err(format!(
            "git diff --numstat {} {}: {text}{}",
            a.display(),
            b.display(),
            String::from_utf8_lossy(&out.stderr)
        )),
    }
}

/// The steps of the tutorial, which must edit the model file once and nothing else.
fn tutorial_steps(root: &Path) -> Result<Vec<Step>, String> {
    let path = root.join(TUTORIAL);
    let page = fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let steps = tutorial::steps(&page).map_err(|e| format!("{TUTORIAL}: {e}"))?;
    let edits: Vec<&Step> = steps
        .iter()
        .filter(|s| matches!(s, Step::Edit { .. }))
        .collect();
    match edits.as_slice() {
        [Step::Edit { file, .. }] if file == MODEL_FILE => Ok(steps),
        _ => Err(format!(
            "{TUTORIAL}: expected one edit, of {MODEL_FILE}; found {edits:?}"
        )),
    }
}

/// The models built from [`MODEL_FILE`], as the generator's registry lists them
/// (`maarco-generate models`: one `NAME FILE` line each; the xtask keeps no list),
/// and the models of other model files.
fn models_of_the_model_file(exe: &Path) -> Result<(Vec<String>, Vec<String>), String> {
    let mut c = Command::new(exe);
    c.arg("models").env("SYMBOLICA_HIDE_BANNER", "1");
    let lock = crate::symbolica_lock()?;
    let out = c
        .output()
        .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
    drop(lock);
    let text = String::from_utf8_lossy(&out.stdout);
    let all: Vec<(&str, &str)> = text.lines().filter_map(|l| l.split_once(' ')).collect();
    let models: Vec<String> = all
        .iter()
        .filter(|(_, file)| *file == MODEL_FILE)
        .map(|(name, _)| name.to_string())
        .collect();
    if !out.status.success() || models.is_empty() {
        return Err(format!(
            "`{} models` listed no model of {MODEL_FILE} ({}): {text}",
            exe.display(),
            out.status
        ));
    }
    let others = all
        .iter()
        .filter(|(_, file)| *file != MODEL_FILE)
        .map(|(name, _)| name.to_string())
        .collect();
    Ok((models, others))
}

/// Copy the workspace at `from` to `to`: every file but `.git` and any `target`
/// directory (and `skip`, the target directory, wherever it is), keeping modification
/// times so that cargo sees unchanged crates as unchanged.
fn copy_tree(from: &Path, to: &Path, skip: &Path) -> Result<(), String> {
    let skip = skip.canonicalize().ok();
    let mut stack = vec![(from.to_path_buf(), to.to_path_buf())];
    while let Some((src, dst)) = stack.pop() {
        fs::create_dir_all(&dst).map_err(|e| format!("cannot create {}: {e}", dst.display()))?;
        let entries =
            fs::read_dir(&src).map_err(|e| format!("cannot list {}: {e}", src.display()))?;
        for entry in entries {
            let entry = entry.map_err(|e| format!("cannot list {}: {e}", src.display()))?;
            let (path, name) = (entry.path(), entry.file_name());
            let kind = entry
                .file_type()
                .map_err(|e| format!("{}: {e}", path.display()))?;
            if name == ".git"
                || name == "target"
                || skip.as_deref() == path.canonicalize().ok().as_deref()
            {
                continue;
            }
            let out = dst.join(&name);
            if kind.is_dir() {
                stack.push((path, out));
            } else if kind.is_file() {
                fs::copy(&path, &out)
                    .map_err(|e| format!("cannot copy {}: {e}", path.display()))?;
                let mtime = entry
                    .metadata()
                    .and_then(|m| m.modified())
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                fs::File::options()
                    .write(true)
                    .open(&out)
                    .and_then(|f| f.set_modified(mtime))
                    .map_err(|e| format!("{}: {e}", out.display()))?;
            }
            // Symbolic links are left out: the workspace has none, and a copy must not
            // reach outside the scratch folder.
        }
    }
    Ok(())
}

/// The files (paths relative to the roots, `/`-separated) that differ between the
/// workspace `a` and its copy `b`, or exist in one only.
fn differing(a: &Path, b: &Path, target: &Path) -> Result<Vec<String>, String> {
    let (fa, fb) = (files(a, target)?, files(b, target)?);
    let mut out: Vec<String> = Vec::new();
    for p in fa.iter().chain(fb.iter()) {
        if out.contains(p) {
            continue;
        }
        let (x, y) = (fs::read(a.join(p)).ok(), fs::read(b.join(p)).ok());
        if x != y {
            out.push(p.clone());
        }
    }
    out.sort();
    Ok(out)
}

/// Every file under `root` as [`copy_tree`] copies them, relative, `/`-separated.
fn files(root: &Path, target: &Path) -> Result<Vec<String>, String> {
    let skip = target.canonicalize().ok();
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        let dir = root.join(&rel);
        for entry in
            fs::read_dir(&dir).map_err(|e| format!("cannot list {}: {e}", dir.display()))?
        {
            let entry = entry.map_err(|e| format!("{}: {e}", dir.display()))?;
            let name = entry.file_name();
            let path = entry.path();
            if name == ".git"
                || name == "target"
                || skip.as_deref() == path.canonicalize().ok().as_deref()
            {
                continue;
            }
            let kind = entry
                .file_type()
                .map_err(|e| format!("{}: {e}", path.display()))?;
            if kind.is_dir() {
                stack.push(rel.join(&name));
            } else if kind.is_file() {
                let r = rel.join(&name);
                out.push(
                    r.components()
                        .map(|c| c.as_os_str().to_string_lossy().into_owned())
                        .collect::<Vec<_>>()
                        .join("/"),
                );
            }
        }
    }
    Ok(out)
}

/// Hard-link into the target directory `to` every dependency's build in `from` (the
/// workspace's target directory): `deps`, `build` and `.fingerprint` of both profiles, but
/// the workspace's own crates. Entries linked by an earlier run stay; returns how many
/// were linked now. Cargo builds a unit's files anew rather than rewriting them, and a
/// dependency's build is up to date in both, so neither directory changes the other's.
pub fn seed_target(from: &Path, to: &Path) -> Result<usize, String> {
    let mut linked = 0;
    for profile in ["release", "debug", crate::GENERATOR_TESTS_PROFILE] {
        for sub in ["deps", "build", ".fingerprint"] {
            let (src, dst) = (from.join(profile).join(sub), to.join(profile).join(sub));
            let Ok(entries) = fs::read_dir(&src) else {
                continue;
            };
            fs::create_dir_all(&dst)
                .map_err(|e| format!("cannot create {}: {e}", dst.display()))?;
            for entry in entries {
                let entry = entry.map_err(|e| format!("cannot list {}: {e}", src.display()))?;
                let name = entry.file_name();
                if is_workspace_unit(&name.to_string_lossy()) || dst.join(&name).exists() {
                    continue;
                }
                link_tree(&entry.path(), &dst.join(&name))?;
                linked += 1;
            }
        }
    }
    Ok(linked)
}

/// True for the name of a build file or folder of one of the workspace's crates
/// (`maarco-cli-HASH`, `libmaarco_generated-HASH.rlib`, `xtask-HASH`, ...).
pub fn is_workspace_unit(name: &str) -> bool {
    let n = name.replace('-', "_");
    let n = n.strip_prefix("lib").unwrap_or(&n);
    n.starts_with("maarco_") || n.starts_with("maarco.") || n == "maarco" || n.starts_with("xtask")
}

/// Hard-link the file `from` to `to`, or every file of the folder `from` below `to`.
fn link_tree(from: &Path, to: &Path) -> Result<(), String> {
    let kind = fs::symlink_metadata(from).map_err(|e| format!("{}: {e}", from.display()))?;
    if kind.is_dir() {
        fs::create_dir_all(to).map_err(|e| format!("cannot create {}: {e}", to.display()))?;
        for entry in
            fs::read_dir(from).map_err(|e| format!("cannot list {}: {e}", from.display()))?
        {
            let entry = entry.map_err(|e| format!("{}: {e}", from.display()))?;
            link_tree(&entry.path(), &to.join(entry.file_name()))?;
        }
        Ok(())
    } else if kind.is_file() {
        fs::hard_link(from, to)
            .map_err(|e| format!("cannot link {} to {}: {e}", from.display(), to.display()))
    } else {
        Ok(())
    }
}

/// `cargo build ARGS` of the workspace at `dir` into the target directory `target`.
fn build(dir: &Path, target: &Path, args: &[&str]) -> Result<(), String> {
    let mut c = crate::cargo();
    c.current_dir(dir)
        .env("CARGO_TARGET_DIR", target)
        .arg("build")
        .arg("--quiet")
        .args(args);
    crate::run(&mut c)
}

fn copy_bin(from: &Path, to: &Path) -> Result<(), String> {
    fs::copy(from, to)
        .map(|_| ())
        .map_err(|e| format!("cannot copy {} to {}: {e}", from.display(), to.display()))
}

/// The two `maarco` binaries, where their runs go, and the models of the model file.
struct Tools {
    /// The unchanged workspace's.
    base: PathBuf,
    /// The changed model's.
    changed: PathBuf,
    runs: PathBuf,
    /// The models the model file defines, as `maarco models` names them.
    models: Vec<String>,
}

/// What one `maarco` run gave.
struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

impl Tools {
    fn maarco(&self, exe: &Path, args: &[&str]) -> Result<Outcome, String> {
        let out = Command::new(exe)
            .args(args)
            .current_dir(&self.runs)
            .output()
            .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
        Ok(Outcome {
            code: out.status.code(),
            stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        })
    }

    fn ok(&self, exe: &Path, args: &[&str]) -> Result<String, String> {
        let o = self.maarco(exe, args)?;
        if o.code != Some(0) {
            return Err(format!(
                "`{} {}` failed ({:?}): {}",
                exe.display(),
                args.join(" "),
                o.code,
                o.stderr
            ));
        }
        Ok(o.stdout)
    }

    /// `maarco models`: both new names, with unit, domain and default, for every model.
    fn models(&self) -> Result<(), String> {
        let text = self.ok(&self.changed, &["models"])?;
        let old = self.ok(&self.base, &["models"])?;
        if old.contains("CD_axial") || old.contains("F_ext") {
            return Err("the unchanged model already lists CD_axial or F_ext".into());
        }
        for model in &self.models {
            let section = model_section(&text, model)?;
            let param = row(section, "CD_axial")?;
            if param.get(1..4) != Some(&["-", "non-negative", "0.01"][..]) {
                return Err(format!(
                    "model {model}: CD_axial is listed as {param:?}, expected unit `-`, domain \
                     non-negative, default 0.01"
                ));
            }
            let input = row(section, "F_ext")?;
            let line = input.join(" ");
            if input.get(1) != Some(&"N")
                || !line.contains("3-vector in O (F_ext_x, F_ext_y, F_ext_z) 0 extra force")
            {
                return Err(format!(
                    "model {model}: F_ext is listed as `{line}`, expected unit N, a 3-vector \
                     with components F_ext_x, F_ext_y, F_ext_z, default 0"
                ));
            }
        }
        Ok(())
    }

    /// `maarco eval` of `model`, changed against unchanged.
    fn eval(&self, model: &str) -> Result<(), String> {
        // Attitude zero, so O- and R-components agree; a flow along i_O.
        let (v, flow) = (0.4, 0.1);
        let geometry = r#""rho": 1000, "d2": 0.06, "l2": 0.3, "d5": 0.05, "l5": 0.25"#;
        let case = |params: &str, u: [f64; 6], q: [f64; 6], inputs: &str| {
            let sep = if params.is_empty() { "" } else { ", " };
            format!(
                r#"{{"model": "{model}", "params": {{{geometry}{sep}{params}}}, "q": {q:?}, "u": {u:?},
                "inputs": {{"T2": 3, "T5": 2, "B2": 4.905, "B5": 4.905, "theta_A": 1.3, "vF": [{flow}, 0, 0]{inputs}}}}}"#
            )
        };
        let (ahead, across) = ([v, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, v, 0.0, 0.0, 0.0, 0.0]);
        let level = [0.2, -0.1, 0.3, 0.0, 0.0, 0.0];
        let yawed = [0.2, -0.1, 0.3, 0.0, 0.0, 0.7];
        let f_ext = [2.5, -1.5, 3.0];
        let ext = format!(r#", "F_ext": {f_ext:?}"#);
        let cases = [
            case("", ahead, level, ""),                    // 0: unchanged model
            case(r#""CD_axial": 0"#, ahead, level, ""),    // 1: neutral
            case("", ahead, level, ""),                    // 2: the default CD_axial
            case(r#""CD_axial": 0.01"#, ahead, level, ""), // 3: the default, given
            case(r#""CD_axial": 0.8"#, ahead, level, ""),  // 4: axial drag
            case(r#""CD_axial": 0"#, across, level, ""),   // 5: across, neutral
            case(r#""CD_axial": 0.8"#, across, level, ""), // 6: across, drag
            case(r#""CD_axial": 0"#, ahead, level, &ext),  // 7: F_ext, level
            case(r#""CD_axial": 0"#, ahead, yawed, ""),    // 8: yawed, neutral
            case(r#""CD_axial": 0"#, ahead, yawed, &ext),  // 9: F_ext, yawed
        ];
        let base = self.eval_cases(&self.base, model, "base", &cases[..1])?;
        let new = self.eval_cases(&self.changed, model, "changed", &cases[1..])?;
        let (base, new) = (&base[0], |k: usize| &new[k - 1]);
        let at = |what: &str, k: usize| format!("model {model}, eval case {k} ({what})");

        same(
            &at("CD_axial = 0 against the unchanged model", 1),
            new(1),
            base,
            1e-12,
        )?;
        if new(2) != new(3) {
            return Err(format!(
                "{}: the default CD_axial is not 0.01 ({:?} against {:?})",
                at("CD_axial left out", 2),
                new(2).f,
                new(3).f
            ));
        }
        // The drives' axes lie along i_R: dv_a = v - vF_x for both.
        let per_unit = -0.5 * 1000.0 * std::f64::consts::PI * (0.06 * 0.3 + 0.05 * 0.25);
        let dva = v - flow;
        for (k, cd) in [(3, 0.01), (4, 0.8)] {
            let want = per_unit * cd * dva.abs() * dva;
            let mut expected = new(1).clone();
            expected.f[0] += want;
            same_f(
                &at("axial drag of the drives", k),
                &new(k).f[..4],
                &expected.f[..4],
                1e-12,
            )?;
            same_mq(&at("axial drag of the drives", k), new(k), new(1))?;
        }
        // Across the drives the axial relative velocity is the flow's alone.
        let mut expected = new(5).clone();
        expected.f[0] += per_unit * 0.8 * flow.abs() * -flow;
        same_f(
            &at("drives moving across their axis", 6),
            &new(6).f[..4],
            &expected.f[..4],
            1e-12,
        )?;
        // F_ext at the centre of mass: R-components of the O-vector, no moment.
        for (k, neutral, psi) in [(7, 1, 0.0_f64), (9, 8, 0.7)] {
            let (s, c) = psi.sin_cos();
            let f_r = [
                c * f_ext[0] + s * f_ext[1],
                -s * f_ext[0] + c * f_ext[1],
                f_ext[2],
            ];
            let mut expected = new(neutral).clone();
            for (f, df) in expected.f.iter_mut().zip(f_r) {
                *f += df;
            }
            same(&at("F_ext on the chassis", k), new(k), &expected, 1e-12)?;
        }
        // The domain comes from the model file too.
        let bad = case(r#""CD_axial": -0.5"#, ahead, level, "");
        let file = self.runs.join(format!("{model}-negative.json"));
        fs::write(&file, bad).map_err(|e| format!("{}: {e}", file.display()))?;
        let o = self.maarco(&self.changed, &["eval", &file.display().to_string()])?;
        if o.code != Some(2)
            || !o.stderr.contains("params.CD_axial")
            || !o.stderr.contains("non-negative")
        {
            return Err(format!(
                "model {model}: eval of a negative CD_axial should fail naming params.CD_axial \
                 and its domain; exit {:?}: {}",
                o.code, o.stderr
            ));
        }
        // The unchanged model must refuse the new input: else the checks above prove nothing.
        let file = self.runs.join(format!("{model}-base-f-ext.json"));
        fs::write(&file, cases[7].replace(r#", "CD_axial": 0"#, ""))
            .map_err(|e| format!("{}: {e}", file.display()))?;
        let o = self.maarco(&self.base, &["eval", &file.display().to_string()])?;
        if o.code != Some(2) || !o.stderr.contains("inputs.F_ext") {
            return Err(format!(
                "model {model}: the unchanged model accepted F_ext (exit {:?}): {}",
                o.code, o.stderr
            ));
        }
        Ok(())
    }

    fn eval_cases(
        &self,
        exe: &Path,
        model: &str,
        tag: &str,
        cases: &[String],
    ) -> Result<Vec<Evaluated>, String> {
        let file = self.runs.join(format!("{model}-{tag}.json"));
        fs::write(&file, format!("[{}]", cases.join(",\n")))
            .map_err(|e| format!("{}: {e}", file.display()))?;
        let out = self.ok(exe, &["eval", &file.display().to_string()])?;
        let v = json::parse(&out).map_err(|e| format!("eval output of {}: {e}", file.display()))?;
        let list = v
            .as_array()
            .ok_or_else(|| format!("eval output of {}: not a list", file.display()))?;
        if list.len() != cases.len() {
            return Err(format!(
                "eval of {}: {} results for {} cases",
                file.display(),
                list.len(),
                cases.len()
            ));
        }
        list.iter()
            .map(|c| {
                Evaluated::from_json(c)
                    .map_err(|e| format!("eval output of {}: {e}", file.display()))
            })
            .collect()
    }

    /// `maarco simulate`: the scenario of the unchanged model, then with the new names.
    fn simulate(&self) -> Result<(), String> {
        let neutral_in = "F_ext = [0, 0, 0]";
        let push = "F_ext = [5, 0, { step = [[0, 0], [1, 2]] }]";
        for model in &self.models {
            let base = self.run(
                &self.base,
                &format!("{model}-base"),
                &scenario(model, "", ""),
            )?;
            let neutral = self.run(
                &self.changed,
                &format!("{model}-neutral"),
                &scenario(model, "CD_axial = 0", neutral_in),
            )?;
            let drag = self.run(
                &self.changed,
                &format!("{model}-drag"),
                &scenario(model, "CD_axial = 0.8", ""),
            )?;
            let pushed = self.run(
                &self.changed,
                &format!("{model}-push"),
                &scenario(model, "CD_axial = 0", push),
            )?;
            let at = |what: &str| format!("model {model}, simulate ({what})");
            neutral_is_unchanged(&base, [&neutral, &drag, &pushed], &at)?;
            drag_and_push_act(&base, &drag, &pushed, &at)?;
            self.scenario_refuses_negative_drag(model, &at)?;
        }
        Ok(())
    }

    /// The domain of the new parameter, in a scenario.
    fn scenario_refuses_negative_drag(
        &self,
        model: &str,
        at: &dyn Fn(&str) -> String,
    ) -> Result<(), String> {
        let file = self.runs.join(format!("{model}-negative.toml"));
        fs::write(&file, scenario(model, "CD_axial = -1", ""))
            .map_err(|e| format!("{}: {e}", file.display()))?;
        let o = self.maarco(
            &self.changed,
            &[
                "simulate",
                &file.display().to_string(),
                "--out",
                "negative",
                "--quiet",
            ],
        )?;
        if o.code != Some(2)
            || !o.stderr.contains("params.CD_axial")
            || !o.stderr.contains("non-negative")
        {
            return Err(format!(
                "{}: exit {:?}: {}",
                at("a negative CD_axial must be refused naming params.CD_axial"),
                o.code,
                o.stderr
            ));
        }
        Ok(())
    }

    /// Write `scenario` as `name.toml`, simulate it with `exe` into `name/`, read the CSV.
    fn run(&self, exe: &Path, name: &str, scenario: &str) -> Result<Csv, String> {
        let file = self.runs.join(format!("{name}.toml"));
        fs::write(&file, scenario).map_err(|e| format!("{}: {e}", file.display()))?;
        self.ok(
            exe,
            &[
                "simulate",
                &file.display().to_string(),
                "--out",
                name,
                "--quiet",
            ],
        )?;
        let csv = self.runs.join(name).join("run.csv");
        Csv::read(&csv)
    }
}

/// The part of `maarco models`' text about `model`.
fn model_section<'t>(text: &'t str, model: &str) -> Result<&'t str, String> {
    let head = format!("model {model}:");
    let start = text
        .find(&head)
        .ok_or_else(|| format!("`maarco models` does not list model {model}"))?;
    let rest = &text[start + head.len()..];
    Ok(&text[start..start + head.len() + rest.find("\nmodel ").unwrap_or(rest.len())])
}

/// The whitespace-separated words of the row of `section` that starts with `name`.
fn row<'t>(section: &'t str, name: &str) -> Result<Vec<&'t str>, String> {
    section
        .lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
        .find(|w| w.first() == Some(&name))
        .ok_or_else(|| format!("`maarco models` has no row for {name}"))
}

/// One case of `maarco eval`'s output.
#[derive(Clone, Debug, PartialEq)]
struct Evaluated {
    m: Vec<f64>,
    f: Vec<f64>,
    qdot: Vec<f64>,
}

impl Evaluated {
    fn from_json(v: &Value) -> Result<Evaluated, String> {
        let numbers = |key: &str, v: Option<&Value>| -> Result<Vec<f64>, String> {
            let mut out = Vec::new();
            let mut stack = vec![v.ok_or_else(|| format!("no `{key}`"))?];
            while let Some(v) = stack.pop() {
                match v {
                    Value::Array(a) => stack.extend(a.iter().rev()),
                    other => out.push(
                        other
                            .as_f64()
                            .ok_or_else(|| format!("`{key}`: not a number"))?,
                    ),
                }
            }
            Ok(out)
        };
        Ok(Evaluated {
            m: numbers("M", v.get("M"))?,
            f: numbers("f", v.get("f"))?,
            qdot: numbers("qdot", v.get("qdot"))?,
        })
    }
}

/// `got` and `want` agree to `rel` relative to the largest of `want`'s magnitudes.
fn same_f(what: &str, got: &[f64], want: &[f64], rel: f64) -> Result<(), String> {
    let scale = want.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
    let worst = got
        .iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    if got.len() != want.len() || worst > rel * scale {
        let mut s = String::new();
        let _ = write!(
            s,
            "{what}: got {got:?}, expected {want:?} (worst difference {worst:e})"
        );
        return Err(s);
    }
    Ok(())
}

/// `M` and `q'` unchanged.
fn same_mq(what: &str, got: &Evaluated, want: &Evaluated) -> Result<(), String> {
    same_f(&format!("{what}, M"), &got.m, &want.m, 1e-14)?;
    same_f(&format!("{what}, qdot"), &got.qdot, &want.qdot, 1e-14)
}

/// `M`, `f` and `q'` agree.
fn same(what: &str, got: &Evaluated, want: &Evaluated, rel: f64) -> Result<(), String> {
    same_f(&format!("{what}, f"), &got.f, &want.f, rel)?;
    same_mq(what, got, want)
}

/// A CSV file of `maarco simulate`: its header and numbers.
/// The scenario the simulate checks run: `params` and `inputs` lines added to a fixed run.
fn scenario(model: &str, params: &str, inputs: &str) -> String {
    format!(
        "model = \"{model}\"\nname = \"run\"\nduration = 3.0\noutput_interval = 0.5\n\
         rtol = 1e-11\natol = 1e-13\n\
         [params]\nm_px = 0.5\n{params}\n\
         [inputs]\nT2 = 10\nT5 = 10\nB2 = 4.905\nB5 = 4.905\n{inputs}\n"
    )
}

/// Column `name` of `run` (its presence checked before).
fn column(run: &Csv, name: &str) -> Vec<f64> {
    let k = run
        .header
        .iter()
        .position(|h| h == name)
        .expect("checked above");
    run.rows.iter().map(|r| r[k]).collect()
}

/// The changed model's runs have the unchanged model's columns and the new input's, and
/// the first of them (`CD_axial = 0`, `F_ext = 0`) the unchanged model's values.
fn neutral_is_unchanged(
    base: &Csv,
    changed: [&Csv; 3],
    at: &dyn Fn(&str) -> String,
) -> Result<(), String> {
    // The new input's columns come last before the kinetic energy.
    let mut expected = base.header.clone();
    let ke = expected.pop().unwrap_or_default();
    expected.extend(["F_ext_x", "F_ext_y", "F_ext_z"].map(String::from));
    expected.push(ke);
    for run in changed {
        if run.header != expected {
            return Err(format!(
                "{}: CSV header {:?}, expected {:?}",
                at("columns"),
                run.header,
                expected
            ));
        }
    }
    for name in &base.header {
        let (a, b) = (column(base, name), column(changed[0], name));
        if a.len() != b.len()
            || a.iter()
                .zip(&b)
                .any(|(x, y)| (x - y).abs() > 1e-9 * (1.0 + x.abs()))
        {
            return Err(format!(
                "{}: column {name} differs: {a:?} against {b:?}",
                at("CD_axial = 0, F_ext = 0 against the unchanged model")
            ));
        }
    }
    Ok(())
}

/// The axial drag slows the rover, the external force pushes it, and the force's columns
/// follow its step.
fn drag_and_push_act(
    base: &Csv,
    drag: &Csv,
    pushed: &Csv,
    at: &dyn Fn(&str) -> String,
) -> Result<(), String> {
    let (x0, x_drag, x_push) = (column(base, "x"), column(drag, "x"), column(pushed, "x"));
    let last = |v: &[f64]| v.last().copied().unwrap_or(f64::NAN);
    let slower = last(&x_drag) < last(&x0) - 1e-3;
    if !slower {
        return Err(format!(
            "{}: x at the end {} with drag, {} without",
            at("CD_axial = 0.8"),
            last(&x_drag),
            last(&x0)
        ));
    }
    // Compared at t = 1 s, before the push's vertical step: a vertical force pitches a
    // model whose forward motion is unstable (maarco_kirchhoff, Munk's moment), which may
    // then end behind; the push along i_O alone carries any model further.
    let times = column(pushed, "t");
    let k1 = times
        .iter()
        .position(|t| (t - 1.0).abs() < 1e-9)
        .unwrap_or(0);
    let at_1 = |v: &[f64]| v.get(k1).copied().unwrap_or(f64::NAN);
    let further = at_1(&x_push) > at_1(&x0) + 1e-2;
    if !further {
        return Err(format!(
            "{}: x at t = 1 s {} pushed, {} not",
            at("F_ext"),
            at_1(&x_push),
            at_1(&x0)
        ));
    }
    let (t, fx, fz) = (
        column(pushed, "t"),
        column(pushed, "F_ext_x"),
        column(pushed, "F_ext_z"),
    );
    for k in 0..t.len() {
        let z = if t[k] >= 1.0 { 2.0 } else { 0.0 };
        if fx[k] != 5.0 || fz[k] != z {
            return Err(format!(
                "{}: at t = {} F_ext_x = {}, F_ext_z = {}; expected 5, {z}",
                at("F_ext columns"),
                t[k],
                fx[k],
                fz[k]
            ));
        }
    }
    Ok(())
}

struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn read(path: &Path) -> Result<Csv, String> {
        let text =
            fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut lines = text.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| format!("{}: empty", path.display()))?
            .split(',')
            .map(String::from)
            .collect();
        let mut rows = Vec::new();
        for (k, l) in lines.enumerate() {
            let row: Result<Vec<f64>, _> = l.split(',').map(str::parse).collect();
            let row = row.map_err(|e| format!("{}: row {}: {e}", path.display(), k + 1))?;
            if row.len() != header.len() {
                return Err(format!(
                    "{}: row {} has {} values for {} columns",
                    path.display(),
                    k + 1,
                    row.len(),
                    header.len()
                ));
            }
            rows.push(row);
        }
        Ok(Csv { header, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tutorial_has_one_edit_of_the_model_file_and_commands() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let page = fs::read_to_string(root.join(TUTORIAL)).unwrap();
        let steps = tutorial::steps(&page).unwrap();
        let edits: Vec<&Step> = steps
            .iter()
            .filter(|s| matches!(s, Step::Edit { .. }))
            .collect();
        assert!(
            matches!(edits.as_slice(), [Step::Edit { file, .. }] if file == MODEL_FILE),
            "{edits:?}"
        );
        let model = fs::read_to_string(root.join(MODEL_FILE)).unwrap();
        if let Step::Edit { function, text, .. } = edits[0] {
            let edited = tutorial::insert_at_end_of(&model, function, text).unwrap();
            assert_eq!(edited.len(), model.len() + text.len());
        }
        let commands: Vec<&str> = steps
            .iter()
            .filter_map(|s| match s {
                Step::Run { command, .. } => Some(command.as_str()),
                _ => None,
            })
            .collect();
        assert!(
            commands
                .iter()
                .any(|c| c.contains("cargo xtask regenerate"))
        );
        assert!(commands.iter().any(|c| c.contains("--bin maarco")));
    }

    #[test]
    fn the_workspace_crates_builds_are_told_from_the_dependencies() {
        for ours in [
            "maarco-cli-0d2a74488ef867e9",
            "libmaarco_generated-4e829d23927402f2.rlib",
            "maarco_generate-afcf2d862c338fc0.d",
            "maarco-bfb73d13028750e6",
            "maarco",
            "xtask-1234",
        ] {
            assert!(is_workspace_unit(ours), "{ours}");
        }
        for theirs in [
            "libm-0123.rlib",
            "symbolica-4b44e164009ceb44",
            "libmarco-1.rlib",
            "rug-9",
        ] {
            assert!(!is_workspace_unit(theirs), "{theirs}");
        }
    }

    #[test]
    fn numbers_are_compared_relative_to_the_largest() {
        assert!(same_f("x", &[1.0, 1e-13], &[1.0, 0.0], 1e-12).is_ok());
        assert!(same_f("x", &[1.0, 1e-11], &[1.0, 0.0], 1e-12).is_err());
        assert!(same_f("x", &[1.0], &[1.0, 0.0], 1e-12).is_err());
    }

    #[test]
    fn a_models_row_is_found_in_its_models_section() {
        let text = "model a: A\n    k  -  positive  1  x\nmodel b: B\n    k  m  any  2  y\n";
        assert_eq!(row(model_section(text, "b").unwrap(), "k").unwrap()[1], "m");
        assert_eq!(row(model_section(text, "a").unwrap(), "k").unwrap()[1], "-");
        assert!(model_section(text, "c").is_err());
        assert!(row(model_section(text, "a").unwrap(), "z").is_err());
    }
}
