//! Trim points: the speeds `u*` with `u' = 0`, i.e. `f(q, u*, inputs) = 0`, at a fixed
//! `q` and fixed inputs (docs/model.md section 12: the coordinates may still move, as in a
//! steady forward run or rise).
//!
//! Newton's method on the generated `df/du` with a backtracking line search on `|f|^2`
//! (Armijo, halving), started from the given `u`. At `u = 0` (and near it) `df/du` is
//! singular: the derivative of quadratic drag vanishes at zero relative speed. And far
//! from the trim point a line search can settle in a local minimum of `|f|^2` that is not
//! a root (the turn of case 5.3 has one at a tenth of its yaw rate). Where the Newton step
//! cannot be solved, its line search finds no decrease, or it gains less than a tenth of
//! `|f|`, the iteration goes on by pseudo-transient continuation to the end,
//! `(M / dt - df/du) du = f`: implicit Euler steps of `M u' = f`, which follow the
//! dynamics toward a stable trim point. Their `dt` starts at [`TrimOptions::dt0`] and
//! follows the residual (switched evolution relaxation: `dt <- dt |f_old| / |f_new|`, at
//! most tenfold per step), so the steps turn into Newton steps as the residual falls.
//!
//! Converged when `|f| <= rtol * S`, `S` the force scale at the point:
//! the largest of the static imbalance `|f(q, 0)|`, the drag-like forces `|(df/du) u|`
//! (for quadratic drag twice the drag forces), the input-driven forces `|(df/dw) w|`, the
//! inertial ones `|M u| |u|` and the weight of the model's masses, so `rtol` is relative
//! to the size of the forces that balance, never to their rounding-level sum: at neutral
//! buoyancy at rest `f(q, 0)` is rounding noise (1e-15 N) while the weight and the
//! buoyancy that cancel are 10 N. Then up to three more plain Newton steps are taken
//! while each halves `|f|`, down to rounding.

use super::{LinearError, factor_mass};
use crate::mass::MassMatrixError;
use crate::model::{Mat6, RoverModel, Vec6};
use std::fmt;

/// Settings of [`trim`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrimOptions {
    /// The most iterations (Jacobian evaluations).
    pub max_iterations: usize,
    /// Converged when `|f| <= rtol * S` (module docs).
    pub rtol: f64,
    /// The first pseudo-time step \[s\].
    pub dt0: f64,
}

impl Default for TrimOptions {
    /// 200 iterations, `rtol = 1e-12`, `dt0 = 1 s`.
    fn default() -> Self {
        TrimOptions {
            max_iterations: 200,
            rtol: 1e-12,
            dt0: 1.0,
        }
    }
}

/// A trim point.
#[derive(Clone, Debug, PartialEq)]
pub struct Trim {
    /// The speeds `u*`.
    pub u: Vec6,
    /// `f(q, u*, inputs)`.
    pub residual: Vec6,
    /// The force scale `S` the residual was judged against (module docs).
    pub scale: f64,
    /// Iterations taken.
    pub iterations: usize,
    /// Of which Newton steps.
    pub newton_steps: usize,
    /// Of which pseudo-transient continuation steps.
    pub continuation_steps: usize,
}

/// Why no trim point was found.
#[derive(Clone, Debug, PartialEq)]
pub enum TrimError {
    /// `M` is not symmetric positive definite at the inputs.
    Mass(MassMatrixError),
    /// `f` or its derivative is not finite at the start.
    NonFinite(String),
    /// The iteration ended without converging.
    NotFound {
        /// Why it ended.
        reason: String,
        /// Iterations taken.
        iterations: usize,
        /// The last speeds.
        u: Vec6,
        /// `|f|` there.
        residual: f64,
        /// The force scale.
        scale: f64,
    },
}

impl fmt::Display for TrimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrimError::Mass(m) => write!(f, "{m}"),
            TrimError::NonFinite(what) => write!(f, "{what} is not a finite number"),
            TrimError::NotFound {
                reason,
                iterations,
                u,
                residual,
                scale,
            } => {
                write!(
                    f,
                    "no trim point found after {iterations} iterations: {reason}; residual |f| = \
                     {residual:.3e} (force scale {scale:.3e}), last u = ["
                )?;
                for (k, x) in u.iter().enumerate() {
                    let sep = if k > 0 { ", " } else { "" };
                    write!(f, "{sep}{}", crate::mass::short(*x))?;
                }
                write!(f, "]")
            }
        }
    }
}

impl std::error::Error for TrimError {}

impl From<LinearError> for TrimError {
    fn from(e: LinearError) -> TrimError {
        match e {
            LinearError::Mass(m) => TrimError::Mass(m),
            other => TrimError::NonFinite(other.to_string()),
        }
    }
}

/// The trim point of `model` at the coordinates `q` and the inputs `inputs`, from the
/// speeds `u0` (module docs).
pub fn trim<M: RoverModel>(
    model: &M,
    q: &Vec6,
    u0: &Vec6,
    inputs: &M::Inputs,
    opts: &TrimOptions,
) -> Result<Trim, TrimError> {
    let (m, _) = factor_mass(model, inputs)?;
    let cfg = model.configure(inputs);
    let force = |u: &Vec6| model.forcing_and_kinematics_in(q, u, inputs, &cfg).0;
    let static_force = force(&Vec6::zeros()).norm();
    if !static_force.is_finite() {
        return Err(TrimError::NonFinite("f(q, 0)".into()));
    }
    let f = force(u0);
    if !f.iter().all(|x| x.is_finite()) {
        return Err(TrimError::NonFinite("f at the starting speeds".into()));
    }
    let start = f.norm();
    let floor = static_force.max(weight(model));
    let w = nalgebra::DVector::from_iterator(
        M::INFO.input_scalars.len(),
        (0..M::INFO.input_scalars.len()).map(|k| M::input(inputs, k)),
    );
    let mut run = Iteration {
        u: *u0,
        f,
        scale: static_force,
        dt: opts.dt0,
        continuing: false,
        newton: 0,
        continuation: 0,
    };
    for it in 0..=opts.max_iterations {
        let jac = model.jacobians(q, &run.u, inputs);
        let j = jac.df_du;
        if !j.iter().all(|x| x.is_finite()) {
            return Err(run.not_found("df/du is not finite".into(), it, run.f.norm()));
        }
        run.scale = force_scale(&m, &j, &jac.df_dw, &run.u, &w, floor);
        let r = run.f.norm();
        if r <= opts.rtol * run.scale || r == 0.0 {
            let polished = run.polish(&force, &|u| model.jacobians(q, u, inputs).df_du);
            return Ok(run.trim(it + polished));
        }
        if it == opts.max_iterations {
            let why = if r >= 0.5 * start {
                format!(
                    "the residual did not fall (|f| = {start:.3e} at the start): nothing \
                     balances the forces at these inputs"
                )
            } else {
                format!(
                    "the iteration limit was reached with |f| still above {:.0e} of the force \
                     scale",
                    opts.rtol
                )
            };
            return Err(run.not_found(why, it, r));
        }
        let Some(step) = run.step(&force, &m, &j) else {
            return Err(run.not_found(
                "neither a Newton step nor a pseudo-time step reduces the residual \
                 (no equilibrium of the speeds near here)"
                    .into(),
                it,
                r,
            ));
        };
        if step == Step::PseudoTime && run.u.norm() > 1e8 * (1.0 + u0.norm()) {
            let r = run.f.norm();
            return Err(run.not_found(
                "the speeds grow without bound (nothing balances the forces)".into(),
                it,
                r,
            ));
        }
    }
    unreachable!("the loop returns at its last iteration")
}

/// The kind of step [`Iteration::step`] took.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    Newton,
    PseudoTime,
}

/// Where the iteration of [`trim`] is: Newton's method until it cannot go on, then
/// pseudo-transient continuation.
struct Iteration {
    u: Vec6,
    /// `f` at `u`.
    f: Vec6,
    /// The force scale at `u`.
    scale: f64,
    /// The pseudo-time step.
    dt: f64,
    /// Taking pseudo-time steps (to the end).
    continuing: bool,
    newton: usize,
    continuation: usize,
}

impl Iteration {
    /// One step from `u`, `j` the `df/du` there: a Newton step while they work, else a
    /// pseudo-time step; `None` when neither reduces the residual.
    fn step(&mut self, force: &dyn Fn(&Vec6) -> Vec6, m: &Mat6, j: &Mat6) -> Option<Step> {
        if !self.continuing {
            match newton_step(force, j, &self.u, &self.f) {
                Some((un, fnew)) => {
                    // A step that gains less than a tenth is a Newton iteration stalling
                    // at a local minimum of |f|^2, not at a trim point: continue from here
                    // by pseudo-time steps, to the end.
                    self.continuing = fnew.norm() > 0.9 * self.f.norm();
                    (self.u, self.f) = (un, fnew);
                    self.newton += 1;
                    return Some(Step::Newton);
                }
                None => self.continuing = true,
            }
        }
        match continuation_step(force, m, j, &self.u, &self.f, &mut self.dt) {
            Some((un, fnew)) => {
                (self.u, self.f) = (un, fnew);
                self.continuation += 1;
                Some(Step::PseudoTime)
            }
            None => None,
        }
    }

    /// Converged: a few more plain Newton steps while they still halve |f|, down to
    /// rounding (`df_du` at the speeds given); the steps taken.
    fn polish(&mut self, force: &dyn Fn(&Vec6) -> Vec6, df_du: &dyn Fn(&Vec6) -> Mat6) -> usize {
        let mut polished = 0;
        while polished < 3 && self.f.norm() > 0.0 {
            let Some(du) = df_du(&self.u).lu().solve(&(-self.f)) else {
                break;
            };
            let un = self.u + du;
            let fnew = force(&un);
            let halves = fnew.norm() < 0.5 * self.f.norm(); // false for NaN too
            if !halves {
                break;
            }
            (self.u, self.f) = (un, fnew);
            polished += 1;
            self.newton += 1;
        }
        polished
    }

    /// The trim point reached after `iterations`.
    fn trim(&self, iterations: usize) -> Trim {
        Trim {
            u: self.u,
            residual: self.f,
            scale: self.scale,
            iterations,
            newton_steps: self.newton,
            continuation_steps: self.continuation,
        }
    }

    /// No trim point, for `reason`, after `iterations`, the residual `residual`.
    fn not_found(&self, reason: String, iterations: usize, residual: f64) -> TrimError {
        TrimError::NotFound {
            reason,
            iterations,
            u: self.u,
            residual,
            scale: self.scale,
        }
    }
}

/// The force scale `S` at `u` (module docs): the largest of `floor` (the static
/// imbalance and the [`weight`]), `|(df/du) u|`, `|(df/dw) w|` and `|M u| |u|` (a bound
/// on the Coriolis and gyroscopic terms, which cancel in a spin about a principal axis).
fn force_scale(
    m: &Mat6,
    j_u: &Mat6,
    j_w: &nalgebra::DMatrix<f64>,
    u: &Vec6,
    w: &nalgebra::DVector<f64>,
    floor: f64,
) -> f64 {
    let driven = (j_w * w).norm();
    let inertial = (m * u).norm() * u.norm();
    floor.max((j_u * u).norm()).max(driven).max(inertial)
}

/// The weight of the model's masses: every parameter in kg summed, times the largest
/// parameter in m/s^2 (units from the model's metadata): the size of what gravity and
/// buoyancy contribute, which a neutrally buoyant rover's `f` sums to rounding noise.
fn weight<M: RoverModel>(model: &M) -> f64 {
    let (mut mass, mut g) = (0.0, 0.0f64);
    for (p, v) in M::INFO.params.iter().zip(model.param_values()) {
        match p.unit {
            "kg" => mass += v.abs(),
            "m/s^2" => g = g.max(v.abs()),
            _ => {}
        }
    }
    let w = mass * g;
    if w.is_finite() { w } else { 0.0 }
}

/// A Newton step with backtracking on `|f|^2`: the new speeds and forcing, or `None`
/// when the step cannot be solved or no step length decreases `|f|^2` enough.
fn newton_step(
    force: &dyn Fn(&Vec6) -> Vec6,
    j: &Mat6,
    u: &Vec6,
    f: &Vec6,
) -> Option<(Vec6, Vec6)> {
    let du = j.lu().solve(&(-f))?;
    if !du.iter().all(|x| x.is_finite()) {
        return None;
    }
    let r2 = f.norm_squared();
    let mut alpha = 1.0;
    for _ in 0..40 {
        let un = u + du * alpha;
        let fnew = force(&un);
        let n2 = fnew.norm_squared();
        if n2.is_finite() && n2 <= (1.0 - 1e-4 * alpha) * r2 {
            return Some((un, fnew));
        }
        alpha *= 0.5;
    }
    None
}

/// A pseudo-transient continuation step `(M / dt - J) du = f`, `dt` adapted: shrunk when
/// the step fails or raises `|f|` more than tenfold, then grown by `|f_old| / |f_new|`.
fn continuation_step(
    force: &dyn Fn(&Vec6) -> Vec6,
    m: &Mat6,
    j: &Mat6,
    u: &Vec6,
    f: &Vec6,
    dt: &mut f64,
) -> Option<(Vec6, Vec6)> {
    let r = f.norm();
    for _ in 0..40 {
        let k = m / *dt - j;
        if let Some(du) = k.lu().solve(f)
            && du.iter().all(|x| x.is_finite())
        {
            let un = u + du;
            let fnew = force(&un);
            let rn = fnew.norm();
            if rn.is_finite() && rn <= 10.0 * r {
                *dt *= (r / rn.max(f64::MIN_POSITIVE)).min(10.0);
                return Some((un, fnew));
            }
        }
        *dt *= 0.25;
    }
    None
}
