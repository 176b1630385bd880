//! [`Workspace`]: one vehicle model with its parameters fixed, the parameter-only work
//! (`Coefficients`) done once and the configuration (`M` and what depends on the same
//! inputs) cached and rebuilt only when the configuration inputs change. Every call
//! checks its arguments, evaluates, checks its results, and allocates nothing.
//!
//! The generic engine (`Core`) is written once for every `maarco_generated::model::
//! Vehicle`; a workspace holds it behind an object-safe trait, so the bindings choose the
//! model by name at run time.

use super::batch::{Batch, BatchOut, staged};
use super::error::{Error, Output, StateEntry};
use super::integrate::{IntegrateError, Run};
use crate::dynamics::{MassSolver, euler_derivative, quaternion_derivative};
use crate::mass;
use crate::params::{Given, resolve};
use crate::rover::Rover;
use maarco_generated::model::{ModelInfo, Vehicle, VehicleJacobians};
use maarco_ode::Integrator;
use nalgebra::SVector;

/// True when every entry of `values` is finite: `x * 0` is 0 for a finite `x` and NaN
/// otherwise, summed in four independent lanes (no branch per entry; the search for
/// which one is left to the rare failure).
#[inline]
pub(crate) fn all_finite(values: &[f64]) -> bool {
    let mut lanes = [0.0f64; 4];
    let mut chunks = values.chunks_exact(4);
    for c in &mut chunks {
        for (l, &x) in lanes.iter_mut().zip(c) {
            *l += x * 0.0;
        }
    }
    for (l, &x) in lanes.iter_mut().zip(chunks.remainder()) {
        *l += x * 0.0;
    }
    (lanes[0] + lanes[1] + lanes[2] + lanes[3]) == 0.0
}

/// `M`, `f` and `q'` at one point: `M u' = f`, `q' = W(q) u` (rows of `M` are rows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// The mass matrix, symmetric positive definite.
    pub m: [[f64; 6]; 6],
    /// The forcing vector.
    pub f: [f64; 6],
    /// The coordinates' derivatives.
    pub qdot: [f64; 6],
}

impl Evaluation {
    /// Every entry zero (a place to evaluate into).
    pub const ZERO: Evaluation = Evaluation {
        m: [[0.0; 6]; 6],
        f: [0.0; 6],
        qdot: [0.0; 6],
    };

    /// The first entry that is not a finite number, in the order `M` (row by row), `f`,
    /// `q'`.
    pub fn first_non_finite(&self) -> Option<(Output, f64)> {
        if all_finite(self.m.as_flattened()) && all_finite(&self.f) && all_finite(&self.qdot) {
            return None;
        }
        for (r, row) in self.m.iter().enumerate() {
            for (c, &x) in row.iter().enumerate() {
                if !x.is_finite() {
                    return Some((Output::M(r, c), x));
                }
            }
        }
        let f = self.f.iter().enumerate().map(|(i, &x)| (Output::F(i), x));
        let qd = self
            .qdot
            .iter()
            .enumerate()
            .map(|(i, &x)| (Output::Qdot(i), x));
        f.chain(qd).find(|(_, x)| !x.is_finite())
    }

    /// The kinetic energy `u^T M u / 2` at the speeds `u` (the added mass included).
    pub fn kinetic_energy(&self, u: &[f64; 6]) -> f64 {
        let mut t = 0.0;
        for (r, row) in self.m.iter().enumerate() {
            for (c, &m) in row.iter().enumerate() {
                t += u[r] * m * u[c];
            }
        }
        0.5 * t
    }
}

/// The first derivatives of `M`, `f` and `q'` at one point (docs/model.md section 12),
/// row = output component, column = variable: what `maarco eval --jacobians` prints.
/// Sized for one model ([`Jacobians::new`]); a workspace fills it without allocating.
#[derive(Clone, Debug, PartialEq)]
pub struct Jacobians {
    /// `df_r/dq_c`, the attitude through the Euler angles of `q`.
    pub df_dq: [[f64; 6]; 6],
    /// `df_r/du_c`.
    pub df_du: [[f64; 6]; 6],
    /// `df_r/dw_c` for the scalar inputs `w` (`INFO.input_scalars`), row by row: 6 rows of
    /// `INFO.input_scalars.len()` columns.
    pub df_dinputs: Vec<f64>,
    /// `dM/dz_n` for the configuration inputs `z_n` (`INFO.configuration_inputs` order).
    pub dm_dinputs: Vec<[[f64; 6]; 6]>,
    /// `df_r/dC_ij` (column `3 i + j`) for the attitude `C = R[C]O` (for a caller that
    /// holds the attitude otherwise, e.g. as a quaternion).
    pub df_dattitude: [[f64; 9]; 6],
    /// `dq'_r/dq_c`.
    pub dqdot_dq: [[f64; 6]; 6],
    /// `dq'_r/du_c`.
    pub dqdot_du: [[f64; 6]; 6],
}

impl Jacobians {
    /// Zeros, sized for the model `info`.
    pub fn new(info: &ModelInfo) -> Jacobians {
        Jacobians {
            df_dq: [[0.0; 6]; 6],
            df_du: [[0.0; 6]; 6],
            df_dinputs: vec![0.0; 6 * info.input_scalars.len()],
            dm_dinputs: vec![[[0.0; 6]; 6]; info.configuration_inputs.len()],
            df_dattitude: [[0.0; 9]; 6],
            dqdot_dq: [[0.0; 6]; 6],
            dqdot_du: [[0.0; 6]; 6],
        }
    }

    /// `df_r/dw_k` for scalar input `k`.
    pub fn df_dinput(&self, r: usize, k: usize) -> f64 {
        let n = self.df_dinputs.len() / 6;
        self.df_dinputs[r * n + k]
    }

    /// The first entry that is not a finite number, in the order of `maarco eval
    /// --jacobians`' checks: `df_dq`, `df_du`, `dqdot_dq`, `dqdot_du` (row by row),
    /// `df_dinputs` (input by input), `dM_dinputs` (input by input), then `df_dattitude`.
    pub fn first_non_finite(&self, info: &ModelInfo) -> Option<(Output, f64)> {
        type Six = fn(usize, usize) -> Output;
        let six: [(&[[f64; 6]; 6], Six); 4] = [
            (&self.df_dq, Output::DfDq),
            (&self.df_du, Output::DfDu),
            (&self.dqdot_dq, Output::DqdotDq),
            (&self.dqdot_du, Output::DqdotDu),
        ];
        for (m, name) in six {
            for (r, row) in m.iter().enumerate() {
                for (c, &x) in row.iter().enumerate() {
                    if !x.is_finite() {
                        return Some((name(r, c), x));
                    }
                }
            }
        }
        for (k, s) in info.input_scalars.iter().enumerate() {
            for r in 0..6 {
                let x = self.df_dinput(r, k);
                if !x.is_finite() {
                    return Some((Output::DfDinput(s.name, r), x));
                }
            }
        }
        for (m, name) in self.dm_dinputs.iter().zip(info.configuration_inputs) {
            for (r, row) in m.iter().enumerate() {
                for (c, &x) in row.iter().enumerate() {
                    if !x.is_finite() {
                        return Some((Output::DmDinput(name, r, c), x));
                    }
                }
            }
        }
        for (r, row) in self.df_dattitude.iter().enumerate() {
            for (c, &x) in row.iter().enumerate() {
                if !x.is_finite() {
                    return Some((Output::DfDattitude(r, c), x));
                }
            }
        }
        None
    }
}

/// How a simulator lays out its state vector `y` (for [`Workspace::derivative`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StateLayout {
    /// `[x, y, z, qw, qx, qy, qz, u1..u6]` (13): the position, the unit quaternion of the
    /// attitude (`O[C]R`, scalar first), the speeds; what `maarco simulate` integrates.
    Quaternion,
    /// `[x, y, z, phi, theta, psi, u1..u6]` (12): `q` and `u` (singular at |theta| = 90°).
    Euler,
}

impl StateLayout {
    /// The length of `y`.
    pub fn len(self) -> usize {
        match self {
            StateLayout::Quaternion => 13,
            StateLayout::Euler => 12,
        }
    }

    /// Never: a state has entries (for clippy's `len` without `is_empty`).
    pub fn is_empty(self) -> bool {
        false
    }

    /// The name of entry `i` of `y` for the model `info`.
    pub fn entry_name(self, info: &ModelInfo, i: usize) -> &'static str {
        const QUATERNION: [&str; 4] = ["qw", "qx", "qy", "qz"];
        let coordinate = |k: usize| info.coordinates.get(k).map_or("?", |s| s.name);
        let speed = |k: usize| info.speeds.get(k).map_or("?", |s| s.name);
        match (self, i) {
            (StateLayout::Quaternion, 0..3) => coordinate(i),
            (StateLayout::Quaternion, 3..7) => QUATERNION[i - 3],
            (StateLayout::Quaternion, _) => speed(i - 7),
            (StateLayout::Euler, 0..6) => coordinate(i),
            (StateLayout::Euler, _) => speed(i - 6),
        }
    }
}

/// What a [`Workspace`] does, object-safe: one implementation, [`Core`], generic over
/// the generated vehicle models.
pub(super) trait Engine: Send + Sync {
    fn info(&self) -> &'static ModelInfo;
    fn set_params(&mut self, given: Given<'_>) -> Result<(), Error>;
    fn param_values(&self, out: &mut [f64]);
    fn eval_into(
        &mut self,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
        out: &mut Evaluation,
    ) -> Result<(), Error>;
    fn jacobians(
        &mut self,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
        out: &mut Jacobians,
    ) -> Result<(), Error>;
    fn derivative(
        &mut self,
        layout: StateLayout,
        y: &[f64],
        inputs: &[f64],
        ydot: &mut [f64],
    ) -> Result<(), Error>;
    fn integrate(&mut self, run: Run<'_>) -> Result<(), IntegrateError>;
    fn eval_batch(
        &mut self,
        batch: &Batch<'_>,
        out: &mut BatchOut<'_>,
        threads: usize,
    ) -> Result<(), (usize, Error)>;
    fn clone_box(&self) -> Box<dyn Engine>;
}

/// The engine for the generated model `V`: its parameters, the cached configuration and
/// factorization of `M`, and the inputs of the last call. Stack-only, no heap.
pub(super) struct Core<V: Vehicle> {
    pub(super) rover: Rover<V>,
    pub(super) solver: MassSolver<V::Configuration>,
    pub(super) inputs: V::Inputs,
    /// The scalar inputs `inputs` holds (for a model of up to [`KEPT`] of them), so a call
    /// sets only those that changed: in a simulator's loop, a few.
    kept: [f64; KEPT],
}

/// How many scalar inputs a [`Core`] keeps a copy of.
const KEPT: usize = 64;

impl<V: Vehicle> Clone for Core<V> {
    fn clone(&self) -> Self {
        Core {
            rover: self.rover,
            solver: self.solver.clone(),
            inputs: self.inputs,
            kept: self.kept,
        }
    }
}

/// `Err` unless `inputs` has one finite value per scalar input of `info`.
pub(super) fn check_inputs(info: &ModelInfo, inputs: &[f64]) -> Result<(), Error> {
    let n = info.input_scalars.len();
    if inputs.len() != n {
        return Err(Error::InputCount {
            expected: n,
            found: inputs.len(),
        });
    }
    if !all_finite(inputs) {
        let k = inputs.iter().position(|x| !x.is_finite()).unwrap_or(0);
        return Err(Error::NonFiniteInput {
            index: k,
            name: info.input_scalars[k].name,
            value: inputs[k],
        });
    }
    Ok(())
}

/// `M`, `f`, `q'` of `V` at `(q, u, inputs)` with the configuration `cfg` built for
/// `inputs`, into `out`; `Err` naming the first non-finite result. `f` as the simulator's
/// Euler layout computes it, `q'` by the generated `kinematics`: the numbers `maarco
/// eval` has always printed.
#[inline]
fn evaluate<V: Vehicle>(
    q: &[f64; 6],
    u: &[f64; 6],
    inputs: &V::Inputs,
    cfg: &V::Configuration,
    out: &mut Evaluation,
) -> Result<(), Error> {
    out.m = V::mass_matrix(cfg);
    out.f = V::forcing_and_kinematics(q, u, inputs, cfg).0;
    out.qdot = V::kinematics(q, u);
    match out.first_non_finite() {
        None => Ok(()),
        Some((output, value)) => Err(Error::NonFiniteResult { output, value }),
    }
}

/// `M`, `f`, `q'` of `V` from the parameters `given`, with every check of a workspace
/// and nothing kept: the parameter work, the configuration and the test of `M` done once,
/// in local values (no engine to build and move).
pub(super) fn eval_once<V: Vehicle>(
    given: Given<'_>,
    q: &[f64; 6],
    u: &[f64; 6],
    inputs: &[f64],
) -> Result<Evaluation, Error> {
    let params = Core::<V>::resolve(given, &mut [])?;
    check_state(&V::INFO, q, u)?;
    check_inputs(&V::INFO, inputs)?;
    let mut w = V::Inputs::default();
    for (k, &x) in inputs.iter().enumerate() {
        V::set_input(&mut w, k, x);
    }
    let k = V::coefficients(&params);
    let cfg = V::configuration(&w, &k);
    if let Err(d) = mass::factor(&V::mass_matrix(&cfg)) {
        let rover = Rover::<V> {
            params,
            coefficients: k,
        };
        return Err(Error::MassMatrix(Box::new(mass::explain(&rover, &w, d))));
    }
    let mut e = Evaluation::ZERO;
    evaluate::<V>(q, u, &w, &cfg, &mut e)?;
    Ok(e)
}

/// `Err` naming the first entry of `values` that is not finite.
pub(super) fn check_state(info: &ModelInfo, q: &[f64; 6], u: &[f64; 6]) -> Result<(), Error> {
    if all_finite(q) && all_finite(u) {
        return Ok(());
    }
    for (i, &x) in q.iter().enumerate() {
        if !x.is_finite() {
            return Err(Error::NonFiniteState {
                entry: StateEntry::Q(i),
                name: info.coordinates.get(i).map_or("?", |s| s.name),
                value: x,
            });
        }
    }
    for (i, &x) in u.iter().enumerate() {
        if !x.is_finite() {
            return Err(Error::NonFiniteState {
                entry: StateEntry::U(i),
                name: info.speeds.get(i).map_or("?", |s| s.name),
                value: x,
            });
        }
    }
    Ok(())
}

impl<V: Vehicle> Core<V> {
    /// The engine with the parameters `given` (length checked, then [`resolve`]).
    pub(super) fn new(given: Given<'_>) -> Result<Core<V>, Error> {
        let params = Core::<V>::resolve(given, &mut [])?;
        let inputs = V::Inputs::default();
        let mut kept = [0.0; KEPT];
        for (k, slot) in kept
            .iter_mut()
            .enumerate()
            .take(V::INFO.input_scalars.len())
        {
            *slot = V::input(&inputs, k);
        }
        Ok(Core {
            rover: Rover::from_params(params),
            solver: MassSolver::default(),
            inputs,
            kept,
        })
    }

    /// The parameters of `given` after its length is checked, the resolved values in
    /// `values` (as long as it is).
    pub(super) fn resolve(given: Given<'_>, values: &mut [f64]) -> Result<V::Params, Error> {
        let n = V::INFO.params.len();
        if let Some(found) = given.len().filter(|&k| k != n) {
            return Err(Error::ParamCount { expected: n, found });
        }
        Ok(resolve::<V>(given, values)?)
    }

    /// Check and take the scalar inputs, then bring the configuration up to date; `Err`
    /// when an input is not finite or `M` is not symmetric positive definite.
    pub(super) fn load(&mut self, inputs: &[f64]) -> Result<(), Error> {
        check_inputs(&V::INFO, inputs)?;
        let n = inputs.len();
        if n <= KEPT {
            for (k, (&x, kept)) in inputs.iter().zip(&mut self.kept).enumerate() {
                if x.to_bits() != kept.to_bits() {
                    *kept = x;
                    V::set_input(&mut self.inputs, k, x);
                }
            }
        } else {
            for (k, &x) in inputs.iter().enumerate() {
                V::set_input(&mut self.inputs, k, x);
            }
        }
        self.solver.update(&self.rover, &self.inputs);
        match self.solver.indefinite() {
            None => Ok(()),
            Some(d) => Err(Error::MassMatrix(Box::new(mass::explain(
                &self.rover,
                &self.inputs,
                d,
            )))),
        }
    }

    /// `M`, `f`, `q'` at `(q, u, inputs)` into `out` (written in place: no copy of the
    /// result), the arguments and the results checked.
    pub(super) fn eval_into(
        &mut self,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
        out: &mut Evaluation,
    ) -> Result<(), Error> {
        check_state(&V::INFO, q, u)?;
        self.load(inputs)?;
        let cfg = self.solver.configuration().expect("load built it");
        evaluate::<V>(q, u, &self.inputs, cfg, out)
    }
}

impl<V: Vehicle> Engine for Core<V> {
    fn info(&self) -> &'static ModelInfo {
        &V::INFO
    }

    fn set_params(&mut self, given: Given<'_>) -> Result<(), Error> {
        let params = Core::<V>::resolve(given, &mut [])?;
        if params != self.rover.params {
            self.rover = Rover::from_params(params);
            // The configuration holds parameter work: rebuild it on the next call.
            self.solver.invalidate();
        }
        Ok(())
    }

    fn param_values(&self, out: &mut [f64]) {
        V::param_values(&self.rover.params, out);
    }

    fn eval_into(
        &mut self,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
        out: &mut Evaluation,
    ) -> Result<(), Error> {
        Core::eval_into(self, q, u, inputs, out)
    }

    fn jacobians(
        &mut self,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
        out: &mut Jacobians,
    ) -> Result<(), Error> {
        let info = &V::INFO;
        check_state(info, q, u)?;
        self.load(inputs)?;
        let j = V::jacobians(q, u, &self.inputs, &self.rover.params);
        out.df_dq = *j.df_dq();
        out.df_du = *j.df_du();
        out.dqdot_dq = *j.dqdot_dq();
        out.dqdot_du = *j.dqdot_du();
        out.df_dattitude = *j.df_dattitude();
        let dw = j.df_dw();
        out.df_dinputs.resize(dw.len(), 0.0);
        out.df_dinputs.copy_from_slice(dw);
        let dz = j.dm_dz();
        out.dm_dinputs.resize(dz.len(), [[0.0; 6]; 6]);
        out.dm_dinputs.copy_from_slice(dz);
        match out.first_non_finite(info) {
            None => Ok(()),
            Some((output, value)) => Err(Error::NonFiniteResult { output, value }),
        }
    }

    fn derivative(
        &mut self,
        layout: StateLayout,
        y: &[f64],
        inputs: &[f64],
        ydot: &mut [f64],
    ) -> Result<(), Error> {
        let info = &V::INFO;
        let n = layout.len();
        for (what, len) in [("y", y.len()), ("ydot", ydot.len())] {
            if len != n {
                return Err(Error::Length {
                    what,
                    expected: n,
                    found: len,
                });
            }
        }
        for (i, &x) in y.iter().enumerate() {
            if !x.is_finite() {
                return Err(Error::NonFiniteState {
                    entry: StateEntry::Y(i),
                    name: layout.entry_name(info, i),
                    value: x,
                });
            }
        }
        if layout == StateLayout::Quaternion && y[3..7].iter().all(|&x| x == 0.0) {
            return Err(Error::NonFiniteState {
                entry: StateEntry::Y(3),
                name: "qw (the quaternion is zero: no attitude)",
                value: 0.0,
            });
        }
        self.load(inputs)?;
        match layout {
            StateLayout::Quaternion => {
                let y = SVector::<f64, 13>::from_column_slice(y);
                let d = quaternion_derivative(&self.rover, &self.inputs, &mut self.solver, &y);
                ydot.copy_from_slice(d.as_slice());
            }
            StateLayout::Euler => {
                let y = SVector::<f64, 12>::from_column_slice(y);
                let d = euler_derivative(&self.rover, &self.inputs, &mut self.solver, &y);
                ydot.copy_from_slice(d.as_slice());
            }
        }
        match ydot.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(i) => Err(Error::NonFiniteResult {
                output: Output::Ydot(i),
                value: ydot[i],
            }),
        }
    }

    fn integrate(&mut self, run: Run<'_>) -> Result<(), IntegrateError> {
        Core::integrate_held(self, run)
    }

    fn eval_batch(
        &mut self,
        batch: &Batch<'_>,
        out: &mut BatchOut<'_>,
        threads: usize,
    ) -> Result<(), (usize, Error)> {
        staged::eval_batch(self, batch, out, threads)
    }

    fn clone_box(&self) -> Box<dyn Engine> {
        Box::new(self.clone())
    }
}

/// One vehicle model with its parameters fixed: `eval`, `jacobians` and the simulator's
/// state derivative at any point, the configuration cached between calls. Made by
/// [`super::VehicleModel::workspace`]. `Send` and `Sync`: one per thread, or moved
/// between threads; `clone` for another thread's copy. No call allocates (the workspace
/// was sized when made), and nothing is shared between workspaces.
pub struct Workspace {
    engine: Box<dyn Engine>,
    jacobians: Jacobians,
}

impl Clone for Workspace {
    fn clone(&self) -> Self {
        Workspace {
            engine: self.engine.clone_box(),
            jacobians: self.jacobians.clone(),
        }
    }
}

impl std::fmt::Debug for Workspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Workspace")
            .field("model", &self.info().name)
            .finish_non_exhaustive()
    }
}

impl Workspace {
    /// The workspace of the engine `V` with the parameters `given`.
    pub(super) fn of<V: Vehicle>(given: Given<'_>) -> Result<Workspace, Error> {
        Ok(Workspace {
            engine: Box::new(Core::<V>::new(given)?),
            jacobians: Jacobians::new(&V::INFO),
        })
    }

    /// The model's metadata.
    pub fn info(&self) -> &'static ModelInfo {
        self.engine.info()
    }

    /// The engine's staged batch ([`Workspace::eval_batch_on`], lengths checked).
    pub(super) fn engine_eval_batch(
        &mut self,
        batch: &Batch<'_>,
        out: &mut BatchOut<'_>,
        threads: usize,
    ) -> Result<(), (usize, Error)> {
        self.engine.eval_batch(batch, out, threads)
    }

    /// Replace the parameters (checked as when the workspace was made; on an error the
    /// old ones stay). Cheap when they do not change; otherwise the parameter-only work
    /// is redone once. No allocation unless it fails.
    pub fn set_params<'a>(&mut self, given: impl Into<Given<'a>>) -> Result<(), Error> {
        self.engine.set_params(given.into())
    }

    /// The parameter values in `INFO.params` order, derived ones as resolved (`out` as
    /// long as it is).
    pub fn param_values(&self, out: &mut [f64]) {
        self.engine.param_values(out)
    }

    /// The parameter values as a vector.
    pub fn params(&self) -> Vec<f64> {
        let mut v = vec![0.0; self.info().params.len()];
        self.param_values(&mut v);
        v
    }

    /// `M`, `f` and `q'` at the coordinates `q`, speeds `u` and scalar inputs `inputs`
    /// (`INFO.input_scalars` order, every one given). Errors: an input count that is not
    /// the model's, a non-finite entry of `q`, `u` or `inputs`, `M` not symmetric positive
    /// definite, a non-finite result.
    pub fn eval(
        &mut self,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
    ) -> Result<Evaluation, Error> {
        let mut e = Evaluation::ZERO;
        self.engine.eval_into(q, u, inputs, &mut e).map(|()| e)
    }

    /// [`Workspace::eval`] into `out` (for a caller that keeps its result in place; on an
    /// error `out` is unspecified).
    pub fn eval_into(
        &mut self,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
        out: &mut Evaluation,
    ) -> Result<(), Error> {
        self.engine.eval_into(q, u, inputs, out)
    }

    /// The first derivatives of `M`, `f` and `q'` at `(q, u, inputs)`, with the checks
    /// of [`Workspace::eval`] (`M` must be symmetric positive definite there too), into
    /// the workspace's own [`Jacobians`].
    pub fn jacobians(
        &mut self,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
    ) -> Result<&Jacobians, Error> {
        self.engine.jacobians(q, u, inputs, &mut self.jacobians)?;
        Ok(&self.jacobians)
    }

    /// [`Workspace::jacobians`] into `out` (made by [`Jacobians::new`] for this model).
    pub fn jacobians_into(
        &mut self,
        q: &[f64; 6],
        u: &[f64; 6],
        inputs: &[f64],
        out: &mut Jacobians,
    ) -> Result<(), Error> {
        self.engine.jacobians(q, u, inputs, out)
    }

    /// The simulator's state derivative `y'` of the state `y` in the layout `layout`
    /// (`maarco simulate`'s right-hand side: `M u' = f` solved by the cached
    /// factorization), into `ydot`. `y` and `ydot` have `layout.len()` entries; a
    /// quaternion need not be of unit norm (the attitude is built from `q / |q|`) but
    /// must not be zero.
    pub fn derivative(
        &mut self,
        layout: StateLayout,
        y: &[f64],
        inputs: &[f64],
        ydot: &mut [f64],
    ) -> Result<(), Error> {
        self.engine.derivative(layout, y, inputs, ydot)
    }

    /// Integrate the quaternion-layout state `y` (see [`StateLayout::Quaternion`]) from
    /// `t0` to `t1` with the scalar inputs `inputs` held (a zero-order hold), by the
    /// simulator's integrator with `options` (and its projection of the quaternion onto
    /// unit norm after every step); `y` becomes the state at `t1`, `stats` gains this
    /// run's counters. The right-hand side is `maarco simulate`'s, so a run agrees with the
    /// simulator's to its tolerance; the integration starts afresh at `t0` (Adams at order
    /// one). [`Workspace::advance`] goes on from where the last call ended instead.
    ///
    /// Errors: arguments that [`Workspace::derivative`] refuses (and `t1 < t0`, or a
    /// time that is not finite) as [`IntegrateError::Invalid`] with nothing done; a run
    /// that fails midway as [`IntegrateError::Failed`], naming the time, the reason (`M`
    /// not positive definite: which inputs and parameters) and the last good state, `y`
    /// unchanged.
    pub fn integrate(
        &mut self,
        t0: f64,
        y: &mut [f64; 13],
        t1: f64,
        inputs: &[f64],
        options: &maarco_ode::Options,
        stats: &mut maarco_ode::Stats,
    ) -> Result<(), IntegrateError> {
        if !(t0.is_finite() && t1.is_finite() && t1 >= t0) {
            return Err(IntegrateError::Times { t0, t1 });
        }
        let mut run = Integrator::new(t0, SVector::from_column_slice(y), *options);
        let r = self.advance(&mut run, t1, inputs);
        *stats += run.stats();
        if r.is_ok() {
            y.copy_from_slice(run.y().as_slice());
        }
        r
    }

    /// Carry the integration `run` (a quaternion-layout state, [`StateLayout::Quaternion`],
    /// at its time `run.t()`) on to `t1` with the scalar inputs `inputs` held, by the
    /// simulator's right-hand side and projection: what an FMU's `fmi3DoStep` does. The
    /// integrator keeps its step size and memory (Adams' order and differences), so
    /// consecutive calls cost what one long run costs; after the inputs change, call
    /// `run.restart()` first (the right-hand side jumps there, as at a breakpoint of
    /// `maarco simulate`). `run` is a plain value: a clone is a saved state.
    ///
    /// Errors: as [`Workspace::integrate`]; after a failure `run` stays at its last good
    /// state.
    pub fn advance(
        &mut self,
        run: &mut Integrator<13>,
        t1: f64,
        inputs: &[f64],
    ) -> Result<(), IntegrateError> {
        // The same checks as a derivative, with its messages.
        let mut scratch = [0.0; 13];
        self.derivative(
            StateLayout::Quaternion,
            run.y().as_slice(),
            inputs,
            &mut scratch,
        )
        .map_err(IntegrateError::Invalid)?;
        let t0 = run.t();
        if !(t0.is_finite() && t1.is_finite() && t1 >= t0) {
            return Err(IntegrateError::Times { t0, t1 });
        }
        self.engine.integrate(Run {
            integrator: run,
            t1,
            inputs,
        })
    }

    /// [`Workspace::eval`] at `q.len()` points, into `out` (as long as `q`): point `i` at
    /// `q[i]`, `u[i]` and the inputs `inputs[i * n..(i + 1) * n]` (`n` scalar inputs), or
    /// `inputs` itself at every point when it has `n` entries. The first error stops it,
    /// with the index of its point.
    pub fn eval_many(
        &mut self,
        q: &[[f64; 6]],
        u: &[[f64; 6]],
        inputs: &[f64],
        out: &mut [Evaluation],
    ) -> Result<(), (usize, Error)> {
        let n = self.info().input_scalars.len();
        let points = q.len();
        let shared = inputs.len() == n;
        for (what, expected, found) in [
            ("u", points, u.len()),
            ("out", points, out.len()),
            (
                "inputs",
                n * points,
                if shared { n * points } else { inputs.len() },
            ),
        ] {
            if found != expected {
                return Err((
                    0,
                    Error::Length {
                        what,
                        expected,
                        found,
                    },
                ));
            }
        }
        for i in 0..points {
            let w = if shared {
                inputs
            } else {
                &inputs[i * n..(i + 1) * n]
            };
            self.eval_into(&q[i], &u[i], w, &mut out[i])
                .map_err(|e| (i, e))?;
        }
        Ok(())
    }
}
