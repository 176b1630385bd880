//! Hand-derived terminal speeds of the paper's cases 5.1 and 5.2, solved in
//! closed form from MODEL.md section 7 without any simulation, so runtime
//! tests can check where a simulation settles.
//!
//! Both cases are pure translations with `u4..u6 = 0`, frozen arms and sliding
//! masses and static water, so every centre of mass moves with the chassis
//! velocity `v` and `dv_k = v`. Static forces balance by construction:
//! buoyancy `rho V_k g` cancels weight `m_k g` when `m_k = rho V_k`, and
//! `B2 = B5 = (m_px + m_py) g / 2` cancels the sliding masses' weight. At the
//! terminal speed the drive force balances the sum of the drags, each of the
//! form `1/2 rho C S |v| v`, so `F = K v^2` and `v = sqrt(F / K)`.

use core::f64::consts::PI;

use crate::reference::RefParams;

/// Links (long axis `j_Lk`) in body-index order.
const LINKS: [usize; 4] = [1, 3, 4, 6];
/// Helical drives (long axis `i_Lk`).
const DRIVES: [usize; 2] = [2, 5];

/// Cylinder reference area `S_k = r_k l_k` of MODEL.md section 7.
fn s_cyl(p: &RefParams, k: usize) -> f64 {
    p.d(k) / 2.0 * p.l(k)
}

/// `K` of `F = K v^2` for forward motion along `i_R` (case 5.1).
///
/// - Chassis: `dv = v i_R` gives `1/2 rho CA0 (pi a^2) v^2` (37).
/// - Links: the arm hinge rotates about `i_R`, so each link axis `j_Lk` lies in
///   the `j_R`-`k_R` plane for every arm angle: `dv` is wholly normal,
///   `sin^2 sigma = 1`, drag `1/2 rho CD_basic S_k v^2` each.
/// - Drives: axis `i_Lk = +-i_R` is parallel to `dv`, so `dv_perp = 0`: no drag.
pub fn forward_drag_coefficient(p: &RefParams) -> f64 {
    let links: f64 = LINKS.iter().map(|&k| s_cyl(p, k)).sum();
    0.5 * p.rho * (p.CA0 * PI * p.a * p.a + p.CD_basic * links)
}

/// `K` of `F = K w^2` for rising along `k_R` (case 5.2, arms at `pi/2`, level).
///
/// - Chassis: `dv = w k_R` gives the cross-flow term `1/2 rho Cdn (pi a b) w^2` (40).
/// - Links: with arms at `pi/2` their axes are `+-j_R`, normal to `k_R`.
/// - Drives: axes `+-i_R`, normal to `k_R`. So all six cylinders see full
///   cross-flow, `1/2 rho CD_basic S_k w^2` each.
pub fn rise_drag_coefficient(p: &RefParams) -> f64 {
    let cyl: f64 = LINKS
        .iter()
        .chain(DRIVES.iter())
        .map(|&k| s_cyl(p, k))
        .sum();
    0.5 * p.rho * (p.Cdn * PI * p.a * p.b + p.CD_basic * cyl)
}

/// Terminal forward speed (m/s) for total thrust `t2 + t5` (case 5.1: 20 N).
pub fn forward_terminal_speed(p: &RefParams, t2: f64, t5: f64) -> f64 {
    ((t2 + t5) / forward_drag_coefficient(p)).sqrt()
}

/// Net static upward force (N) at any attitude-free rest: ballast plus the
/// bodies' buoyancy surplus minus the sliding masses' weight. Case 5.2 with
/// defaults and `B2 = B5 = W + 10` gives 20 N.
pub fn net_lift(p: &RefParams, b2: f64, b5: f64) -> f64 {
    let cyl: f64 = (1..=6)
        .map(|k| (p.rho * p.cyl_volume(k) - p.m(k)) * p.g)
        .sum();
    let rov = (p.rho * p.rov_volume() - p.m_rov) * p.g;
    b2 + b5 + cyl + rov - (p.m_px + p.m_py) * p.g
}

/// Terminal rise speed (m/s) for ballast `b2`, `b5` (case 5.2).
pub fn rise_terminal_speed(p: &RefParams, b2: f64, b5: f64) -> f64 {
    (net_lift(p, b2, b5) / rise_drag_coefficient(p)).sqrt()
}
