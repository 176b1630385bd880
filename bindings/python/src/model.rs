//! `maarco.Model`: one vehicle model's metadata, and `Model.eval`, `M`, `f`, `q'` (and the
//! Jacobians) at one point or a batch, through the core's `Workspace::eval_batch` with
//! the interpreter released.

use crate::args::{self, Values};
use crate::errors::{core_error, input_error};
use maarco_generated::model::{DefaultValue, InputKind, ModelInfo};
use maarco_sim::vehicles::{self, Batch, BatchOut, Column, Given, JacobianOut, VehicleModel};
use numpy::{PyArray1, PyArrayMethods, PyReadwriteArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The vehicle model called `name`, or an [`crate::errors::InputError`] listing them.
pub fn find(py: Python<'_>, name: &str) -> PyResult<&'static dyn VehicleModel> {
    vehicles::find(name).ok_or_else(|| {
        let names: Vec<&str> = vehicles::all().map(|m| m.name()).collect();
        input_error(
            py,
            "model",
            None,
            &format!(
                "model: no vehicle model named {name:?}; the models: {}",
                names.join(", ")
            ),
        )
    })
}

/// A vehicle model: its parameters, inputs and states (every name, unit, default and
/// domain from the generated metadata), and `eval`. `Model(name="maarco")`: the model
/// called `name` (`maarco.models()` lists them).
#[pyclass(module = "maarco", frozen)]
pub struct Model {
    model: &'static dyn VehicleModel,
}

/// A zeroed float64 array of `shape` and a writable view of its data.
fn zeros<'py>(
    py: Python<'py>,
    shape: &[usize],
) -> PyResult<(Bound<'py, PyAny>, PyReadwriteArray1<'py, f64>)> {
    let len: usize = shape.iter().product();
    let flat = PyArray1::<f64>::zeros(py, [len], false);
    let view = flat.readwrite();
    let shaped = flat.reshape(shape.to_vec())?.into_any();
    Ok((shaped, view))
}

/// The data of a new (contiguous) array.
fn slice<'a>(v: &'a mut PyReadwriteArray1<'_, f64>) -> &'a mut [f64] {
    v.as_slice_mut().expect("a new array is contiguous")
}

/// `data` as rows of 6.
fn sixes(data: &mut [f64]) -> &mut [[f64; 6]] {
    data.as_chunks_mut::<6>().0
}

/// `data` as 6x6 matrices.
fn matrices(data: &mut [f64]) -> &mut [[[f64; 6]; 6]] {
    sixes(data).as_chunks_mut::<6>().0
}

impl Model {
    /// The model's metadata.
    pub fn info(&self) -> &'static ModelInfo {
        self.model.info()
    }

    /// The model behind it.
    pub fn model(&self) -> &'static dyn VehicleModel {
        self.model
    }
}

#[pymethods]
impl Model {
    /// The vehicle model called `name` (`maarco.models()` lists them). Raises
    /// `maarco.InputError` (a ValueError) for an unknown name.
    #[new]
    #[pyo3(signature = (name = "maarco"))]
    fn new(py: Python<'_>, name: &str) -> PyResult<Model> {
        Ok(Model {
            model: find(py, name)?,
        })
    }

    /// The model's name (`maarco`).
    #[getter]
    fn name(&self) -> &'static str {
        self.model.name()
    }

    /// One line saying what the model is.
    #[getter]
    fn title(&self) -> &'static str {
        self.model.title()
    }

    /// The parameters in `maarco models` order: a list of dicts with `name`, `unit`,
    /// `default` (a float, or None for a derived one), `formula` (the formula of a derived
    /// one, else None), `derived`, `domain` (`"positive"`, `"non-negative"` or `"any"`)
    /// and `description`.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for p in self.info().params {
            let d = PyDict::new(py);
            d.set_item("name", p.name)?;
            d.set_item("unit", p.unit)?;
            let (default, formula) = match p.default {
                DefaultValue::Number(x) => (Some(x), None),
                DefaultValue::Formula(f) => (None, Some(f)),
            };
            d.set_item("default", default)?;
            d.set_item("formula", formula)?;
            d.set_item("derived", p.derived)?;
            d.set_item("domain", p.domain.describe())?;
            d.set_item("description", p.description)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The scalar input names in `maarco models` order (`T2`, ..., `x_p`, `x_p_d`,
    /// `x_p_dd`, ..., `vF_x`, ..., `aF_z`): the keys of `eval`'s `inputs` and of a
    /// controller's outputs, the columns of `linearize`'s `B`.
    #[getter]
    fn inputs(&self) -> Vec<&'static str> {
        self.info().input_scalars.iter().map(|s| s.name).collect()
    }

    /// Every scalar input in detail: a list of dicts with `name`, `unit`, `default`,
    /// `input` (the input it belongs to: `x_p` for `x_p_d`, `vF` for `vF_x`), `kind`
    /// (`"applied"`, `"prescribed"` or `"vector"`), `index` (which derivative of a
    /// prescribed motion, or which component of a vector) and `description`.
    #[getter]
    fn input_details<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let info = self.info();
        let list = PyList::empty(py);
        for s in info.input_scalars {
            let input = &info.inputs[s.input];
            let d = PyDict::new(py);
            d.set_item("name", s.name)?;
            d.set_item("unit", s.unit)?;
            d.set_item("default", s.default)?;
            d.set_item("input", input.name)?;
            let kind = match input.kind {
                InputKind::Applied => "applied",
                InputKind::Prescribed { .. } => "prescribed",
                InputKind::Vector => "vector",
            };
            d.set_item("kind", kind)?;
            d.set_item("index", s.index)?;
            d.set_item("description", input.description)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The inputs `M` depends on (the configuration: arm angles, sliding-mass
    /// positions), the keys of `eval`'s `dM_dinputs`.
    #[getter]
    fn configuration_inputs(&self) -> Vec<&'static str> {
        self.info().configuration_inputs.to_vec()
    }

    /// The generalized coordinates' names (`x`, `y`, `z`, `phi`, `theta`, `psi`).
    #[getter]
    fn coordinates(&self) -> Vec<&'static str> {
        self.info().coordinates.iter().map(|s| s.name).collect()
    }

    /// The generalized speeds' names (`u1` .. `u6`).
    #[getter]
    fn speeds(&self) -> Vec<&'static str> {
        self.info().speeds.iter().map(|s| s.name).collect()
    }

    fn __repr__(&self) -> String {
        format!("maarco.Model({:?})", self.model.name())
    }

    /// `M`, `f` and `q'` (`M u' = f`, `q' = W(q) u`) at one point or at N points: what
    /// `maarco eval` computes, bit for bit.
    ///
    /// `q`, `u`: 6 numbers or an `(N, 6)` array. `inputs`, `params`: dicts from a name
    /// (`Model.inputs`, `Model.params`; a vector input also by its own name, `vF`, with 3
    /// numbers or `(N, 3)`) to a number or an `(N,)` array: a sweep over parameters is
    /// one call. Left-out inputs and parameters take their defaults, derived parameters
    /// their formula of the given ones. Every batched argument has the same N; the others
    /// are shared by every point.
    ///
    /// Returns a dict of float64 arrays: `M` `(N, 6, 6)`, `f` and `qdot` `(N, 6)`
    /// (without the leading axis when no argument is batched); with `jacobians=True` also
    /// `df_dq`, `df_du`, `dqdot_dq`, `dqdot_du` `(N, 6, 6)`, `df_dinputs` (a dict from
    /// every scalar input to `(N, 6)`) and `dM_dinputs` (a dict from every
    /// configuration input to `(N, 6, 6)`), row = output component, as `maarco eval
    /// --jacobians`. The loop runs in Rust with the interpreter released.
    ///
    /// Raises `maarco.InputError` (a ValueError) naming the key (and the point of a
    /// batch): an unknown name, a wrong shape, a parameter outside its domain, a
    /// non-finite state or input, an `M` that is not positive definite, a non-finite
    /// result.
    #[pyo3(signature = (q, u, inputs = None, params = None, jacobians = false))]
    fn eval<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        inputs: Option<&Bound<'py, PyAny>>,
        params: Option<&Bound<'py, PyAny>>,
        jacobians: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let info = self.info();
        let q = args::states(q, "q")?;
        let u = args::states(u, "u")?;
        let params = args::params(info, params)?;
        let inputs = args::inputs(info, inputs)?;
        let batched = args::points(py, info, &q, &u, &params, &inputs)?;
        let n = batched.unwrap_or(1);
        let lead = |rest: &[usize]| -> Vec<usize> {
            batched
                .map(|n| vec![n])
                .unwrap_or_default()
                .into_iter()
                .chain(rest.iter().copied())
                .collect()
        };
        let out = PyDict::new(py);
        let (m, mut m_data) = zeros(py, &lead(&[6, 6]))?;
        let (f, mut f_data) = zeros(py, &lead(&[6]))?;
        let (qdot, mut qdot_data) = zeros(py, &lead(&[6]))?;
        out.set_item("M", m)?;
        out.set_item("f", f)?;
        out.set_item("qdot", qdot)?;
        let mut six = Vec::new();
        let mut dw = Vec::new();
        let mut dm = Vec::new();
        if jacobians {
            for name in ["df_dq", "df_du", "dqdot_dq", "dqdot_du"] {
                let (a, data) = zeros(py, &lead(&[6, 6]))?;
                out.set_item(name, a)?;
                six.push(data);
            }
            let d = PyDict::new(py);
            for s in info.input_scalars {
                let (a, data) = zeros(py, &lead(&[6]))?;
                d.set_item(s.name, a)?;
                dw.push(data);
            }
            out.set_item("df_dinputs", d)?;
            let d = PyDict::new(py);
            for name in info.configuration_inputs {
                let (a, data) = zeros(py, &lead(&[6, 6]))?;
                d.set_item(*name, a)?;
                dm.push(data);
            }
            out.set_item("dM_dinputs", d)?;
        }
        let given: Vec<Option<f64>> = params
            .iter()
            .map(|p| match p {
                Some(Values::Shared(x)) => Some(*x),
                Some(Values::PerPoint(v)) => v.first().copied(),
                None => None,
            })
            .collect();
        let mut ws = self
            .model
            .workspace(Given::Defaults)
            .map_err(|e| core_error(py, info, &[], None, &e))?;
        let columns: Vec<Column<'_>> = inputs.iter().map(Values::column).collect();
        let param_columns: Vec<Option<Column<'_>>> = params
            .iter()
            .map(|p| p.as_ref().map(Values::column))
            .collect();
        let batch = Batch {
            points: n,
            q: q.rows(),
            u: u.rows(),
            inputs: &columns,
            params: &param_columns,
        };
        let mut dw_slices: Vec<&mut [[f64; 6]]> = dw.iter_mut().map(|v| sixes(slice(v))).collect();
        let mut dm_slices: Vec<&mut [[[f64; 6]; 6]]> =
            dm.iter_mut().map(|v| matrices(slice(v))).collect();
        let jac = match six.as_mut_slice() {
            [a, b, c, d] => Some(JacobianOut {
                df_dq: matrices(slice(a)),
                df_du: matrices(slice(b)),
                dqdot_dq: matrices(slice(c)),
                dqdot_du: matrices(slice(d)),
                df_dinputs: &mut dw_slices,
                dm_dinputs: &mut dm_slices,
            }),
            _ => None,
        };
        let mut results = BatchOut {
            m: matrices(slice(&mut m_data)),
            f: sixes(slice(&mut f_data)),
            qdot: sixes(slice(&mut qdot_data)),
            jacobians: jac,
        };
        let r = py.detach(|| ws.eval_batch(&batch, &mut results));
        if let Err((i, e)) = r {
            // The parameters of the failing point, for the key of an indefinite `M`.
            let at: Vec<Option<f64>> = params
                .iter()
                .zip(&given)
                .map(|(p, g)| match p {
                    Some(Values::PerPoint(v)) => v.get(i).copied(),
                    _ => *g,
                })
                .collect();
            return Err(core_error(py, info, &at, batched.map(|_| i), &e));
        }
        Ok(out)
    }
}

/// `Model` for the Python class of the same name.
pub fn new_model(model: &'static dyn VehicleModel) -> Model {
    Model { model }
}
