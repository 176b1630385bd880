//! Unit quaternion `[w, x, y, z]` for the chassis attitude.
//!
//! The quaternion `q` represents the rotation whose matrix `Rot(q)` maps R-components to
//! O-components, i.e. `Rot(q) = O[C]R = C^T` with `C = R[C]O`. With the body angular
//! velocity `w` in R-components, `Rot' = Rot [w]x`, hence `q' = q (x) (0, w) / 2`.

use crate::model::Mat3;

/// A quaternion `[w, x, y, z]` (scalar first).
pub type Quat = [f64; 4];

/// Hamilton product `a (x) b`.
#[inline]
pub fn mul(a: &Quat, b: &Quat) -> Quat {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// `|q|`.
#[inline]
pub fn norm(q: &Quat) -> f64 {
    (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt()
}

/// `q / |q|`; the scalar part is made non-negative (q and -q are the same attitude) only
/// by [`from_dcm`], never here, so a quaternion trajectory stays continuous.
pub fn normalize(q: &Quat) -> Quat {
    let n = norm(q);
    [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
}

/// `q' = q (x) (0, w) / 2`, `w` = body angular velocity in R-components.
#[inline]
pub fn derivative(q: &Quat, w: &[f64; 3]) -> Quat {
    // The product with a pure quaternion, written out (12 multiplications, not 16).
    let [a, b, c, d] = *q;
    let [x, y, z] = *w;
    [
        -0.5 * (b * x + c * y + d * z),
        0.5 * (a * x + c * z - d * y),
        0.5 * (a * y - b * z + d * x),
        0.5 * (a * z + b * y - c * x),
    ]
}

/// `C = R[C]O` of the (not necessarily unit) quaternion: normalizing here makes the
/// dynamics independent of the small norm drift between renormalizations.
#[inline]
pub fn to_dcm(q: &Quat) -> Mat3 {
    let [w, x, y, z] = *q;
    // Rot(q / |q|) with s = 2 / |q|^2: one division instead of a square root and four.
    let s = 2.0 / (w * w + x * x + y * y + z * z);
    // Rot(q) (R -> O) written transposed: C = Rot^T.
    Mat3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y + w * z),
        s * (x * z - w * y),
        s * (x * y - w * z),
        1.0 - s * (x * x + z * z),
        s * (y * z + w * x),
        s * (x * z + w * y),
        s * (y * z - w * x),
        1.0 - s * (x * x + y * y),
    )
}

/// The derivatives `dC/dq_k` (`k` = w, x, y, z) of [`to_dcm`] at the (not necessarily unit)
/// quaternion `q`, the normalization included: `C = I + s P(q)` with `s = 2 / |q|^2` and
/// `P` quadratic, so `dC/dq_k = s dP/dq_k - s^2 q_k P`. Exact (no differencing): the
/// state Jacobian of the quaternion layout is built from it.
pub fn dcm_derivative(q: &Quat) -> [Mat3; 4] {
    let [w, x, y, z] = *q;
    let s = 2.0 / (w * w + x * x + y * y + z * z);
    // P(q), so that C = I + s P (the terms of `to_dcm`).
    let p = Mat3::new(
        -(y * y + z * z),
        x * y + w * z,
        x * z - w * y,
        x * y - w * z,
        -(x * x + z * z),
        y * z + w * x,
        x * z + w * y,
        y * z - w * x,
        -(x * x + y * y),
    );
    // dP/dq_k, entry by entry.
    let dp = [
        Mat3::new(0.0, z, -y, -z, 0.0, x, y, -x, 0.0),
        Mat3::new(0.0, y, z, y, -2.0 * x, w, z, -w, -2.0 * x),
        Mat3::new(-2.0 * y, x, -w, x, 0.0, z, w, z, -2.0 * y),
        Mat3::new(-2.0 * z, w, x, -w, -2.0 * z, y, x, y, 0.0),
    ];
    std::array::from_fn(|k| dp[k] * s - p * (s * s * q[k]))
}

/// The quaternion of `C = Rx(phi) Ry(theta) Rz(psi)` ([`crate::attitude::euler::dcm_from_euler`]) as
/// [`from_dcm`] gives it (non-negative scalar part), and its derivatives with respect to
/// `phi`, `theta`, `psi`: `Rot = C^T` is the product of the three elementary rotations,
/// so the quaternion is `qz(psi) (x) qy(theta) (x) qx(phi)` up to its sign.
pub fn from_euler_with_derivatives(phi: f64, theta: f64, psi: f64) -> (Quat, [Quat; 3]) {
    let half = |a: f64| {
        let (s, c) = (0.5 * a).sin_cos();
        (s, c)
    };
    let ((sf, cf), (st, ct), (sp, cp)) = (half(phi), half(theta), half(psi));
    let qx = |s: f64, c: f64| [c, s, 0.0, 0.0];
    let qy = |s: f64, c: f64| [c, 0.0, s, 0.0];
    let qz = |s: f64, c: f64| [c, 0.0, 0.0, s];
    // d/da of (cos a/2, sin a/2) is (-sin a/2, cos a/2) / 2.
    let product = |z: Quat, y: Quat, x: Quat| mul(&mul(&z, &y), &x);
    let q = product(qz(sp, cp), qy(st, ct), qx(sf, cf));
    let dq = [
        product(qz(sp, cp), qy(st, ct), qx(0.5 * cf, -0.5 * sf)),
        product(qz(sp, cp), qy(0.5 * ct, -0.5 * st), qx(sf, cf)),
        product(qz(0.5 * cp, -0.5 * sp), qy(st, ct), qx(sf, cf)),
    ];
    let reference = from_dcm(&crate::attitude::euler::dcm_from_euler(phi, theta, psi));
    let dot: f64 = (0..4).map(|i| q[i] * reference[i]).sum();
    let sign = if dot < 0.0 { -1.0 } else { 1.0 };
    let scale = |v: Quat| v.map(|c| sign * c);
    (reference, dq.map(scale))
}

/// The unit quaternion of `C = R[C]O` (Shepperd's method, stable for every attitude),
/// with a non-negative scalar part.
pub fn from_dcm(c: &Mat3) -> Quat {
    let r = c.transpose(); // Rot = O[C]R
    let tr = r[(0, 0)] + r[(1, 1)] + r[(2, 2)];
    let q = if tr > r[(0, 0)].max(r[(1, 1)]).max(r[(2, 2)]) {
        let s = 2.0 * (1.0 + tr).sqrt();
        [
            0.25 * s,
            (r[(2, 1)] - r[(1, 2)]) / s,
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(1, 0)] - r[(0, 1)]) / s,
        ]
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let s = 2.0 * (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).sqrt();
        [
            (r[(2, 1)] - r[(1, 2)]) / s,
            0.25 * s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
        ]
    } else if r[(1, 1)] >= r[(2, 2)] {
        let s = 2.0 * (1.0 + r[(1, 1)] - r[(0, 0)] - r[(2, 2)]).sqrt();
        [
            (r[(0, 2)] - r[(2, 0)]) / s,
            (r[(0, 1)] + r[(1, 0)]) / s,
            0.25 * s,
            (r[(1, 2)] + r[(2, 1)]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + r[(2, 2)] - r[(0, 0)] - r[(1, 1)]).sqrt();
        [
            (r[(1, 0)] - r[(0, 1)]) / s,
            (r[(0, 2)] + r[(2, 0)]) / s,
            (r[(1, 2)] + r[(2, 1)]) / s,
            0.25 * s,
        ]
    };
    let q = normalize(&q);
    if q[0] < 0.0 {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        q
    }
}

/// Make `q` the sign closest to `prev` (q and -q are the same attitude), for continuous output.
pub fn align_sign(q: &Quat, prev: &Quat) -> Quat {
    let dot = q[0] * prev[0] + q[1] * prev[1] + q[2] * prev[2] + q[3] * prev[3];
    if dot < 0.0 {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        *q
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::euler::{dcm_from_euler, rx, ry, rz};

    #[test]
    fn dcm_round_trip() {
        for &(a, b, c) in &[
            (0.1, 0.2, 0.3),
            (3.0, -1.4, 2.0),
            (-2.9, 0.0, -3.1),
            (1.0, 1.5, 0.0),
        ] {
            let m = dcm_from_euler(a, b, c);
            let q = from_dcm(&m);
            assert!((to_dcm(&q) - m).norm() < 1e-14);
        }
    }

    #[test]
    fn dcm_does_not_depend_on_the_norm() {
        // The quaternion state drifts off unit norm between projections; C must not.
        let q = from_dcm(&dcm_from_euler(0.4, -1.1, 2.5));
        let c = to_dcm(&q);
        assert!((c * c.transpose() - Mat3::identity()).norm() < 1e-15);
        for scale in [0.5, 0.999_999, 1.000_001, 3.0] {
            let qs: Quat = std::array::from_fn(|i| q[i] * scale);
            assert!((to_dcm(&qs) - c).norm() < 1e-15, "scale {scale}");
        }
    }

    #[test]
    fn elementary_rotations() {
        // A body rotated by +a about k_O: {v}_R = Rz(a) {v}_O; quaternion (cos a/2, 0, 0, sin a/2).
        let a = 0.7f64;
        let q = [(a / 2.0).cos(), 0.0, 0.0, (a / 2.0).sin()];
        assert!((to_dcm(&q) - rz(a)).norm() < 1e-15);
        let q = [(a / 2.0).cos(), (a / 2.0).sin(), 0.0, 0.0];
        assert!((to_dcm(&q) - rx(a)).norm() < 1e-15);
        let q = [(a / 2.0).cos(), 0.0, (a / 2.0).sin(), 0.0];
        assert!((to_dcm(&q) - ry(a)).norm() < 1e-15);
    }

    #[test]
    fn dcm_derivative_matches_central_differences() {
        // Off unit norm on purpose: the normalization is part of the derivative.
        let q = [0.7, -0.4, 0.55, 0.3];
        let d = dcm_derivative(&q);
        let h = 1e-6;
        for (k, dk) in d.iter().enumerate() {
            let mut qp = q;
            let mut qm = q;
            qp[k] += h;
            qm[k] -= h;
            let fd = (to_dcm(&qp) - to_dcm(&qm)) / (2.0 * h);
            assert!((fd - dk).norm() < 1e-9, "k = {k}: {}", (fd - dk).norm());
        }
    }

    #[test]
    fn euler_quaternion_and_its_derivatives() {
        use crate::attitude::euler::dcm_from_euler;
        for &(a, b, c) in &[
            (0.3, -0.2, 1.0),
            (2.9, 1.2, -2.5),
            (0.0, std::f64::consts::FRAC_PI_2, 0.4),
        ] {
            let (q, dq) = from_euler_with_derivatives(a, b, c);
            assert_eq!(q, from_dcm(&dcm_from_euler(a, b, c)));
            let h = 1e-6;
            for (k, dk) in dq.iter().enumerate() {
                let mut p = [a, b, c];
                let mut m = [a, b, c];
                p[k] += h;
                m[k] -= h;
                let qp = from_euler_with_derivatives(p[0], p[1], p[2]).0;
                let qm = from_euler_with_derivatives(m[0], m[1], m[2]).0;
                for i in 0..4 {
                    let fd = (qp[i] - qm[i]) / (2.0 * h);
                    assert!(
                        (fd - dk[i]).abs() < 1e-9,
                        "angle {k}, entry {i}: {fd} vs {}",
                        dk[i]
                    );
                }
            }
        }
    }

    #[test]
    fn derivative_matches_dcm_rate() {
        // C' = -[w]x C for w in R-components.
        let q = from_dcm(&dcm_from_euler(0.3, -0.2, 1.0));
        let w = [0.3, -0.7, 0.5];
        let h = 1e-6;
        let d = derivative(&q, &w);
        let qp: Quat = std::array::from_fn(|i| q[i] + h * d[i]);
        let qm: Quat = std::array::from_fn(|i| q[i] - h * d[i]);
        let cdot = (to_dcm(&qp) - to_dcm(&qm)) / (2.0 * h);
        let wx = Mat3::new(0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0);
        assert!((cdot + wx * to_dcm(&q)).norm() < 1e-8);
    }
}
