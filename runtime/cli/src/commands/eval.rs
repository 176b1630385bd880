//! `maarco eval`: `M`, `f` and `q'` for cases given as JSON ([`crate::input::cases`]),
//! through the core every front door uses (`maarco_sim::vehicles`, what the C library and
//! the other bindings call), every argument and result checked there.
//!
//! Output per case: `{"M": [[6] x 6], "f": [6], "qdot": [6]}` (a list for a list input).
//! With `--jacobians` ([`EvalOptions::jacobians`]) each output object also has the first
//! derivatives, row = output component, column = variable: `df_dq`, `df_du`,
//! `dqdot_dq`, `dqdot_du` (6x6 each), `df_dinputs` (an object from each scalar input of
//! the model, `INFO.input_scalars`, vector components as `vF_x`.., to the 6-vector
//! `df/dw`) and `dM_dinputs` (an object from each configuration input,
//! `INFO.configuration_inputs`, to the 6x6 `dM/dz`). Every name is the model's own
//! ([`crate::output::json::eval_result`]).
//!
//! Every case is validated and evaluated before any is printed: one bad case (bad input,
//! `M` not symmetric positive definite, a non-finite result) means no output at all. The
//! output is streamed.

use super::Streams;
use crate::Error;
use crate::input::cases::{EvalCase, bad, read_cases};
use crate::output::json::{eval_result, write_results};
use maarco_sim::vehicles::{self, Output};
use serde_json::Value;
use std::io::{BufWriter, Read, Write};
use std::path::PathBuf;

/// `maarco eval`'s arguments.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// JSON file; stdin when left out.
    pub file: Option<PathBuf>,
    /// Also the first derivatives: df_dq, df_du, dqdot_dq, dqdot_du, df_dinputs,
    /// dM_dinputs.
    #[arg(long)]
    pub jacobians: bool,
}

/// `maarco eval [FILE] [--jacobians]`: the results on stdout; exit code 0, or the error.
pub fn run(args: &Args, io: Streams<'_>) -> Result<i32, Error> {
    let Streams {
        stdin,
        stdout,
        interrupt,
        ..
    } = io;
    let name = match &args.file {
        Some(f) => f.display().to_string(),
        None => "<stdin>".to_string(),
    };
    let input = crate::input::cases_source(args.file.as_deref(), stdin)?;
    let mut out = BufWriter::new(stdout);
    let opts = EvalOptions {
        jacobians: args.jacobians,
    };
    run_eval_stream(input, &mut out, &|| interrupt.is_set(), opts)
        .and_then(|()| out.flush().map_err(Error::Stdout))
        .map_err(|e| match e {
            Error::Interrupted(_) | Error::Stdout(_) => e,
            e => Error::message(format!("{name}: {e}")),
        })?;
    Ok(0)
}

/// What `maarco eval` computes besides `M`, `f` and `q'`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EvalOptions {
    /// Also the first derivatives (`--jacobians`; the module docs).
    pub jacobians: bool,
}

/// The core's error for case `index` in `maarco eval`'s terms: the key a user wrote
/// (`params.rho`, `M`, `f[2]`, `df_dinputs.T2[3]`) and a message without it.
fn case_error(index: usize, case: &EvalCase, e: vehicles::Error) -> Error {
    let key = e.key(case.model, &case.params);
    let message = match &e {
        vehicles::Error::Param(p) => {
            let text = p.to_string();
            text.strip_prefix(&format!("params.{}: ", p.name))
                .unwrap_or(&text)
                .to_string()
        }
        vehicles::Error::NonFiniteResult { output, value } => {
            let what = match output {
                Output::M(..) | Output::F(_) | Output::Qdot(_) | Output::Ydot(_) => "result",
                _ => "derivative",
            };
            format!(
                "the {what} is {value:?}, not a finite number: look for extreme values \
                 among this case's q, u, inputs and params"
            )
        }
        _ => e.to_string(),
    };
    bad(index, &key, message)
}

/// Evaluate case `index` through the core: `M`, `f`, `q'` and, with `opts.jacobians`,
/// the first derivatives, every argument and result checked there.
fn evaluate(index: usize, case: &EvalCase, opts: EvalOptions) -> Result<Value, Error> {
    let model = vehicles::find(case.model.name).expect("the reader accepts vehicle models only");
    let fail = |e| case_error(index, case, e);
    let mut ws = model
        .workspace(vehicles::Given::Values(&case.params))
        .map_err(fail)?;
    let e = ws.eval(&case.q, &case.u, &case.inputs).map_err(fail)?;
    let j = if opts.jacobians {
        Some(ws.jacobians(&case.q, &case.u, &case.inputs).map_err(fail)?)
    } else {
        None
    };
    Ok(eval_result(model.info(), &e, j))
}

/// The whole command on a stream: read and check every case (the first error, with its
/// case and key, ends it and nothing is written), then write the JSON output to `out`,
/// with what `opts` asks for besides `M`, `f` and `q'`. `interrupted` is polled between
/// cases.
pub fn run_eval_stream(
    input: impl Read,
    out: &mut dyn Write,
    interrupted: &dyn Fn() -> bool,
    opts: EvalOptions,
) -> Result<(), Error> {
    let check = |k: usize, c: &EvalCase| evaluate(k, c, opts).map(drop);
    let (cases, list) = read_cases(input, interrupted, &check)?;
    write_results(out, list, cases.len(), interrupted, &mut |k| {
        evaluate(k, &cases.case(k), opts)
    })
}

/// Parse and validate a whole text. Returns the cases and whether the input was a list.
pub fn parse_cases(text: &str) -> Result<(Vec<EvalCase>, bool), Error> {
    let check = |k: usize, c: &EvalCase| evaluate(k, c, EvalOptions::default()).map(drop);
    let (cases, list) = read_cases(text.as_bytes(), &|| false, &check)?;
    Ok(((0..cases.len()).map(|k| cases.case(k)).collect(), list))
}

/// The whole command on a text: the JSON text to print (without the final line break),
/// or the first error.
pub fn run_eval(text: &str) -> Result<String, Error> {
    run_eval_with(text, EvalOptions::default())
}

/// [`run_eval`] computing what `opts` asks for besides `M`, `f` and `q'`.
pub fn run_eval_with(text: &str, opts: EvalOptions) -> Result<String, Error> {
    let mut out = Vec::new();
    run_eval_stream(text.as_bytes(), &mut out, &|| false, opts)?;
    out.pop();
    Ok(String::from_utf8(out).expect("JSON output is UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::vehicle;
    use maarco_generated::maarco::{Inputs, Model};
    use maarco_sim::model::{RoverModel, Vec6};
    use maarco_sim::rover::Rover;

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

    /// A vector input by component, as the output (`df_dinputs`) and `maarco models` name
    /// it, is the same input as the vector whole.
    #[test]
    fn a_vector_input_may_be_given_by_component() {
        let base = r#""q": [0,0,0,0.1,0.2,0.3], "u": [1,0,0,0,0,0.5]"#;
        let whole = run_eval(&format!(
            r#"{{{base}, "inputs": {{"vF": [0.1, 0, -0.2]}}}}"#
        ))
        .unwrap();
        let parts = run_eval(&format!(
            r#"{{{base}, "inputs": {{"vF_x": 0.1, "vF_z": -0.2}}}}"#
        ))
        .unwrap();
        assert_eq!(whole, parts);
        let none = run_eval(&format!("{{{base}}}")).unwrap();
        assert_ne!(whole, none, "the flow matters");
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

    /// `--jacobians`: every key named from the model's metadata, and the derivatives equal
    /// to central differences of eval's own `f`, `q'` and `M` (both models).
    #[test]
    fn jacobians_are_named_from_the_model_and_match_differences() {
        let opts = EvalOptions { jacobians: true };
        for model in ["maarco", "maarco_strip"] {
            let info = vehicle(model).unwrap();
            let case = |q: [f64; 6], u: [f64; 6], x_p: f64, t2: f64| {
                format!(
                    r#"{{"model": "{model}", "q": {q:?}, "u": {u:?}, "inputs": {{"T2": {t2:?}, "x_p": {x_p:?}, "vF": [0.1, 0, -0.05]}}}}"#
                )
            };
            let (q, u) = (
                [0.1, -0.2, 0.3, 0.4, -0.5, 0.6],
                [0.3, -0.1, 0.2, 0.05, -0.07, 0.11],
            );
            let v: Value =
                serde_json::from_str(&run_eval_with(&case(q, u, 0.02, 10.0), opts).unwrap())
                    .unwrap();
            let plain: Value =
                serde_json::from_str(&run_eval(&case(q, u, 0.02, 10.0)).unwrap()).unwrap();
            assert!(plain.get("df_du").is_none(), "only with --jacobians");
            assert_eq!(v["f"], plain["f"]);
            let names: Vec<&str> = v["df_dinputs"]
                .as_object()
                .unwrap()
                .keys()
                .map(|k| k.as_str())
                .collect();
            let mut want: Vec<&str> = info.input_scalars.iter().map(|s| s.name).collect();
            want.sort_unstable();
            assert_eq!(names, want, "{model}");
            let mut want: Vec<&str> = info.configuration_inputs.to_vec();
            want.sort_unstable();
            let names: Vec<&str> = v["dM_dinputs"]
                .as_object()
                .unwrap()
                .keys()
                .map(|k| k.as_str())
                .collect();
            assert_eq!(names, want, "{model}");
            let at = |text: String| -> Value {
                serde_json::from_str(&run_eval(&text).unwrap()).unwrap()
            };
            let num = |x: &Value| x.as_f64().unwrap();
            let h = 1e-6;
            for c in 0..6 {
                let (mut up, mut um) = (u, u);
                up[c] += h;
                um[c] -= h;
                let (a, b) = (at(case(q, up, 0.02, 10.0)), at(case(q, um, 0.02, 10.0)));
                for r in 0..6 {
                    let d = (num(&a["f"][r]) - num(&b["f"][r])) / (2.0 * h);
                    let j = num(&v["df_du"][r][c]);
                    assert!(
                        (d - j).abs() < 1e-6 * (1.0 + j.abs()),
                        "{model} df_du[{r}][{c}]: {j} vs {d}"
                    );
                }
                let (mut qp, mut qm) = (q, q);
                qp[c] += h;
                qm[c] -= h;
                let (a, b) = (at(case(qp, u, 0.02, 10.0)), at(case(qm, u, 0.02, 10.0)));
                for r in 0..6 {
                    for (key, jac) in [("f", "df_dq"), ("qdot", "dqdot_dq")] {
                        let d = (num(&a[key][r]) - num(&b[key][r])) / (2.0 * h);
                        let j = num(&v[jac][r][c]);
                        assert!(
                            (d - j).abs() < 1e-6 * (1.0 + j.abs()),
                            "{model} {jac}[{r}][{c}]: {j} vs {d}"
                        );
                    }
                }
            }
            let (a, b) = (
                at(case(q, u, 0.02 + h, 10.0)),
                at(case(q, u, 0.02 - h, 10.0)),
            );
            for r in 0..6 {
                let d = (num(&a["f"][r]) - num(&b["f"][r])) / (2.0 * h);
                let j = num(&v["df_dinputs"]["x_p"][r]);
                assert!(
                    (d - j).abs() < 1e-6 * (1.0 + j.abs()),
                    "{model} df/dx_p[{r}]"
                );
                for s in 0..6 {
                    let d = (num(&a["M"][r][s]) - num(&b["M"][r][s])) / (2.0 * h);
                    let j = num(&v["dM_dinputs"]["x_p"][r][s]);
                    assert!(
                        (d - j).abs() < 1e-6 * (1.0 + j.abs()),
                        "{model} dM/dx_p[{r}][{s}]"
                    );
                }
            }
            let (a, b) = (
                at(case(q, u, 0.02, 10.0 + h)),
                at(case(q, u, 0.02, 10.0 - h)),
            );
            for r in 0..6 {
                let d = (num(&a["f"][r]) - num(&b["f"][r])) / (2.0 * h);
                let j = num(&v["df_dinputs"]["T2"][r]);
                assert!(
                    (d - j).abs() < 1e-6 * (1.0 + j.abs()),
                    "{model} df/dT2[{r}]"
                );
            }
        }
    }

    /// At rest, where the drag's derivative is its limit 0, every entry is finite, and a
    /// list of cases gives a list of objects with the Jacobians.
    #[test]
    fn jacobians_at_rest_are_finite() {
        let opts = EvalOptions { jacobians: true };
        let one = r#"{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0]}"#;
        let v: Value =
            serde_json::from_str(&run_eval_with(&format!("[{one}, {one}]"), opts).unwrap())
                .unwrap();
        assert_eq!(v.as_array().unwrap().len(), 2);
        assert_eq!(v[0]["df_du"].as_array().unwrap().len(), 6);
        assert!(
            v[1]["dM_dinputs"]["theta_A"][5]
                .as_array()
                .unwrap()
                .iter()
                .all(|x| x.as_f64().unwrap().is_finite())
        );
    }
}
