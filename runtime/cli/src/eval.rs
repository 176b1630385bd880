//! `maarco eval`: evaluate `M`, `f` and `q'` for cases given as JSON.
//!
//! Input: one case object or a list of them. A case is
//! `{"params": {...}, "q": [6], "u": [6], "inputs": {...}}`; `q` and `u` are required,
//! `params` and `inputs` optional. Parameter keys are exactly the MODEL.md section 5 names,
//! any may be left out (default, or derived from the given ones). Input keys: `T2, T5, B2,
//! B5, x_p, x_p_d, x_p_dd, y_p, y_p_d, y_p_dd, theta_A, theta_A_d, theta_A_dd, theta_C,
//! theta_C_d, theta_C_dd` (numbers) and `vF, aF` (3 numbers each, O-components); a left-out
//! input is 0 except `theta_A = theta_C = pi/2`.
//! Output per case: `{"M": [[6] x 6], "f": [6], "qdot": [6]}` (a list for a list input).
//! Every case is validated before any is evaluated: one bad case means no output at all.

use crate::Error;
use maarco_sim::model::{
    InputValues, NPARAM, PARAM_NAMES, PartialParams, RoverModel, Vec6, param_index,
    param_must_be_positive,
};
use serde_json::{Map, Value, json};

/// A validated case.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalCase {
    /// Parameters as given.
    pub params: PartialParams,
    /// Generalized coordinates.
    pub q: [f64; 6],
    /// Generalized speeds.
    pub u: [f64; 6],
    /// Inputs (the left-out ones at their defaults).
    pub inputs: InputValues,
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

/// Check a full parameter set for physical sense (after defaults and derivations).
pub fn check_params(
    case: usize,
    values: &[f64; NPARAM],
    given: &PartialParams,
) -> Result<(), Error> {
    for (i, name) in PARAM_NAMES.iter().enumerate() {
        let x = values[i];
        let how = if given[i].is_some() {
            ""
        } else {
            " (derived from the given parameters)"
        };
        if !x.is_finite() {
            return Err(bad(
                case,
                &format!("params.{name}"),
                format!("non-finite value {x}{how}"),
            ));
        }
        if param_must_be_positive(name) && x <= 0.0 {
            return Err(bad(
                case,
                &format!("params.{name}"),
                format!("must be positive, found {x}{how}"),
            ));
        }
    }
    Ok(())
}

fn parse_case(case: usize, v: &Value) -> Result<EvalCase, Error> {
    let obj = object(case, "(case)", v)?;
    for k in obj.keys() {
        if !matches!(k.as_str(), "params" | "q" | "u" | "inputs") {
            return Err(bad(
                case,
                k,
                "unknown key, expected one of params, q, u, inputs",
            ));
        }
    }
    let mut params: PartialParams = [None; NPARAM];
    if let Some(p) = obj.get("params") {
        for (name, x) in object(case, "params", p)? {
            let key = format!("params.{name}");
            let Some(i) = param_index(name) else {
                return Err(bad(
                    case,
                    &key,
                    "unknown parameter (expected a MODEL.md section 5 name)",
                ));
            };
            let x = number(case, &key, x)?;
            if param_must_be_positive(name) && x <= 0.0 {
                return Err(bad(case, &key, format!("must be positive, found {x}")));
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
    let mut inputs = InputValues::default();
    if let Some(iv) = obj.get("inputs") {
        for (name, x) in object(case, "inputs", iv)? {
            let key = format!("inputs.{name}");
            let i = &mut inputs;
            let slot: &mut f64 = match name.as_str() {
                "vF" => {
                    i.vF = array::<3>(case, &key, x)?;
                    continue;
                }
                "aF" => {
                    i.aF = array::<3>(case, &key, x)?;
                    continue;
                }
                "T2" => &mut i.T2,
                "T5" => &mut i.T5,
                "B2" => &mut i.B2,
                "B5" => &mut i.B5,
                "x_p" => &mut i.x_p,
                "x_p_d" => &mut i.x_p_d,
                "x_p_dd" => &mut i.x_p_dd,
                "y_p" => &mut i.y_p,
                "y_p_d" => &mut i.y_p_d,
                "y_p_dd" => &mut i.y_p_dd,
                "theta_A" => &mut i.theta_A,
                "theta_A_d" => &mut i.theta_A_d,
                "theta_A_dd" => &mut i.theta_A_dd,
                "theta_C" => &mut i.theta_C,
                "theta_C_d" => &mut i.theta_C_d,
                "theta_C_dd" => &mut i.theta_C_dd,
                _ => {
                    return Err(bad(
                        case,
                        &key,
                        "unknown input (expected a MODEL.md section 4 input)",
                    ));
                }
            };
            *slot = number(case, &key, x)?;
        }
    }
    Ok(EvalCase {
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

/// Evaluate one case with the model `M`.
pub fn eval_case<M: RoverModel>(model: &M, c: &EvalCase) -> Value {
    let q = Vec6::from(c.q);
    let u = Vec6::from(c.u);
    let m = model.mass_matrix(&c.inputs);
    let f = model.forcing(&q, &u, &c.inputs);
    let qd = model.kinematics(&q, &u);
    let rows: Vec<Vec<f64>> = (0..6)
        .map(|i| (0..6).map(|j| m[(i, j)]).collect())
        .collect();
    json!({"M": rows, "f": f.as_slice(), "qdot": qd.as_slice()})
}

/// The whole command: parse, validate every case (including derived parameters), then
/// evaluate; the JSON text to print, or the first error.
pub fn run_eval<M: RoverModel>(text: &str) -> Result<String, Error> {
    let (cases, list) = parse_cases(text)?;
    let mut models = Vec::with_capacity(cases.len());
    for (i, c) in cases.iter().enumerate() {
        let m = M::from_partial(&c.params);
        check_params(i, &m.param_values(), &c.params)?;
        models.push(m);
    }
    let out: Vec<Value> = cases
        .iter()
        .zip(&models)
        .map(|(c, m)| eval_case(m, c))
        .collect();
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
    use maarco_sim::Rover;

    fn err(text: &str) -> String {
        run_eval::<Rover>(text).unwrap_err().to_string()
    }

    #[test]
    fn single_and_list() {
        let one = r#"{"q": [0,0,0,0.1,0.2,0.3], "u": [1,0,0,0,0,0.5], "params": {"rho": 1000}, "inputs": {"T2": 10, "vF": [0.1, 0, 0]}}"#;
        let v: Value = serde_json::from_str(&run_eval::<Rover>(one).unwrap()).unwrap();
        assert_eq!(v["M"].as_array().unwrap().len(), 6);
        assert_eq!(v["f"].as_array().unwrap().len(), 6);
        assert_eq!(v["qdot"].as_array().unwrap().len(), 6);
        let list = format!("[{one}, {one}]");
        let v: Value = serde_json::from_str(&run_eval::<Rover>(&list).unwrap()).unwrap();
        assert_eq!(v.as_array().unwrap().len(), 2);
        // Full precision: the printed number parses back to the computed one.
        let c = parse_cases(one).unwrap().0.remove(0);
        let m = Rover::from_partial(&c.params);
        let q = Vec6::from(c.q);
        let u = Vec6::from(c.u);
        let f0 = m.forcing(&q, &u, &c.inputs)[0];
        let v: Value = serde_json::from_str(&run_eval::<Rover>(one).unwrap()).unwrap();
        assert_eq!(v["f"][0].as_f64().unwrap(), f0);
        assert_eq!(c.inputs.theta_A, std::f64::consts::FRAC_PI_2);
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
        let e = err(r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "params": {"m_py": 0}}"#);
        assert!(e.contains("`params.m_py`"), "{e}");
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
