//! The generated module's header: the model's title and the operation count of
//! every function at every level.

use crate::optimize::OpCount;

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
            "//! - `mass_matrix_with` and `forcing_with` together, per call: {}; with a `Configuration` reused (it holds `M`), `forcing_in` alone: {}\n",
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

/// The header line of one compiled function or level.
fn line(n: &str, c: &OpCount, configured: bool) -> String {
    if let Some(f) = n.strip_suffix(" coefficients") {
        format!("//! - `{f}`, once per parameter set (in `Coefficients::new`): {c}\n")
    } else if n == "mass_matrix_and_forcing" {
        format!("//! - `{n}`, `M` and `f` from `Params` as one program (nothing staged): {c}\n")
    } else if n == "configuration" {
        format!(
            "//! - `Configuration::new` (`M` and the configuration part of `f`, sharing their sines and cosines), once per configuration: {c}\n"
        )
    } else if let Some(f) = n.strip_suffix(" configuration") {
        format!(
            "//! - `{f}`, its configuration part alone (what `{f}_with` adds to every call; `Configuration::new` shares it with `M`): {c}\n"
        )
    } else if configured {
        format!("//! - `{n}`, per call with a `Configuration` (`{n}_in`): {c}\n")
    } else if n == "mass_matrix" || n == "forcing" {
        format!(
            "//! - `{n}`, per call (`{n}_with`; `{n}` from `Params` adds the coefficients): {c}\n"
        )
    } else {
        format!("//! - `{n}`: {c}\n")
    }
}
