//! MODEL.md section 2 kinematic differential equations `q' = W(q) u`.

use super::dual::Scalar;
use super::frames::mtv;
use super::frames::r_c_o;

/// `q'` from `q = (x, y, z, phi, theta, psi)` and the body-frame speeds `u`.
/// Generic so that feeding duals `(q, q')`, `(u, u')` yields `q''`.
pub fn qdot<T: Scalar>(q: &[T; 6], u: &[T; 6]) -> [T; 6] {
    let (phi, theta, psi) = (q[3], q[4], q[5]);
    let v_o = mtv(&r_c_o(phi, theta, psi), &[u[0], u[1], u[2]]);
    let (sp, cp) = (phi.sin(), phi.cos());
    let spin = u[4] * sp + u[5] * cp;
    [
        v_o[0],
        v_o[1],
        v_o[2],
        u[3] + spin * theta.tan(),
        u[4] * cp - u[5] * sp,
        spin / theta.cos(),
    ]
}
