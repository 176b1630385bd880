//! The package's exceptions, and the core's errors turned into them: bad input is an
//! [`InputError`] (a `ValueError`) whose message and `key` attribute name what is wrong
//! and where; a run that fails is a [`SimulationError`] carrying the rows so far.

use maarco_generated::model::ModelInfo;
use maarco_sim::vehicles;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    maarco,
    InputError,
    PyValueError,
    "Bad input (a ValueError): the message names the key and what is wrong with it (the \
     domain of a parameter, the shape of an array, a scenario file's line). Attributes: \
     `key` (`params.rho`, `q[3]`, `inputs.T2`, `control_interval`, or for a scenario \
     the dotted key in its file) and `point` (the index of the point in a batched \
     `Model.eval`, else None)."
);

pyo3::create_exception!(
    maarco,
    SimulationError,
    PyRuntimeError,
    "A run that failed (the integration: step limit, step-size underflow, a non-finite \
     state, M not positive definite) or found no answer (no trim point). Attributes: `t` \
     (when, or None) and `partial` (for `simulate`: the rows up to the failure, as the \
     columns `simulate` returns; else None)."
);

/// An [`InputError`] with `message`, its `key` and `point` set.
pub fn input_error(py: Python<'_>, key: &str, point: Option<usize>, message: &str) -> PyErr {
    let err = InputError::new_err(message.to_string());
    let value = err.value(py);
    // Setting an attribute on a fresh exception of our own type cannot fail.
    let _ = value.setattr("key", key);
    let _ = value.setattr("point", point);
    err
}

/// The core's error `e` (at `point` of a batch) as an [`InputError`]: the message starts
/// with the point and the key, then says what is wrong (a parameter's domain, a
/// non-finite entry, an indefinite `M`).
pub fn core_error(
    py: Python<'_>,
    info: &ModelInfo,
    given: &[Option<f64>],
    point: Option<usize>,
    e: &vehicles::Error,
) -> PyErr {
    let key = e.key(info, given);
    let text = e.to_string();
    let text = if text.starts_with(&key) {
        text
    } else {
        format!("{key}: {text}")
    };
    let message = match point {
        Some(i) => format!("point {i}: {text}"),
        None => text,
    };
    input_error(py, &key, point, &message)
}

/// A [`SimulationError`] with its `t` and `partial` set.
pub fn simulation_error(
    py: Python<'_>,
    message: &str,
    t: Option<f64>,
    partial: Option<Bound<'_, PyAny>>,
) -> PyErr {
    let err = SimulationError::new_err(message.to_string());
    let value = err.value(py);
    let _ = value.setattr("t", t);
    let _ = value.setattr("partial", partial);
    err
}
