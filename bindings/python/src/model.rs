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

/// A float64 array of `shape` and a writable view of its data, its entries not
/// initialized (no pass over the memory before the batch writes it; the pages are first
/// touched by the thread that fills them).
///
/// # Safety
/// The caller writes every entry before Python sees the array, or drops it unseen.
unsafe fn uninit<'py>(
    py: Python<'py>,
    shape: &[usize],
) -> PyResult<(Bound<'py, PyAny>, PyReadwriteArray1<'py, f64>)> {
    let len: usize = shape.iter().product();
    // SAFETY: the caller's promise above; f64 has no invalid bit patterns.
    let flat = unsafe { PyArray1::<f64>::new(py, [len], false) };
    let view = flat.readwrite();
    let shaped = flat.reshape(shape.to_vec())?.into_any();
    Ok((shaped, view))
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

/// A matrix output of a batch: one per point, or (when it is the same at every point
/// and no copy is wanted) one 6x6 matrix, returned as a read-only view broadcast to
/// `(N, 6, 6)` (stride 0 along N, as `numpy.broadcast_to` makes).
fn matrix_output<'py>(
    py: Python<'py>,
    lead: &[usize],
    single: bool,
) -> PyResult<(Bound<'py, PyAny>, PyReadwriteArray1<'py, f64>)> {
    if !single {
        // SAFETY: the batch writes every entry of a per-point output, or fails.
        return unsafe { uninit(py, &[lead, &[6, 6]].concat()) };
    }
    let (one, data) = zeros(py, &[6, 6])?;
    let shape: Vec<usize> = [lead, &[6, 6]].concat();
    let view = py
        .import("numpy")?
        .getattr("broadcast_to")?
        .call1((one, pyo3::types::PyTuple::new(py, shape)?))?;
    Ok((view, data))
}

/// The number of threads for a batch: `threads` (0 or None: automatic), else the
/// environment's `MAARCO_THREADS`, else automatic; an error naming the key for anything
/// but a non-negative integer.
fn thread_count(py: Python<'_>, threads: Option<i64>) -> PyResult<usize> {
    let bad = |key: &str, found: &str| {
        input_error(
            py,
            key,
            None,
            &format!(
                "{key}: expected a number of threads (1 or more; 0 for automatic), \
                 found {found}"
            ),
        )
    };
    if let Some(t) = threads {
        return usize::try_from(t).map_err(|_| bad("threads", &t.to_string()));
    }
    match std::env::var("MAARCO_THREADS") {
        Ok(v) if !v.trim().is_empty() => v
            .trim()
            .parse::<usize>()
            .map_err(|_| bad("MAARCO_THREADS", &format!("{v:?}"))),
        _ => Ok(0),
    }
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
    /// --jacobians`.
    ///
    /// When the parameters and the configuration inputs (`Model.configuration_inputs`)
    /// are shared by every point, `M` (and each `dM_dinputs` entry) is the same at every
    /// point: it is computed once and returned as a read-only `(N, 6, 6)` view of one
    /// 6x6 matrix (stride 0 along N, as `numpy.broadcast_to` makes), which indexing,
    /// `np.linalg.solve(M, f[..., None])` and every reading use as they would a full
    /// array; `copy_m=True` returns a writable array of N copies instead.
    ///
    /// The loop runs in Rust with the interpreter released, the points split into
    /// contiguous chunks on several threads: `threads=None` (or 0) is automatic (one per
    /// 4096 points, up to the cores), unless the environment variable `MAARCO_THREADS`
    /// says otherwise; the numbers are the same bit for bit whatever the count.
    ///
    /// Raises `maarco.InputError` (a ValueError) naming the key (and the point of a
    /// batch, the lowest failing one): an unknown name, a wrong shape, a parameter
    /// outside its domain, a non-finite state or input, an `M` that is not positive
    /// definite, a non-finite result.
    #[pyo3(signature = (q, u, inputs = None, params = None, jacobians = false, threads = None, copy_m = false))]
    #[allow(clippy::too_many_arguments)] // Python's keyword arguments
    fn eval<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
        inputs: Option<&Bound<'py, PyAny>>,
        params: Option<&Bound<'py, PyAny>>,
        jacobians: bool,
        threads: Option<i64>,
        copy_m: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let info = self.info();
        let q = args::states(q, "q")?;
        let u = args::states(u, "u")?;
        let params = args::params(info, params)?;
        let inputs = args::inputs(info, inputs)?;
        let batched = args::points(py, info, &q, &u, &params, &inputs)?;
        let threads = thread_count(py, threads)?;
        let n = batched.unwrap_or(1);
        let lead: Vec<usize> = batched.into_iter().collect();
        let with = |rest: &[usize]| [&lead[..], rest].concat();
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
        let single = batched.is_some() && !copy_m && batch.m_is_shared(info);
        let out = PyDict::new(py);
        let (m, mut m_data) = matrix_output(py, &lead, single)?;
        // SAFETY (f, qdot and the Jacobians): the batch writes every entry, or fails and
        // the arrays are dropped unseen.
        let (f, mut f_data) = unsafe { uninit(py, &with(&[6]))? };
        let (qdot, mut qdot_data) = unsafe { uninit(py, &with(&[6]))? };
        out.set_item("M", m)?;
        out.set_item("f", f)?;
        out.set_item("qdot", qdot)?;
        let mut six = Vec::new();
        let mut dw = Vec::new();
        let mut dm = Vec::new();
        if jacobians {
            for name in ["df_dq", "df_du", "dqdot_dq", "dqdot_du"] {
                let (a, data) = unsafe { uninit(py, &with(&[6, 6]))? };
                out.set_item(name, a)?;
                six.push(data);
            }
            let d = PyDict::new(py);
            for s in info.input_scalars {
                let (a, data) = unsafe { uninit(py, &with(&[6]))? };
                d.set_item(s.name, a)?;
                dw.push(data);
            }
            out.set_item("df_dinputs", d)?;
            let d = PyDict::new(py);
            for name in info.configuration_inputs {
                let (a, data) = matrix_output(py, &lead, single)?;
                d.set_item(*name, a)?;
                dm.push(data);
            }
            out.set_item("dM_dinputs", d)?;
        }
        let mut ws = self
            .model
            .workspace(Given::Defaults)
            .map_err(|e| core_error(py, info, &[], None, &e))?;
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
        let r = py.detach(|| ws.eval_batch_on(&batch, &mut results, threads));
        if let Err((i, e)) = r {
            // The parameters of the failing point, for the key of an indefinite `M`.
            let at: Vec<Option<f64>> = params
                .iter()
                .map(|p| p.as_ref().and_then(|v| v.at(i)))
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
