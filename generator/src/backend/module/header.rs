//! The generated module's header: the model's title and the operation count of
//! every function at every level.

use crate::backend::optimize::OpCount;

/// The `//!` lines after the generated-file line: title, then one line per
/// compiled function and level, then the per-call totals.
pub fn header(title: &str, ops: &[(String, OpCount)]) -> String {
    let total_mf = ops
        .iter()
        .filter(|(n, _)| n == "mass_matrix" || n == "forcing")
        .fold(OpCount::default(), |a, (_, c)| a.plus(c));
    let mut header = format!(
        "//! {title}\n//!\n//! Operation counts (each binary `+ - * /` one operation, each call one):\n"
    );
    let configured = |n: &str| ops.iter().any(|(m, _)| *m == format!("{n} configuration"));
    for (n, c) in ops {
        header.push_str(&line(n, c, configured(n)));
    }
    let count = |n: &str| ops.iter().find(|(m, _)| m == n).map(|(_, c)| c.total());
    match count("forcing configuration") {
        Some(cfg) => header.push_str(&format!(
            "//! - `Coefficients::mass_matrix` and `Coefficients::forcing` together, per call: {}; with a `Configuration` reused (it holds `M`), `Configuration::forcing` alone: {}\n",
            total_mf.total() + cfg,
            count("forcing").unwrap_or(0)
        )),
        None => header.push_str(&format!(
            "//! - `mass_matrix` and `forcing` together, per call: {}\n",
            total_mf.total()
        )),
    }
    header
}

/// The types holding a function's parameter-only and configuration-only
/// work: the Jacobians and the parameter sensitivities have their own.
fn level_types(function: &str) -> (&'static str, &'static str) {
    if function == "jacobians" {
        ("JacobianCoefficients", "JacobianConfiguration")
    } else if function == "param_sensitivities" {
        ("SensitivityCoefficients", "SensitivityConfiguration")
    } else {
        ("Coefficients", "Configuration")
    }
}

/// The header line of one compiled function or level.
fn line(n: &str, c: &OpCount, configured: bool) -> String {
    if let Some(f) = n.strip_suffix(" coefficients") {
        let (k, _) = level_types(f);
        format!("//! - `{f}`, once per parameter set (in `{k}::new`): {c}\n")
    } else if n == "mass_matrix_and_forcing" {
        format!("//! - `{n}`, `M` and `f` from `Params` as one program (nothing staged): {c}\n")
    } else if n == "configuration" {
        format!(
            "//! - `Configuration::new` (`M` and the configuration part of `f`, sharing their sines and cosines), once per configuration: {c}\n"
        )
    } else if let Some(f) = n.strip_suffix(" configuration") {
        let (k, cfg) = level_types(f);
        let once = if k == "Coefficients" {
            format!("`{cfg}::new` shares it with `M`")
        } else {
            format!("`{cfg}::new` computes it once")
        };
        format!(
            "//! - `{f}`, its configuration part alone (what `{k}::{f}` adds to every call; {once}): {c}\n"
        )
    } else if configured {
        let (_, cfg) = level_types(n);
        format!("//! - `{n}`, per call with a `{cfg}` (`{cfg}::{n}`): {c}\n")
    } else if n == "mass_matrix" || n == "forcing" {
        format!(
            "//! - `{n}`, per call (`Coefficients::{n}`; `{n}` from `Params` adds the coefficients): {c}\n"
        )
    } else {
        format!("//! - `{n}`: {c}\n")
    }
}
