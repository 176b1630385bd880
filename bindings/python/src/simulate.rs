//! `maarco.simulate`: a scenario (the `maarco simulate` TOML format, read by the
//! command-line tool's own reader) run by the simulator core, the rows as NumPy columns
//! named as the CSV header; with a Python controller in the loop through the core's
//! [`Controller`] hook (zero-order hold, the integrator restarted at each sample).

use crate::errors::{input_error, simulation_error};
use crate::scenario::{read, source_of};
use maarco_cli::output::csv::{header, row};
use maarco_generated::model::{InputKind, ModelInfo, Vehicle, VehicleVisitor};
use maarco_sim::control::{ControlState, Controller};
use maarco_sim::{
    Observer, Rover, RoverModel, Sample, Scenario, simulate_controlled, simulate_with,
};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

/// How often a run without a controller looks for a pending signal (Ctrl-C).
const SIGNAL_CHECK: Duration = Duration::from_millis(100);

/// The most controller samples one run may take (as the CLI's limit on rows).
const MAX_SAMPLES: f64 = 1e8;

/// The rows of a run, flat (one row of `columns` values after another), and the
/// interruption a signal asked for.
struct Rows<M: RoverModel> {
    columns: usize,
    values: Vec<f64>,
    row: Vec<f64>,
    checked: Instant,
    signal: Option<PyErr>,
    _model: std::marker::PhantomData<fn() -> M>,
}

impl<M: RoverModel> Rows<M> {
    fn new(info: &ModelInfo) -> Rows<M> {
        Rows {
            columns: header(info).split(',').count(),
            values: Vec::new(),
            row: Vec::new(),
            checked: Instant::now(),
            signal: None,
            _model: std::marker::PhantomData,
        }
    }

    /// The columns as a dict of arrays, in the CSV header's order.
    fn to_dict<'py>(&self, py: Python<'py>, info: &ModelInfo) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let n = self.values.len() / self.columns.max(1);
        for (c, name) in header(info).split(',').enumerate() {
            let col: Vec<f64> = (0..n).map(|r| self.values[r * self.columns + c]).collect();
            d.set_item(name, PyArray1::from_vec(py, col))?;
        }
        Ok(d)
    }
}

impl<M: RoverModel> Observer<M::Inputs> for Rows<M> {
    fn sample(&mut self, s: &Sample<M::Inputs>) {
        row::<M>(s, &mut self.row);
        self.values.extend_from_slice(&self.row);
    }

    fn progress(&mut self, _t: f64) -> ControlFlow<()> {
        if self.checked.elapsed() < SIGNAL_CHECK {
            return ControlFlow::Continue(());
        }
        self.checked = Instant::now();
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                self.signal = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

/// The Python controller: `controller(t, state) -> dict`, called with the interpreter
/// attached; its first exception, or a bad return value, is kept and stops the run.
struct PyController<'a> {
    function: &'a Py<PyAny>,
    interval: f64,
    info: &'static ModelInfo,
    error: Option<PyErr>,
}

impl PyController<'_> {
    /// Call the function at `state` and put its outputs into `held`.
    fn call(
        &self,
        py: Python<'_>,
        state: &ControlState<'_>,
        held: &mut [Option<f64>],
    ) -> PyResult<()> {
        let info = self.info;
        let s = PyDict::new(py);
        s.set_item("q", PyArray1::from_slice(py, &state.q))?;
        s.set_item("u", PyArray1::from_slice(py, &state.u))?;
        s.set_item("quaternion", PyArray1::from_slice(py, &state.quaternion))?;
        let inputs = PyDict::new(py);
        for (sc, v) in info.input_scalars.iter().zip(state.inputs) {
            inputs.set_item(sc.name, *v)?;
        }
        s.set_item("inputs", inputs)?;
        let out = self.function.call1(py, (state.t, s))?;
        let out = out.bind(py);
        if out.is_none() {
            return Ok(());
        }
        let at = format!("t = {:?}", state.t);
        let Ok(dict) = out.cast::<PyDict>() else {
            return Err(input_error(
                py,
                "controller",
                None,
                &format!(
                    "controller: at {at} it returned {}, not a dict from input name to value",
                    crate::args::type_name(out)
                ),
            ));
        };
        for (k, v) in dict.iter() {
            let name: String = k.extract().map_err(|_| {
                input_error(
                    py,
                    "controller",
                    None,
                    &format!("controller: at {at} a key is not a name: {k}"),
                )
            })?;
            let key = format!("controller.{name}");
            let number = |v: &Bound<'_, PyAny>| -> PyResult<f64> {
                let x = v
                    .extract::<f64>()
                    .or_else(|_| v.call_method0("__float__").and_then(|f| f.extract::<f64>()))
                    .map_err(|_| {
                        input_error(
                            py,
                            &key,
                            None,
                            &format!(
                                "{key}: at {at} the value is {}, not a number",
                                crate::args::type_name(v)
                            ),
                        )
                    })?;
                if x.is_finite() {
                    Ok(x)
                } else {
                    Err(input_error(
                        py,
                        &key,
                        None,
                        &format!("{key}: at {at} the value is {x:?}, not a finite number"),
                    ))
                }
            };
            if let Some(i) = info.scalar_index(&name) {
                held[i] = Some(number(&v)?);
                continue;
            }
            match info.input_index(&name).map(|i| &info.inputs[i]) {
                Some(input) if input.kind == InputKind::Vector => {
                    let items: Vec<Bound<'_, PyAny>> = v
                        .try_iter()
                        .and_then(|it| it.collect::<PyResult<Vec<_>>>())
                        .ok()
                        .filter(|items| items.len() == 3)
                        .ok_or_else(|| {
                            input_error(
                                py,
                                &key,
                                None,
                                &format!("{key}: at {at} expected 3 numbers"),
                            )
                        })?;
                    for (c, item) in items.iter().enumerate() {
                        held[input.first_scalar + c] = Some(number(item)?);
                    }
                }
                _ => {
                    let names: Vec<&str> = info.input_scalars.iter().map(|s| s.name).collect();
                    return Err(input_error(
                        py,
                        &key,
                        None,
                        &format!(
                            "{key}: at {at} the controller set {name}, which model {} does not \
                             have; its scalar inputs: {}",
                            info.name,
                            names.join(", ")
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

impl Controller for PyController<'_> {
    fn interval(&self) -> f64 {
        self.interval
    }

    fn sample(&mut self, state: &ControlState<'_>, held: &mut [Option<f64>]) -> ControlFlow<()> {
        match Python::attach(|py| self.call(py, state, held)) {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                self.error = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

/// The run of one scenario, its model chosen.
struct Run<'a, 'py> {
    py: Python<'py>,
    scenario: &'a Scenario,
    controller: Option<(&'a Py<PyAny>, f64)>,
}

impl<'py> VehicleVisitor for Run<'_, 'py> {
    type Output = PyResult<Bound<'py, PyDict>>;

    fn visit<V: Vehicle>(self) -> Self::Output {
        let Run {
            py,
            scenario: s,
            controller,
        } = self;
        let info: &'static ModelInfo = &V::INFO;
        let model = Rover::<V>::new(&s.params).map_err(|e| {
            input_error(
                py,
                &format!("params.{}", e.name),
                None,
                &format!("scenario {}: {e}", s.name),
            )
        })?;
        let mut rows = Rows::<Rover<V>>::new(info);
        let mut ctl = controller.map(|(function, interval)| PyController {
            function,
            interval,
            info,
            error: None,
        });
        let report = py.detach(|| match ctl.as_mut() {
            None => Ok(simulate_with(&model, &s.inputs, &s.config, &mut rows)),
            Some(c) => simulate_controlled(&model, &s.inputs, &s.config, c, &mut rows),
        });
        let report = report.map_err(|e| {
            input_error(
                py,
                "control_interval",
                None,
                &format!("control_interval: {e}"),
            )
        })?;
        let signal = rows.signal.take();
        let partial = || rows.to_dict(py, info);
        if let Some(err) = ctl.and_then(|c| c.error) {
            // The controller's own exception goes on up, with when and the rows so far.
            let value = err.value(py);
            let t = report.controller_stop;
            if value.setattr("partial", partial()?).is_err() || value.setattr("t", t).is_err() {
                return Err(simulation_error(
                    py,
                    &format!("the controller raised at t = {t:?}: {value}"),
                    t,
                    Some(partial()?.into_any()),
                ));
            }
            if let Some(t) = t {
                let _ = value.call_method1(
                    "add_note",
                    (format!("raised by the controller at t = {t:?}"),),
                );
            }
            return Err(err);
        }
        if let Some(e) = signal {
            let value = e.value(py);
            let _ = value.setattr("partial", partial()?);
            let _ = value.setattr("t", report.stopped_at);
            return Err(e);
        }
        if let Some(f) = &report.failure {
            return Err(simulation_error(
                py,
                &format!("scenario {}: {f}", s.name),
                Some(f.error.t),
                Some(partial()?.into_any()),
            ));
        }
        partial()
    }
}

/// Run a scenario as `maarco simulate` does and return its rows as a dict of float64
/// arrays named as the CSV header (`t`, `x`, ..., `psi`, `u1`, ..., `u6`, `qw`, ...,
/// `qz`, every scalar input, `kinetic_energy`): the same numbers as the CSV.
///
/// `scenario`: a TOML file's path (a `str` without `=` or a line break, or an
/// `os.PathLike`) or the TOML text itself, in the format of runtime/cli/SCENARIOS.md.
/// `model`: run it on this model instead of the one it names.
///
/// `controller(t, state) -> dict`: called at `t = k * control_interval` (k = 0, 1, ...,
/// before the end; default interval: the scenario's `output_interval`) with `state` a
/// dict of `q` (x, y, z, phi, theta, psi; the angles continuous in time, as the rows),
/// `u`, `quaternion` (qw, qx, qy, qz) and `inputs` (the scenario's own inputs at t). It
/// returns scalar inputs by name (`T2`, `vF_y`, or a vector `vF` as 3 numbers; None or
/// `{}` for none), held until the next call in place of the scenario's: a digital
/// controller's zero-order hold, the integration restarted at each sample. An input a
/// call leaves out follows the scenario; a prescribed motion held at a value (`x_p`)
/// has zero derivatives unless they are returned too.
///
/// Errors: `maarco.InputError` (a ValueError) for a bad scenario (its message names the
/// file, line and key), a bad controller output (its key `controller.NAME`) or a bad
/// `control_interval`; `maarco.SimulationError` when the integration fails. An exception
/// the controller raises stops the run and propagates itself, with `t` (when) and
/// `partial` (the rows so far, as the result's columns) set on it; so do the errors
/// above that happen during the run, and a KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (scenario, model = None, controller = None, control_interval = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    model: Option<&str>,
    controller: Option<Py<PyAny>>,
    control_interval: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (file, src) = source_of(scenario)?;
    let s = read(py, &file, &src, model)?;
    let interval = match (&controller, control_interval) {
        (_, Some(i)) if !i.is_none() => {
            let x = i.extract::<f64>().map_err(|_| {
                input_error(
                    py,
                    "control_interval",
                    None,
                    &format!(
                        "control_interval: expected a number of seconds, found {}",
                        crate::args::type_name(i)
                    ),
                )
            })?;
            if controller.is_none() {
                return Err(input_error(
                    py,
                    "control_interval",
                    None,
                    "control_interval: given without a controller",
                ));
            }
            x
        }
        _ => s.config.output_interval,
    };
    if let Some(c) = &controller
        && !c.bind(py).is_callable()
    {
        return Err(input_error(
            py,
            "controller",
            None,
            &format!(
                "controller: expected a function controller(t, state) -> dict, found {}",
                crate::args::type_name(c.bind(py))
            ),
        ));
    }
    if controller.is_some() {
        let ok = interval.is_finite() && interval > 0.0;
        if !ok || s.config.duration / interval > MAX_SAMPLES {
            return Err(input_error(
                py,
                "control_interval",
                None,
                &format!(
                    "control_interval: must be a positive number of seconds with at most {} \
                     samples in the run's {} s, found {interval:?}",
                    MAX_SAMPLES as u64, s.config.duration
                ),
            ));
        }
    }
    maarco_generated::with_vehicle(
        s.model,
        Run {
            py,
            scenario: &s,
            controller: controller.as_ref().map(|c| (c, interval)),
        },
    )
    .unwrap_or_else(|| {
        Err(input_error(
            py,
            "model",
            None,
            &format!("model: unknown model {}", s.model),
        ))
    })
}
