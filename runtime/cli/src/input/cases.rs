//! `maarco eval`'s input: one case object or a list of them, read as a stream and kept
//! in a compact form (their numbers, not their text or a tree of it), so memory stays
//! proportional to the input.
//!
//! A case is `{"model": "maarco", "params": {...}, "q": [6], "u": [6], "inputs": {...}}`;
//! `q` and `u` are required, the rest optional (`model` defaults to `maarco`; `maarco
//! models` lists every model with its parameters and inputs). Parameter keys are the
//! model's parameter names, any may be left out (default, or derived from the given
//! ones). Input keys are the model's scalar inputs (for MAARCO `T2`, `x_p`, `x_p_d`, ...:
//! a number each) and its vector inputs whole (`vF`, `aF`: 3 numbers, O-components) or by
//! component (`vF_x`, `vF_y`, `vF_z`: the names the output and `maarco models` use; a
//! vector given both ways is an error naming the two keys); a left-out input takes its
//! default. A key given twice is an error (JSON parsers differ on which one wins).
//!
//! Every error names the case and the key (`case 2: key `inputs.T2`: ...`), or the line
//! and column of a syntax error; a key or a value the user wrote is echoed cut, never
//! whole.

use crate::Error;
use crate::models::{DEFAULT_MODEL, vehicle};
use crate::text::{clip, clip_quoted};
use maarco_generated::model::{InputKind, ModelInfo};
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::Value;
use std::cell::{Cell, RefCell};
use std::fmt;
use std::io::{BufRead, BufReader, Read};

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
pub(crate) fn bad(case: usize, key: &str, message: impl Into<String>) -> Error {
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
    /// Its given parameters and inputs in [`Cases::given`].
    given: std::ops::Range<usize>,
}

/// A given value: parameter `i`, or scalar input `i` (with [`INPUT`] set).
type Given = (u16, f64);
const INPUT: u16 = 0x8000;

/// The validated cases, compactly: per case its `q`, `u` and the values it gave.
#[derive(Default)]
pub struct Cases {
    cases: Vec<Stored>,
    given: Vec<Given>,
}

impl Cases {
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

    /// The number of cases.
    pub fn len(&self) -> usize {
        self.cases.len()
    }

    /// True when there is none.
    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// Case `k`, whole again.
    pub fn case(&self, k: usize) -> EvalCase {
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

/// Reading the cases: each parsed and checked as it arrives, then stored.
struct Reader<'a> {
    store: &'a RefCell<Cases>,
    /// The case being read (for the position of a syntax error).
    current: &'a Cell<Option<usize>>,
    /// A case's own error, which stopped the reading.
    failed: &'a RefCell<Option<Error>>,
    interrupted: &'a dyn Fn() -> bool,
    /// The caller's check of a parsed case (eval's: its evaluation).
    check: &'a dyn Fn(usize, &EvalCase) -> Result<(), Error>,
}

impl Reader<'_> {
    fn take<E: de::Error>(&self, index: usize, raw: RawCase) -> Result<(), E> {
        if (self.interrupted)() {
            *self.failed.borrow_mut() = Some(Error::Interrupted("while reading the cases".into()));
            return Err(E::custom("interrupted"));
        }
        let checked = parse_case(index, &raw).and_then(|c| (self.check)(index, &c).map(|()| c));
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

/// Read and check every case of `input`, each parsed and then `check`ed as it arrives
/// (the first error, with its case and key, ends it): the cases, and whether the input
/// was a list. `interrupted` is polled per case.
pub fn read_cases(
    input: impl Read,
    interrupted: &dyn Fn() -> bool,
    check: &dyn Fn(usize, &EvalCase) -> Result<(), Error>,
) -> Result<(Cases, bool), Error> {
    let mut r = BufReader::new(input);
    // A byte-order mark is no part of the JSON (scenario files are read the same way).
    if r.fill_buf()
        .map_err(|e| Error::message(format!("reading: {e}")))?
        .starts_with(&super::BOM)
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
    let store = RefCell::new(Cases::default());
    let current = Cell::new(None);
    let failed = RefCell::new(None);
    let reader = Reader {
        store: &store,
        current: &current,
        failed: &failed,
        interrupted,
        check,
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
