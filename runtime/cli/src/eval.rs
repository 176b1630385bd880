//! `maarco eval`: evaluate `M`, `f` and `q'` for cases given as JSON.
//!
//! Input: one case object or a list of them. A case is
//! `{"model": "maarco", "params": {...}, "q": [6], "u": [6], "inputs": {...}}`; `q` and `u`
//! are required, the rest optional (`model` defaults to `maarco`; `maarco models` lists
//! every model with its parameters and inputs). Parameter keys are the model's parameter
//! names, any may be left out (default, or derived from the given ones). Input keys are
//! the model's scalar inputs (for MAARCO `T2`, `x_p`, `x_p_d`, ...: a number each) and its
//! vector inputs whole (`vF`, `aF`: 3 numbers, O-components) or by component (`vF_x`,
//! `vF_y`, `vF_z`: the names the output and `maarco models` use; a vector given both ways
//! is an error naming the two keys); a left-out input takes its default. A key given twice is an error (JSON parsers differ on which one wins). Output
//! per case: `{"M": [[6] x 6], "f": [6], "qdot": [6]}` (a list for a list input).
//!
//! With `--jacobians` ([`EvalOptions::jacobians`]) each output object also has the first
//! derivatives, row = output component, column = variable: `df_dq`, `df_du`,
//! `dqdot_dq`, `dqdot_du` (6x6 each), `df_dinputs` (an object from each scalar input of
//! the model, `INFO.input_scalars`, vector components as `vF_x`.., to the 6-vector
//! `df/dw`) and `dM_dinputs` (an object from each configuration input,
//! `INFO.configuration_inputs`, to the 6x6 `dM/dz`). Every name is the model's own.
//!
//! Every case is validated and evaluated before any is printed: one bad case (bad input,
//! `M` not symmetric positive definite, a non-finite result) means no output at all. The
//! cases are read as a stream and kept in a compact form (their numbers, not their text
//! or a tree of it), so memory stays proportional to the input; the output is streamed.

use crate::Error;
use crate::models::{DEFAULT_MODEL, vehicle};
use crate::text::{clip, clip_quoted};
use maarco_generated::model::{InputKind, ModelInfo};
use maarco_sim::vehicles::{self, Output};
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::{Value, json};
use std::cell::{Cell, RefCell};
use std::fmt;
use std::io::{BufRead, BufReader, Read, Write};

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

/// A case as read, its keys checked for duplicates: the objects `params` and `inputs` as
/// lists of entries in file order, everything else as JSON values.
#[derive(Default)]
struct RawCase {
    model: Option<ModelField>,
    params: Option<Vec<(String, Value)>>,
    q: Option<Value>,
    u: Option<Value>,
    inputs: Option<Vec<(String, Value)>>,
}

/// A case's error; the key and any quoted user text in the message are cut, never
/// echoed whole.
fn bad(case: usize, key: &str, message: impl Into<String>) -> Error {
    Error::Case {
        case,
        key: clip(key).into_owned(),
        message: clip_quoted(&message.into()),
    }
}

/// The `model` of a case as read: a name (cut like a [`Key`] when longer than any model's
/// name, so a 50 MB name is not kept whole), or the kind of what was found instead.
enum ModelField {
    Name(String),
    Other(&'static str),
}

impl<'de> de::Deserialize<'de> for ModelField {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<ModelField, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ModelField;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a model name")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<ModelField, E> {
                let Key(name) = Key::from_str(v);
                Ok(ModelField::Name(name))
            }
            fn visit_bool<E: de::Error>(self, _: bool) -> Result<ModelField, E> {
                Ok(ModelField::Other("a boolean"))
            }
            fn visit_i64<E: de::Error>(self, _: i64) -> Result<ModelField, E> {
                Ok(ModelField::Other("a number"))
            }
            fn visit_u64<E: de::Error>(self, _: u64) -> Result<ModelField, E> {
                Ok(ModelField::Other("a number"))
            }
            fn visit_f64<E: de::Error>(self, _: f64) -> Result<ModelField, E> {
                Ok(ModelField::Other("a number"))
            }
            fn visit_unit<E: de::Error>(self) -> Result<ModelField, E> {
                Ok(ModelField::Other("null"))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ModelField, A::Error> {
                while seq.next_element::<de::IgnoredAny>()?.is_some() {}
                Ok(ModelField::Other("an array"))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ModelField, A::Error> {
                while map
                    .next_entry::<de::IgnoredAny, de::IgnoredAny>()?
                    .is_some()
                {}
                Ok(ModelField::Other("an object"))
            }
        }
        d.deserialize_any(V)
    }
}

/// An object key as read: whole when short, cut when longer than any name of a model
/// ([`MAX_KEY`]), so a 200 MB key costs the parser's buffer and no copies.
struct Key(String);

/// Longer keys are nobody's name: kept cut, for the message.
const MAX_KEY: usize = 256;

impl<'de> de::Deserialize<'de> for Key {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Key, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Key;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a key")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Key, E> {
                Ok(Key::from_str(v))
            }
        }
        d.deserialize_str(V)
    }
}

impl Key {
    fn from_str(v: &str) -> Key {
        Key(if v.len() > MAX_KEY {
            clip(v).into_owned()
        } else {
            v.to_string()
        })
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

/// The names a user may write for the inputs of `info`: every scalar of a scalar input,
/// every vector input by name and by component (`vF` or `vF_x`, `vF_y`, `vF_z`, the names
/// the output and `maarco models` use).
fn input_keys(info: &ModelInfo) -> Vec<&'static str> {
    let mut keys = Vec::new();
    for i in info.inputs {
        if i.kind == InputKind::Vector {
            keys.push(i.name);
        }
        keys.extend(
            info.input_scalars[i.first_scalar..i.first_scalar + i.scalar_count]
                .iter()
                .map(|s| s.name),
        );
    }
    keys
}

/// The inputs of a case: each key set, a vector input given whole (`"vF": [x, y, z]`) or
/// by component (`"vF_x": x`), never both (an error naming the two keys).
fn case_inputs(
    case: usize,
    model: &'static ModelInfo,
    given: &[(String, Value)],
) -> Result<Vec<f64>, Error> {
    let mut inputs: Vec<f64> = model.input_scalars.iter().map(|s| s.default).collect();
    // Per vector input, the key that gave it whole and a key that gave a component.
    let mut forms: Vec<(Option<&str>, Option<&str>)> = vec![(None, None); model.inputs.len()];
    for (name, x) in given {
        let key = format!("inputs.{name}");
        if let Some(n) = model
            .inputs
            .iter()
            .position(|i| i.name == name && i.kind == InputKind::Vector)
        {
            let i = &model.inputs[n];
            let v = array::<3>(case, &key, x)?;
            inputs[i.first_scalar..i.first_scalar + 3].copy_from_slice(&v);
            forms[n].0 = Some(name);
            continue;
        }
        match model.scalar_index(name) {
            Some(k) if input_keys(model).contains(&name.as_str()) => {
                inputs[k] = number(case, &key, x)?;
                let n = model.input_scalars[k].input;
                if model.inputs[n].kind == InputKind::Vector {
                    forms[n].1 = Some(name);
                }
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
    for (n, form) in forms.iter().enumerate() {
        if let (Some(whole), Some(part)) = form {
            let i = model.inputs[n].name;
            return Err(bad(
                case,
                &format!("inputs.{part}"),
                format!(
                    "inputs.{whole} and inputs.{part} both give {i}: give it whole \
                     (\"{i}\": [x, y, z]) or by component, not both"
                ),
            ));
        }
    }
    Ok(inputs)
}

fn parse_case(case: usize, raw: &RawCase) -> Result<EvalCase, Error> {
    let model = match &raw.model {
        None => vehicle(DEFAULT_MODEL).expect("the default model exists"),
        Some(ModelField::Name(name)) => vehicle(name).ok_or_else(|| {
            bad(
                case,
                "model",
                format!(
                    "unknown model \"{name}\" (models: {})",
                    crate::models::names().join(", ")
                ),
            )
        })?,
        Some(ModelField::Other(found)) => {
            return Err(bad(
                case,
                "model",
                format!("expected a model name, found {found}"),
            ));
        }
    };
    let mut params: Vec<Option<f64>> = vec![None; model.params.len()];
    for (name, x) in raw.params.iter().flatten() {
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
                format!("must be {}, found {x:?}", domain.describe()),
            ));
        }
        params[i] = Some(x);
    }
    let q = array::<6>(
        case,
        "q",
        raw.q.as_ref().ok_or_else(|| bad(case, "q", "missing"))?,
    )?;
    let u = array::<6>(
        case,
        "u",
        raw.u.as_ref().ok_or_else(|| bad(case, "u", "missing"))?,
    )?;
    let inputs = case_inputs(case, model, raw.inputs.as_deref().unwrap_or_default())?;
    Ok(EvalCase {
        model,
        params,
        q,
        u,
        inputs,
    })
}

/// An object's entries, refusing a key given twice (naming it, `prefix` first).
struct Entries<'p> {
    prefix: &'p str,
}

impl<'de> DeserializeSeed<'de> for Entries<'_> {
    type Value = Vec<(String, Value)>;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        // `any`, not `map`: a string where the object goes then reaches `visit_str`,
        // which cuts it, instead of being repeated whole in the parser's own message.
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Entries<'_> {
    type Value = Vec<(String, Value)>;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an object")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
        Err(E::invalid_type(de::Unexpected::Str(&clip(v)), &self))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut out: Vec<(String, Value)> = Vec::new();
        while let Some(Key(k)) = map.next_key::<Key>()? {
            if out.iter().any(|(seen, _)| *seen == k) {
                return Err(de::Error::custom(format!(
                    "duplicate key `{}{k}` (given twice: keep one)",
                    self.prefix
                )));
            }
            let v = map.next_value::<Value>()?;
            out.push((k, v));
        }
        Ok(out)
    }
}

/// One case object.
struct CaseSeed;

impl<'de> DeserializeSeed<'de> for CaseSeed {
    type Value = RawCase;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<RawCase, D::Error> {
        // `any`, for `visit_str` (see `Entries`).
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for CaseSeed {
    type Value = RawCase;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an object (a case)")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<RawCase, E> {
        Err(E::invalid_type(de::Unexpected::Str(&clip(v)), &self))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawCase, A::Error> {
        let mut c = RawCase::default();
        let dup =
            |k: &str| de::Error::custom(format!("duplicate key `{k}` (given twice: keep one)"));
        while let Some(Key(k)) = map.next_key::<Key>()? {
            match k.as_str() {
                "model" if c.model.is_none() => c.model = Some(map.next_value()?),
                "q" if c.q.is_none() => c.q = Some(map.next_value()?),
                "u" if c.u.is_none() => c.u = Some(map.next_value()?),
                "params" if c.params.is_none() => {
                    c.params = Some(map.next_value_seed(Entries { prefix: "params." })?)
                }
                "inputs" if c.inputs.is_none() => {
                    c.inputs = Some(map.next_value_seed(Entries { prefix: "inputs." })?)
                }
                "model" | "q" | "u" | "params" | "inputs" => return Err(dup(&k)),
                _ => {
                    return Err(de::Error::custom(format!(
                        "unknown key `{k}`, expected one of model, params, q, u, inputs"
                    )));
                }
            }
        }
        Ok(c)
    }
}

/// A case as kept between validation and output: its numbers only.
struct Stored {
    model: &'static ModelInfo,
    q: [f64; 6],
    u: [f64; 6],
    /// Its given parameters and inputs in [`Store::given`].
    given: std::ops::Range<usize>,
}

/// A given value: parameter `i`, or scalar input `i` (with [`INPUT`] set).
type Given = (u16, f64);
const INPUT: u16 = 0x8000;

/// The validated cases, compactly: per case its `q`, `u` and the values it gave.
#[derive(Default)]
struct Store {
    cases: Vec<Stored>,
    given: Vec<Given>,
}

impl Store {
    fn push(&mut self, c: &EvalCase) {
        let start = self.given.len();
        for (i, p) in c.params.iter().enumerate() {
            if let Some(x) = p {
                self.given.push((i as u16, *x));
            }
        }
        for (k, (x, s)) in c.inputs.iter().zip(c.model.input_scalars).enumerate() {
            if x.to_bits() != s.default.to_bits() {
                self.given.push((INPUT | k as u16, *x));
            }
        }
        self.cases.push(Stored {
            model: c.model,
            q: c.q,
            u: c.u,
            given: start..self.given.len(),
        });
    }

    fn case(&self, k: usize) -> EvalCase {
        let s = &self.cases[k];
        let mut params = vec![None; s.model.params.len()];
        let mut inputs: Vec<f64> = s.model.input_scalars.iter().map(|x| x.default).collect();
        for &(slot, x) in &self.given[s.given.clone()] {
            match slot & INPUT {
                0 => params[slot as usize] = Some(x),
                _ => inputs[(slot & !INPUT) as usize] = x,
            }
        }
        EvalCase {
            model: s.model,
            params,
            q: s.q,
            u: s.u,
            inputs,
        }
    }
}

/// What `maarco eval` computes besides `M`, `f` and `q'`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EvalOptions {
    /// Also the first derivatives (`--jacobians`; the module docs).
    pub jacobians: bool,
}

/// A 6x6 matrix as nested lists (rows).
fn rows6(m: &[[f64; 6]; 6]) -> Vec<Vec<f64>> {
    m.iter().map(|r| r.to_vec()).collect()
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

/// The Jacobian keys of a case's output: row = output component, column = variable,
/// every name the model's own.
fn jacobian_fields(info: &ModelInfo, j: &vehicles::Jacobians) -> Vec<(&'static str, Value)> {
    let mut fields = Vec::new();
    for (name, m) in [
        ("df_dq", &j.df_dq),
        ("df_du", &j.df_du),
        ("dqdot_dq", &j.dqdot_dq),
        ("dqdot_du", &j.dqdot_du),
    ] {
        fields.push((name, json!(rows6(m))));
    }
    let mut dw = serde_json::Map::new();
    for (c, s) in info.input_scalars.iter().enumerate() {
        let col: Vec<f64> = (0..6).map(|r| j.df_dinput(r, c)).collect();
        dw.insert(s.name.to_string(), json!(col));
    }
    fields.push(("df_dinputs", Value::Object(dw)));
    let mut dm = serde_json::Map::new();
    for (name, m) in info.configuration_inputs.iter().zip(&j.dm_dinputs) {
        dm.insert(name.to_string(), json!(rows6(m)));
    }
    fields.push(("dM_dinputs", Value::Object(dm)));
    fields
}

/// Evaluate case `index` through the core (`maarco_sim::vehicles`, what the C library
/// and the other bindings call): `M`, `f`, `q'` and, with `opts.jacobians`, the first
/// derivatives, every argument and result checked there.
fn evaluate(index: usize, case: &EvalCase, opts: EvalOptions) -> Result<Value, Error> {
    let model = vehicles::find(case.model.name).expect("parse_case accepts vehicle models only");
    let fail = |e| case_error(index, case, e);
    let mut ws = model
        .workspace(vehicles::Given::Values(&case.params))
        .map_err(fail)?;
    let e = ws.eval(&case.q, &case.u, &case.inputs).map_err(fail)?;
    let mut out = json!({"M": rows6(&e.m), "f": e.f.as_slice(), "qdot": e.qdot.as_slice()});
    if opts.jacobians {
        let j = ws.jacobians(&case.q, &case.u, &case.inputs).map_err(fail)?;
        let obj = out.as_object_mut().expect("an object");
        for (k, v) in jacobian_fields(model.info(), j) {
            obj.insert(k.to_string(), v);
        }
    }
    Ok(out)
}

/// Reading the cases: each validated and evaluated as it arrives, then stored.
struct Reader<'a> {
    store: &'a RefCell<Store>,
    /// The case being read (for the position of a syntax error).
    current: &'a Cell<Option<usize>>,
    /// A case's own error, which stopped the reading.
    failed: &'a RefCell<Option<Error>>,
    interrupted: &'a dyn Fn() -> bool,
    opts: EvalOptions,
}

impl Reader<'_> {
    fn take<E: de::Error>(&self, index: usize, raw: RawCase) -> Result<(), E> {
        if (self.interrupted)() {
            *self.failed.borrow_mut() = Some(Error::Interrupted("while reading the cases".into()));
            return Err(E::custom("interrupted"));
        }
        let checked =
            parse_case(index, &raw).and_then(|c| evaluate(index, &c, self.opts).map(|_| c));
        match checked {
            Ok(c) => {
                self.store.borrow_mut().push(&c);
                Ok(())
            }
            Err(e) => {
                *self.failed.borrow_mut() = Some(e);
                Err(E::custom("case rejected"))
            }
        }
    }
}

impl<'de> Visitor<'de> for &Reader<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a case object or a list of cases")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        for index in 0.. {
            self.current.set(Some(index));
            match seq.next_element_seed(CaseSeed)? {
                Some(raw) => self.take(index, raw)?,
                None => break,
            }
        }
        self.current.set(None);
        Ok(())
    }
}

/// Skip leading white space of `r`; the number of lines skipped.
fn skip_space(r: &mut impl BufRead) -> std::io::Result<(usize, Option<u8>)> {
    let mut lines = 0;
    loop {
        let buf = r.fill_buf()?;
        if buf.is_empty() {
            return Ok((lines, None));
        }
        match buf.iter().position(|b| !b.is_ascii_whitespace()) {
            Some(i) => {
                lines += buf[..i].iter().filter(|&&b| b == b'\n').count();
                let first = buf[i];
                r.consume(i);
                return Ok((lines, Some(first)));
            }
            None => {
                lines += buf.iter().filter(|&&b| b == b'\n').count();
                let n = buf.len();
                r.consume(n);
            }
        }
    }
}

/// Read and check every case of `input` (the first error, with its case and key, ends
/// it): the cases, and whether the input was a list. `interrupted` is polled per case.
fn read_cases(
    input: impl Read,
    interrupted: &dyn Fn() -> bool,
    opts: EvalOptions,
) -> Result<(Store, bool), Error> {
    let mut r = BufReader::new(input);
    // A byte-order mark is no part of the JSON (scenario files are read the same way).
    if r.fill_buf()
        .map_err(|e| Error::message(format!("reading: {e}")))?
        .starts_with(&[0xef, 0xbb, 0xbf])
    {
        r.consume(3);
    }
    let (skipped, first) =
        skip_space(&mut r).map_err(|e| Error::message(format!("reading: {e}")))?;
    let list = match first {
        Some(b'[') => true,
        Some(b'{') => false,
        Some(_) | None => {
            return Err(Error::Json(
                "expected a case object or a list of cases".into(),
            ));
        }
    };
    let store = RefCell::new(Store::default());
    let current = Cell::new(None);
    let failed = RefCell::new(None);
    let reader = Reader {
        store: &store,
        current: &current,
        failed: &failed,
        interrupted,
        opts,
    };
    let mut de = serde_json::Deserializer::from_reader(r);
    let read = if list {
        de::Deserializer::deserialize_seq(&mut de, &reader)
    } else {
        current.set(Some(0));
        CaseSeed
            .deserialize(&mut de)
            .and_then(|raw| reader.take(0, raw))
    }
    .and_then(|()| de.end());
    if let Err(e) = read {
        if let Some(mine) = failed.borrow_mut().take() {
            return Err(mine);
        }
        let text = clip_quoted(&json_error(&e, skipped));
        return Err(Error::Json(match current.get() {
            Some(i) => format!("case {i}: {text}"),
            None => text,
        }));
    }
    Ok((store.into_inner(), list))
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
    let (store, list) = read_cases(input, interrupted, opts)?;
    let io = Error::Stdout;
    if list {
        out.write_all(b"[").map_err(io)?;
    }
    for k in 0..store.cases.len() {
        if interrupted() {
            return Err(Error::Interrupted("while writing the results".into()));
        }
        if k > 0 {
            out.write_all(b",").map_err(io)?;
        }
        let v = evaluate(k, &store.case(k), opts)?;
        serde_json::to_writer(&mut *out, &v).map_err(|e| io(e.into()))?;
    }
    if list {
        out.write_all(b"]").map_err(io)?;
    }
    out.write_all(b"\n").map_err(io)
}

/// A serde_json error in the input's terms: its position counted from the input's start,
/// no Rust type names.
fn json_error(e: &serde_json::Error, skipped_lines: usize) -> String {
    let text = e.to_string();
    let (line, column) = (e.line(), e.column());
    let suffix = format!(" at line {line} column {column}");
    let message = text.strip_suffix(&suffix).unwrap_or(&text);
    let message = match message.strip_prefix("invalid type: ") {
        Some(rest) => match rest.split_once(", expected ") {
            Some((found, expected)) => format!("expected {expected}, found {found}"),
            None => message.to_string(),
        },
        None => message.to_string(),
    };
    if line == 0 {
        return message;
    }
    format!("{message} at line {} column {column}", line + skipped_lines)
}

/// Parse and validate a whole text. Returns the cases and whether the input was a list.
pub fn parse_cases(text: &str) -> Result<(Vec<EvalCase>, bool), Error> {
    let (store, list) = read_cases(text.as_bytes(), &|| false, EvalOptions::default())?;
    Ok((
        (0..store.cases.len()).map(|k| store.case(k)).collect(),
        list,
    ))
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
