//! A scenario file's `[sweep]` table into the core's [`Plan`] (format:
//! `runtime/cli/SCENARIOS.md`, "Sweeps"); every error names the file, the key and the
//! line.

use super::syntax::toml_error;
use super::values::Ctx;
use crate::Error;
use maarco_generated::model::ModelInfo;
use maarco_sim::Scenario;
use maarco_sim::sweep::{Law, Plan, Swept};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use toml::Spanned;

/// The file as the sweep reads it: its `[sweep]` table only (the rest is the scenario's).
#[derive(Deserialize)]
struct OnlySweep {
    sweep: Option<Spanned<RawSweep>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    runs: Option<Spanned<toml::Value>>,
    seed: Option<Spanned<toml::Value>>,
    params: Option<BTreeMap<String, Spanned<toml::Value>>>,
    inputs: Option<BTreeMap<String, Spanned<toml::Value>>>,
}

/// What a law is written as, for messages.
const LAWS: &str = "{ normal = [mean, sd] }, { uniform = [low, high] }, { lognormal = [mu, \
                    sigma] } or { grid = [v1, v2, ...] }";

/// The plan of the `[sweep]` table of the scenario file `file` (text `src`), whose
/// scenario `base` was parsed from the same text; `None` without a `[sweep]` table.
pub fn parse_sweep(
    file: &str,
    src: &str,
    base: &Scenario,
    info: &ModelInfo,
) -> Result<Option<Plan>, Error> {
    let cx = Ctx { file, src };
    let de = toml::Deserializer::parse(src).map_err(|e| toml_error(&cx, &e, String::new()))?;
    let raw: OnlySweep = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e
            .path()
            .to_string()
            .replace(".$__serde_spanned_private_value", "")
            .replace("$__serde_spanned_private_value", "");
        toml_error(
            &cx,
            e.inner(),
            if path == "." { String::new() } else { path },
        )
    })?;
    let Some(sweep) = raw.sweep else {
        return Ok(None);
    };
    let table = sweep.span();
    let sweep = sweep.into_inner();
    let runs = match &sweep.runs {
        Some(v) => whole(&cx, v, "sweep.runs", 1)?,
        None => return Err(cx.err(table, "sweep.runs", "missing: how many runs per grid point")),
    };
    let seed = match &sweep.seed {
        Some(v) => whole(&cx, v, "sweep.seed", 0)?,
        None => 0,
    };
    let mut swept = Vec::new();
    let mut spans: BTreeMap<&'static str, (String, Range<usize>)> = BTreeMap::new();
    for (section, entries) in [("params", &sweep.params), ("inputs", &sweep.inputs)] {
        for (name, v) in entries.iter().flatten() {
            let key = format!("sweep.{section}.{name}");
            let law = law(&cx, v, &key)?;
            let s = if section == "params" {
                Swept::param(info, name, law)
            } else {
                Swept::input(info, name, law)
            }
            .map_err(|e| cx.err(v.span(), &key, e.0))?;
            spans.insert(s.name, (key, v.span()));
            swept.push(s);
        }
    }
    if swept.is_empty() {
        return Err(cx.err(
            table,
            "sweep",
            "sweeps nothing: give [sweep.params] or [sweep.inputs] (each name with a law: \
             normal, uniform, lognormal or grid)",
        ));
    }
    let at = |name: Option<&'static str>| match name.and_then(|n| spans.get(n)) {
        Some((key, span)) => (key.clone(), span.clone()),
        None => (
            "sweep.runs".to_string(),
            sweep.runs.as_ref().map_or(table.clone(), |r| r.span()),
        ),
    };
    let plan = Plan::new(seed, runs, swept).map_err(|e| {
        let (key, span) = at(e.name);
        cx.err(span, &key, e.message)
    })?;
    plan.check_base(info, base).map_err(|e| {
        let (key, span) = at(e.name);
        cx.err(span, &key, e.message)
    })?;
    Ok(Some(plan))
}

/// A whole number at least `min`: an integer, or a float with no fraction (`1e5`).
fn whole(cx: &Ctx<'_>, v: &Spanned<toml::Value>, key: &str, min: u64) -> Result<u64, Error> {
    let err = |m: String| cx.err(v.span(), key, m);
    let n = match v.get_ref() {
        toml::Value::Integer(i) if *i >= 0 => *i as u64,
        toml::Value::Integer(i) => return Err(err(format!("must be at least {min}, found {i}"))),
        toml::Value::Float(x) if x.is_finite() && x.fract() == 0.0 && *x >= 0.0 && *x < 9.2e18 => {
            *x as u64
        }
        toml::Value::Float(x) => {
            return Err(err(format!(
                "expected a whole number at least {min}, found {x:?}"
            )));
        }
        other => {
            return Err(err(format!(
                "expected an integer, found {}",
                other.type_str()
            )));
        }
    };
    if n < min {
        return Err(err(format!("must be at least {min}, found {n}")));
    }
    Ok(n)
}

/// A law: an inline table with one of `normal`, `uniform`, `lognormal`, `grid`.
fn law(cx: &Ctx<'_>, v: &Spanned<toml::Value>, key: &str) -> Result<Law, Error> {
    let span = v.span();
    let toml::Value::Table(t) = v.get_ref() else {
        let hint = if matches!(v.get_ref(), toml::Value::Integer(_) | toml::Value::Float(_)) {
            " (a fixed value goes in [params] or [inputs])"
        } else {
            ""
        };
        return Err(cx.err(
            span,
            key,
            format!(
                "expected a law, {LAWS}, found {}{hint}",
                v.get_ref().type_str()
            ),
        ));
    };
    let mut it = t.iter();
    let (Some((kind, value)), None) = (it.next(), it.next()) else {
        return Err(cx.err(
            span,
            key,
            format!("expected exactly one law, {LAWS}, found {} keys", t.len()),
        ));
    };
    let key = format!("{key}.{kind}");
    let numbers = |want: Option<usize>, what: &str| -> Result<Vec<f64>, Error> {
        let toml::Value::Array(a) = value else {
            return Err(cx.err(
                span.clone(),
                &key,
                format!("expected an array [{what}], found {}", value.type_str()),
            ));
        };
        if let Some(n) = want
            && a.len() != n
        {
            return Err(cx.err(
                span.clone(),
                &key,
                format!("expected [{what}], {n} numbers, found {}", a.len()),
            ));
        }
        a.iter()
            .enumerate()
            .map(|(k, x)| cx.number(x, span.clone(), &format!("{key}[{k}]")))
            .collect()
    };
    let law = match kind.as_str() {
        "normal" => {
            let v = numbers(Some(2), "mean, sd")?;
            Law::Normal {
                mean: v[0],
                sd: v[1],
            }
        }
        "uniform" => {
            let v = numbers(Some(2), "low, high")?;
            Law::Uniform {
                low: v[0],
                high: v[1],
            }
        }
        "lognormal" => {
            let v = numbers(Some(2), "mu, sigma")?;
            Law::LogNormal {
                mu: v[0],
                sigma: v[1],
            }
        }
        "grid" => Law::Grid(numbers(None, "v1, v2, ...")?),
        other => {
            return Err(cx.err(
                span,
                &key,
                format!(
                    "unknown law \"{}\", expected {LAWS}",
                    crate::text::clip(other)
                ),
            ));
        }
    };
    Ok(law)
}
