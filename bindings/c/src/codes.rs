//! The C library's error codes: `kind * 1 000 000 + a * 10 000 + b`, the kind one of the
//! core's stable [`ErrorKind`] numbers, `a` and `b` saying where (a model and a parameter,
//! input, state entry or result; or a function and its argument). The code alone
//! determines its message ([`message`]), so `maarco_error_message` needs nothing else and
//! the library keeps no error state: the messages are a table built once, on the first
//! call, and never changed.

use crate::api::FUNCTIONS;
use maarco_generated::model::{DefaultValue, Domain, ModelInfo};
use maarco_sim::vehicles::{self, ErrorKind, Output};
use std::ffi::{CString, c_char, c_int};
use std::sync::OnceLock;

/// An error code (0: no error).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Code(pub c_int);

const KIND: c_int = 1_000_000;
const WHERE: c_int = 10_000;

/// Where the result entries start among the `b` of [`ErrorKind::NonFiniteResult`].
mod slot {
    pub const M: usize = 0;
    pub const F: usize = 36;
    pub const QDOT: usize = 42;
    pub const YDOT: usize = 48;
    pub const DF_DQ: usize = 1000;
    pub const DF_DU: usize = 1100;
    pub const DQDOT_DQ: usize = 1200;
    pub const DQDOT_DU: usize = 1300;
    pub const DF_DATTITUDE: usize = 1400;
    pub const DF_DINPUTS: usize = 2000;
    pub const DM_DINPUTS: usize = 5000;
    pub const END: usize = 10_000;
}

impl Code {
    /// No error.
    pub const OK: Code = Code(0);

    /// The code of `kind` at `(a, b)` (each clamped to its field).
    pub fn new(kind: ErrorKind, a: usize, b: usize) -> Code {
        let a = a.min(99) as c_int;
        let b = b.min(WHERE as usize - 1) as c_int;
        Code(kind.number() * KIND + a * WHERE + b)
    }

    /// Its kind (`None` for 0 and for numbers that are no code).
    pub fn kind(self) -> Option<ErrorKind> {
        if self.0 <= 0 {
            return None;
        }
        ErrorKind::from_number(self.0 / KIND)
    }

    /// Its `(a, b)`.
    pub fn place(self) -> (usize, usize) {
        let rest = self.0 % KIND;
        ((rest / WHERE) as usize, (rest % WHERE) as usize)
    }

    /// `kind` for argument `arg` of the exported function `function`.
    pub fn at_argument(kind: ErrorKind, function: &str, arg: &str) -> Code {
        let f = FUNCTIONS.iter().position(|f| f.name == function);
        let a = f.and_then(|f| FUNCTIONS[f].arg_index(arg));
        Code::new(kind, f.unwrap_or(99), a.unwrap_or(WHERE as usize - 1))
    }

    /// A panic caught in `function`.
    pub fn internal(function: &str) -> Code {
        let f = FUNCTIONS.iter().position(|f| f.name == function);
        Code::new(ErrorKind::Internal, f.unwrap_or(99), 0)
    }

    /// The core's error `e` for the model at registry position `model`.
    pub fn of(model: usize, e: &vehicles::Error) -> Code {
        let info = vehicles::at(model).map(|m| m.info());
        let b = match e {
            vehicles::Error::Param(p) => p.index,
            vehicles::Error::NonFiniteState { entry, .. } => entry.detail(),
            vehicles::Error::NonFiniteInput { index, .. } => *index,
            vehicles::Error::NonFiniteResult { output, .. } => {
                info.map_or(slot::END - 1, |i| output_slot(i, *output))
            }
            _ => 0,
        };
        Code::new(e.kind(), model, b)
    }
}

/// The `b` of a result entry.
fn output_slot(info: &ModelInfo, o: Output) -> usize {
    let scalar = |n: &str| info.scalar_index(n).unwrap_or(0);
    let config = |n: &str| {
        info.configuration_inputs
            .iter()
            .position(|c| *c == n)
            .unwrap_or(0)
    };
    match o {
        Output::M(r, c) => slot::M + 6 * r + c,
        Output::F(i) => slot::F + i,
        Output::Qdot(i) => slot::QDOT + i,
        Output::Ydot(i) => slot::YDOT + i,
        Output::DfDq(r, c) => slot::DF_DQ + 6 * r + c,
        Output::DfDu(r, c) => slot::DF_DU + 6 * r + c,
        Output::DqdotDq(r, c) => slot::DQDOT_DQ + 6 * r + c,
        Output::DqdotDu(r, c) => slot::DQDOT_DU + 6 * r + c,
        Output::DfDattitude(r, c) => slot::DF_DATTITUDE + 9 * r + c,
        Output::DfDinput(n, r) => slot::DF_DINPUTS + 6 * scalar(n) + r,
        Output::DmDinput(n, r, c) => slot::DM_DINPUTS + 36 * config(n) + 6 * r + c,
    }
}

/// Every result entry of the model `info` with its `b`.
fn outputs(info: &'static ModelInfo) -> Vec<(usize, Output)> {
    let mut out = Vec::new();
    for r in 0..6 {
        for c in 0..6 {
            out.extend([
                Output::M(r, c),
                Output::DfDq(r, c),
                Output::DfDu(r, c),
                Output::DqdotDq(r, c),
                Output::DqdotDu(r, c),
            ]);
            for n in info.configuration_inputs {
                out.push(Output::DmDinput(n, r, c));
            }
        }
        out.extend([Output::F(r), Output::Qdot(r)]);
        out.extend((0..9).map(|c| Output::DfDattitude(r, c)));
        out.extend(
            info.input_scalars
                .iter()
                .map(|s| Output::DfDinput(s.name, r)),
        );
    }
    out.extend((0..13).map(Output::Ydot));
    out.into_iter().map(|o| (output_slot(info, o), o)).collect()
}

fn domain_text(d: Domain) -> String {
    match d {
        Domain::Any => "a finite number".to_string(),
        d => format!("{} and finite", d.describe()),
    }
}

/// The message of `code` (`None` for numbers that are no code of this library).
pub fn message(code: Code) -> Option<String> {
    if code == Code::OK {
        return Some("no error".to_string());
    }
    let kind = code.kind()?;
    let (a, b) = code.place();
    let argument = || -> Option<(&'static str, &'static str)> {
        let f = FUNCTIONS.get(a)?;
        Some((f.name, f.args.get(b)?.0))
    };
    let model = || vehicles::at(a).map(|m| m.info());
    Some(match kind {
        ErrorKind::NullPointer => {
            let (f, arg) = argument()?;
            format!("{f}: argument `{arg}` is NULL")
        }
        ErrorKind::UnknownModel => {
            let (f, arg) = argument()?;
            format!(
                "{f}: argument `{arg}` is not a model handle (one that maarco_model_at or \
                 maarco_model_find returned)"
            )
        }
        ErrorKind::Internal => {
            let f = FUNCTIONS.get(a)?.name;
            format!(
                "{f}: internal error, a panic caught at the library's boundary (a bug: please report it)"
            )
        }
        ErrorKind::ParamDomain => {
            let info = model()?;
            let p = info.params.get(b)?;
            format!(
                "model {}: parameter `{}` ({}, index {b}) is outside its domain: it must be {} \
                 (NAN means its default)",
                info.name,
                p.name,
                p.unit,
                domain_text(p.domain)
            )
        }
        ErrorKind::DerivedParamDomain => {
            let info = model()?;
            let p = info.params.get(b)?;
            let how = match p.default {
                DefaultValue::Formula(f) => format!("derived as {f}"),
                DefaultValue::Number(_) => "at its default".to_string(),
            };
            format!(
                "model {}: parameter `{}` ({}, index {b}), {how}, is outside its domain: it \
                 must be {}; change the parameters it comes from, or give {} itself",
                info.name,
                p.name,
                p.unit,
                domain_text(p.domain),
                p.name
            )
        }
        ErrorKind::NonFiniteState => {
            let info = model()?;
            let (entry, name) = match b {
                0..6 => (format!("q[{b}]"), info.coordinates.get(b)?.name),
                6..12 => (format!("u[{}]", b - 6), info.speeds.get(b - 6)?.name),
                12..25 => {
                    let i = b - 12;
                    let layout = vehicles::StateLayout::Quaternion;
                    (format!("y[{i}]"), layout.entry_name(info, i))
                }
                _ => return None,
            };
            let zero = if (15..19).contains(&b) {
                ", or the quaternion is zero"
            } else {
                ""
            };
            format!(
                "model {}: {entry} ({name}) is not a finite number (NaN or infinite){zero}",
                info.name
            )
        }
        ErrorKind::NonFiniteInput => {
            let info = model()?;
            let s = info.input_scalars.get(b)?;
            format!(
                "model {}: input `{}` ({}, index {b}) is not a finite number (NaN or infinite)",
                info.name, s.name, s.unit
            )
        }
        ErrorKind::MassMatrix => {
            let info = model()?;
            format!(
                "model {}: the mass matrix M is not symmetric positive definite at these \
                 configuration inputs ({}) and parameters: look for parameters far from their \
                 defaults (extreme masses) or configuration inputs out of their range",
                info.name,
                info.configuration_inputs.join(", ")
            )
        }
        ErrorKind::NonFiniteResult => {
            let info = model()?;
            let (_, o) = outputs(info).into_iter().find(|(s, _)| *s == b)?;
            format!(
                "model {}: the result {o} is not a finite number: look for extreme values \
                 among q, u, inputs and params",
                info.name
            )
        }
        ErrorKind::ParamCount
        | ErrorKind::InputCount
        | ErrorKind::OutOfRange
        | ErrorKind::Length => kind.describe().to_string(),
    })
}

/// Every code this library can return.
fn all_codes() -> Vec<Code> {
    let mut codes = vec![Code::OK];
    for (f, function) in FUNCTIONS.iter().enumerate() {
        for a in 0..function.args.len() {
            codes.push(Code::new(ErrorKind::NullPointer, f, a));
            codes.push(Code::new(ErrorKind::UnknownModel, f, a));
        }
        codes.push(Code::new(ErrorKind::Internal, f, 0));
    }
    for m in vehicles::all() {
        let (i, info) = (m.index(), m.info());
        for p in 0..info.params.len() {
            codes.push(Code::new(ErrorKind::ParamDomain, i, p));
            codes.push(Code::new(ErrorKind::DerivedParamDomain, i, p));
        }
        codes.extend((0..25).map(|b| Code::new(ErrorKind::NonFiniteState, i, b)));
        codes.extend(
            (0..info.input_scalars.len()).map(|b| Code::new(ErrorKind::NonFiniteInput, i, b)),
        );
        codes.push(Code::new(ErrorKind::MassMatrix, i, 0));
        codes.extend(
            outputs(info)
                .into_iter()
                .map(|(b, _)| Code::new(ErrorKind::NonFiniteResult, i, b)),
        );
    }
    for k in [
        ErrorKind::ParamCount,
        ErrorKind::InputCount,
        ErrorKind::OutOfRange,
        ErrorKind::Length,
    ] {
        codes.push(Code::new(k, 0, 0));
    }
    codes.sort_unstable();
    codes.dedup();
    codes
}

/// The message table, sorted by code: built on first use, immutable afterwards.
fn table() -> &'static [(Code, CString)] {
    static TABLE: OnceLock<Vec<(Code, CString)>> = OnceLock::new();
    TABLE.get_or_init(|| {
        all_codes()
            .into_iter()
            .filter_map(|c| {
                let text = message(c)?;
                Some((c, CString::new(text).expect("no NUL in a message")))
            })
            .collect()
    })
}

/// The message of `code` as a C string that lives as long as the program.
pub fn message_ptr(code: Code) -> *const c_char {
    let t = table();
    match t.binary_search_by_key(&code, |(c, _)| *c) {
        Ok(i) => t[i].1.as_ptr(),
        Err(_) => c"unknown error code (not one of this library's)".as_ptr(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        let c = Code::new(ErrorKind::ParamDomain, 1, 17);
        assert_eq!(c.0, 4_010_017);
        assert_eq!(
            (c.kind(), c.place()),
            (Some(ErrorKind::ParamDomain), (1, 17))
        );
        assert_eq!(Code::OK.kind(), None);
        assert_eq!(Code(-3).kind(), None);
    }

    #[test]
    fn every_code_has_its_own_message() {
        let t = table();
        assert!(t.len() > 1000, "{}", t.len());
        let mut texts: Vec<&CString> = t.iter().map(|(_, m)| m).collect();
        texts.sort();
        texts.dedup();
        assert_eq!(texts.len(), t.len(), "two codes share a message");
        // Result slots decode to the entry they encode.
        let info = vehicles::at(0).unwrap().info();
        for (s, o) in outputs(info) {
            assert_eq!(output_slot(info, o), s);
            assert!(s < slot::END);
        }
    }

    #[test]
    fn a_parameter_error_names_it() {
        let model = vehicles::find("maarco").unwrap();
        let info = model.info();
        let mut p = vec![f64::NAN; info.params.len()];
        let k = info.param_index("rho").unwrap();
        p[k] = -1.0;
        let e = model
            .workspace(vehicles::Given::NanIsDefault(&p))
            .unwrap_err();
        let m = message(Code::of(model.index(), &e)).unwrap();
        assert!(
            m.contains("parameter `rho`") && m.contains("positive and finite"),
            "{m}"
        );
    }
}
