//! MODEL.md section 6: masses, volumes, translational (added-mass) dyadics and
//! central inertias. All dyadics are diagonal in the body's own frame.

use core::f64::consts::PI;

use super::frames::V3;
use super::geometry::NB;
use super::params::RefParams;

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
pub struct MassProps {
    /// Rigid-body mass `m_k` (gravity uses it).
    pub mass: [f64; NB],
    /// Displaced volume `V_k` (buoyancy and flow acceleration use it).
    pub volume: [f64; NB],
    /// Diagonal of the translational dyadic `Mt_k`, body frame.
    pub mt: [V3<f64>; NB],
    /// Diagonal of the central inertia `I_k`, body frame.
    pub inertia: [V3<f64>; NB],
    /// Particle masses `m_px`, `m_py`.
    pub particle_mass: [f64; 2],
}

/// Evaluate section 6 for parameters `p`.
pub fn mass_props(p: &RefParams) -> MassProps {
    let v_rov = p.rov_volume();
    let mut mp = MassProps {
        mass: [p.m_rov, p.m1, p.m2, p.m3, p.m4, p.m5, p.m6],
        volume: [v_rov; NB],
        mt: [[0.0; 3]; NB],
        inertia: [[0.0; 3]; NB],
        particle_mass: [p.m_px, p.m_py],
    };
    let added = |c: f64| p.m_rov + p.rho * v_rov * c;
    mp.mt[0] = [added(p.cm_x), added(p.cm_y), added(p.cm_z)];
    let j_minor = added(p.cI) * (p.a * p.a + p.b * p.b) / 5.0;
    mp.inertia[0] = [p.m_rov * 2.0 * p.a * p.a / 5.0, j_minor, j_minor];
    for (k, kind) in KINDS.iter().enumerate().skip(1) {
        let (m, l) = (p.m(k), p.l(k));
        let r = p.d(k) / 2.0;
        let vol = PI * r * r * l;
        // Added mass acts only normal to the long axis (45, 46).
        let big = m + p.k_add * p.rho * vol;
        let j = big * l * l / 12.0;
        mp.volume[k] = vol;
        (mp.mt[k], mp.inertia[k]) = match kind {
            Kind::Link => ([big, m, big], [j, 0.0, j]),
            _ => ([m, big, big], [0.0, j, j]),
        };
    }
    mp
}
