//! Which files `cargo xtask regenerate` writes, and `--check`.

use crate::emit::HEADER;
use crate::kane::derive;
use crate::model::Model;
use crate::module::generate;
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

/// The models written to `generated/`.
pub fn shipped_models() -> Vec<Model> {
    vec![
        crate::models::maarco::model(),
        crate::models::pendulum::model(2),
    ]
}

/// One model's output: module text, snapshot texts by function, timings, op counts.
pub type ModelOutput = (
    String,
    Vec<(String, String)>,
    Timing,
    Vec<(String, OpCount)>,
);

/// Derive, optimize and emit one model; returns its module text and costs.
pub fn one_model(model: &Model, settings: Settings) -> Result<ModelOutput, String> {
    let t = Instant::now();
    let eq = derive(model).map_err(|e| e.to_string())?;
    let total = t.elapsed();
    let simplify = eq.names.trig.time.get();
    let m =
        generate(model, &eq, settings).map_err(|e| format!("model `{}`: {}", model.name, e.0))?;
    let snaps = ["mass_matrix", "forcing", "kinematics"]
        .iter()
        .map(|f| (f.to_string(), snapshot::text(model, &eq, f)))
        .collect();
    let timing = Timing {
        model: model.name.clone(),
        derive: total.saturating_sub(simplify),
        simplify,
        optimize: m.optimize,
        emit: m.emit,
    };
    Ok((m.text, snaps, timing, m.ops))
}

/// Regenerate everything in memory.
pub fn build(settings: Settings) -> Result<Output, String> {
    let models = shipped_models();
    let mut files = Vec::new();
    let mut timings = Vec::new();
    let mut ops = Vec::new();
    let mut mods = String::new();
    for model in &models {
        let (text, snaps, timing, counts) = one_model(model, settings)?;
        files.push(OutFile {
            path: PathBuf::from(format!("generated/src/{}.rs", model.name)),
            contents: text,
        });
        for (f, body) in snaps {
            let name = format!("{}_{f}", model.name);
            files.push(OutFile {
                path: PathBuf::from(format!("generator/tests/snapshots/equations__{name}.snap")),
                contents: snapshot::insta_file(&name, &body),
            });
        }
        timings.push(timing);
        for (f, c) in counts {
            ops.push((model.name.clone(), f, c));
        }
        // Formatted by prettyplease; rustfmt leaves it alone (and is slow on it).
        mods.push_str(&format!("#[rustfmt::skip]\npub mod {};\n", model.name));
    }
    files.push(OutFile {
        path: PathBuf::from("generated/src/lib.rs"),
        contents: rustfmt(&format!("{}{mods}", LIB_RS.replace("{HEADER}", HEADER)))?,
    });
    files.push(OutFile {
        path: PathBuf::from("generated/src/math.rs"),
        contents: rustfmt(&MATH_RS.replace("{HEADER}", HEADER))?,
    });
    Ok(Output {
        files,
        timings,
        ops,
    })
}

/// Format Rust source with the toolchain's `rustfmt`, so the generated files are
/// exactly what `cargo fmt` would leave (and `cargo fmt --check` passes on them).
pub fn rustfmt(text: &str) -> Result<String, String> {
    use std::io::Write;
    let mut child =
        std::process::Command::new(std::env::var("RUSTFMT").unwrap_or_else(|_| "rustfmt".into()))
            .args(["--edition", "2024", "--emit", "stdout", "--quiet"])
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .map_err(|e| {
                format!("cannot run rustfmt (install it with `rustup component add rustfmt`): {e}")
            })?;
    child
        .stdin
        .take()
        .ok_or("rustfmt: no stdin")?
        .write_all(text.as_bytes())
        .map_err(|e| format!("rustfmt: {e}"))?;
    let out = child
        .wait_with_output()
        .map_err(|e| format!("rustfmt: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "rustfmt rejected generated code: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    String::from_utf8(out.stdout).map_err(|e| format!("rustfmt: {e}"))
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
pub fn write(root: &Path, out: &Output) -> Result<Vec<PathBuf>, String> {
    let stale = stale(root, out);
    for p in &stale {
        let full = root.join(p);
        if let Ok(old) = std::fs::read_to_string(&full) {
            let generated = old.starts_with(&format!("//! {HEADER}"))
                || old.contains(snapshot::SNAPSHOT_SOURCE);
            if !generated {
                return Err(format!(
                    "{}: exists and is not a generated file (no `{HEADER}` header); not overwriting it",
                    full.display()
                ));
            }
        }
    }
    for f in out.files.iter().filter(|f| stale.contains(&f.path)) {
        let full = root.join(&f.path);
        if let Some(dir) = full.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(&full, &f.contents).map_err(|e| format!("{}: {e}", full.display()))?;
    }
    Ok(stale)
}

const LIB_RS: &str = r#"//! {HEADER}.
//!
//! Kane's equations of motion, emitted by the MAARCO generator as flat,
//! allocation-free, panic-free `f64` code. No dependencies; `no_std`. With the
//! default `std` feature, square roots and sines use the standard library;
//! without it, the portable implementations of [`math`].
//!
//! Each model module has `Params`, `Inputs`, `mass_matrix`, `forcing` and
//! `kinematics`: solve `M u' = f`, integrate `q' = W(q) u`. `Coefficients`
//! holds the parameter-only work, done once per parameter set; the `_with`
//! functions take it and do only the per-call part.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

pub mod math;
"#;

const MATH_RS: &str = r#"//! {HEADER}.
//!
//! The two transcendental functions the equations need. With the `std`
//! feature they are the standard library's; without it (a bare `no_std`
//! target), portable versions: Newton's square root and a reduced Taylor
//! series for sine and cosine, both within a few ulp of the standard ones
//! (tested against them).
#![allow(clippy::excessive_precision)]

/// Square root.
#[cfg(feature = "std")]
#[inline(always)]
pub fn sqrt(x: f64) -> f64 {
    x.sqrt()
}

/// `(sin x, cos x)`.
#[cfg(feature = "std")]
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

/// Square root (portable: Newton's iteration from an exponent-halving guess).
#[cfg(not(feature = "std"))]
pub fn sqrt(x: f64) -> f64 {
    portable_sqrt(x)
}

/// `(sin x, cos x)` (portable: Cody-Waite reduction, Taylor series on |r| <= pi/4).
#[cfg(not(feature = "std"))]
pub fn sin_cos(x: f64) -> (f64, f64) {
    portable_sin_cos(x)
}

/// The portable square root.
pub fn portable_sqrt(x: f64) -> f64 {
    if x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 || x == f64::INFINITY {
        return x;
    }
    // Scale subnormals up so the bit guess is good; undo it at the end.
    let (x, scale) = if x < f64::MIN_POSITIVE { (x * 18014398509481984.0, 1.0 / 134217728.0) } else { (x, 1.0) };
    let mut y = f64::from_bits((x.to_bits() >> 1) + 0x1FF8_0000_0000_0000);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y = 0.5 * (y + x / y);
    y * scale
}

/// The portable sine and cosine.
pub fn portable_sin_cos(x: f64) -> (f64, f64) {
    if !x.is_finite() {
        return (f64::NAN, f64::NAN);
    }
    // x = k pi/2 + r, pi/2 split in three parts (fdlibm's pio2_1, pio2_2, pio2_3).
    const P1: f64 = 1.57079632673412561417e+00;
    const P2: f64 = 6.07710050630396597660e-11;
    const P3: f64 = 2.02226624871116645580e-21;
    let kf = x * core::f64::consts::FRAC_2_PI;
    let kf = if kf >= 0.0 { (kf + 0.5) as i64 as f64 } else { (kf - 0.5) as i64 as f64 };
    let r = ((x - kf * P1) - kf * P2) - kf * P3;
    let r2 = r * r;
    // Taylor series to r^17 and r^18 in Horner form: truncation below 1e-19 on |r| <= pi/4.
    const SIN: [f64; 9] = [
        1.0,
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362880.0,
        -1.0 / 39916800.0,
        1.0 / 6227020800.0,
        -1.0 / 1307674368000.0,
        1.0 / 355687428096000.0,
    ];
    const COS: [f64; 10] = [
        1.0,
        -0.5,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40320.0,
        -1.0 / 3628800.0,
        1.0 / 479001600.0,
        -1.0 / 87178291200.0,
        1.0 / 20922789888000.0,
        -1.0 / 6402373705728000.0,
    ];
    let s = r * SIN.iter().rev().fold(0.0, |p, c| p * r2 + c);
    let c = COS.iter().rev().fold(0.0, |p, c| p * r2 + c);
    match (kf as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn portable_sqrt_matches_std_within_one_ulp() {
        let mut x = 1.0e-310_f64;
        while x < 1.0e300 {
            let (a, b) = (portable_sqrt(x), x.sqrt());
            assert!((a - b).abs() <= b * 2.3e-16, "sqrt({x}) = {a}, std {b}");
            x *= 1.37;
        }
        assert_eq!(portable_sqrt(0.0), 0.0);
        assert!(portable_sqrt(-1.0).is_nan());
    }

    #[test]
    fn portable_sin_cos_matches_std() {
        let mut x = -1000.0_f64;
        while x < 1000.0 {
            let (s, c) = portable_sin_cos(x);
            assert!((s - x.sin()).abs() < 4e-16 * (1.0 + x.abs() * 1e-3), "sin({x})");
            assert!((c - x.cos()).abs() < 4e-16 * (1.0 + x.abs() * 1e-3), "cos({x})");
            x += 0.0137;
        }
    }
}
"#;
