//! Euler angles `C = Rx(phi) Ry(theta) Rz(psi)`: the DCM, the kinematics `q' = W(q) u`
//! of docs/model.md section 2, and a continuous extraction of the angles from a DCM.

use crate::model::{Mat3, Vec6};
use std::f64::consts::{PI, TAU};

/// `Rx(a)` of docs/model.md section 1.
pub fn rx(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}
/// `Ry(a)` of docs/model.md section 1.
pub fn ry(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}
/// `Rz(a)` of docs/model.md section 1.
pub fn rz(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `R[C]O = Rx(phi) Ry(theta) Rz(psi)`.
pub fn dcm_from_euler(phi: f64, theta: f64, psi: f64) -> Mat3 {
    rx(phi) * ry(theta) * rz(psi)
}

/// `q' = W(q) u` exactly as docs/model.md section 2 writes it.
pub fn kinematics(q: &Vec6, u: &Vec6) -> Vec6 {
    let (sph, cph) = q[3].sin_cos();
    let (sth, cth) = q[4].sin_cos();
    let c = dcm_from_euler(q[3], q[4], q[5]);
    let v = c.transpose() * u.fixed_rows::<3>(0);
    let a = u[4] * sph + u[5] * cph;
    Vec6::new(
        v[0],
        v[1],
        v[2],
        u[3] + a * sth / cth,
        u[4] * cph - u[5] * sph,
        a / cth,
    )
}

/// Wrap an angle difference into `(-pi, pi]`.
pub fn wrap_pi(a: f64) -> f64 {
    // The common cases (consecutive samples, the other Euler triple): no (software) fmod.
    if -PI < a && a <= PI {
        return a;
    }
    let r = if a > 0.0 { a - TAU } else { a + TAU };
    if -PI < r && r <= PI {
        return r;
    }
    let r = (a + PI).rem_euclid(TAU) - PI;
    if r == -PI { PI } else { r }
}

/// Below this `|cos theta|` the DCM is treated as gimbal-locked.
const LOCK: f64 = 1e-9;

/// The angle closest to `prev` that equals `a` modulo 2 pi.
fn unwrap_to(a: f64, prev: f64) -> f64 {
    prev + wrap_pi(a - prev)
}

/// Euler angles of `C = Rx(phi) Ry(theta) Rz(psi)`.
///
/// With `prev = None` the principal branch (`|theta| <= pi/2`, `phi, psi` in `(-pi, pi]`).
/// With `prev = Some(..)` the result is continuous in time: of the two angle triples that
/// give the same DCM, `(phi, theta, psi)` and `(phi + pi, pi - theta, psi + pi)`, the one
/// closest to `prev` is returned, with phi, theta and psi unwrapped (no 2 pi jumps), so a yaw
/// plot is continuous and the nose can swing past vertical without angle jumps.
pub fn euler_from_dcm(c: &Mat3, prev: Option<[f64; 3]>) -> [f64; 3] {
    // C row 0 = [cth cps, cth sps, -sth]; C[1][2] = sph cth; C[2][2] = cph cth.
    // Entries of a rotation are at most 1 in size: no overflow, so no need for `hypot`.
    let cth = (c[(0, 0)] * c[(0, 0)] + c[(0, 1)] * c[(0, 1)]).sqrt();
    let theta = (-c[(0, 2)]).atan2(cth);
    let (phi, psi) = if cth > LOCK {
        (c[(1, 2)].atan2(c[(2, 2)]), c[(0, 1)].atan2(c[(0, 0)]))
    } else {
        // Gimbal lock: only phi -+ psi is defined; keep psi at its previous value.
        let psi = prev.map_or(0.0, |p| p[2]);
        if theta > 0.0 {
            // sth = 1: row 1 = [sin(phi - psi), cos(phi - psi), 0].
            (c[(1, 0)].atan2(c[(1, 1)]) + psi, psi)
        } else {
            // sth = -1: row 1 = [-sin(phi + psi), cos(phi + psi), 0].
            ((-c[(1, 0)]).atan2(c[(1, 1)]) - psi, psi)
        }
    };
    let Some(p) = prev else {
        return [phi, theta, psi];
    };
    let cand = |ph: f64, th: f64, ps: f64| {
        let r = [
            unwrap_to(ph, p[0]),
            unwrap_to(th, p[1]),
            unwrap_to(ps, p[2]),
        ];
        let d = (r[0] - p[0]).powi(2) + (r[1] - p[1]).powi(2) + (r[2] - p[2]).powi(2);
        (r, d)
    };
    let (a, da) = cand(phi, theta, psi);
    let (b, db) = cand(phi + PI, PI - theta, psi + PI);
    if db < da { b } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dcm_matches_model_md_check() {
        // Rz(psi) maps O-components to R-components: i_O seen from R rotated by -psi.
        let c = rz(0.3);
        assert!((c[(0, 1)] - 0.3f64.sin()).abs() < 1e-15);
        let c = dcm_from_euler(0.1, 0.2, 0.3);
        assert!((c * c.transpose() - Mat3::identity()).norm() < 1e-14);
        assert!((c.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn extraction_round_trips() {
        for &(ph, th, ps) in &[(0.1, 0.2, 0.3), (-2.0, 1.2, 3.0), (3.0, -1.5, -2.5)] {
            let e = euler_from_dcm(&dcm_from_euler(ph, th, ps), None);
            assert!(
                (e[0] - ph).abs() < 1e-12 && (e[1] - th).abs() < 1e-12 && (e[2] - ps).abs() < 1e-12,
                "{e:?}"
            );
        }
    }

    #[test]
    fn wrap_pi_is_the_remainder_in_the_half_open_range() {
        // Every branch: inside, one turn out either way, many turns out, the edges.
        for k in -2000..=2000 {
            let a = k as f64 * 0.0137 * PI;
            let r = wrap_pi(a);
            assert!(-PI < r && r <= PI, "{a} -> {r}");
            let turns = (a - r) / TAU;
            assert!((turns - turns.round()).abs() < 1e-9, "{a} -> {r}");
        }
        assert_eq!(wrap_pi(PI), PI);
        assert_eq!(wrap_pi(-PI), PI);
        assert_eq!(wrap_pi(1e-300), 1e-300);
    }

    #[test]
    fn extraction_is_continuous_through_wrap_and_vertical() {
        // Yaw growing through many turns stays unwrapped.
        let mut prev = None;
        for k in 0..200 {
            let ps = 0.1 * k as f64;
            let e = euler_from_dcm(&dcm_from_euler(0.05, 0.1, ps), prev);
            assert!((e[2] - ps).abs() < 1e-10, "k={k} {e:?}");
            prev = Some(e);
        }
        // Pitch sweeping past vertical: theta keeps increasing past pi/2.
        let mut prev = None;
        for k in 0..300 {
            let th = 0.01 * k as f64;
            let e = euler_from_dcm(&dcm_from_euler(0.02, th, 0.03), prev);
            assert!((e[1] - th).abs() < 1e-6, "k={k} {e:?}");
            prev = Some(e);
        }
    }

    #[test]
    fn kinematics_match_body_rates() {
        // docs/model.md: w = (phi' - psi' sth, theta' cph + psi' sph cth, -theta' sph + psi' cph cth).
        let q = Vec6::new(0.0, 0.0, 0.0, 0.4, -0.3, 1.1);
        let u = Vec6::new(1.0, 2.0, 3.0, 0.2, -0.5, 0.7);
        let d = kinematics(&q, &u);
        let (sph, cph) = q[3].sin_cos();
        let (sth, cth) = q[4].sin_cos();
        let w = [
            d[3] - d[5] * sth,
            d[4] * cph + d[5] * sph * cth,
            -d[4] * sph + d[5] * cph * cth,
        ];
        for i in 0..3 {
            assert!((w[i] - u[3 + i]).abs() < 1e-14);
        }
    }
}
