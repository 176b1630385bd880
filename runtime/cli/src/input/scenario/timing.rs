//! A scenario's times: its duration and output interval (the file's, or the command
//! line's in their place), the rows they make, and the knots of its inputs, each refused
//! when a run could not resolve it ([`resolution`]).

use super::Overrides;
use super::syntax::RawScenario;
use super::values::Ctx;
use crate::Error;
use maarco_generated::model::ModelInfo;
use maarco_sim::profiles::{InputProfile, InputProfiles, Profile};
use maarco_sim::{OutputGrid, SimConfig};

/// The most output rows one run may write (about 70 GB of CSV): a request for more is
/// refused before anything runs.
pub const MAX_ROWS: u64 = 100_000_000;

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

/// The duration and the output interval \[s\] of the scenario `raw` with `overrides` in
/// place of its own values (a message names where each came from: the flag, the file's
/// key and line, or the default), refused when a run could not resolve them or would
/// write more than [`MAX_ROWS`] rows.
pub(super) fn times(
    cx: &Ctx<'_>,
    raw: &RawScenario,
    overrides: &Overrides,
) -> Result<(f64, f64), Error> {
    let (file_duration, duration) = durations(cx, raw, overrides)?;
    let output_interval = output_interval(cx, raw, overrides, file_duration, duration)?;
    check_rows(cx, raw, overrides, duration, output_interval)?;
    Ok((duration, output_interval))
}

/// The file's duration and the one in force (`--duration` or the file's).
fn durations(cx: &Ctx<'_>, raw: &RawScenario, overrides: &Overrides) -> Result<(f64, f64), Error> {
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
    Ok((file_duration, duration))
}

/// The output interval in force: `--dt`, the file's, or the default (clamped to the
/// duration in force).
fn output_interval(
    cx: &Ctx<'_>,
    raw: &RawScenario,
    overrides: &Overrides,
    file_duration: f64,
    duration: f64,
) -> Result<f64, Error> {
    let file = cx.file;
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
    Ok(match (overrides.output_interval, &raw.output_interval) {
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
    })
}

/// Refuse more than [`MAX_ROWS`] rows, and an output interval the run does not resolve.
fn check_rows(
    cx: &Ctx<'_>,
    raw: &RawScenario,
    overrides: &Overrides,
    duration: f64,
    output_interval: f64,
) -> Result<(), Error> {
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
    Ok(())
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
pub(super) fn check_knots(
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
