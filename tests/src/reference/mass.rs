//! MODEL.md section 6: masses, volumes, translational (added-mass) dyadics and
//! central inertias, and section 13's split of each body's dyadics into its own
//! (rigid) part and the fluid's (added mass `A_k`, added inertia `J_k`). All dyadics
//! are diagonal in the body's own frame.

use core::f64::consts::PI;

use super::dual::Scalar;
use super::frames::V3;
use super::geometry::NB;
use super::params::Params;

/// What a rigid body is, which fixes its long axis and drag law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Ellipsoidal chassis `R`.
    Chassis,
    /// Arm link, long axis `j`.
    Link,
    /// Helical drive, long axis `i`.
    Drive,
}

/// Kind of each body in index order (R, L1..L6).
pub const KINDS: [Kind; NB] = [
    Kind::Chassis,
    Kind::Link,
    Kind::Drive,
    Kind::Link,
    Kind::Link,
    Kind::Drive,
    Kind::Link,
];

/// Mass properties of the system.
#[derive(Clone, Copy, Debug)]
pub struct MassProps<S> {
    /// Rigid-body mass `m_k` (gravity uses it).
    pub mass: [S; NB],
    /// Displaced volume `V_k` (buoyancy and flow acceleration use it).
    pub volume: [S; NB],
    /// Diagonal of the translational dyadic `Mt_k` (section 6: own mass and added mass),
    /// body frame.
    pub mt: [V3<S>; NB],
    /// Diagonal of the central inertia `I_k` (section 6: own and added), body frame.
    pub inertia: [V3<S>; NB],
    /// Diagonal of the body's own central inertia (section 13's table), body frame.
    pub rigid_inertia: [V3<S>; NB],
    /// Diagonal of the fluid's added-mass dyadic `A_k` (section 13), body frame.
    pub added_mass: [V3<S>; NB],
    /// Diagonal of the fluid's added inertia `J_k` (section 13), body frame.
    pub added_inertia: [V3<S>; NB],
    /// Particle masses `m_px`, `m_py`.
    pub particle_mass: [S; 2],
}

/// Evaluate sections 6 and 13 for parameters `p`. The section 6 totals and the section
/// 13 parts are each written from their own table (not one from the other), so that
/// `Mt_k = m_k 1 + A_k` and `I_k = I_rigid + J_k` are checks.
pub fn mass_props<S: Scalar>(p: &Params<S>) -> MassProps<S> {
    let c = S::cst;
    let z = c(0.0);
    let v_rov = p.rov_volume();
    let mut mp = MassProps {
        mass: [p.m_rov, p.m1, p.m2, p.m3, p.m4, p.m5, p.m6],
        volume: [v_rov; NB],
        mt: [[z; 3]; NB],
        inertia: [[z; 3]; NB],
        rigid_inertia: [[z; 3]; NB],
        added_mass: [[z; 3]; NB],
        added_inertia: [[z; 3]; NB],
        particle_mass: [p.m_px, p.m_py],
    };
    let added = |k: S| p.m_rov + p.rho * v_rov * k;
    mp.mt[0] = [added(p.cm_x), added(p.cm_y), added(p.cm_z)];
    let a2b2 = p.a * p.a + p.b * p.b;
    let j_minor = added(p.cI) * a2b2 / c(5.0);
    mp.inertia[0] = [p.m_rov * c(2.0) * p.a * p.a / c(5.0), j_minor, j_minor];
    // Section 13, chassis: own mass and inertia of a solid ellipsoid; the fluid's part.
    let own_minor = p.m_rov * a2b2 / c(5.0);
    mp.rigid_inertia[0] = [c(2.0) * p.m_rov * p.a * p.a / c(5.0), own_minor, own_minor];
    let rho_v = p.rho * v_rov;
    mp.added_mass[0] = [rho_v * p.cm_x, rho_v * p.cm_y, rho_v * p.cm_z];
    let fluid_minor = rho_v * p.cI * a2b2 / c(5.0);
    mp.added_inertia[0] = [z, fluid_minor, fluid_minor];
    for (k, kind) in KINDS.iter().enumerate().skip(1) {
        let (m, l) = (p.m(k), p.l(k));
        let r = p.d(k) / c(2.0);
        let vol = c(PI) * r * r * l;
        // Added mass acts only normal to the long axis (45, 46).
        let big = m + p.k_add * p.rho * vol;
        let j = big * l * l / c(12.0);
        mp.volume[k] = vol;
        // Section 13: `dM_k = k_add rho pi r_k^2 l_k`, the rod's `l^2/12` for both parts.
        let dm = p.k_add * p.rho * c(PI) * r * r * l;
        let (j_own, j_fluid) = (m * l * l / c(12.0), dm * l * l / c(12.0));
        (
            mp.mt[k],
            mp.inertia[k],
            mp.rigid_inertia[k],
            mp.added_mass[k],
            mp.added_inertia[k],
        ) = match kind {
            Kind::Link => (
                [big, m, big],
                [j, z, j],
                [j_own, z, j_own],
                [dm, z, dm],
                [j_fluid, z, j_fluid],
            ),
            _ => (
                [m, big, big],
                [z, j, j],
                [z, j_own, j_own],
                [z, dm, dm],
                [z, j_fluid, j_fluid],
            ),
        };
    }
    mp
}
