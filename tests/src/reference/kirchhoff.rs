//! MODEL.md section 13 (`maarco_kirchhoff`): the fluid's inertia as the rate of its
//! impulse. Each rigid body keeps its own mass and inertia in Kane's `F*` (rigid part
//! of section 13's table); the fluid adds, at the centre of mass, the force and moment
//!
//! ```text
//! P   = A . dv                                   (the fluid's impulse, dv = v_cm - vF)
//! F^A = -( A . (a - aF - w x dv) + w x P )
//! T^A = -( J . alpha + w x (J . w) ) - dv x P    (the last term: Munk's moment)
//! ```
//!
//! all in the body's own frame, where `A` and `J` are diagonal and fixed:
//! `a - aF - w x dv` is the rate of `dv` seen from the body (`a`, `alpha`, `w`
//! inertial). `F^A` and `T^A` enter `F*_r` through the partial velocities and partial
//! angular velocities, like applied forces.

use super::dual::Scalar;
use super::frames::{V3, add, cross, diag_mul, mv, sub};
use super::inputs::Inputs;
use super::kane::euler_moment;
use super::mass::MassProps;
use super::motion::BodyMotion;

/// The fluid's inertial force `F^A_k` and moment `T^A_k` about the centre of mass on
/// body `k` in the motion `b`, both in body components.
pub fn fluid_inertia<S: Scalar>(
    mp: &MassProps<S>,
    k: usize,
    b: &BodyMotion<S>,
    inp: &Inputs<S>,
) -> (V3<S>, V3<S>) {
    let (a_k, j_k) = (&mp.added_mass[k], &mp.added_inertia[k]);
    // Everything in the body's frame B_k.
    let dv = mv(&b.c_o, &sub(&b.v, &inp.vF));
    let rel_acc = sub(&mv(&b.c_o, &sub(&b.a, &inp.aF)), &cross(&b.w, &dv));
    let impulse = diag_mul(a_k, &dv);
    let force = add(&diag_mul(a_k, &rel_acc), &cross(&b.w, &impulse)).map(|x| -x);
    let spin = euler_moment(j_k, b);
    let munk = cross(&dv, &impulse);
    let moment = add(&spin, &munk).map(|x| -x);
    (force, moment)
}
