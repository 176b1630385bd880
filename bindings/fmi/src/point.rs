//! What the FMU computes at one point `(y, inputs)` from the core: the state derivative
//! (the simulator's right-hand side, [`Workspace::derivative`]), the Euler-angle outputs
//! and the kinetic energy. The getters, the model-structure probe and the directional
//! derivatives all read it from here.

use crate::variables::NX;
use maarco_sim::attitude::{euler::euler_from_dcm, quaternion};
use maarco_sim::vehicles::{Error, StateLayout, Workspace};

/// The FMU's computed values at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// `y'`.
    pub ydot: [f64; NX],
    /// `phi, theta, psi` of the attitude (principal branch).
    pub angles: [f64; 3],
    /// `u^T M u / 2`.
    pub kinetic_energy: f64,
}

/// The Euler angles of the quaternion `y[3..7]` (principal branch).
pub fn angles(y: &[f64; NX]) -> [f64; 3] {
    euler_from_dcm(&quaternion::to_dcm(&[y[3], y[4], y[5], y[6]]), None)
}

/// The generalized coordinates `q` (position and Euler angles) and speeds `u` of `y`.
pub fn coordinates(y: &[f64; NX]) -> ([f64; 6], [f64; 6]) {
    let e = angles(y);
    (
        [y[0], y[1], y[2], e[0], e[1], e[2]],
        std::array::from_fn(|i| y[7 + i]),
    )
}

impl Point {
    /// Everything at `(y, inputs)`; the core's errors (a non-finite entry, a zero
    /// quaternion, `M` not positive definite, a non-finite result) as they are.
    pub fn at(ws: &mut Workspace, y: &[f64; NX], inputs: &[f64]) -> Result<Point, Error> {
        let mut ydot = [0.0; NX];
        ws.derivative(StateLayout::Quaternion, y, inputs, &mut ydot)?;
        let (q, u) = coordinates(y);
        let e = ws.eval(&q, &u, inputs)?;
        Ok(Point {
            ydot,
            angles: [q[3], q[4], q[5]],
            kinetic_energy: e.kinetic_energy(&u),
        })
    }
}
