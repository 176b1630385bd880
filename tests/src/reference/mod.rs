//! Numeric reference implementation of MODEL.md, independent of the
//! Symbolica generator: f64 frame algebra, forward-mode dual numbers for the
//! time derivatives, and Kane's equations assembled numerically.
//!
//! Modules, one job each:
//! - [`dual`]: dual numbers (nested for second derivatives);
//! - [`frames`]: vectors, matrices, the DCMs of section 1;
//! - [`params`], [`inputs`]: section 5 parameters and section 4 inputs;
//! - [`geometry`]: body DCMs and centre-of-mass positions (section 3);
//! - [`kinematics`]: `q' = W(q) u` (section 2);
//! - [`motion`](mod@motion): velocities, accelerations, angular rates by differentiation;
//! - [`mass`]: mass, added mass and inertia (section 6);
//! - [`forces`]: applied forces including drag (section 7);
//! - [`kane`]: partial velocities, `F_r`, `F*_r` (section 8);
//! - [`energy`]: kinetic and potential energy for conservation checks.

pub mod dual;
pub mod energy;
pub mod forces;
pub mod frames;
pub mod geometry;
pub mod inputs;
pub mod kane;
pub mod kinematics;
pub mod mass;
pub mod motion;
pub mod params;

pub use inputs::RefInputs;
pub use params::RefParams;

use kane::{active_forces, inertia_forces, partials};
use mass::mass_props;
use motion::motion;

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

/// Evaluate the equations of motion at `(q, u)` with inputs `inp`.
pub fn evaluate(p: &RefParams, q: &[f64; 6], u: &[f64; 6], inp: &RefInputs) -> RefOutput {
    RefOutput {
        m: mass_matrix(p, q, inp),
        f: forcing(p, q, u, inp),
        qdot: kinematics::qdot(q, u),
    }
}

/// `M` alone. `F*` is affine in `u'`; at `u = 0` with frozen input rates every
/// velocity-dependent term vanishes, so `F*(u' = e_s) = -M e_s` exactly (no
/// subtraction of a large `F*|_{u'=0}`).
pub fn mass_matrix(p: &RefParams, q: &[f64; 6], inp: &RefInputs) -> [[f64; 6]; 6] {
    let frozen = inp.frozen();
    let mp = mass_props(p);
    let pv = partials(p, q, &frozen);
    let mut m = [[0.0; 6]; 6];
    for s in 0..6 {
        let mut e = [0.0; 6];
        e[s] = 1.0;
        let fs = inertia_forces(&mp, &motion(p, q, &[0.0; 6], &e, &frozen), &pv);
        for r in 0..6 {
            m[r][s] = -fs[r];
        }
    }
    m
}

/// `f` alone.
pub fn forcing(p: &RefParams, q: &[f64; 6], u: &[f64; 6], inp: &RefInputs) -> [f64; 6] {
    let mp = mass_props(p);
    let pv = partials(p, q, inp);
    let mo = motion(p, q, u, &[0.0; 6], inp);
    let fa = active_forces(p, &mp, inp, &mo, &pv);
    let fs = inertia_forces(&mp, &mo, &pv);
    core::array::from_fn(|r| fa[r] + fs[r])
}

/// `R[C]O` at `q` (rows = R's unit vectors in O).
pub fn attitude(q: &[f64; 6]) -> [[f64; 3]; 3] {
    frames::r_c_o(q[3], q[4], q[5])
}
