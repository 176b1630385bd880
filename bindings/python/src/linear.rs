//! `maarco.linearize` and `maarco.trim`: the command-line tool's own computation
//! (`maarco_cli::linear::analyse`), its JSON as a Python dict with the matrices as NumPy
//! arrays and the main results at the top level.

use crate::errors::{input_error, simulation_error};
use crate::scenario::{cli_error, read, source_of};
use maarco_cli::linear::{Task, TaskError, analyse};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyModule};

/// Run `task` on the scenario argument and return the CLI's JSON as a dict.
fn task<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    model: Option<&str>,
    task: Task,
) -> PyResult<Bound<'py, PyDict>> {
    let (file, src) = source_of(scenario)?;
    let s = read(py, &file, &src, model)?;
    let stop = || Python::attach(|py| py.check_signals().is_err());
    let a = py
        .detach(|| analyse(&s, task, &stop))
        .map_err(|e| match e {
            TaskError::Input(e) => {
                let err = cli_error(py, &e);
                if let maarco_cli::Error::Message(m) = &e
                    && m.starts_with("--at")
                {
                    return input_error(py, "at", None, &m.replacen("--at", "at", 1));
                }
                err
            }
            TaskError::Failed(what) => {
                simulation_error(py, &format!("scenario {}: {what}", s.name), None, None)
            }
            TaskError::Interrupted { t, .. } => {
                // The signal's own exception (KeyboardInterrupt), raised again.
                py.check_signals().err().unwrap_or_else(|| {
                    simulation_error(py, &format!("interrupted at t = {t:?}"), Some(t), None)
                })
            }
        })?;
    let text = serde_json::to_string(&a.json).expect("JSON of numbers and names");
    PyModule::import(py, "maarco")?
        .getattr("_shape")?
        .getattr("linearization")?
        .call1((text,))?
        .cast_into::<PyDict>()
        .map_err(Into::into)
}

/// The state-space model `x' = A x + B w` (docs/model.md section 12) at time `at` of the
/// scenario's run (simulated with its own settings; `at = 0`: its initial state), as
/// `maarco linearize --at` computes it. `scenario` as for `simulate`.
///
/// Returns the JSON of `maarco linearize --out` as a dict (its keys are in
/// runtime/cli/SCENARIOS.md, "Linearization and trim"), every matrix a NumPy array, and
/// on top: `A` (12x12) and `B` (12 x inputs) in local attitude coordinates (the states
/// `x, y, z, rot_1, rot_2, rot_3, u1..u6`: small rotations about the chassis axes, well
/// defined at every attitude), `state_names`, `input_names` (the columns of `B`: the
/// scalar inputs), `eigenvalues` (complex, of `A`), `q`, `u`, `inputs` (the point, the
/// inputs by name). The Euler-angle matrices are under `euler` (None where not finite).
///
/// Errors: `maarco.InputError` for a bad scenario or `at`; `maarco.SimulationError`
/// when the run to `at` fails.
#[pyfunction]
#[pyo3(signature = (scenario, at = 0.0, model = None))]
pub fn linearize<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    at: f64,
    model: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    task(py, scenario, model, Task::Linearize { at })
}

/// The trim point of the scenario, as `maarco trim` computes it: the speeds `u*` with
/// `u' = 0` at its initial `q` with every input held at its `t = 0` value (Newton's
/// method on the generated `df/du`, pseudo-time steps where that is singular), from its
/// initial `u`, and the linearization there. Returns what `linearize` returns at that
/// point, with `trim` (the dict of the CLI's JSON: `u`, `u0`, `residual`,
/// `residual_norm`, `scale`, `iterations`, ...) and `u` the trim speeds.
///
/// Errors: `maarco.InputError` for a bad scenario; `maarco.SimulationError` when no trim
/// point is found (the message says the iterations, the residual and the last `u`).
#[pyfunction]
#[pyo3(signature = (scenario, model = None))]
pub fn trim<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    model: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    task(py, scenario, model, Task::Trim)
}
