//! Chassis attitude: Euler angles (docs/model.md sections 1-2) and unit quaternions.
//!
//! Convention everywhere: `C = R[C]O = Rx(phi) Ry(theta) Rz(psi)`, `{v}_R = C {v}_O`,
//! with docs/model.md's elementary matrices (`Rz(a) = [[c, s, 0], [-s, c, 0], [0, 0, 1]]`, ...).

pub mod euler;
pub mod quaternion;

/// How the attitude is integrated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AttitudeMode {
    /// Unit quaternion, renormalized after each accepted step (no singularity). Default.
    #[default]
    Quaternion,
    /// The Euler angles of docs/model.md section 2 literally, `q' = W(q) u` (singular at |theta| = pi/2).
    Euler,
}
