//! Python arguments into the core's values: states of shape `(6,)` or `(N, 6)`, and
//! dictionaries from a parameter's or an input's name to a number or an `(N,)` array,
//! every name and shape checked against the model's metadata. The leading axis `N` is
//! common to every batched argument; one without it is shared by every point. A NumPy
//! float64 array in C order is read in place (no copy); anything else is converted once.

use crate::errors::input_error;
use maarco_generated::model::{InputKind, ModelInfo};
use maarco_sim::vehicles::{Column, Rows};
use numpy::{AllowTypeChange, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A float64 array as the caller gave it (a NumPy array of float64 in C order is read in
/// place, no copy; anything else was converted once).
pub type Array<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// A scalar argument as given: one number, or one per point.
#[derive(Debug)]
pub enum Values<'py> {
    /// The same value at every point.
    Shared(f64),
    /// One per point, copied.
    PerPoint(Vec<f64>),
    /// One per point, the caller's contiguous `(N,)` array read in place.
    Borrowed(Array<'py>),
}

impl Values<'_> {
    /// As the core's column.
    pub fn column(&self) -> Column<'_> {
        match self {
            Values::Shared(x) => Column::Shared(*x),
            Values::PerPoint(v) => Column::PerPoint(v),
            Values::Borrowed(a) => Column::PerPoint(a.as_slice().unwrap_or_default()),
        }
    }

    /// The value at point `i` (`None` past the end).
    pub fn at(&self, i: usize) -> Option<f64> {
        match self.column() {
            Column::Shared(x) => Some(x),
            Column::PerPoint(v) => v.get(i).copied(),
        }
    }

    fn len(&self) -> Option<usize> {
        match self.column() {
            Column::Shared(_) => None,
            Column::PerPoint(v) => Some(v.len()),
        }
    }
}

/// A 6-vector argument: one, or one per point.
#[derive(Debug)]
pub enum States<'py> {
    /// The same at every point.
    Shared([f64; 6]),
    /// One per point, copied.
    PerPoint(Vec<[f64; 6]>),
    /// One per point, the caller's contiguous `(N, 6)` array read in place.
    Borrowed(Array<'py>),
}

impl States<'_> {
    /// As the core's rows.
    pub fn rows(&self) -> Rows<'_> {
        match self {
            States::Shared(x) => Rows::Shared(x),
            States::PerPoint(v) => Rows::PerPoint(v),
            States::Borrowed(a) => Rows::PerPoint(a.as_slice().unwrap_or_default().as_chunks().0),
        }
    }

    fn len(&self) -> Option<usize> {
        match self.rows() {
            Rows::Shared(_) => None,
            Rows::PerPoint(v) => Some(v.len()),
        }
    }
}

/// `ob` as a float64 array (lists, tuples, NumPy arrays of any real dtype), or an
/// [`crate::errors::InputError`] naming `key`.
fn array<'py>(ob: &Bound<'py, PyAny>, key: &str, expected: &str) -> PyResult<Array<'py>> {
    ob.extract::<Array<'py>>().map_err(|e| {
        let shown = ob
            .repr()
            .map(|r| r.to_string())
            .unwrap_or_else(|_| "?".into());
        let shown = if shown.chars().count() > 60 {
            format!("{}...", shown.chars().take(57).collect::<String>())
        } else {
            shown
        };
        input_error(
            ob.py(),
            key,
            None,
            &format!(
                "{key}: expected {expected}, found {shown} ({})",
                e.value(ob.py())
            ),
        )
    })
}

/// A state argument (`q`, `u`): shape `(6,)` or `(N, 6)`.
pub fn states<'py>(ob: &Bound<'py, PyAny>, key: &str) -> PyResult<States<'py>> {
    let expected = "6 numbers, or an (N, 6) array";
    let a = array(ob, key, expected)?;
    let v = a.as_array();
    let shape = v.shape().to_vec();
    let bad = |what: String| input_error(ob.py(), key, None, &format!("{key}: {what}"));
    match shape.as_slice() {
        [6] => Ok(States::Shared(std::array::from_fn(|i| v[[i]]))),
        [_, 6] if a.is_c_contiguous() => {
            drop(v);
            Ok(States::Borrowed(a))
        }
        [n, 6] => Ok(States::PerPoint(
            (0..*n)
                .map(|r| std::array::from_fn(|c| v[[r, c]]))
                .collect(),
        )),
        _ => Err(bad(format!(
            "expected {expected}, found an array of shape {}",
            shape_text(&shape)
        ))),
    }
}

/// A scalar argument (`params.rho`, `inputs.T2`): a number or an `(N,)` array.
fn values<'py>(ob: &Bound<'py, PyAny>, key: &str) -> PyResult<Values<'py>> {
    let expected = "a number, or an (N,) array";
    let a = array(ob, key, expected)?;
    let v = a.as_array();
    match v.shape() {
        [] => Ok(Values::Shared(v.iter().copied().next().unwrap_or(f64::NAN))),
        [_] if a.as_slice().is_ok() => {
            drop(v);
            Ok(Values::Borrowed(a))
        }
        [_] => Ok(Values::PerPoint(v.iter().copied().collect())),
        shape => Err(input_error(
            ob.py(),
            key,
            None,
            &format!(
                "{key}: expected {expected}, found an array of shape {}",
                shape_text(shape)
            ),
        )),
    }
}

/// A dictionary argument's entries as `(name, value)`, or an error when it is not a
/// dictionary with string keys. `None` is no entries.
fn entries<'py>(
    ob: Option<&Bound<'py, PyAny>>,
    what: &str,
) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
    let Some(ob) = ob.filter(|o| !o.is_none()) else {
        return Ok(Vec::new());
    };
    let py = ob.py();
    let dict = ob.cast::<PyDict>().map_err(|_| {
        input_error(
            py,
            what,
            None,
            &format!(
                "{what}: expected a dict from name to value, found {}",
                type_name(ob)
            ),
        )
    })?;
    let mut out = Vec::with_capacity(dict.len());
    for (k, v) in dict.iter() {
        let name: String = k.extract().map_err(|_| {
            input_error(
                py,
                what,
                None,
                &format!("{what}: keys must be names (str), found {}", type_name(&k)),
            )
        })?;
        out.push((name, v));
    }
    Ok(out)
}

/// A shape as Python writes it: `(5,)`, `(3, 7)`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The Python type name of `ob`.
pub fn type_name(ob: &Bound<'_, PyAny>) -> String {
    ob.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// A close name among `names` for the unknown `name` (same letters but for case, or a
/// prefix), for the message.
fn near<'a>(name: &str, names: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_ascii_lowercase();
    names
        .into_iter()
        .find(|n| n.to_ascii_lowercase() == lower || (n.len() > 1 && lower.starts_with(n)))
}

/// `params`: one entry per parameter of `info` (`None`: its default, or its formula).
pub fn params<'py>(
    info: &ModelInfo,
    ob: Option<&Bound<'py, PyAny>>,
) -> PyResult<Vec<Option<Values<'py>>>> {
    let mut out: Vec<Option<Values<'py>>> = (0..info.params.len()).map(|_| None).collect();
    for (name, v) in entries(ob, "params")? {
        let key = format!("params.{name}");
        let Some(i) = info.param_index(&name) else {
            let names: Vec<&str> = info.params.iter().map(|p| p.name).collect();
            let hint = near(&name, names.iter().copied())
                .map(|n| format!(" (did you mean {n}?)"))
                .unwrap_or_default();
            return Err(input_error(
                v.py(),
                &key,
                None,
                &format!(
                    "{key}: model {} has no parameter {name}{hint}; its parameters: {}",
                    info.name,
                    names.join(", ")
                ),
            ));
        };
        out[i] = Some(values(&v, &key)?);
    }
    Ok(out)
}

/// `inputs`: one column per scalar input of `info`, the left-out ones at their defaults.
/// A scalar input by its name (`T2`, `x_p_d`, `vF_x`); a vector input also by its own
/// name (`vF`) with 3 numbers or an `(N, 3)` array; no scalar twice.
pub fn inputs<'py>(info: &ModelInfo, ob: Option<&Bound<'py, PyAny>>) -> PyResult<Vec<Values<'py>>> {
    let mut out: Vec<Option<Values<'py>>> = (0..info.input_scalars.len()).map(|_| None).collect();
    let mut set = |py: Python<'_>, k: usize, key: &str, v: Values<'py>| -> PyResult<()> {
        if out[k].is_some() {
            return Err(input_error(
                py,
                key,
                None,
                &format!(
                    "{key}: inputs.{} is given twice (by its name and by its vector's)",
                    info.input_scalars[k].name
                ),
            ));
        }
        out[k] = Some(v);
        Ok(())
    };
    for (name, v) in entries(ob, "inputs")? {
        let py = v.py();
        let key = format!("inputs.{name}");
        if let Some(k) = info.scalar_index(&name) {
            let x = values(&v, &key)?;
            set(py, k, &key, x)?;
            continue;
        }
        match info.input_index(&name).map(|i| &info.inputs[i]) {
            Some(input) if input.kind == InputKind::Vector => {
                let expected = "3 numbers, or an (N, 3) array";
                let a = array(&v, &key, expected)?;
                let view = a.as_array();
                let shape = view.shape().to_vec();
                for c in 0..3 {
                    let x = match shape.as_slice() {
                        [3] => Values::Shared(view[[c]]),
                        [n, 3] => Values::PerPoint((0..*n).map(|r| view[[r, c]]).collect()),
                        _ => {
                            return Err(input_error(
                                py,
                                &key,
                                None,
                                &format!(
                                    "{key}: expected {expected}, found an array of shape {}",
                                    shape_text(&shape)
                                ),
                            ));
                        }
                    };
                    set(py, input.first_scalar + c, &key, x)?;
                }
            }
            _ => {
                let names: Vec<&str> = info.input_scalars.iter().map(|s| s.name).collect();
                let hint = near(&name, names.iter().copied())
                    .map(|n| format!(" (did you mean {n}?)"))
                    .unwrap_or_default();
                return Err(input_error(
                    py,
                    &key,
                    None,
                    &format!(
                        "{key}: model {} has no input {name}{hint}; its scalar inputs: {}",
                        info.name,
                        names.join(", ")
                    ),
                ));
            }
        }
    }
    Ok(out
        .into_iter()
        .zip(info.input_scalars)
        .map(|(v, s)| v.unwrap_or(Values::Shared(s.default)))
        .collect())
}

/// The number of points of a batch: the common leading axis of every batched argument
/// (`None` for one point, no argument batched), or an error naming two that disagree.
pub fn points(
    py: Python<'_>,
    info: &ModelInfo,
    q: &States,
    u: &States,
    params: &[Option<Values>],
    inputs: &[Values],
) -> PyResult<Option<usize>> {
    let mut lens: Vec<(String, usize)> = Vec::new();
    for (name, len) in [("q", q.len()), ("u", u.len())] {
        if let Some(n) = len {
            lens.push((name.to_string(), n));
        }
    }
    for (p, v) in info.params.iter().zip(params) {
        if let Some(n) = v.as_ref().and_then(Values::len) {
            lens.push((format!("params.{}", p.name), n));
        }
    }
    for (s, v) in info.input_scalars.iter().zip(inputs) {
        if let Some(n) = v.len() {
            lens.push((format!("inputs.{}", s.name), n));
        }
    }
    let Some((first, n)) = lens.first().cloned() else {
        return Ok(None);
    };
    if let Some((other, m)) = lens.iter().find(|(_, m)| *m != n) {
        return Err(input_error(
            py,
            other,
            None,
            &format!(
                "{other}: {m} points, but {first} has {n}: every batched argument must have \
                 the same leading length N (or none, to be shared by every point)"
            ),
        ));
    }
    Ok(Some(n))
}
