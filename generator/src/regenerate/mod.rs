//! What `cargo xtask regenerate` produces from the shipped models
//! ([`crate::models::SHIPPED`]): each model's module of `generated/` and its
//! review snapshots ([`one_model`]), the crate's other files ([`crate_root`]), the
//! generated region of the API page ([`api_doc`]); and how it is written, or
//! checked with `--check` ([`files`]), and what changed, for a reviewer
//! ([`summary`]).

pub mod api_doc;
pub mod crate_root;
pub mod files;
pub mod summary;

pub use files::{HEADER, OutFile, REGION_BEGIN, REGION_END, Region, rustfmt, stale, write};

use crate::algebra::expr::with_fresh_symbols;
use crate::backend::module::{Formatting, generate};
use crate::backend::optimize::Settings;
use crate::cost::OpCount;
use crate::error::Result;
use crate::front::Model;
use crate::models::Shipped;
use crate::review::snapshot;
use files::generated;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Stage timings of one model.
#[derive(Clone, Debug)]
pub struct Timing {
    /// Model name.
    pub model: String,
    /// Kane's method without simplification, and the choice of its forms.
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
    /// Regions of hand-written files.
    pub regions: Vec<Region>,
    /// Per model timings.
    pub timings: Vec<Timing>,
    /// Per model and function operation counts.
    pub ops: Vec<(String, String, OpCount)>,
}

/// What one model produces.
pub struct ModelOutput {
    /// The generated module's text (without its generated-file line), being formatted.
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
    let (eq, jacobians) = crate::backend::equations(model, settings)?;
    let total = t.elapsed();
    let simplify = eq.names.trig.time.get();
    let m = generate(model, &eq, jacobians.as_ref(), settings)
        .map_err(|e| e.in_function(&format!("model `{}`", model.name)))?;
    let mut snapshots: Vec<(String, String)> = ["mass_matrix", "forcing", "kinematics"]
        .iter()
        .map(|f| (f.to_string(), snapshot::text(model, &eq, f)))
        .collect();
    if let Some(j) = &jacobians {
        let text = snapshot::jacobian_text(model, &eq, j);
        snapshots.push(("jacobians".to_string(), text));
        if let Some(s) = &j.parameters {
            let text = snapshot::sensitivity_text(model, &eq, s);
            snapshots.push(("param_sensitivities".to_string(), text));
        }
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

/// Build, derive, optimize and emit one shipped model on a fresh symbol table
/// ([`with_fresh_symbols`]), so that what it produces depends on its model file
/// alone, not on the models built before it in this process. The model's atoms
/// stay valid until the next model is built.
pub fn shipped_model(shipped: &Shipped, settings: Settings) -> Result<(Model, ModelOutput)> {
    with_fresh_symbols(|| {
        let model = (shipped.build)();
        let out = one_model(&model, settings)?;
        Ok((model, out))
    })
}

/// Regenerate everything in memory.
pub fn build(settings: Settings) -> Result<Output> {
    build_models(crate::models::SHIPPED, settings)
}

/// Regenerate `shipped` (in this order) in memory, as [`build`] does the shipped models.
pub fn build_models(shipped: &[Shipped], settings: Settings) -> Result<Output> {
    let mut names = Vec::new();
    let mut lists = Vec::new();
    let mut files = Vec::new();
    let mut timings = Vec::new();
    let mut ops = Vec::new();
    let mut mods = String::new();
    let mut vehicles = Vec::new();
    let mut pending = Vec::new();
    for shipped in shipped {
        let (model, out) = shipped_model(shipped, settings)?;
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
        // As text now: the next model's fresh symbol table makes this one's atoms stale.
        lists.push((model.name.clone(), api_doc::model_lists(&model)));
        names.push(model.name);
    }
    // Each module where it was produced, before its snapshots.
    for (k, (at, path, text)) in pending.into_iter().enumerate() {
        let contents = generated(&text.wait()?);
        files.insert(at + k, OutFile { path, contents });
    }
    let root = format!(
        "{}{mods}{}",
        crate_root::LIB_RS,
        crate_root::registry(&names, &vehicles)
    );
    for (path, text) in [
        ("generated/src/lib.rs", root.as_str()),
        ("generated/src/model.rs", crate_root::MODEL_RS),
        ("generated/src/math.rs", crate_root::MATH_RS),
    ] {
        files.push(OutFile {
            path: PathBuf::from(path),
            contents: rustfmt(&generated(text))?,
        });
    }
    let regions = vec![Region {
        path: PathBuf::from(api_doc::API_DOC),
        text: api_doc::region(&lists),
    }];
    Ok(Output {
        files,
        regions,
        timings,
        ops,
    })
}
