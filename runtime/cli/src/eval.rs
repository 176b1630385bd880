//! `maarco eval`: evaluate `M`, `f` and `q'` for cases given as JSON.
//!
//! Input: one case object or a list of them. A case is
//! `{"model": "maarco", "params": {...}, "q": [6], "u": [6], "inputs": {...}}`; `q` and `u`
//! are required, the rest optional (`model` defaults to `maarco`; `maarco models` lists
//! every model with its parameters and inputs). Parameter keys are the model's parameter
//! names, any may be left out (default, or derived from the given ones). Input keys are
//! the model's scalar inputs (for MAARCO `T2`, `x_p`, `x_p_d`, ...: a number each) and its
//! vector inputs by name (`vF`, `aF`: 3 numbers, O-components); a left-out input takes its
//! default. Output per case: `{"M": [[6] x 6], "f": [6], "qdot": [6]}` (a list for a
//! list input). Every case is validated before any is evaluated: one bad case means no
//! output at all.

use crate::Error;
use crate::models::{DEFAULT_MODEL, vehicle};
use maarco_generated::model::{InputKind, ModelInfo, Vehicle, VehicleVisitor};
use maarco_sim::model::{RoverModel, Vec6};
use maarco_sim::rover::Rover;
use serde_json::{Map, Value, json};

/// A validated case.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalCase {
    /// The model.
    pub model: &'static ModelInfo,
    /// Parameters as given, in `model.params` order.
    pub params: Vec<Option<f64>>,
    /// Generalized coordinates.
    pub q: [f64; 6],
    /// Generalized speeds.
    pub u: [f64; 6],
    /// Every scalar input in `model.input_scalars` order (the left-out ones at their defaults).
    pub inputs: Vec<f64>,
}

fn bad(case: usize, key: &str, message: impl Into<String>) -> Error {
    Error::Case {
        case,
        key: key.to_string(),
        message: message.into(),
    }
}

fn number(case: usize, key: &str, v: &Value) -> Result<f64, Error> {
    // Out-of-range literals (1e999) come through as text with arbitrary_precision.
    let x = match v {
        Value::Number(n) => n
            .as_f64()
            .unwrap_or_else(|| n.to_string().parse().unwrap_or(f64::NAN)),
        _ => {
            return Err(bad(
                case,
                key,
                format!("expected a number, found {}", kind(v)),
            ));
        }
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(bad(case, key, format!("non-finite number {v}")))
    }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

fn array<const N: usize>(case: usize, key: &str, v: &Value) -> Result<[f64; N], Error> {
    let Value::Array(a) = v else {
        return Err(bad(
            case,
            key,
            format!("expected an array of {N} numbers, found {}", kind(v)),
        ));
    };
    if a.len() != N {
        return Err(bad(
            case,
            key,
            format!("expected {N} numbers, found {}", a.len()),
        ));
    }
    let mut out = [0.0; N];
    for (i, x) in a.iter().enumerate() {
        out[i] = number(case, &format!("{key}[{i}]"), x)?;
    }
    Ok(out)
}

fn object<'a>(case: usize, key: &str, v: &'a Value) -> Result<&'a Map<String, Value>, Error> {
    v.as_object()
        .ok_or_else(|| bad(case, key, format!("expected an object, found {}", kind(v))))
}

/// The names a user may write for the inputs of `info`: every scalar of a scalar input,
/// every vector input by name.
fn input_keys(info: &ModelInfo) -> Vec<&'static str> {
    let mut keys = Vec::new();
    for i in info.inputs {
        match i.kind {
            InputKind::Vector => keys.push(i.name),
            _ => keys.extend(
                info.input_scalars[i.first_scalar..i.first_scalar + i.scalar_count]
                    .iter()
                    .map(|s| s.name),
            ),
        }
    }
    keys
}

fn parse_case(case: usize, v: &Value) -> Result<EvalCase, Error> {
    let obj = object(case, "(case)", v)?;
    for k in obj.keys() {
        if !matches!(k.as_str(), "model" | "params" | "q" | "u" | "inputs") {
            return Err(bad(
                case,
                k,
                "unknown key, expected one of model, params, q, u, inputs",
            ));
        }
    }
    let model = match obj.get("model") {
        None => vehicle(DEFAULT_MODEL).expect("the default model exists"),
        Some(Value::String(name)) => vehicle(name).ok_or_else(|| {
            bad(
                case,
                "model",
                format!(
                    "unknown model \"{name}\" (models: {})",
                    crate::models::names().join(", ")
                ),
            )
        })?,
        Some(other) => {
            return Err(bad(
                case,
                "model",
                format!("expected a model name, found {}", kind(other)),
            ));
        }
    };
    let mut params: Vec<Option<f64>> = vec![None; model.params.len()];
    if let Some(p) = obj.get("params") {
        for (name, x) in object(case, "params", p)? {
            let key = format!("params.{name}");
            let Some(i) = model.param_index(name) else {
                return Err(bad(
                    case,
                    &key,
                    format!(
                        "unknown parameter of model {} (`maarco models` lists them)",
                        model.name
                    ),
                ));
            };
            let x = number(case, &key, x)?;
            let domain = model.params[i].domain;
            if !domain.contains(x) {
                return Err(bad(
                    case,
                    &key,
                    format!("must be {}, found {x}", domain.describe()),
                ));
            }
            params[i] = Some(x);
        }
    }
    let q = array::<6>(
        case,
        "q",
        obj.get("q").ok_or_else(|| bad(case, "q", "missing"))?,
    )?;
    let u = array::<6>(
        case,
        "u",
        obj.get("u").ok_or_else(|| bad(case, "u", "missing"))?,
    )?;
    let mut inputs: Vec<f64> = model.input_scalars.iter().map(|s| s.default).collect();
    if let Some(iv) = obj.get("inputs") {
        for (name, x) in object(case, "inputs", iv)? {
            let key = format!("inputs.{name}");
            if let Some(i) = model
                .inputs
                .iter()
                .find(|i| i.name == name && i.kind == InputKind::Vector)
            {
                let v = array::<3>(case, &key, x)?;
                inputs[i.first_scalar..i.first_scalar + 3].copy_from_slice(&v);
                continue;
            }
            match model.scalar_index(name) {
                Some(k) if input_keys(model).contains(&name.as_str()) => {
                    inputs[k] = number(case, &key, x)?;
                }
                _ => {
                    return Err(bad(
                        case,
                        &key,
                        format!(
                            "unknown input of model {} (its inputs: {})",
                            model.name,
                            input_keys(model).join(", ")
                        ),
                    ));
                }
            }
        }
    }
    Ok(EvalCase {
        model,
        params,
        q,
        u,
        inputs,
    })
}

/// Parse and validate. Returns the cases and whether the input was a list.
pub fn parse_cases(text: &str) -> Result<(Vec<EvalCase>, bool), Error> {
    let v: Value = serde_json::from_str(text).map_err(|e| Error::Json(e.to_string()))?;
    match &v {
        Value::Array(items) => Ok((
            items
                .iter()
                .enumerate()
                .map(|(i, c)| parse_case(i, c))
                .collect::<Result<_, _>>()?,
            true,
        )),
        Value::Object(_) => Ok((vec![parse_case(0, &v)?], false)),
        other => Err(Error::Json(format!(
            "expected a case object or a list of cases, found {}",
            kind(other)
        ))),
    }
}

/// One case with its model `V`: validated parameters (`evaluate = false`) or the output.
struct Case<'c> {
    index: usize,
    case: &'c EvalCase,
    evaluate: bool,
}

impl VehicleVisitor for Case<'_> {
    type Output = Result<Value, Error>;

    fn visit<V: Vehicle>(self) -> Self::Output {
        let c = self.case;
        let model = Rover::<V>::new(&c.params).map_err(|e| {
            let text = e.to_string();
            let (key, message) = text.split_once(": ").unwrap_or(("params", &text));
            bad(self.index, key, message)
        })?;
        if !self.evaluate {
            return Ok(Value::Null);
        }
        let mut inputs = V::Inputs::default();
        for (k, x) in c.inputs.iter().enumerate() {
            V::set_input(&mut inputs, k, *x);
        }
        let q = Vec6::from(c.q);
        let u = Vec6::from(c.u);
        let m = model.mass_matrix(&inputs);
        let f = model.forcing(&q, &u, &inputs);
        let qd = model.kinematics(&q, &u);
        let rows: Vec<Vec<f64>> = (0..6)
            .map(|i| (0..6).map(|j| m[(i, j)]).collect())
            .collect();
        Ok(json!({"M": rows, "f": f.as_slice(), "qdot": qd.as_slice()}))
    }
}

fn visit(index: usize, case: &EvalCase, evaluate: bool) -> Result<Value, Error> {
    maarco_generated::with_vehicle(
        case.model.name,
        Case {
            index,
            case,
            evaluate,
        },
    )
    .expect("parse_case accepts vehicle models only")
}

/// The whole command: parse, validate every case (including derived parameters), then
/// evaluate; the JSON text to print, or the first error.
pub fn run_eval(text: &str) -> Result<String, Error> {
    let (cases, list) = parse_cases(text)?;
    for (i, c) in cases.iter().enumerate() {
        visit(i, c, false)?;
    }
    let out: Vec<Value> = cases
        .iter()
        .enumerate()
        .map(|(i, c)| visit(i, c, true))
        .collect::<Result<_, _>>()?;
    let v = if list {
        Value::Array(out)
    } else {
        out.into_iter().next().expect("one case")
    };
    Ok(serde_json::to_string(&v).expect("JSON values serialize"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use maarco_generated::maarco::{Inputs, Model};

    fn err(text: &str) -> String {
        run_eval(text).unwrap_err().to_string()
    }

    #[test]
    fn single_and_list() {
        let one = r#"{"q": [0,0,0,0.1,0.2,0.3], "u": [1,0,0,0,0,0.5], "params": {"rho": 1000}, "inputs": {"T2": 10, "vF": [0.1, 0, 0]}}"#;
        let v: Value = serde_json::from_str(&run_eval(one).unwrap()).unwrap();
        assert_eq!(v["M"].as_array().unwrap().len(), 6);
        assert_eq!(v["f"].as_array().unwrap().len(), 6);
        assert_eq!(v["qdot"].as_array().unwrap().len(), 6);
        let list = format!("[{one}, {one}]");
        let v: Value = serde_json::from_str(&run_eval(&list).unwrap()).unwrap();
        assert_eq!(v.as_array().unwrap().len(), 2);
        // Full precision: the printed number parses back to the computed one.
        let c = parse_cases(one).unwrap().0.remove(0);
        let m = Rover::<Model>::new(&c.params).unwrap();
        let inputs = Inputs {
            T2: 10.0,
            vF: [0.1, 0.0, 0.0],
            ..Inputs::default()
        };
        let f0 = m.forcing(&Vec6::from(c.q), &Vec6::from(c.u), &inputs)[0];
        assert_eq!(v[0]["f"][0].as_f64().unwrap(), f0);
        let theta_a = c.model.scalar_index("theta_A").unwrap();
        assert_eq!(c.inputs[theta_a], std::f64::consts::FRAC_PI_2);
    }

    #[test]
    fn the_model_is_chosen_per_case() {
        // A spinning rover in still water: the strip law's drag torque differs from the
        // point law's (which has none), so the two models give different f.
        let case = |model: &str| {
            format!(r#"{{"model": "{model}", "q": [0,0,0,0,0,0], "u": [0,0,0,0,0,2]}}"#)
        };
        let list = format!("[{}, {}]", case("maarco"), case("maarco_strip"));
        let v: Value = serde_json::from_str(&run_eval(&list).unwrap()).unwrap();
        assert_eq!(v[0]["M"], v[1]["M"], "the variants share M");
        assert_ne!(v[0]["f"], v[1]["f"], "but not f");
        let e = err(&case("maarco_wide"));
        assert!(
            e.contains("case 0") && e.contains("`model`") && e.contains("maarco_strip"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_case_and_key() {
        let ok = r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0]}"#;
        let e = err(&format!(
            r#"[{ok}, {{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "speed": 1}}]"#
        ));
        assert!(
            e.contains("case 1") && e.contains("`speed`") && e.contains("unknown key"),
            "{e}"
        );
        let e = err(r#"{"q": [0,0,0,0,0], "u": [0,0,0,0,0,0]}"#);
        assert!(
            e.contains("case 0") && e.contains("`q`") && e.contains("expected 6 numbers, found 5"),
            "{e}"
        );
        let e = err(r#"{"q": [0,0,0,0,0,"x"], "u": [0,0,0,0,0,0]}"#);
        assert!(
            e.contains("`q[5]`") && e.contains("expected a number"),
            "{e}"
        );
        let e = err(&format!(
            r#"[{ok}, {ok}, {{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {{"T2": 1e999}}}}]"#
        ));
        assert!(
            e.contains("case 2") && e.contains("`inputs.T2`") && e.contains("non-finite"),
            "{e}"
        );
        let e = err(r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"rho": -1}}"#);
        assert!(e.contains("`params.rho`") && e.contains("positive"), "{e}");
        let e = err(r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"m_py": -0.5}}"#);
        assert!(
            e.contains("`params.m_py`") && e.contains("non-negative"),
            "{e}"
        );
        // A sliding mass may be left out of the rover: zero is in its domain.
        assert!(
            run_eval(r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"m_py": 0}}"#).is_ok()
        );
        let e = err(r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"a": 0}}"#);
        assert!(e.contains("`params.a`"), "{e}");
        let e = err(r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"l7": 1}}"#);
        assert!(
            e.contains("`params.l7`") && e.contains("unknown parameter"),
            "{e}"
        );
        let e = err(r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {"vF": [1, 2]}}"#);
        assert!(e.contains("`inputs.vF`") && e.contains("expected 3"), "{e}");
        let e = err(r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {"T3": 2}}"#);
        assert!(e.contains("`inputs.T3`"), "{e}");
        let e = err(r#"{"u": [0,0,0,0,0,0]}"#);
        assert!(e.contains("`q`") && e.contains("missing"), "{e}");
        let e = err("[1, 2");
        assert!(e.contains("invalid JSON"), "{e}");
        let e = err("[1]");
        assert!(
            e.contains("case 0") && e.contains("expected an object"),
            "{e}"
        );
    }
}
