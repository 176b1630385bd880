//! Every JSON document maarco writes, and where a document goes.
//!
//! - A run's metadata, `NAME.json` beside its CSV ([`metadata`], the [`Metadata`] format
//!   of an output folder): what the CSV holds and how it was made.
//! - `maarco eval`'s results ([`eval_result`], [`write_results`]).
//! - A linearization and a trim point ([`linearization`], [`linearize_document`],
//!   [`trim_document`]), what `linearize` and `trim` write with `--out`.
//!
//! A document a command writes to a file says so: its [`WRITTEN_BY`] key, which is what
//! lets a later command replace it ([`super::OutFile`]). Numbers are written at full
//! precision (the shortest text that reads back the same `f64`); a value that is not
//! finite is `null` where it may occur.

use super::file::{WRITTEN_BY, signature};
use super::folder::OutDir;
use super::sink::{Finished, Format, RunSink, Staging};
use crate::Error;
use crate::linear::Linearized;
use maarco_generated::model::ModelInfo;
use maarco_sim::linear::{Coordinates, Mode, StateSpace, Trim};
use maarco_sim::model::Vec6;
use maarco_sim::vehicles::{Evaluation, Jacobians};
use maarco_sim::{RoverModel, Scenario};
use serde_json::{Value, json};
use std::io::Write;

/// `doc` as the text written to a file: indented, with a final line break.
pub fn pretty(doc: &Value) -> String {
    serde_json::to_string_pretty(doc).expect("JSON of numbers and names") + "\n"
}

// A run's metadata.

/// How a run's CSV came to be, for [`metadata`].
pub struct RunRecord<'a> {
    /// The command that wrote it (`simulate`, `paper`).
    pub command: &'a str,
    /// The scenario.
    pub scenario: &'a Scenario,
    /// The rows written.
    pub rows: u64,
    /// Why the run stopped early (an integration failure, an interruption), if it did.
    pub incomplete: Option<&'a str>,
}

/// `NAME.json`, the metadata of the run's CSV of model `info`: `written_by`, `csv` (the
/// file), `scenario`, `description`, `model` (`name`, `title`), `columns` (`name`,
/// `unit` of each, in the CSV's order), `rows`, `complete`, `incomplete` (the reason, or
/// null) and `settings` (`duration`, `output_interval`, `integrator`, `rtol`, `atol`,
/// `max_steps`, `attitude`).
pub fn metadata(info: &ModelInfo, r: &RunRecord<'_>) -> String {
    let s = r.scenario;
    let c = &s.config;
    let columns: Vec<Value> = super::csv::columns(info)
        .iter()
        .map(|(name, unit)| json!({"name": name, "unit": unit}))
        .collect();
    let doc = json!({
        WRITTEN_BY: signature(r.command),
        "csv": format!("{}.csv", s.name),
        "scenario": s.name,
        "description": s.description,
        "model": {"name": info.name, "title": info.title},
        "columns": columns,
        "rows": r.rows,
        "complete": r.incomplete.is_none(),
        "incomplete": r.incomplete,
        "settings": {
            "duration": c.duration,
            "output_interval": c.output_interval,
            "integrator": c.options.method.name(),
            "rtol": c.options.rtol,
            "atol": c.options.atol,
            "max_steps": c.options.max_steps,
            "attitude": match c.attitude {
                maarco_sim::AttitudeMode::Quaternion => "quaternion",
                maarco_sim::AttitudeMode::Euler => "euler",
            },
        },
    });
    pretty(&doc)
}

/// The metadata format of an output folder: `NAME.json` per run, made when the run has
/// ended (its rows, whether it is complete). `command` wrote it (`simulate`, `paper`).
pub struct Metadata {
    /// The command, for [`WRITTEN_BY`].
    pub command: &'static str,
}

impl<M: RoverModel> Format<M> for Metadata {
    fn files(&self, name: &str) -> Vec<String> {
        vec![format!("{name}.json")]
    }

    fn sink(&self, _: &Scenario, _: &OutDir) -> Result<Box<dyn RunSink<M> + '_>, Error> {
        Ok(Box::new(MetadataSink {
            command: self.command,
        }))
    }
}

/// [`Metadata`]'s part of one run: nothing until the run has ended.
struct MetadataSink {
    command: &'static str,
}

impl<M: RoverModel> RunSink<M> for MetadataSink {
    fn finish(
        self: Box<Self>,
        run: &Finished<'_, M>,
        staging: &mut Staging<'_>,
    ) -> Result<(), Error> {
        let reason = run.ending.reason();
        let record = RunRecord {
            command: self.command,
            scenario: run.scenario,
            rows: run.report.rows as u64,
            incomplete: reason.as_deref(),
        };
        let name = format!("{}.json", run.scenario.name);
        staging.stage(&name, metadata(&M::INFO, &record).as_bytes())
    }
}

// `maarco eval`'s results.

/// A 6x6 matrix as nested lists (rows).
fn rows6(m: &[[f64; 6]; 6]) -> Vec<Vec<f64>> {
    m.iter().map(|r| r.to_vec()).collect()
}

/// One case's result: `M`, `f`, `q'` of `e` and, when given, the Jacobians `j` of the
/// model `info`, row = output component, column = variable, every name the model's own
/// (`df_dinputs.vF_x`, `dM_dinputs.x_p`).
pub fn eval_result(info: &ModelInfo, e: &Evaluation, j: Option<&Jacobians>) -> Value {
    let mut out = json!({"M": rows6(&e.m), "f": e.f.as_slice(), "qdot": e.qdot.as_slice()});
    if let Some(j) = j {
        let obj = out.as_object_mut().expect("an object");
        for (name, m) in [
            ("df_dq", &j.df_dq),
            ("df_du", &j.df_du),
            ("dqdot_dq", &j.dqdot_dq),
            ("dqdot_du", &j.dqdot_du),
        ] {
            obj.insert(name.into(), json!(rows6(m)));
        }
        let mut dw = serde_json::Map::new();
        for (c, s) in info.input_scalars.iter().enumerate() {
            let col: Vec<f64> = (0..6).map(|r| j.df_dinput(r, c)).collect();
            dw.insert(s.name.to_string(), json!(col));
        }
        obj.insert("df_dinputs".into(), Value::Object(dw));
        let mut dm = serde_json::Map::new();
        for (name, m) in info.configuration_inputs.iter().zip(&j.dm_dinputs) {
            dm.insert(name.to_string(), json!(rows6(m)));
        }
        obj.insert("dM_dinputs".into(), Value::Object(dm));
    }
    out
}

/// `count` results on one line to `out`, a list when `list` (else the one object), each
/// made by `result(k)` as it is written; `interrupted` is polled before each. The first
/// error ends the output there.
pub fn write_results(
    out: &mut dyn Write,
    list: bool,
    count: usize,
    interrupted: &dyn Fn() -> bool,
    result: &mut dyn FnMut(usize) -> Result<Value, Error>,
) -> Result<(), Error> {
    let io = Error::Stdout;
    if list {
        out.write_all(b"[").map_err(io)?;
    }
    for k in 0..count {
        if interrupted() {
            return Err(Error::Interrupted("while writing the results".into()));
        }
        if k > 0 {
            out.write_all(b",").map_err(io)?;
        }
        let v = result(k)?;
        serde_json::to_writer(&mut *out, &v).map_err(|e| io(e.into()))?;
    }
    if list {
        out.write_all(b"]").map_err(io)?;
    }
    out.write_all(b"\n").map_err(io)
}

// Linearizations and trim points.

/// A matrix of `rows x cols` entries `at(r, c)` as nested lists (rows).
fn nested(rows: usize, cols: usize, at: impl Fn(usize, usize) -> f64) -> Vec<Vec<f64>> {
    (0..rows)
        .map(|r| (0..cols).map(|c| at(r, c)).collect())
        .collect()
}

/// `x` or `null` (JSON has no NaN; a value that is not finite is left out as null).
fn opt(x: Option<f64>) -> Value {
    match x {
        Some(v) if v.is_finite() => json!(v),
        _ => Value::Null,
    }
}

/// One mode of `lin` as JSON, its participation as an object from state name to share.
fn mode(lin: &Linearized, m: &Mode) -> Value {
    let mut p = serde_json::Map::new();
    for (name, x) in lin.local_names.iter().zip(m.participation) {
        p.insert(name.to_string(), json!(x));
    }
    json!({
        "eigenvalue": {"re": m.eigenvalue.re, "im": m.eigenvalue.im},
        "oscillatory": m.oscillatory,
        "neutral": m.neutral,
        "natural_frequency": m.natural_frequency,
        "damping_ratio": opt(m.damping_ratio),
        "period": opt(m.period),
        "time_constant": opt(m.time_constant),
        "dominant_state": lin.local_names[m.dominant],
        "participation": Value::Object(p),
    })
}

/// The linearization `lin` as JSON (the keys are documented in runtime/cli/SCENARIOS.md,
/// "Linearization and trim").
pub fn linearization(lin: &Linearized) -> Value {
    let matrices = |ss: &StateSpace, names: &[&str]| {
        json!({
            "states": names,
            "A": nested(12, 12, |r, c| ss.a[(r, c)]),
            "B": nested(12, ss.b.ncols(), |r, c| ss.b[(r, c)]),
        })
    };
    let eigenvalues: Vec<Value> = lin
        .modes
        .iter()
        .flat_map(|m| {
            let l = m.eigenvalue;
            let one = json!([l.re, l.im]);
            if m.oscillatory {
                vec![one, json!([l.re, -l.im])]
            } else {
                vec![one]
            }
        })
        .collect();
    json!({
        "model": lin.model,
        "t": lin.t,
        "coordinates": lin.coordinate_names,
        "speeds": lin.speed_names,
        "inputs": lin.input_names,
        "q": lin.q.as_slice(),
        "u": lin.u.as_slice(),
        "input_values": lin.inputs,
        "udot": lin.local.udot.as_slice(),
        "M": nested(6, 6, |r, c| lin.local.m[(r, c)]),
        "local": matrices(&lin.local, &lin.local_names),
        "euler": match &lin.euler {
            Ok(ss) => matrices(ss, &lin.euler_names),
            Err(_) => Value::Null,
        },
        "euler_note": match (&lin.euler, &lin.euler_note) {
            (Err(e), _) => json!(e),
            (Ok(_), Some(n)) => json!(n),
            (Ok(_), None) => Value::Null,
        },
        "modes": {
            "coordinates": Coordinates::Local.name(),
            "length": lin.length,
            "eigenvalues": eigenvalues,
            "list": lin.modes.iter().map(|m| mode(lin, m)).collect::<Vec<_>>(),
        },
    })
}

/// `maarco linearize`'s document: the [`linearization`] of the scenario `scenario`.
pub fn linearize_document(lin: &Linearized, scenario: &str) -> Value {
    let mut doc = linearization(lin);
    let obj = doc.as_object_mut().expect("an object");
    obj.insert("scenario".into(), json!(scenario));
    obj.insert(WRITTEN_BY.into(), json!(signature("linearize")));
    doc
}

/// `maarco trim`'s document: the [`linearization`] at the trim point `t` of the scenario
/// `scenario` (from the speeds `u0`), with `trim`: the point and how it was found.
pub fn trim_document(lin: &Linearized, scenario: &str, t: &Trim, u0: &Vec6) -> Value {
    let mut doc = linearization(lin);
    let obj = doc.as_object_mut().expect("an object");
    obj.insert("scenario".into(), json!(scenario));
    obj.insert(WRITTEN_BY.into(), json!(signature("trim")));
    obj.insert(
        "trim".into(),
        json!({
            "u": t.u.as_slice(),
            "u0": u0.as_slice(),
            "residual": t.residual.as_slice(),
            "residual_norm": t.residual.norm(),
            "scale": t.scale,
            "iterations": t.iterations,
            "newton_steps": t.newton_steps,
            "continuation_steps": t.continuation_steps,
        }),
    );
    doc
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::csv::header;
    use maarco_generated::maarco::INFO;

    #[test]
    fn the_metadata_says_what_the_csv_holds() {
        let scenario =
            crate::input::scenario::parse_scenario("x/run.toml", "duration = 2\n").unwrap();
        let record = RunRecord {
            command: "simulate",
            scenario: &scenario,
            rows: 41,
            incomplete: Some("interrupted at t = 1.5"),
        };
        let v: Value = serde_json::from_str(&metadata(&INFO, &record)).unwrap();
        assert!(v["written_by"].as_str().unwrap().starts_with("maarco "));
        assert_eq!(
            (v["csv"].as_str(), v["rows"].as_u64()),
            (Some("run.csv"), Some(41))
        );
        assert_eq!(v["model"]["name"], "maarco");
        assert_eq!(
            (&v["complete"], &v["incomplete"]),
            (&json!(false), &json!("interrupted at t = 1.5"))
        );
        let names: Vec<&str> = v["columns"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["name"].as_str().unwrap())
            .collect();
        assert_eq!(
            names.join(","),
            header(&INFO),
            "the columns are the header's"
        );
        assert_eq!(v["columns"][1]["unit"], "m");
        assert_eq!(v["columns"][0]["unit"], "s");
        assert_eq!(v["settings"]["integrator"], "adams");
        assert_eq!(v["settings"]["duration"], 2.0);
    }
}
