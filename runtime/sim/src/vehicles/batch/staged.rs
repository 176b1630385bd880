//! The staged evaluation of a batch for the generated model `V`: the arguments checked
//! over whole arrays first, the shared work done once ([`Stage`]), then per point only
//! what depends on the point, chunk by chunk ([`Stage::run`]). Every number comes from
//! the functions [`Workspace::eval`](crate::vehicles::Workspace::eval) calls, in the same
//! order, so a batch is its points bit for bit; every error is the one `eval` (or
//! `jacobians`) gives at the failing point.

use super::{Batch, BatchOut, Column, Rows, lanes, parallel};
use crate::mass::{self, Defect};
use crate::params::Given;
use crate::rover::Rover;
use crate::spd6::Spd6;
use crate::vehicles::error::Error;
use crate::vehicles::workspace::{
    Core, Engine, Evaluation, Jacobians, all_finite, check_inputs, check_state,
};
use maarco_generated::model::{Vehicle, VehicleJacobians};

/// Parameters and inputs of a model fit in this many entries on the stack; larger models
/// use a heap buffer.
const ON_STACK: usize = 64;

/// A buffer of `n` values: on the stack when it fits.
macro_rules! buffer {
    ($stack:ident, $heap:ident, $n:expr, $zero:expr) => {{
        if $n <= ON_STACK {
            &mut $stack[..$n]
        } else {
            $heap.resize($n, $zero);
            &mut $heap[..]
        }
    }};
}

/// The parameters given at point `i` into `given` (as long as `batch.params`).
fn given_at(batch: &Batch<'_>, i: usize, given: &mut [Option<f64>]) {
    for (slot, c) in given.iter_mut().zip(batch.params) {
        *slot = c.map(|c| c.at(i));
    }
}

/// The lowest point with a non-finite coordinate, speed or input, and the error
/// [`Workspace::eval`](crate::vehicles::Workspace::eval) gives there; `None` when every
/// one is finite. Whole arrays are scanned at once (no branch per entry); only a failing
/// one is searched.
fn first_bad_argument<V: Vehicle>(batch: &Batch<'_>) -> Option<(usize, Error)> {
    let rows = |r: &Rows<'_>| match r {
        Rows::Shared(x) => (!all_finite(&x[..])).then_some(0),
        Rows::PerPoint(v) => (!all_finite(v.as_flattened()))
            .then(|| v.iter().position(|x| !all_finite(x)).unwrap_or(0)),
    };
    let column = |c: &Column<'_>| match c {
        Column::Shared(x) => (!x.is_finite()).then_some(0),
        Column::PerPoint(v) => {
            (!all_finite(v)).then(|| v.iter().position(|x| !x.is_finite()).unwrap_or(0))
        }
    };
    let i = [rows(&batch.q), rows(&batch.u)]
        .into_iter()
        .chain(batch.inputs.iter().map(column))
        .flatten()
        .min()?;
    let info = &V::INFO;
    if let Err(e) = check_state(info, batch.q.at(i), batch.u.at(i)) {
        return Some((i, e));
    }
    let (mut stack, mut heap) = ([0.0; ON_STACK], Vec::new());
    let w: &mut [f64] = buffer!(stack, heap, batch.inputs.len(), 0.0);
    for (slot, c) in w.iter_mut().zip(batch.inputs) {
        *slot = c.at(i);
    }
    check_inputs(info, w).err().map(|e| (i, e))
}

/// What is wrong with `m`, the simulator's test of a mass matrix
/// ([`crate::dynamics::MassSolver`]): the factorization, and symmetry on the first one.
fn mass_defect(m: &[[f64; 6]; 6], first: bool) -> Option<Defect> {
    let symmetric = !first || mass::is_symmetric(m);
    match Spd6::new(m) {
        Some(_) if symmetric => None,
        _ => Some(mass::defect(m).unwrap_or(Defect::NotPositiveDefinite)),
    }
}

/// A configuration with its `M`, tested. Aligned to a cache line: its place on the stack
/// (a point-by-point batch builds it at every point) otherwise depends on the caller's
/// stack, and some places made the whole per-point loop 1.7x slower (measured in the
/// Python package's `Model.eval` with the inputs per state).
#[derive(Clone, Copy)]
#[repr(align(64))]
struct Configured<C> {
    config: C,
    m: [[f64; 6]; 6],
    /// Every entry of `m` finite.
    m_finite: bool,
}

/// The configuration of `inputs` for `rover` (rebuilt in place in `slot`), or the error of
/// an `M` that is not symmetric positive definite.
fn configure<'s, V: Vehicle>(
    rover: &Rover<V>,
    inputs: &V::Inputs,
    slot: &'s mut Option<Configured<V::Configuration>>,
    first: bool,
) -> Result<&'s Configured<V::Configuration>, Error> {
    let c = match slot {
        Some(c) => {
            V::update_configuration(&mut c.config, inputs, &rover.coefficients);
            c
        }
        None => slot.insert(Configured {
            config: V::configuration(inputs, &rover.coefficients),
            m: [[0.0; 6]; 6],
            m_finite: false,
        }),
    };
    c.m = V::mass_matrix(&c.config);
    c.m_finite = all_finite(c.m.as_flattened());
    match mass_defect(&c.m, first) {
        None => Ok(c),
        Some(d) => Err(Error::MassMatrix(Box::new(mass::explain(rover, inputs, d)))),
    }
}

/// True when every derivative in `j` is finite (the same entries as
/// [`Jacobians::first_non_finite`]).
fn jacobians_finite<J: VehicleJacobians>(j: &J) -> bool {
    all_finite(j.df_dq().as_flattened())
        && all_finite(j.df_du().as_flattened())
        && all_finite(j.dqdot_dq().as_flattened())
        && all_finite(j.dqdot_du().as_flattened())
        && all_finite(j.df_dw())
        && all_finite(j.dm_dz().as_flattened().as_flattened())
        && all_finite(j.df_dattitude().as_flattened())
}

/// The error of the non-finite derivatives `j` (the rare path: it allocates).
fn jacobians_error<V: Vehicle>(j: &V::Jacobians) -> Error {
    let info = &V::INFO;
    let mut all = Jacobians::new(info);
    all.df_dq = *j.df_dq();
    all.df_du = *j.df_du();
    all.dqdot_dq = *j.dqdot_dq();
    all.dqdot_du = *j.dqdot_du();
    all.df_dattitude = *j.df_dattitude();
    all.df_dinputs = j.df_dw().to_vec();
    all.dm_dinputs = j.dm_dz().to_vec();
    match all.first_non_finite(info) {
        Some((output, value)) => Error::NonFiniteResult { output, value },
        None => unreachable_finite(),
    }
}

/// The error for results that a fast check found non-finite and the exact search did not
/// (it cannot happen: both read the same entries); a NaN result rather than a panic.
#[cold]
fn unreachable_finite() -> Error {
    Error::NonFiniteResult {
        output: crate::vehicles::Output::F(0),
        value: f64::NAN,
    }
}

/// The work every chunk of a batch starts from.
pub(super) struct Stage<'b, V: Vehicle> {
    batch: &'b Batch<'b>,
    /// The model with the shared parameters (per-point ones are resolved per chunk).
    rover: Rover<V>,
    /// The parameters differ between points.
    params_vary: bool,
    /// Some scalar input differs between points.
    inputs_vary: bool,
    /// The configuration shared by every point, `M` tested (when `M` is shared).
    shared: Option<Configured<V::Configuration>>,
}

impl<'b, V: Vehicle> Stage<'b, V> {
    /// The inputs at point `i`, every one set.
    fn inputs_at(&self, i: usize) -> V::Inputs {
        let mut w = V::Inputs::default();
        for (k, c) in self.batch.inputs.iter().enumerate() {
            V::set_input(&mut w, k, c.at(i));
        }
        w
    }

    /// The parameters given at point `i`, resolved into `rover` (unchanged when they are
    /// the same bits as `last`, which becomes them).
    fn params_at(
        &self,
        i: usize,
        rover: &mut Rover<V>,
        given: &mut [Option<f64>],
        last: &mut [Option<f64>],
        first: bool,
    ) -> Result<bool, Error> {
        given_at(self.batch, i, given);
        let same = |a: &Option<f64>, b: &Option<f64>| a.map(f64::to_bits) == b.map(f64::to_bits);
        if !first && given.iter().zip(last.iter()).all(|(a, b)| same(a, b)) {
            return Ok(false);
        }
        last.copy_from_slice(given);
        let params = Core::<V>::resolve(Given::Values(given), &mut [])?;
        if first || params != rover.params {
            *rover = Rover::from_params(params);
            return Ok(true);
        }
        Ok(false)
    }

    /// The leading points of `start..start + len` that [`lanes::run`] evaluates (`f` for
    /// several points at once) into `out`: when the configuration and `inputs` are shared
    /// by every point, `M` is finite and no Jacobians are asked for (else none). The
    /// number of points written; the rest is left to the point-by-point loop.
    fn run_lanes(
        &self,
        start: usize,
        len: usize,
        inputs: &V::Inputs,
        out: &mut BatchOut<'_>,
    ) -> usize {
        let Some(cfg) = &self.shared else {
            return 0;
        };
        if self.inputs_vary || out.jacobians.is_some() || !cfg.m_finite {
            return 0;
        }
        let shared = lanes::Shared::<V> {
            q: self.batch.q,
            u: self.batch.u,
            start,
            inputs,
            config: &cfg.config,
        };
        let done = lanes::run(&shared, &mut out.f[..len], &mut out.qdot[..len]);
        for slot in out.m.iter_mut().take(done) {
            *slot = cfg.m;
        }
        done
    }

    /// Points `start..start + len` into `out`, whose entry 0 is point `start` (an array of
    /// `M` or `dM/dz` shorter than `len`, a shared one, is written where it has entries).
    /// Stops at the first failing point, with its index and error.
    pub(super) fn run(
        &self,
        start: usize,
        len: usize,
        out: &mut BatchOut<'_>,
    ) -> Result<(), (usize, Error)> {
        let batch = self.batch;
        let np = batch.params.len();
        let (mut g_stack, mut g_heap) = ([None; ON_STACK], Vec::new());
        let (mut l_stack, mut l_heap) = ([None; ON_STACK], Vec::new());
        let given: &mut [Option<f64>] = buffer!(g_stack, g_heap, np, None);
        let last: &mut [Option<f64>] = buffer!(l_stack, l_heap, np, None);
        let mut rover = self.rover;
        let mut inputs = self.inputs_at(start);
        let mut own: Option<Configured<V::Configuration>> = None;
        let mut built = false;
        let lanes_done = self.run_lanes(start, len, &inputs, out);
        for o in lanes_done..len {
            let i = start + o;
            if self.params_vary {
                let changed = self
                    .params_at(i, &mut rover, given, last, o == 0)
                    .map_err(|e| (i, e))?;
                built &= !changed;
            }
            if self.inputs_vary && o > 0 {
                for (k, c) in batch.inputs.iter().enumerate() {
                    if let Column::PerPoint(v) = c {
                        V::set_input(&mut inputs, k, v[i]);
                    }
                }
            }
            let cfg = match (&self.shared, &mut own) {
                (Some(c), _) => c,
                (None, Some(c)) if built && V::is_for(&c.config, &inputs) => c,
                (None, slot) => {
                    built = true;
                    let first = slot.is_none();
                    configure(&rover, &inputs, slot, first).map_err(|e| (i, e))?
                }
            };
            let (q, u) = (batch.q.at(i), batch.u.at(i));
            // What `eval` computes (`workspace::evaluate`), in the same calls.
            let (f, qdot) = V::forcing_and_kinematics(q, u, &inputs, &cfg.config);
            if !(cfg.m_finite && all_finite(&f) && all_finite(&qdot)) {
                let e = Evaluation { m: cfg.m, f, qdot };
                let e = match e.first_non_finite() {
                    Some((output, value)) => Error::NonFiniteResult { output, value },
                    None => unreachable_finite(),
                };
                return Err((i, e));
            }
            if let Some(slot) = out.m.get_mut(o) {
                *slot = cfg.m;
            }
            out.f[o] = f;
            out.qdot[o] = qdot;
            if let Some(jo) = &mut out.jacobians {
                let j = V::jacobians(q, u, &inputs, &rover.params);
                if !jacobians_finite(&j) {
                    return Err((i, jacobians_error::<V>(&j)));
                }
                jo.df_dq[o] = *j.df_dq();
                jo.df_du[o] = *j.df_du();
                jo.dqdot_dq[o] = *j.dqdot_dq();
                jo.dqdot_du[o] = *j.dqdot_du();
                let dw = j.df_dw();
                let nw = jo.df_dinputs.len();
                for (k, a) in jo.df_dinputs.iter_mut().enumerate() {
                    a[o] = std::array::from_fn(|r| dw[r * nw + k]);
                }
                for (a, m) in jo.dm_dinputs.iter_mut().zip(j.dm_dz()) {
                    if let Some(slot) = a.get_mut(o) {
                        *slot = *m;
                    }
                }
            }
        }
        Ok(())
    }
}

/// [`crate::vehicles::Workspace::eval_batch_on`] for the engine `core` of model `V`, the
/// lengths checked already.
pub(in crate::vehicles) fn eval_batch<V: Vehicle>(
    core: &mut Core<V>,
    batch: &Batch<'_>,
    out: &mut BatchOut<'_>,
    threads: usize,
) -> Result<(), (usize, Error)> {
    let n = batch.points;
    if n == 0 {
        return Ok(());
    }
    let info = &V::INFO;
    let np = batch.params.len();
    let params_vary = batch.params_vary();
    let (mut g_stack, mut g_heap) = ([None; ON_STACK], Vec::new());
    let given: &mut [Option<f64>] = buffer!(g_stack, g_heap, np, None);
    if np > 0 && !params_vary {
        given_at(batch, 0, given);
        core.set_params(Given::Values(given)).map_err(|e| (0, e))?;
    }
    let bad = first_bad_argument::<V>(batch);
    let end = bad.as_ref().map_or(n, |(i, _)| *i);
    let mut stage = Stage::<V> {
        batch,
        rover: core.rover,
        params_vary,
        inputs_vary: batch
            .inputs
            .iter()
            .any(|c| matches!(c, Column::PerPoint(_))),
        shared: None,
    };
    let mut r = Ok(());
    if end > 0 && batch.m_is_shared(info) {
        let inputs = stage.inputs_at(0);
        r = configure(&stage.rover, &inputs, &mut stage.shared, true)
            .map(|_| ())
            .map_err(|e| (0, e));
    }
    if r.is_ok() && end > 0 {
        r = parallel::run(end, threads, out, |start, len, part| {
            stage.run(start, len, part)
        });
    }
    // An argument error comes after every failure at an earlier point; at its own point
    // after the parameters' (the order of `eval`'s checks).
    if r.is_ok()
        && let Some((i, e)) = bad
    {
        let at_params = params_vary
            .then(|| {
                given_at(batch, i, given);
                Core::<V>::resolve(Given::Values(given), &mut []).err()
            })
            .flatten();
        r = Err((i, at_params.unwrap_or(e)));
    }
    if params_vary {
        // The workspace keeps the parameters of the last point (or of the failing one,
        // else the one before it), as a loop of `set_params` would leave them.
        let last = r.as_ref().err().map_or(n - 1, |(i, _)| *i);
        given_at(batch, last, given);
        if core.set_params(Given::Values(given)).is_err() && last > 0 {
            given_at(batch, last - 1, given);
            let _ = core.set_params(Given::Values(given));
        }
    }
    r
}
