//! The attitude as a unit quaternion, for an integration that never meets the Euler
//! angles' singularity at `|theta| = pi/2`, and the Euler angles of section 1 read back
//! from it, continuous in time.
//!
//! Conventions (those of the scenario output, runtime/cli/SCENARIOS.md): the quaternion
//! `(w, x, y, z)` rotates R-components to O-components, `Rot(q) = C^T` with
//! `C = R[C]O = Rx(phi) Ry(theta) Rz(psi)`, and moves by `q' = q (0, w_R) / 2` with the
//! chassis' angular velocity in R-components.

use core::f64::consts::{PI, TAU};

use crate::reference::frames::{M3, V3};

/// A quaternion `(w, x, y, z)`.
pub type Quaternion = [f64; 4];

/// The Hamilton product `a b`.
pub fn product(a: &Quaternion, b: &Quaternion) -> Quaternion {
    let [aw, ax, ay, az] = *a;
    let [bw, bx, by, bz] = *b;
    [
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]
}

/// `q` scaled to unit length.
pub fn normalized(q: &Quaternion) -> Quaternion {
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    q.map(|x| x / n)
}

/// `C = R[C]O` of the unit quaternion `q` (the transpose of its rotation matrix).
pub fn dcm(q: &Quaternion) -> M3<f64> {
    let [w, x, y, z] = *q;
    // Rot(q), row-major; C is its transpose.
    let rot = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    core::array::from_fn(|i| core::array::from_fn(|j| rot[j][i]))
}

/// The quaternion of the Euler angles `(phi, theta, psi)`: `C^T = Rz(psi)^T Ry(theta)^T
/// Rx(phi)^T`, and `Rx(a)^T` turns by `+a` about `x` (likewise `y`, `z`).
pub fn from_euler(phi: f64, theta: f64, psi: f64) -> Quaternion {
    let turn = |a: f64, axis: usize| {
        let (s, c) = (a / 2.0).sin_cos();
        let mut q = [c, 0.0, 0.0, 0.0];
        q[1 + axis] = s;
        q
    };
    product(&product(&turn(psi, 2), &turn(theta, 1)), &turn(phi, 0))
}

/// `q' = q (0, w) / 2` for the body rates `w` (R-components).
pub fn rate(q: &Quaternion, w: &V3<f64>) -> Quaternion {
    product(q, &[0.0, w[0], w[1], w[2]]).map(|x| 0.5 * x)
}

/// The Euler angles `(phi, theta, psi)` of `C` nearest to `previous`: of the two triples
/// that give `C`, `(phi, theta, psi)` with `|theta| <= pi/2` and `(phi + pi, pi - theta,
/// psi + pi)`, each angle shifted by whole turns to lie within half a turn of
/// `previous`, the one closer to it (so angles stay continuous along a run, through
/// `|theta| = pi/2` too). `theta` is read as `atan2(sin, cos)`, which stays accurate near
/// `pi/2` where `asin` would not.
pub fn euler_near(c: &M3<f64>, previous: &[f64; 3]) -> [f64; 3] {
    let theta = (-c[0][2]).atan2(c[0][0].hypot(c[0][1]));
    let phi = c[1][2].atan2(c[2][2]);
    let psi = c[0][1].atan2(c[0][0]);
    let near = |a: f64, to: f64| a + TAU * ((to - a) / TAU).round();
    let unwrap = |e: [f64; 3]| core::array::from_fn(|i| near(e[i], previous[i]));
    let a: [f64; 3] = unwrap([phi, theta, psi]);
    let b: [f64; 3] = unwrap([phi + PI, PI - theta, psi + PI]);
    let dist = |e: &[f64; 3]| (0..3).map(|i| (e[i] - previous[i]).powi(2)).sum::<f64>();
    if dist(&b) < dist(&a) { b } else { a }
}
