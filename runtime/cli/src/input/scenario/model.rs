//! A scenario's model and what it sets of it: the model (the file's, or the command
//! line's), its parameters and inputs by name, each checked against the model's metadata,
//! and the rules the runtime applies (derived parameters in their domains, `M` positive
//! definite), checked here so a message can point into the file.

use super::syntax::RawScenario;
use super::values::Ctx;
use crate::Error;
use crate::models::{DEFAULT_MODEL, names, vehicle};
use crate::text::clip_quoted;
use maarco_generated::model::{InputKind, ModelInfo, Vehicle, VehicleVisitor};
use maarco_sim::profiles::InputProfiles;
use maarco_sim::{InputSchedule, Rover};
use std::ops::Range;

/// The model of the scenario: `model` when given (the command line's `--model`), else
/// the file's, else the default.
pub(super) fn choose(
    cx: &Ctx<'_>,
    raw: &RawScenario,
    model: Option<&str>,
) -> Result<&'static ModelInfo, Error> {
    Ok(match (model, &raw.model) {
        (Some(name), _) => vehicle(name).ok_or_else(|| {
            Error::message(clip_quoted(&format!(
                "--model: unknown model \"{name}\" (models: {}; `maarco models` describes them)",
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
    })
}

/// The parameters the file gives, in `info.params` order, each in its domain.
pub(super) fn params(
    cx: &Ctx<'_>,
    raw: &RawScenario,
    info: &ModelInfo,
) -> Result<Vec<Option<f64>>, Error> {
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
    Ok(params)
}

/// The inputs' profiles: the file's, the defaults for the rest.
pub(super) fn inputs(
    cx: &Ctx<'_>,
    raw: &RawScenario,
    info: &ModelInfo,
) -> Result<InputProfiles, Error> {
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
    Ok(inputs)
}

/// The rules the runtime applies, checked here so a message can point into the file:
/// derived parameters in their domains, M positive definite where the inputs start and
/// at every breakpoint.
pub(super) fn check_physical(
    cx: &Ctx<'_>,
    raw: &RawScenario,
    info: &ModelInfo,
    params: &[Option<f64>],
    inputs: &InputProfiles,
    duration: f64,
) -> Result<(), Error> {
    maarco_generated::with_vehicle(
        info.name,
        Physical {
            cx,
            raw,
            params,
            inputs,
            duration,
        },
    )
    .expect("a vehicle model")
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
