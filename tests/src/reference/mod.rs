//! Numeric reference implementation of MODEL.md, independent of the
//! Symbolica generator: frame algebra generic over its scalar (f64, or a dual
//! number for Jacobians), forward-mode dual numbers for the time derivatives,
//! and Kane's equations assembled numerically.
//!
//! Modules, one job each:
//! - [`dual`]: dual numbers (nested: time jets, and one seeded input direction);
//! - [`frames`]: vectors, matrices, the DCMs of section 1;
//! - [`params`], [`inputs`]: section 5 parameters and section 4 inputs;
//! - [`geometry`]: body DCMs and centre-of-mass positions (section 3);
//! - [`kinematics`]: `q' = W(q) u` (section 2);
//! - [`motion`](mod@motion): velocities, accelerations, angular rates by differentiation;
//! - [`mass`]: mass, added mass and inertia (section 6);
//! - [`forces`]: applied forces including the point drag (section 7), and the
//!   choice of model variant ([`DragLaw`]: point drag, strip drag, Kirchhoff);
//! - [`quadrature`], [`strip`]: the strip-integrated drag of section 11
//!   (`maarco_strip`) and its two quadrature rules;
//! - [`kirchhoff`]: the fluid's inertial force and Munk's moment of section 13
//!   (`maarco_kirchhoff`);
//! - [`kane`]: partial velocities, `F_r`, `F*_r` (sections 8 and 13);
//! - [`jacobian`]: exact derivatives of `M`, `f`, `q'` by the dual numbers, and the
//!   state-space `A`, `B` of section 12;
//! - [`sensitivity`]: derivatives of `f` and `M` with respect to the parameters, partial
//!   and total (the derived parameters through their formulas), by the dual numbers;
//! - [`energy`]: kinetic and potential energy for conservation checks.
//!
//! Every function that evaluates the equations is generic over the scalar
//! ([`dual::Scalar`]) of the state, the inputs and the parameters alike; called with
//! `f64` arguments it is the plain reference. The chassis is placed either by the Euler
//! angles of `q` or by its attitude matrix ([`Pose`]; the `_at` functions), which the
//! quaternion integration of [`crate::simulate`] uses.

pub mod dual;
pub mod energy;
pub mod forces;
pub mod frames;
pub mod geometry;
pub mod inputs;
pub mod jacobian;
pub mod kane;
pub mod kinematics;
pub mod kirchhoff;
pub mod mass;
pub mod motion;
pub mod params;
pub mod quadrature;
pub mod sensitivity;
pub mod strip;

pub use forces::DragLaw;
pub use inputs::{Inputs, RefInputs};
pub use jacobian::{RefJacobians, StateSpace, jacobians, state_space};
pub use motion::Pose;
pub use params::{Params, RefParams};
pub use sensitivity::{ParamDerivatives, param_partials, param_totals, resolution_jacobian};

use dual::Scalar;
use frames::M3;
use kane::{inertia_forces, partials_at, unit};
use mass::mass_props;
use motion::motion_at;

/// `M u' = f` and `q' = W u` at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefOutput {
    /// Mass matrix `M[r][s] = -dF*_r/du'_s`.
    pub m: [[f64; 6]; 6],
    /// Forcing `f_r = F_r + F*_r|_{u'=0}`.
    pub f: [f64; 6],
    /// `q'` (section 2).
    pub qdot: [f64; 6],
}

/// Evaluate the equations of motion at `(q, u)` with inputs `inp` and the point drag
/// law (model `maarco`).
pub fn evaluate(p: &RefParams, q: &[f64; 6], u: &[f64; 6], inp: &RefInputs) -> RefOutput {
    evaluate_with(DragLaw::Point, p, q, u, inp)
}

/// Evaluate the equations of motion of the variant `law` (`M` comes from that variant's
/// own `F*`; `q'` does not depend on it).
pub fn evaluate_with(
    law: DragLaw,
    p: &RefParams,
    q: &[f64; 6],
    u: &[f64; 6],
    inp: &RefInputs,
) -> RefOutput {
    RefOutput {
        m: mass_matrix_with(law, p, q, inp),
        f: forcing_with(law, p, q, u, inp),
        qdot: kinematics::qdot(q, u),
    }
}

/// `M` alone, model `maarco` (the point and strip laws share it).
pub fn mass_matrix<S: Scalar>(p: &Params<S>, q: &[S; 6], inp: &Inputs<S>) -> [[S; 6]; 6] {
    mass_matrix_with(DragLaw::Point, p, q, inp)
}

/// `M` of the variant `law`.
pub fn mass_matrix_with<S: Scalar>(
    law: DragLaw,
    p: &Params<S>,
    q: &[S; 6],
    inp: &Inputs<S>,
) -> [[S; 6]; 6] {
    mass_matrix_at(law, p, &Pose::Euler(*q), inp)
}

/// `M` of the variant `law` in the pose `pose`. `F*` is affine in `u'`; at `u = 0` with
/// frozen input rates and still water (`vF = aF = 0`, which only section 13's `F*`
/// reads) every velocity-dependent term vanishes, so `F*(u' = e_s) = -M e_s` exactly
/// (no subtraction of a large `F*|_{u'=0}`).
pub fn mass_matrix_at<S: Scalar>(
    law: DragLaw,
    p: &Params<S>,
    pose: &Pose<S>,
    inp: &Inputs<S>,
) -> [[S; 6]; 6] {
    let still = Inputs {
        vF: [S::cst(0.0); 3],
        aF: [S::cst(0.0); 3],
        ..inp.frozen()
    };
    let mp = mass_props(p);
    let pv = partials_at(p, pose, &still);
    let mut m = [[S::cst(0.0); 6]; 6];
    for s in 0..6 {
        let fs = inertia_forces(
            law,
            &mp,
            &motion_at(p, pose, &[S::cst(0.0); 6], &unit(s), &still),
            &pv,
            &still,
        );
        for (row, x) in m.iter_mut().zip(fs) {
            row[s] = -x;
        }
    }
    m
}

/// `f` alone, point drag law.
pub fn forcing<S: Scalar>(p: &Params<S>, q: &[S; 6], u: &[S; 6], inp: &Inputs<S>) -> [S; 6] {
    forcing_with(DragLaw::Point, p, q, u, inp)
}

/// `f` alone of the variant `law`.
pub fn forcing_with<S: Scalar>(
    law: DragLaw,
    p: &Params<S>,
    q: &[S; 6],
    u: &[S; 6],
    inp: &Inputs<S>,
) -> [S; 6] {
    forcing_at(law, p, &Pose::Euler(*q), u, inp)
}

/// `f` of the variant `law` in the pose `pose` (with [`Pose::Attitude`]: the generated
/// `forcing_at_attitude`).
pub fn forcing_at<S: Scalar>(
    law: DragLaw,
    p: &Params<S>,
    pose: &Pose<S>,
    u: &[S; 6],
    inp: &Inputs<S>,
) -> [S; 6] {
    let (fa, fs) = kane::generalized_forces_at(law, p, pose, u, inp);
    core::array::from_fn(|r| fa[r] + fs[r])
}

/// `R[C]O` at `q` (rows = R's unit vectors in O).
pub fn attitude(q: &[f64; 6]) -> M3<f64> {
    frames::r_c_o(q[3], q[4], q[5])
}
