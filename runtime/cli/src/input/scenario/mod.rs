//! Scenario TOML files into [`Scenario`] values, validated: the format is documented in
//! `runtime/cli/SCENARIOS.md`; every error names the file, the key and the line.
//!
//! - `syntax`: the text into its raw shape, the parser's errors in the file's terms.
//! - `values`: numbers, knots, profiles and state vectors, each checked where it is.
//! - `timing`: the duration, the output interval, the rows and the inputs' knots.
//! - `model`: the model, its parameters and inputs, and the physical rules.

mod model;
mod syntax;
mod timing;
mod values;

pub use syntax::MAX_VALUES;
pub(crate) use timing::knot_times;
pub use timing::{MAX_ROWS, resolution, unresolved};

use crate::Error;
use crate::output::MAX_FILE_NAME;
use maarco_ode::{Method, Options};
use maarco_sim::{Scenario, SimConfig};
use syntax::RawScenario;
use values::Ctx;

/// The longest scenario name, in characters (it names the output files).
pub const MAX_NAME: usize = 100;

// Output files are `<name>.csv` and `<name>.svg`: the name must leave room for them.
const _: () = assert!(MAX_NAME + 4 <= MAX_FILE_NAME);

/// Values from the command line that replace the file's: `--duration` and `--dt`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Overrides {
    /// `--duration` \[s\].
    pub duration: Option<f64>,
    /// `--dt` \[s\] (the output interval).
    pub output_interval: Option<f64>,
    /// Treat the file's `output_interval` as a default, shortened to a shorter
    /// `--duration` (for the embedded paper files, which the user did not write).
    pub interval_is_default: bool,
}

/// Parse and validate a scenario. `file` is used in messages and, without a `name` key,
/// its stem gives the scenario name.
pub fn parse_scenario(file: &str, src: &str) -> Result<Scenario, Error> {
    parse_scenario_with(file, src, None, &Overrides::default())
}

/// [`parse_scenario`] for the model `model` instead of the one the file names (for
/// `maarco paper --model`); names are checked against that model.
pub fn parse_scenario_for(file: &str, src: &str, model: Option<&str>) -> Result<Scenario, Error> {
    parse_scenario_with(file, src, model, &Overrides::default())
}

/// [`parse_scenario_for`] with the command line's `--duration` and `--dt` in place of
/// the file's values: checked as the file's are, and a message names where each value
/// came from (the flag, the file's key and line, or the default). The checks run in the
/// file's order, so the first error is the first a reader of it meets.
pub fn parse_scenario_with(
    file: &str,
    src: &str,
    model: Option<&str>,
    overrides: &Overrides,
) -> Result<Scenario, Error> {
    let cx = Ctx { file, src };
    let raw = syntax::read(&cx)?;
    let name = name(&cx, &raw)?;
    let (duration, output_interval) = timing::times(&cx, &raw, overrides)?;
    let options = options(&cx, &raw)?;
    let (q0, u0) = match &raw.initial {
        None => ([0.0; 6], [0.0; 6]),
        Some(i) => (cx.six(&i.q, "initial.q")?, cx.six(&i.u, "initial.u")?),
    };
    let info = model::choose(&cx, &raw, model)?;
    let params = model::params(&cx, &raw, info)?;
    let inputs = model::inputs(&cx, &raw, info)?;
    timing::check_knots(&cx, &raw, info, &inputs, duration)?;
    model::check_physical(&cx, &raw, info, &params, &inputs, duration)?;
    Ok(Scenario {
        name,
        description: raw.description.unwrap_or_default(),
        config: SimConfig {
            duration,
            output_interval,
            options,
            attitude: raw.attitude.unwrap_or_default().into(),
            q0,
            u0,
        },
        model: info.name,
        params,
        inputs,
    })
}

/// The scenario's name: its `name` key, or the file's stem made a name.
fn name(cx: &Ctx<'_>, raw: &RawScenario) -> Result<String, Error> {
    let file = cx.file;
    Ok(match &raw.name {
        Some(n) => {
            let s = n.get_ref();
            if s.is_empty()
                || !s
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err(cx.err(
                    n.span(),
                    "name",
                    "must be non-empty and use only letters, digits, '_' and '-'",
                ));
            }
            if s.chars().count() > MAX_NAME {
                return Err(cx.err(
                    n.span(),
                    "name",
                    format!(
                        "{} characters long, more than {MAX_NAME} (it names the output files)",
                        s.chars().count()
                    ),
                ));
            }
            s.clone()
        }
        None => {
            let stem = std::path::Path::new(file)
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("scenario");
            let name: String = stem
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '-' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect();
            if name.chars().count() > MAX_NAME {
                return Err(cx.err(
                    0..0,
                    "name",
                    format!(
                        "the file name gives the scenario name, {} characters long, more than \
                         {MAX_NAME} (it names the output files): set `name = \"...\"` in the file",
                        name.chars().count()
                    ),
                ));
            }
            name
        }
    })
}

/// The integrator's settings: the file's, the defaults for the rest.
fn options(cx: &Ctx<'_>, raw: &RawScenario) -> Result<Options, Error> {
    let mut options = Options::default();
    if let Some(s) = &raw.rtol {
        let x = cx.finite(s, "rtol")?;
        if !(1e-14..=0.1).contains(&x) {
            return Err(cx.err(
                s.span(),
                "rtol",
                format!("out of range [1e-14, 0.1]: {x:?}"),
            ));
        }
        options.rtol = x;
    }
    if let Some(s) = &raw.atol {
        let x = cx.finite(s, "atol")?;
        if !(x > 0.0 && x <= 1.0) {
            return Err(cx.err(s.span(), "atol", format!("out of range (0, 1]: {x:?}")));
        }
        options.atol = x;
    }
    if let Some(s) = &raw.max_steps {
        options.max_steps = cx.step_count(s)?;
    }
    if let Some(s) = &raw.integrator {
        options.method = Method::from_name(s.get_ref())
            .ok_or_else(|| cx.err(s.span(), "integrator", unknown_method(s.get_ref())))?;
    }
    Ok(options)
}

/// `unknown integrator "NAME", expected "dopri5", "dop853" or "adams"`.
fn unknown_method(name: &str) -> String {
    let names: Vec<String> = Method::ALL.iter().map(|m| format!("\"{m}\"")).collect();
    let (last, rest) = names.split_last().expect("there are methods");
    if rest.is_empty() {
        format!("unknown integrator \"{name}\", expected {last}")
    } else {
        format!(
            "unknown integrator \"{name}\", expected {} or {last}",
            rest.join(", ")
        )
    }
}

#[cfg(test)]
mod tests;
