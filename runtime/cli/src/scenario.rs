//! Parsing and validation of scenario TOML files into [`Scenario`] values. The format is
//! documented in `runtime/cli/SCENARIOS.md`; every error names the file, the key and the
//! line.

use crate::Error;
use crate::args::Attitude;
use crate::models::{DEFAULT_MODEL, names, vehicle};
use crate::outdir::MAX_FILE_NAME;
use crate::text::{clip, clip_quoted};
use maarco_generated::model::{InputKind, ModelInfo, Vehicle, VehicleVisitor};
use maarco_ode::{Method, Options};
use maarco_sim::profiles::{InputProfile, InputProfiles, Profile};
use maarco_sim::{InputSchedule, OutputGrid, Rover, Scenario, SimConfig};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use toml::Spanned;

/// The most output rows one run may write (about 70 GB of CSV): a request for more is
/// refused before anything runs.
pub const MAX_ROWS: u64 = 100_000_000;

/// The most values (numbers, strings, arrays, tables) a scenario file may hold: 200 000
/// `[time, value]` knots. The TOML parser keeps about 200 bytes per value, so this bounds
/// a scenario's memory (about 120 MB) where the 16 MiB file limit alone would allow a
/// gigabyte.
pub const MAX_VALUES: usize = 600_000;

/// The values of a TOML text, counted on the lexer's tokens (no tree is built): every
/// number, string, date, `[` and `{`.
fn count_values(src: &str) -> usize {
    use toml_parser::lexer::TokenKind as K;
    toml_parser::Source::new(src)
        .lex()
        .filter(|t| {
            matches!(
                t.kind(),
                K::Atom
                    | K::BasicString
                    | K::LiteralString
                    | K::MlBasicString
                    | K::MlLiteralString
                    | K::LeftSquareBracket
                    | K::LeftCurlyBracket
            )
        })
        .count()
}

/// The longest scenario name, in characters (it names the output files).
pub const MAX_NAME: usize = 100;

/// The shortest time span \[s\] a run resolves around time `t`: a thousand rounding
/// steps of `max(|t|, 1 s)` (2.2e-13 s up to 1 s). A shorter duration, output interval or
/// `--at`, or two knots closer than this (a subnormal time, knots one rounding step apart)
/// is refused before anything runs: the integrator could not step across it.
pub fn resolution(t: f64) -> f64 {
    1e3 * f64::EPSILON * t.abs().max(1.0)
}

/// Why `span` \[s\] (of `what`) is too short at time `t`, if it is.
pub fn unresolved(what: &str, span: f64, t: f64) -> Option<String> {
    let r = resolution(t);
    (span < r).then(|| {
        format!(
            "{what} is {span:?} s, shorter than {r:.1e} s, the shortest time span a run \
             resolves there (a thousand rounding steps of max(|t|, 1 s))"
        )
    })
}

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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    model: Option<Spanned<String>>,
    name: Option<Spanned<String>>,
    description: Option<String>,
    duration: Spanned<f64>,
    output_interval: Option<Spanned<f64>>,
    rtol: Option<Spanned<f64>>,
    atol: Option<Spanned<f64>>,
    max_steps: Option<Spanned<toml::Value>>,
    integrator: Option<Spanned<String>>,
    attitude: Option<Attitude>,
    initial: Option<RawInitial>,
    params: Option<BTreeMap<String, Spanned<toml::Value>>>,
    inputs: Option<BTreeMap<String, Spanned<toml::Value>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    q: Option<Spanned<Vec<f64>>>,
    u: Option<Spanned<Vec<f64>>>,
}

/// 1-based line and column of a byte offset.
fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(offset, |i| offset - i - 1) + 1;
    (line, col)
}

struct Ctx<'a> {
    file: &'a str,
    src: &'a str,
}

impl Ctx<'_> {
    fn err(&self, span: Range<usize>, key: &str, message: impl Into<String>) -> Error {
        let (line, column) = line_col(self.src, span.start);
        // A key or value the user wrote is echoed cut, never whole (a 16 MB key).
        Error::Scenario {
            file: self.file.to_string(),
            line,
            column,
            key: clip(key).into_owned(),
            message: clip_quoted(&message.into()),
        }
    }

    fn finite(&self, v: &Spanned<f64>, key: &str) -> Result<f64, Error> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(v.span(), key, format!("non-finite number {x:?}")))
        }
    }

    fn number(&self, v: &toml::Value, span: Range<usize>, key: &str) -> Result<f64, Error> {
        let x = match v {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(self.err(
                    span,
                    key,
                    format!("expected a number, found {}", other.type_str()),
                ));
            }
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(span, key, format!("non-finite number {x:?}")))
        }
    }

    /// `max_steps`: a whole number of steps, at least 1, written as an integer or as a
    /// float with no fraction (`1e6`, as the documentation writes the default).
    fn step_count(&self, v: &Spanned<toml::Value>) -> Result<usize, Error> {
        let err = |m: String| self.err(v.span(), "max_steps", m);
        let n = match v.get_ref() {
            toml::Value::Integer(i) => *i as f64,
            toml::Value::Float(x) if x.is_finite() && x.fract() == 0.0 => *x,
            toml::Value::Float(x) => {
                return Err(err(format!(
                    "expected an integer (a whole number of steps), found {x:?}"
                )));
            }
            other => {
                return Err(err(format!(
                    "expected an integer, found {}",
                    other.type_str()
                )));
            }
        };
        if n < 1.0 {
            return Err(err(format!("must be at least 1, found {n}")));
        }
        // Beyond 2^53 steps is beyond any run; usize holds what f64 holds whole.
        if n > 9.007_199_254_740_992e15 {
            return Err(err(format!("at most 2^53 steps, found {n:e}")));
        }
        Ok(n as usize)
    }

    /// `[[t, v], ...]` with finite numbers and strictly increasing times.
    fn points(
        &self,
        v: &toml::Value,
        span: Range<usize>,
        key: &str,
    ) -> Result<Vec<(f64, f64)>, Error> {
        let toml::Value::Array(rows) = v else {
            return Err(self.err(
                span,
                key,
                format!(
                    "expected an array of [time, value] pairs, found {}",
                    v.type_str()
                ),
            ));
        };
        if rows.is_empty() {
            return Err(self.err(span, key, "needs at least one [time, value] pair"));
        }
        let mut out: Vec<(f64, f64)> = Vec::with_capacity(rows.len());
        for (i, r) in rows.iter().enumerate() {
            let k = format!("{key}[{i}]");
            let pair = match r {
                toml::Value::Array(p) if p.len() == 2 => (
                    self.number(&p[0], span.clone(), &k)?,
                    self.number(&p[1], span.clone(), &k)?,
                ),
                _ => return Err(self.err(span, &k, "expected a [time, value] pair")),
            };
            if let Some(last) = out.last()
                && pair.0 <= last.0
            {
                return Err(self.err(span, &k, "times must be strictly increasing"));
            }
            out.push(pair);
        }
        Ok(out)
    }

    fn profile(
        &self,
        v: &toml::Value,
        span: Range<usize>,
        key: &str,
        smooth_only: bool,
    ) -> Result<Profile, Error> {
        let p = match v {
            toml::Value::Float(_) | toml::Value::Integer(_) => {
                Profile::Constant(self.number(v, span.clone(), key)?)
            }
            toml::Value::Table(t) if t.len() == 1 => {
                let (kind, body) = t.iter().next().expect("one entry");
                let k = format!("{key}.{kind}");
                match kind.as_str() {
                    "constant" => Profile::Constant(self.number(body, span.clone(), &k)?),
                    "step" => Profile::Step(self.points(body, span.clone(), &k)?),
                    "table" => Profile::Table(self.points(body, span.clone(), &k)?),
                    "smooth" => Profile::Smooth(self.points(body, span.clone(), &k)?),
                    "sine" => {
                        let toml::Value::Table(s) = body else {
                            return Err(self.err(
                                span,
                                &k,
                                "expected a table {amplitude, frequency, phase, offset}",
                            ));
                        };
                        let mut f = [0.0; 4];
                        for (name, val) in s {
                            let i = ["amplitude", "frequency", "phase", "offset"]
                                .iter()
                                .position(|n| n == name)
                                .ok_or_else(|| {
                                    self.err(
                                        span.clone(),
                                        &format!("{k}.{name}"),
                                        "unknown key, expected one of amplitude, frequency, phase, offset",
                                    )
                                })?;
                            f[i] = self.number(val, span.clone(), &format!("{k}.{name}"))?;
                        }
                        for req in ["amplitude", "frequency"] {
                            if !s.contains_key(req) {
                                return Err(self.err(span, &format!("{k}.{req}"), "missing"));
                            }
                        }
                        Profile::Sine {
                            amplitude: f[0],
                            frequency: f[1],
                            phase: f[2],
                            offset: f[3],
                        }
                    }
                    _ => {
                        return Err(self.err(
                            span,
                            &k,
                            "unknown profile kind, expected one of constant, step, table, smooth, sine",
                        ));
                    }
                }
            }
            _ => {
                return Err(self.err(
                    span,
                    key,
                    format!("expected a number or a one-key profile table (constant, step, table, smooth, sine), found {}", v.type_str()),
                ));
            }
        };
        if smooth_only && !p.is_smooth() {
            return Err(self.err(
                span,
                key,
                "prescribed motion needs analytic first and second derivatives: use a number, constant, smooth or sine",
            ));
        }
        Ok(p)
    }

    /// The profile of input `info.inputs[k]` from its TOML value.
    fn input(
        &self,
        info: &ModelInfo,
        k: usize,
        v: &Spanned<toml::Value>,
    ) -> Result<InputProfile, Error> {
        let input = &info.inputs[k];
        let key = format!("inputs.{}", input.name);
        match input.kind {
            InputKind::Vector => {
                let toml::Value::Array(items) = v.get_ref() else {
                    return Err(self.err(
                        v.span(),
                        &key,
                        format!(
                            "expected 3 O-components (numbers or profiles), found {}",
                            v.get_ref().type_str()
                        ),
                    ));
                };
                if items.len() != 3 {
                    return Err(self.err(
                        v.span(),
                        &key,
                        format!("expected 3 O-components, found {}", items.len()),
                    ));
                }
                let p = |i: usize| self.profile(&items[i], v.span(), &format!("{key}[{i}]"), false);
                Ok(InputProfile::Vector([p(0)?, p(1)?, p(2)?]))
            }
            InputKind::Prescribed { derivatives } => {
                if derivatives > 2 {
                    return Err(self.err(
                        v.span(),
                        &key,
                        format!("the model needs {derivatives} derivatives of this input; profiles give two"),
                    ));
                }
                let p = self.profile(v.get_ref(), v.span(), &key, derivatives > 0)?;
                Ok(InputProfile::Scalar(p))
            }
            InputKind::Applied => Ok(InputProfile::Scalar(self.profile(
                v.get_ref(),
                v.span(),
                &key,
                false,
            )?)),
        }
    }

    fn six(&self, v: &Option<Spanned<Vec<f64>>>, key: &str) -> Result<[f64; 6], Error> {
        let Some(s) = v else {
            return Ok([0.0; 6]);
        };
        let a = s.get_ref();
        if a.len() != 6 {
            return Err(self.err(
                s.span(),
                key,
                format!("expected 6 numbers, found {}", a.len()),
            ));
        }
        let mut out = [0.0; 6];
        for (i, x) in a.iter().enumerate() {
            if !x.is_finite() {
                return Err(self.err(
                    s.span(),
                    &format!("{key}[{i}]"),
                    format!("non-finite number {x:?}"),
                ));
            }
            out[i] = *x;
        }
        Ok(out)
    }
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
/// came from (the flag, the file's key and line, or the default).
pub fn parse_scenario_with(
    file: &str,
    src: &str,
    model: Option<&str>,
    overrides: &Overrides,
) -> Result<Scenario, Error> {
    let cx = Ctx { file, src };
    let values = count_values(src);
    if values > MAX_VALUES {
        return Err(Error::message(format!(
            "{file}: {values} values (numbers, strings, arrays, tables), more than the \
             {MAX_VALUES} a scenario may hold ({} [time, value] knots): split the run, or \
             thin the profile",
            MAX_VALUES / 3
        )));
    }
    let de = toml::Deserializer::parse(src).map_err(|e| toml_error(&cx, &e, String::new()))?;
    let raw: RawScenario = serde_path_to_error::deserialize(de).map_err(|e| {
        // Spanned<T> shows up as an internal path segment; drop it.
        let path = e
            .path()
            .to_string()
            .replace(".$__serde_spanned_private_value", "");
        toml_error(
            &cx,
            e.inner(),
            if path == "." { String::new() } else { path },
        )
    })?;

    let name = match &raw.name {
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
    };

    let file_duration = cx.finite(&raw.duration, "duration")?;
    if file_duration <= 0.0 {
        return Err(cx.err(
            raw.duration.span(),
            "duration",
            format!("must be positive, found {file_duration:?}"),
        ));
    }
    if let Some(why) = unresolved("the duration", file_duration, file_duration) {
        return Err(cx.err(raw.duration.span(), "duration", why));
    }
    let duration = match overrides.duration {
        None => file_duration,
        Some(d) if d.is_finite() && d > 0.0 => {
            if let Some(why) = unresolved("the duration", d, d) {
                return Err(Error::message(format!("--duration: {why}")));
            }
            d
        }
        Some(d) => {
            return Err(Error::message(format!(
                "--duration must be a positive number of seconds, found {d:?}"
            )));
        }
    };
    let dflt = SimConfig::default();
    // The file's own interval must make sense for the file's own duration, even when a
    // flag overrides it.
    if let Some(s) = &raw.output_interval {
        let x = cx.finite(s, "output_interval")?;
        if x <= 0.0 || x > file_duration {
            return Err(cx.err(
                s.span(),
                "output_interval",
                format!("must be in (0, duration = {file_duration:?}], found {x:?}"),
            ));
        }
    }
    let output_interval = match (overrides.output_interval, &raw.output_interval) {
        (Some(x), _) => {
            if !(x.is_finite() && x > 0.0 && x <= duration) {
                let from = match overrides.duration {
                    Some(_) => "--duration".to_string(),
                    None => format!("duration in {file}"),
                };
                return Err(Error::message(format!(
                    "--dt must be in (0, {duration:?}] ({from}), found {x:?}"
                )));
            }
            x
        }
        (None, Some(s)) if overrides.interval_is_default => {
            cx.finite(s, "output_interval")?.min(duration)
        }
        (None, Some(s)) => {
            let x = cx.finite(s, "output_interval")?;
            if x > 0.0 && x > duration && x <= file_duration {
                return Err(cx.err(
                    s.span(),
                    "output_interval",
                    format!(
                        "{x:?} is longer than --duration {duration:?}: give --dt too, at most {duration:?}"
                    ),
                ));
            }
            if x <= 0.0 || x > duration {
                return Err(cx.err(
                    s.span(),
                    "output_interval",
                    format!("must be in (0, duration = {duration:?}], found {x:?}"),
                ));
            }
            x
        }
        // The default, clamped to the duration in force (the file's or --duration).
        (None, None) => dflt.output_interval.min(duration),
    };
    let rows = OutputGrid::new(duration, output_interval).len();
    if rows.is_none_or(|n| n > MAX_ROWS) {
        let d_from = if overrides.duration.is_some() {
            "--duration"
        } else {
            "duration"
        };
        let i_from = match (overrides.output_interval, &raw.output_interval) {
            (Some(_), _) => "--dt",
            (None, Some(_)) if overrides.interval_is_default => "the default output interval",
            (None, Some(_)) => "output_interval",
            (None, None) => "the default output_interval",
        };
        let message = format!(
            "{d_from} = {duration:?} s at {i_from} = {output_interval:?} s means {:.3e} output rows, \
             more than the {MAX_ROWS} a run may write: raise the output interval or shorten the duration",
            duration / output_interval
        );
        return Err(match (overrides.output_interval, &raw.output_interval) {
            (None, Some(s)) if overrides.duration.is_none() => {
                cx.err(s.span(), "output_interval", message)
            }
            (None, None) if overrides.duration.is_none() => {
                cx.err(raw.duration.span(), "duration", message)
            }
            _ => Error::message(message),
        });
    }
    // Only a short run can have an interval it does not resolve (the row limit keeps a
    // long one's interval well above it).
    if let Some(why) = unresolved("the output interval", output_interval, duration) {
        return Err(match (overrides.output_interval, &raw.output_interval) {
            (Some(_), _) => Error::message(format!("--dt: {why}")),
            (None, Some(s)) => cx.err(s.span(), "output_interval", why),
            (None, None) => Error::message(format!("the default output interval: {why}")),
        });
    }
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
    let (q0, u0) = match &raw.initial {
        None => ([0.0; 6], [0.0; 6]),
        Some(i) => (cx.six(&i.q, "initial.q")?, cx.six(&i.u, "initial.u")?),
    };

    let info = match (model, &raw.model) {
        (Some(name), _) => vehicle(name).ok_or_else(|| {
            Error::message(clip_quoted(&format!(
                "unknown model \"{name}\" (models: {})",
                names().join(", ")
            )))
        })?,
        (None, None) => vehicle(DEFAULT_MODEL).expect("the default model exists"),
        (None, Some(m)) => vehicle(m.get_ref()).ok_or_else(|| {
            cx.err(
                m.span(),
                "model",
                format!(
                    "unknown model \"{}\" (models: {}; `maarco models` describes them)",
                    m.get_ref(),
                    names().join(", ")
                ),
            )
        })?,
    };

    let mut params: Vec<Option<f64>> = vec![None; info.params.len()];
    for (name, v) in raw.params.iter().flatten() {
        let key = format!("params.{name}");
        let Some(i) = info.param_index(name) else {
            let known: Vec<&str> = info.params.iter().map(|p| p.name).collect();
            return Err(cx.err(
                v.span(),
                &key,
                format!(
                    "unknown parameter of model {} (its parameters: {})",
                    info.name,
                    known.join(", ")
                ),
            ));
        };
        let x = cx.number(v.get_ref(), v.span(), &key)?;
        let domain = info.params[i].domain;
        if !domain.contains(x) {
            return Err(cx.err(
                v.span(),
                &key,
                format!("must be {}, found {x:?}", domain.describe()),
            ));
        }
        params[i] = Some(x);
    }

    let mut inputs = InputProfiles::defaults(info);
    for (name, v) in raw.inputs.iter().flatten() {
        let key = format!("inputs.{name}");
        let Some(k) = info.input_index(name) else {
            let known: Vec<&str> = info.inputs.iter().map(|i| i.name).collect();
            let derivative = info.input_scalars.iter().find(|s| {
                s.name == name && s.index > 0 && info.inputs[s.input].kind != InputKind::Vector
            });
            let message = match derivative {
                Some(s) => format!(
                    "a derivative of input {}: give {}'s profile, its derivatives come from it",
                    info.inputs[s.input].name, info.inputs[s.input].name
                ),
                None => format!(
                    "unknown input of model {} (its inputs: {})",
                    info.name,
                    known.join(", ")
                ),
            };
            return Err(cx.err(v.span(), &key, message));
        };
        inputs.set(k, cx.input(info, k, v)?);
    }

    check_knots(&cx, &raw, info, &inputs, duration)?;

    // The rules the runtime applies, checked here so a message can point into the file:
    // derived parameters in their domains, M positive definite where the inputs start
    // and at every breakpoint.
    maarco_generated::with_vehicle(
        info.name,
        Physical {
            cx: &cx,
            raw: &raw,
            params: &params,
            inputs: &inputs,
            duration,
        },
    )
    .expect("a vehicle model")?;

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

/// Every knot time of `inputs` inside the run `[0, duration]`, with the key it came from
/// (`inputs.T2.step[1]`, `inputs.vF[0].table[2]`) and the input's name; the start and the
/// end of the run too.
pub(crate) fn knot_times(
    info: &ModelInfo,
    inputs: &InputProfiles,
    duration: f64,
) -> Vec<(f64, String, Option<&'static str>)> {
    let mut times = vec![
        (0.0, "the start of the run (t = 0)".to_string(), None),
        (duration, "the end of the run (duration)".to_string(), None),
    ];
    for (input, profile) in info.inputs.iter().zip(inputs.inputs()) {
        let profiles: &[Profile] = match profile {
            InputProfile::Scalar(p) => std::slice::from_ref(p),
            InputProfile::Vector(v) => v,
        };
        for (c, p) in profiles.iter().enumerate() {
            let (kind, points) = match p {
                Profile::Step(x) => ("step", x),
                Profile::Table(x) => ("table", x),
                Profile::Smooth(x) => ("smooth", x),
                _ => continue,
            };
            let component = if profiles.len() > 1 {
                format!("[{c}]")
            } else {
                String::new()
            };
            for (i, (t, _)) in points.iter().enumerate() {
                if (0.0..=duration).contains(t) {
                    let key = format!("inputs.{}{component}.{kind}[{i}]", input.name);
                    times.push((*t, key, Some(input.name)));
                }
            }
        }
    }
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    times
}

/// Refuse knots closer to each other (or to the run's start or end) than the run
/// resolves ([`resolution`]): each would make a segment the integrator cannot step.
fn check_knots(
    cx: &Ctx<'_>,
    raw: &RawScenario,
    info: &ModelInfo,
    inputs: &InputProfiles,
    duration: f64,
) -> Result<(), Error> {
    let times = knot_times(info, inputs, duration);
    for w in times.windows(2) {
        let ((t0, k0, _), (t1, k1, name)) = (&w[0], &w[1]);
        let gap = t1 - t0;
        if gap <= 0.0 || gap >= resolution(*t1) {
            continue;
        }
        // Point at the knot's input (the later one; the earlier if the later is the end).
        let (key, input) = match (name, &w[0].2) {
            (Some(n), _) => (k1.as_str(), *n),
            (None, Some(n)) => (k0.as_str(), *n),
            (None, None) => continue,
        };
        let span = raw
            .inputs
            .as_ref()
            .and_then(|m| m.get(input))
            .map_or(0..0, |v| v.span());
        let later = if name.is_some() { "the knot" } else { k1 };
        let message = format!(
            "{later} at t = {t1:?} s is {gap:.1e} s after {k0} at t = {t0:?} s: closer than \
             {:.1e} s, the shortest time span a run resolves there (a thousand rounding \
             steps of max(|t|, 1 s)); merge the two or move one",
            resolution(*t1)
        );
        return Err(cx.err(span, key, message));
    }
    Ok(())
}

/// The checks of a parsed scenario that need its model's equations.
struct Physical<'a> {
    cx: &'a Ctx<'a>,
    raw: &'a RawScenario,
    params: &'a [Option<f64>],
    inputs: &'a InputProfiles,
    duration: f64,
}

impl Physical<'_> {
    /// The span of the parameter `name` in the file, if the user gave it.
    fn param_span(&self, name: &str) -> Option<Range<usize>> {
        self.raw.params.as_ref()?.get(name).map(|v| v.span())
    }
}

impl VehicleVisitor for Physical<'_> {
    type Output = Result<(), Error>;

    fn visit<V: Vehicle>(self) -> Self::Output {
        let cx = self.cx;
        let rover = Rover::<V>::new(self.params).map_err(|e| {
            // Point at what the user wrote: the parameter, or the first given one a
            // derived parameter comes from.
            let given = e.given();
            let message = e.to_string();
            let message = message
                .strip_prefix(&format!("params.{}: ", e.name))
                .unwrap_or(&message)
                .to_string();
            match given.iter().find_map(|g| Some((*g, self.param_span(g)?))) {
                Some((g, span)) => cx.err(span, &format!("params.{g}"), message),
                None => cx.err(0..0, "params", message),
            }
        })?;
        let mut times: Vec<f64> = <InputProfiles as InputSchedule<Rover<V>>>::breakpoints(
            self.inputs,
            0.0,
            self.duration,
        );
        times.retain(|t| *t > 0.0 && *t < self.duration);
        times.insert(0, 0.0);
        for t in times {
            let at = <InputProfiles as InputSchedule<Rover<V>>>::at(self.inputs, t);
            if let Err(e) = maarco_sim::mass::check(&rover, &at) {
                let span = e
                    .unusual
                    .iter()
                    .find_map(|(name, ..)| Some((*name, self.param_span(name)?)));
                let message = format!("at t = {t:?}: {e}");
                return Err(match span {
                    Some((name, span)) => cx.err(span, &format!("params.{name}"), message),
                    None => cx.err(0..0, "params", message),
                });
            }
        }
        Ok(())
    }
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

fn toml_error(cx: &Ctx<'_>, e: &toml::de::Error, path: String) -> Error {
    let (line, column) = e.span().map_or((0, 0), |s| line_col(cx.src, s.start));
    let mut key = if path.is_empty() {
        "(top level)".to_string()
    } else {
        path
    };
    let mut message = plain(e.message());
    if let (true, Some(span)) = (e.message().contains("duplicate key"), e.span()) {
        let (k, table) = duplicate(cx.src, span);
        message = if table {
            format!("the table [{k}] is given twice: merge them into one")
        } else {
            format!("`{k}` is given twice: keep one")
        };
        key = k;
    }
    Error::Scenario {
        file: cx.file.to_string(),
        line,
        column,
        key: clip(&key).into_owned(),
        message: clip_quoted(&message),
    }
}

/// The dotted key a duplicate-key error's span points at, and whether it is a table
/// header: the key as written, prefixed by the table it is in.
fn duplicate(src: &str, span: Range<usize>) -> (String, bool) {
    let start = span.start.min(src.len());
    let end = span.end.clamp(start, src.len());
    let word = src
        .get(start..end)
        .unwrap_or("")
        .trim()
        .trim_matches(['"', '\'', '[', ']'])
        .to_string();
    let line_start = src[..start].rfind('\n').map_or(0, |i| i + 1);
    if src[line_start..].trim_start().starts_with('[') {
        return (word, true);
    }
    let table = src[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(['[', ']']).trim().to_string());
    // Inside an inline table (`T2 = { step = ..., step = ... }`): the line's own key too.
    let before = &src[line_start..start];
    let word = match before.split_once('=') {
        Some((key, rest)) if rest.contains('{') => format!("{}.{word}", key.trim()),
        _ => word,
    };
    match table {
        Some(t) if !t.is_empty() => (format!("{t}.{word}"), false),
        _ => (word, false),
    }
}

/// A serde message in the file's terms: no Rust type names (`struct RawInitial`, `f64`,
/// `a map`), "expected ..., found ..." in that order.
fn plain(message: &str) -> String {
    let mut m = message.to_string();
    for (from, to) in [
        ("a sequence", "an array"),
        ("a map", "a table"),
        ("wanted string or table", "expected a string"),
    ] {
        m = m.replace(from, to);
    }
    if let Some(i) = m.find("expected struct ") {
        let end = m[i + 16..].find([' ', ',']).map_or(m.len(), |j| i + 16 + j);
        m.replace_range(i..end, "expected a table");
    }
    for (from, to) in [
        ("expected f64", "expected a number"),
        ("expected i64", "expected an integer"),
    ] {
        m = m.replace(from, to);
    }
    if let Some(rest) = m.strip_prefix("invalid type: ")
        && let Some((found, expected)) = rest.split_once(", ")
    {
        return format!("{expected}, found {found}");
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use maarco_sim::AttitudeMode;
    use std::fmt;

    /// The parts of a scenario error, and its message.
    struct E {
        file: String,
        line: usize,
        column: usize,
        key: String,
        message: String,
        text: String,
    }

    impl fmt::Display for E {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str(&self.text)
        }
    }

    fn err(src: &str) -> E {
        let e = parse_scenario("bad.toml", src).unwrap_err();
        let text = e.to_string();
        match e {
            Error::Scenario {
                file,
                line,
                column,
                key,
                message,
            } => E {
                file,
                line,
                column,
                key,
                message,
                text,
            },
            other => panic!("not a scenario error: {other}"),
        }
    }

    #[test]
    fn full_example_parses() {
        let s = parse_scenario(
            "dir/my_case.toml",
            r#"
description = "test"
duration = 5
output_interval = 0.1
rtol = 1e-8
atol = 1e-11
integrator = "dop853"
attitude = "euler"
[initial]
q = [0, 0, -1, 0, 0, 0.5]
u = [0.1, 0, 0, 0, 0, 0]
[params]
m_px = 0.6
rho = 1000
[inputs]
T2 = 10
T5 = { step = [[0, 10], [2.5, 5]] }
B2 = { table = [[0, 0], [1, 4.905]] }
B5 = { sine = { amplitude = 1, frequency = 0.5, offset = 4.905 } }
x_p = { smooth = [[0, 0], [2, -0.0762]] }
y_p = { constant = 0.01 }
vF = [0, { sine = { amplitude = 0.1, frequency = 1 } }, 0]
"#,
        )
        .unwrap();
        assert_eq!(s.name, "my_case");
        assert_eq!(s.config.duration, 5.0);
        assert_eq!(s.config.attitude, AttitudeMode::Euler);
        assert_eq!(s.config.options.method, Method::Dop853);
        assert_eq!(
            (s.config.options.rtol, s.config.options.atol),
            (1e-8, 1e-11)
        );
        assert_eq!(s.config.q0[2], -1.0);
        let info = vehicle("maarco").unwrap();
        assert_eq!(s.model, "maarco");
        assert_eq!(s.params[info.param_index("m_px").unwrap()], Some(0.6));
        assert_eq!(
            s.inputs.inputs()[info.input_index("T5").unwrap()],
            InputProfile::Scalar(Profile::Step(vec![(0.0, 10.0), (2.5, 5.0)]))
        );
        assert!(matches!(
            &s.inputs.inputs()[info.input_index("vF").unwrap()],
            InputProfile::Vector([_, Profile::Sine { .. }, _])
        ));
    }

    #[test]
    fn unknown_key_names_key_and_line() {
        let e = err("duration = 1\n\n[inputs]\nT3 = 4\n");
        assert_eq!((e.file.as_str(), e.line), ("bad.toml", 4), "{e}");
        assert!(e.to_string().contains("T3"), "{e}");
        let e = err("duration = 1\nspeed = 2\n");
        assert_eq!(e.line, 2, "{e}");
        assert!(e.to_string().contains("speed"), "{e}");
        let e = err("duration = 1\n[params]\nmass = 2\n");
        assert_eq!(e.line, 3);
        assert!(
            e.to_string().contains("params.mass") && e.to_string().contains("unknown parameter"),
            "{e}"
        );
    }

    #[test]
    fn wrong_type_names_key_and_line() {
        let e = err("duration = \"long\"\n");
        assert_eq!(e.line, 1, "{e}");
        assert!(e.to_string().contains("duration"), "{e}");
        let e = err("duration = 1\n[inputs]\nT2 = \"ten\"\n");
        assert_eq!(e.line, 3, "{e}");
        assert!(
            e.key == "inputs.T2" && e.message.contains("found string"),
            "{e}"
        );
        let e = err("duration = 1\n[params]\nrho = \"water\"\n");
        assert_eq!(e.line, 3, "{e}");
        assert!(e.to_string().contains("rho"), "{e}");
    }

    #[test]
    fn non_finite_rejected() {
        let e = err("duration = 1\n[params]\ng = nan\n");
        assert!(
            e.line == 3 && e.key == "params.g" && e.message.contains("non-finite"),
            "{e}"
        );
        let e = err("duration = inf\n");
        assert!(e.line == 1 && e.message.contains("non-finite"), "{e}");
        let e = err("duration = 1\n[inputs]\nT2 = { step = [[0, 1], [1, -inf]] }\n");
        assert!(
            e.line == 3 && e.key == "inputs.T2.step[1]" && e.message.contains("non-finite"),
            "{e}"
        );
        let e = err("duration = 1\n[initial]\nu = [0, 0, nan, 0, 0, 0]\n");
        assert!(e.line == 3 && e.key == "initial.u[2]", "{e}");
    }

    #[test]
    fn ranges_checked() {
        let e = err("duration = -2\n");
        assert!(e.key == "duration" && e.message.contains("positive"), "{e}");
        let e = err("duration = 1\nrtol = 2\n");
        assert!(
            e.line == 2 && e.key == "rtol" && e.message.contains("out of range"),
            "{e}"
        );
        let e = err("duration = 1\natol = 0\n");
        assert!(e.line == 2 && e.key == "atol", "{e}");
        let e = err("duration = 1\noutput_interval = 3\n");
        assert!(e.key == "output_interval", "{e}");
        let e = err("duration = 1\n[params]\nd2 = -0.1\n");
        assert!(
            e.key == "params.d2" && e.message.contains("positive"),
            "{e}"
        );
        let e = err("duration = 1\nrtol = 1e-9\nintegrator = \"rk4\"\n");
        assert!(
            e.file == "bad.toml"
                && e.line == 3
                && e.column == 14
                && e.key == "integrator"
                && e.message.contains("unknown integrator \"rk4\"")
                && e.message.contains("\"dopri5\", \"dop853\" or \"adams\""),
            "{e}"
        );
        let e = err("duration = 1\n\nintegrator = 853\n");
        assert!(
            e.line == 3 && e.key == "integrator" && e.to_string().starts_with("bad.toml:3:"),
            "{e}"
        );
        let e = err("duration = 1\n[initial]\nq = [0, 0]\n");
        assert!(
            e.key == "initial.q" && e.message.contains("expected 6"),
            "{e}"
        );
    }

    #[test]
    fn prescribed_motion_must_be_smooth() {
        let e = err("duration = 1\n[inputs]\ny_p = { step = [[0, 0], [1, 0.07]] }\n");
        assert!(
            e.line == 3 && e.key == "inputs.y_p" && e.message.contains("derivatives"),
            "{e}"
        );
        let e = err("duration = 1\n[inputs]\nx_p = { wobble = 1 }\n");
        assert!(
            e.key == "inputs.x_p.wobble" && e.message.contains("unknown profile kind"),
            "{e}"
        );
        let e = err("duration = 1\n[inputs]\nT2 = { step = [[1, 0], [0, 1]] }\n");
        assert!(e.message.contains("increasing"), "{e}");
    }

    #[test]
    fn integrator_key() {
        let m = |src: &str| parse_scenario("x.toml", src).unwrap().config.options.method;
        assert_eq!(m("duration = 1\n"), Options::default().method);
        assert_eq!(m("duration = 1\nintegrator = \"dopri5\"\n"), Method::Dopri5);
        assert_eq!(m("duration = 1\nintegrator = \"dop853\"\n"), Method::Dop853);
        assert_eq!(m("duration = 1\nintegrator = \"adams\"\n"), Method::Adams);
        // Names are exact (case-sensitive), and the message lists every one.
        let e = err("duration = 1\nintegrator = \"DOP853\"\n");
        assert_eq!(
            e.message,
            r#"unknown integrator "DOP853", expected "dopri5", "dop853" or "adams""#
        );
    }

    #[test]
    fn the_model_is_named_and_checked() {
        let s = parse_scenario("x.toml", "model = \"maarco_strip\"\nduration = 1\n").unwrap();
        assert_eq!(s.model, "maarco_strip");
        let e = err("model = \"maarco_wide\"\nduration = 1\n");
        assert!(
            e.line == 1 && e.key == "model" && e.message.contains("maarco_strip"),
            "{e}"
        );
        let e = err("duration = 1\n[inputs]\nx_p_d = 0.1\n");
        assert!(
            e.line == 3
                && e.key == "inputs.x_p_d"
                && e.message.contains("derivatives come from it"),
            "{e}"
        );
        // An override wins over the file (maarco paper --model).
        let s = parse_scenario_for("x.toml", "duration = 1\n", Some("maarco_strip")).unwrap();
        assert_eq!(s.model, "maarco_strip");
    }

    #[test]
    fn duplicate_keys_are_named() {
        let e = err("duration = 1\n[params]\nrho = 1000\nrho = 2\n");
        assert!(e.line == 4 && e.key == "params.rho", "{e}");
        let e = err("duration = 1\n[inputs]\nT2 = { step = [[0, 1]], step = [[0, 2]] }\n");
        assert!(
            e.key == "inputs.T2.step" && e.message.contains("twice"),
            "{e}"
        );
        let e = err("[inputs]\nT2 = 1\n[inputs]\nduration = 1\n");
        assert!(e.key == "inputs" && e.message.contains("[inputs]"), "{e}");
    }

    #[test]
    fn missing_duration() {
        let e = err("rtol = 1e-9\n");
        assert!(e.message.contains("duration"), "{e}");
    }
}
