//! A body's added mass: the fluid's share of its mass properties, and the law by
//! which the fluid's inertia acts on it ([`AddedMassLaw`]). A model declares each
//! body's own mass and inertia in its [`crate::front::Body`] and the fluid's part
//! apart with [`crate::front::Model::added_mass`].

use crate::algebra::expr::{int, is_zero};
use crate::algebra::vector::{M3, V3, add, cross, mul_v, scale, sub};

/// How the fluid's inertia acts on a body moving through it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AddedMassLaw {
    /// The added dyadics multiply the body's inertial acceleration, as if the fluid
    /// were part of the body: `-A . a - J . alpha - w x (J . w)` (the MAARCO paper's
    /// (51)). Where `A` is anisotropic and the body turns, this does work that no
    /// force in the fluid does.
    Inertial,
    /// Kirchhoff's: the fluid's impulse `P = A . dv` with the relative velocity
    /// `dv = v - vF`, its rate seen from the body frame, and Munk's moment:
    /// `F = -(A . (a - aF - w x dv) + w x P)`, `T = -(J . alpha + w x (J . w)) - dv x P`.
    /// Energy-conserving in an ideal fluid.
    Kirchhoff,
}

/// The fluid's share of a body's mass properties, in the body's own frame: the
/// added-mass dyadic `A` and the added inertia `J` about the centre of mass.
#[derive(Clone, Debug)]
pub struct AddedMass {
    /// `A`.
    pub mass: M3,
    /// `J`.
    pub inertia: M3,
}

/// The motion of the fluid at a body, as the Kirchhoff law needs it: both with
/// components in the frame the model gives them in ([`crate::front::Model::added_mass`]).
pub struct FluidMotion {
    /// The body's centre of mass relative to the fluid, `dv = v_cm - vF`.
    pub relative_velocity: V3,
    /// The fluid's acceleration `aF`.
    pub acceleration: V3,
}

impl AddedMass {
    /// The axis `k` about which the added-mass dyadic is symmetric, if it is
    /// diagonal with its two other entries equal (a cylinder's): its components
    /// are then the same in every frame that shares that axis.
    pub fn symmetry_axis(&self) -> Option<usize> {
        let a = &self.mass;
        let diagonal = (0..3).all(|i| (0..3).all(|j| i == j || is_zero(&a[i][j])));
        let others = |k: usize| -> [usize; 2] { [(k + 1) % 3, (k + 2) % 3] };
        (0..3).find(|&k| {
            let [i, j] = others(k);
            diagonal && a[i][i] == a[j][j]
        })
    }

    /// What Kirchhoff's law adds to the inertial form's `F*` (whose terms in the
    /// accelerations are the same, so that `M` is): the force at the centre of
    /// mass `A . (aF + w x dv) - w x P` and the moment `-dv x P`, `P = A . dv`,
    /// with `w` the body's angular velocity, all in one frame in which `A` has
    /// the components `self.mass`. For a diagonal `A` written out term by term:
    /// `(A . (w x dv) - w x (A . dv))_x = (a_x - a_z) w_y dv_z + (a_y - a_x) w_z dv_y`
    /// and `(dv x A . dv)_x = (a_z - a_y) dv_y dv_z` (and cyclically), so that the
    /// parts the two products share cancel before any code is written.
    pub fn kirchhoff_wrench(&self, motion: &FluidMotion, w: &V3) -> (V3, V3) {
        let (a, dv) = (&self.mass, &motion.relative_velocity);
        let diagonal = (0..3).all(|i| (0..3).all(|j| i == j || is_zero(&a[i][j])));
        if !diagonal {
            let p = mul_v(a, dv);
            let carried = add(&motion.acceleration, &cross(w, dv));
            let force = sub(&mul_v(a, &carried), &cross(w, &p));
            return (force, scale(&int(-1), &cross(dv, &p)));
        }
        let d = |i: usize, j: usize| &a[i][i] - &a[j][j];
        let force = std::array::from_fn(|x| {
            let (y, z) = ((x + 1) % 3, (x + 2) % 3);
            &a[x][x] * &motion.acceleration[x] + d(x, z) * &w[y] * &dv[z] + d(y, x) * &w[z] * &dv[y]
        });
        let moment = std::array::from_fn(|x| {
            let (y, z) = ((x + 1) % 3, (x + 2) % 3);
            d(y, z) * &dv[y] * &dv[z]
        });
        (force, moment)
    }
}
