//! Which files `cargo xtask regenerate` writes, and `--check`.

use crate::emit::HEADER;
use crate::error::{Error, Result};
use crate::jacobian::derive_with_jacobians;
use crate::model::Model;
use crate::module::{Formatting, generate};
use crate::optimize::{OpCount, Settings};
use crate::snapshot;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A file to write, path relative to the workspace root.
pub struct OutFile {
    /// Relative path.
    pub path: PathBuf,
    /// Contents.
    pub contents: String,
}

/// Stage timings of one model.
#[derive(Clone, Debug)]
pub struct Timing {
    /// Model name.
    pub model: String,
    /// Kane's method without simplification.
    pub derive: Duration,
    /// Simplification.
    pub simplify: Duration,
    /// Symbolica's optimizer.
    pub optimize: Duration,
    /// Rust emission and formatting.
    pub emit: Duration,
}

/// Everything one regeneration produces.
pub struct Output {
    /// Files.
    pub files: Vec<OutFile>,
    /// Per model timings.
    pub timings: Vec<Timing>,
    /// Per model and function operation counts.
    pub ops: Vec<(String, String, OpCount)>,
}

/// The crate root of `generated/`, after its generated-file line; the model
/// modules are appended. A real file, so editors and rustfmt see Rust.
const LIB_RS: &str = include_str!("../templates/lib.rs");
/// `generated/src/math.rs` after its generated-file line.
const MATH_RS: &str = include_str!("../templates/math.rs");
/// `generated/src/model.rs` (the metadata types and the `Vehicle` trait) after
/// its generated-file line.
const MODEL_RS: &str = include_str!("../templates/model.rs");

/// The models written to `generated/`, in order, each as the function that
/// builds it. Building a model creates its symbols, and Symbolica orders terms
/// by when their symbols were created; so each is built only when its turn
/// comes, and a model added at the end leaves the files of those before it
/// unchanged.
pub fn shipped_models() -> Vec<Box<dyn Fn() -> Model>> {
    use crate::models::{maarco, pendulum};
    let mut models: Vec<Box<dyn Fn() -> Model>> = Vec::new();
    for drag in maarco::DRAG_LAWS {
        models.push(Box::new(move || maarco::model(maarco::Options { drag })));
    }
    for n in [2, 4] {
        models.push(Box::new(move || pendulum::model(n)));
    }
    models
}

/// What one model produces.
pub struct ModelOutput {
    /// The generated module's text, being formatted.
    pub module: Formatting,
    /// The review snapshots: `(function, text)`.
    pub snapshots: Vec<(String, String)>,
    /// Stage timings.
    pub timing: Timing,
    /// Operation counts per function and level.
    pub ops: Vec<(String, OpCount)>,
    /// True when the module implements `model::Vehicle`.
    pub vehicle: bool,
}

/// Derive, optimize and emit one model.
pub fn one_model(model: &Model, settings: Settings) -> Result<ModelOutput> {
    let t = Instant::now();
    let eq = derive_with_jacobians(model)?;
    let total = t.elapsed();
    let simplify = eq.names.trig.time.get();
    let m = generate(model, &eq, settings)
        .map_err(|e| e.in_function(&format!("model `{}`", model.name)))?;
    let mut snapshots: Vec<(String, String)> = ["mass_matrix", "forcing", "kinematics"]
        .iter()
        .map(|f| (f.to_string(), snapshot::text(model, &eq, f)))
        .collect();
    if let Some(text) = snapshot::jacobian_text(model, &eq) {
        snapshots.push(("jacobians".to_string(), text));
    }
    let timing = Timing {
        model: model.name.clone(),
        derive: total.saturating_sub(simplify),
        simplify,
        optimize: m.optimize,
        emit: m.emit,
    };
    Ok(ModelOutput {
        module: m.text,
        snapshots,
        timing,
        ops: m.ops,
        vehicle: m.vehicle,
    })
}

/// Regenerate everything in memory.
pub fn build(settings: Settings) -> Result<Output> {
    let mut models = Vec::new();
    let mut files = Vec::new();
    let mut timings = Vec::new();
    let mut ops = Vec::new();
    let mut mods = String::new();
    let mut vehicles = Vec::new();
    let mut pending = Vec::new();
    for build_model in shipped_models() {
        let model = build_model();
        let out = one_model(&model, settings)?;
        pending.push((
            files.len(),
            PathBuf::from(format!("generated/src/{}.rs", model.name)),
            out.module,
        ));
        for (f, body) in out.snapshots {
            let name = format!("{}_{f}", model.name);
            files.push(OutFile {
                path: PathBuf::from(format!("generator/tests/snapshots/equations__{name}.snap")),
                contents: snapshot::insta_file(&name, &body),
            });
        }
        if out.vehicle {
            vehicles.push(model.name.clone());
        }
        timings.push(out.timing);
        for (f, c) in out.ops {
            ops.push((model.name.clone(), f, c));
        }
        // Formatted by prettyplease; rustfmt leaves it alone (and is slow on it).
        mods.push_str(&format!("#[rustfmt::skip]\npub mod {};\n", model.name));
        models.push(model);
    }
    // Each module where it was produced, before its snapshots.
    for (k, (at, path, text)) in pending.into_iter().enumerate() {
        let contents = text.wait()?;
        files.insert(at + k, OutFile { path, contents });
    }
    files.push(OutFile {
        path: PathBuf::from("generated/src/lib.rs"),
        contents: rustfmt(&format!(
            "//! {HEADER}.\n{LIB_RS}{mods}{}",
            registry(&models, &vehicles)
        ))?,
    });
    files.push(OutFile {
        path: PathBuf::from("generated/src/model.rs"),
        contents: rustfmt(&format!("//! {HEADER}.\n{MODEL_RS}"))?,
    });
    files.push(OutFile {
        path: PathBuf::from("generated/src/math.rs"),
        contents: rustfmt(&format!("//! {HEADER}.\n{MATH_RS}"))?,
    });
    Ok(Output {
        files,
        timings,
        ops,
    })
}

/// The crate root's list of every model and the dispatch to a vehicle model by name.
fn registry(models: &[Model], vehicles: &[String]) -> String {
    let infos: Vec<String> = models
        .iter()
        .map(|m| format!("&{}::INFO", m.name))
        .collect();
    let arms: String = vehicles
        .iter()
        .map(|v| format!("        \"{v}\" => Some(visitor.visit::<{v}::Model>()),\n"))
        .collect();
    let names: Vec<String> = vehicles.iter().map(|v| format!("\"{v}\"")).collect();
    format!(
        "\n/// Every model of this crate.\npub const MODELS: [&model::ModelInfo; {}] = [{}];\n\n\
/// The vehicle models (those implementing [`model::Vehicle`]), by name.\npub const VEHICLES: [&str; {}] = [{}];\n\n\
/// Run `visitor` with the vehicle model called `name`; `None` when there is no such model.\n\
pub fn with_vehicle<V: model::VehicleVisitor>(name: &str, visitor: V) -> Option<V::Output> {{\n    match name {{\n{arms}        _ => None,\n    }}\n}}\n",
        infos.len(),
        infos.join(", "),
        names.len(),
        names.join(", ")
    )
}

/// Format Rust source with the toolchain's `rustfmt`, so the generated files are
/// exactly what `cargo fmt` would leave (and `cargo fmt --check` passes on them).
pub fn rustfmt(text: &str) -> Result<String> {
    use std::io::Write;
    let fail = |e: std::io::Error| Error::Rustfmt(e.to_string());
    let mut child =
        std::process::Command::new(std::env::var("RUSTFMT").unwrap_or_else(|_| "rustfmt".into()))
            .args(["--edition", "2024", "--emit", "stdout", "--quiet"])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .map_err(|e| {
                Error::Rustfmt(format!(
                    "cannot run it (install it with `rustup component add rustfmt`): {e}"
                ))
            })?;
    child
        .stdin
        .take()
        .ok_or_else(|| Error::Rustfmt("no stdin".into()))?
        .write_all(text.as_bytes())
        .map_err(fail)?;
    let out = child.wait_with_output().map_err(fail)?;
    if !out.status.success() {
        return Err(Error::Rustfmt(format!(
            "rejected generated code: {}",
            String::from_utf8_lossy(&out.stderr)
        )));
    }
    String::from_utf8(out.stdout).map_err(|e| Error::Rustfmt(e.to_string()))
}

/// Files under `root` that differ from `out` (missing ones included).
pub fn stale(root: &Path, out: &Output) -> Vec<PathBuf> {
    out.files
        .iter()
        .filter(|f| {
            std::fs::read_to_string(root.join(&f.path)).ok().as_deref() != Some(f.contents.as_str())
        })
        .map(|f| f.path.clone())
        .collect()
}

/// Write the stale files. A file that exists but does not carry the
/// generated-file header was written by someone, and is never overwritten.
pub fn write(root: &Path, out: &Output) -> Result<Vec<PathBuf>> {
    let stale = stale(root, out);
    for p in &stale {
        let full = root.join(p);
        if let Ok(old) = std::fs::read_to_string(&full) {
            let generated = old.starts_with(&format!("//! {HEADER}"))
                || old.contains(snapshot::SNAPSHOT_SOURCE);
            if !generated {
                return Err(Error::NotGenerated(full));
            }
        }
    }
    for f in out.files.iter().filter(|f| stale.contains(&f.path)) {
        let full = root.join(&f.path);
        if let Some(dir) = full.parent() {
            std::fs::create_dir_all(dir).map_err(|source| Error::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        }
        std::fs::write(&full, &f.contents).map_err(|source| Error::Io {
            path: full.clone(),
            source,
        })?;
    }
    Ok(stale)
}
