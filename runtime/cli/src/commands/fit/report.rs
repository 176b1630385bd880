//! `maarco fit`'s table and JSON.

use crate::output::{WRITTEN_BY, signature};
use maarco_generated::model::ModelInfo;
use maarco_sim::fit::Fit;
use serde_json::{Map, Value, json};

/// A number for JSON: `null` where it is not finite (a standard error the data do not
/// determine).
fn num(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// `name -> value` in the free parameters' order.
fn by_name(names: &[&str], values: &[f64]) -> Value {
    let mut m = Map::new();
    for (n, &v) in names.iter().zip(values) {
        m.insert((*n).to_string(), num(v));
    }
    Value::Object(m)
}

/// The JSON document of `--out` (runtime/cli/SCENARIOS.md, "Fitting parameters").
pub fn json(
    scenario: &str,
    f: &Fit,
    columns: &[&str],
    info: &ModelInfo,
    figure: &str,
    seconds: f64,
) -> String {
    let units: Map<String, Value> = f
        .free
        .iter()
        .map(|&k| (info.params[k].name.to_string(), json!(info.params[k].unit)))
        .collect();
    let mut identifiable = Map::new();
    for (n, &b) in f.names.iter().zip(&f.identifiable) {
        identifiable.insert((*n).to_string(), json!(b));
    }
    let doc = json!({
        WRITTEN_BY: signature("fit"),
        "scenario": scenario,
        "model": info.name,
        "free": f.names,
        "units": units,
        "estimate": by_name(&f.names, &f.estimate),
        "std_error": by_name(&f.names, &f.std_error),
        "std_error_scaled_by_residual_variance": f.sigma_estimated,
        "correlation": f.correlation.iter().map(|row| row.iter().map(|&x| num(x)).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "initial": by_name(&f.names, &f.initial),
        "cost": num(f.cost),
        "iterations": f.iterations,
        "evaluations": f.evaluations,
        "converged": f.converged,
        "residual_rms": by_name(columns, &f.residual_rms),
        "sigma": by_name(columns, &f.sigma),
        "sigma_estimated": f.sigma_estimated,
        "identifiable": identifiable,
        "unidentified": f.unidentified,
        "rows": f.fitted.len() / columns.len().max(1),
        "figure": figure,
        "seconds": seconds,
    });
    serde_json::to_string_pretty(&doc).expect("JSON of numbers and names") + "\n"
}

/// The table on stdout.
pub fn table(scenario: &str, f: &Fit, columns: &[&str], info: &ModelInfo) -> String {
    let mut t = format!(
        "fit of {scenario} (model {}): {} in {} iterations ({} runs), cost {:.6e}\n",
        info.name,
        if f.converged {
            "converged"
        } else {
            "NOT converged"
        },
        f.iterations,
        f.evaluations,
        f.cost
    );
    t.push_str(&format!(
        "  {:<10} {:>14} {:>14} {:>12} {:>8}  unit\n",
        "parameter", "initial", "estimate", "std_error", "ident."
    ));
    for i in 0..f.names.len() {
        let se = if f.std_error[i].is_finite() {
            format!("{:.4e}", f.std_error[i])
        } else {
            "-".to_string()
        };
        t.push_str(&format!(
            "  {:<10} {:>14.6e} {:>14.6e} {:>12} {:>8}  {}\n",
            f.names[i],
            f.initial[i],
            f.estimate[i],
            se,
            if f.identifiable[i] { "yes" } else { "NO" },
            info.params[f.free[i]].unit
        ));
    }
    t.push_str(&format!(
        "  std_error: Gauss-Newton covariance{}\n",
        if f.sigma_estimated {
            ", scaled by the residual variance (no --sigma: the noise of each column estimated from the residuals)"
        } else {
            " with the --sigma noise"
        }
    ));
    t.push_str("  residual RMS:");
    for (c, r) in columns.iter().zip(&f.residual_rms) {
        t.push_str(&format!(" {c} {r:.3e}"));
    }
    t.push('\n');
    for u in &f.unidentified {
        t.push_str(&format!("  not identifiable: {u}\n"));
    }
    t
}
