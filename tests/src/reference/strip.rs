//! MODEL.md section 11 (`maarco_strip`): the drag of each body integrated along its
//! long axis by fixed quadrature, as a force at the centre of mass and a torque about it.
//!
//! The section at signed distance `s` along the unit long axis `e` (links `j`, drives
//! `i`, chassis `i`, body components) moves relative to the water with
//! `dv(s) = dv_cm + w x (s e)`; its force `dF(s)` is the section 7 law with the
//! section's share of the area, and it adds `(s e) x dF(s)` to the torque.
//!
//! - links and drives: 6-point Gauss-Legendre over `[-l/2, l/2]`, section `i` at
//!   `s_i = (l/2) x_i` with area `r (l/2) w_i`;
//! - chassis, normal part: 6-point Gauss-Chebyshev of the second kind over `[-b, b]`,
//!   section `j` at `s_j = b t_j` with area `2 a b W_j` (the local diameter
//!   `2 a sqrt(1 - t^2)` is the rule's weight function);
//! - chassis, axial part: the point law's, at the centre (38).
//!
//! With `w = 0` every section sees `dv_cm`, the areas add up to the point law's
//! (`sum (l/2) w_i = l`, `2 a b sum W_j = pi a b`) and the torques cancel pairwise: the
//! point law again, to rounding.

use core::f64::consts::PI;
use std::sync::OnceLock;

use super::dual::Scalar;
use super::forces::{chassis_drag, cylinder_drag};
use super::frames::{V3, add, cross, scale};
use super::mass::{KINDS, Kind};
use super::params::Params;
use super::quadrature::{Rule, gauss_chebyshev2, gauss_legendre};

/// Gauss-Legendre (links, drives) and Gauss-Chebyshev-2 (chassis), computed once.
fn rules() -> &'static (Rule, Rule) {
    static RULES: OnceLock<(Rule, Rule)> = OnceLock::new();
    RULES.get_or_init(|| (gauss_legendre(), gauss_chebyshev2()))
}

/// Unit long axis of body `k` in its own frame: links `j`, drives and chassis `i`.
pub fn long_axis(k: usize) -> [f64; 3] {
    match KINDS[k] {
        Kind::Link => [0.0, 1.0, 0.0],
        Kind::Drive | Kind::Chassis => [1.0, 0.0, 0.0],
    }
}

/// Strip drag on body `k` from the relative velocity of its centre of mass `dv`
/// (`v_cm - vF`) and its angular velocity `w`, both in body components: the resultant
/// force and the torque about the centre of mass, in body components.
pub fn strip_drag<S: Scalar>(p: &Params<S>, k: usize, dv: &V3<S>, w: &V3<S>) -> (V3<S>, V3<S>) {
    let (legendre, chebyshev) = rules();
    let zero = [S::cst(0.0); 3];
    let (mut force, mut torque) = (zero, zero);
    let e = long_axis(k).map(S::cst);
    let c = S::cst;
    let mut section = |s: S, df: &dyn Fn(&V3<S>) -> V3<S>| {
        let arm = scale(s, &e);
        let f = df(&add(dv, &cross(w, &arm)));
        force = add(&force, &f);
        torque = add(&torque, &cross(&arm, &f));
    };
    if KINDS[k] == Kind::Chassis {
        for (t, wt) in chebyshev.nodes.iter().zip(&chebyshev.weights) {
            let area = c(2.0) * p.a * p.b * c(*wt);
            section(p.b * c(*t), &|v| chassis_drag(p, v, c(0.0), area));
        }
        // The axial part stays at the centre (zero normal area: the axial term alone).
        force = add(&force, &chassis_drag(p, dv, c(PI) * p.a * p.a, c(0.0)));
    } else {
        let (half, r) = (p.l(k) / c(2.0), p.d(k) / c(2.0));
        for (x, wt) in legendre.nodes.iter().zip(&legendre.weights) {
            let area = r * half * c(*wt);
            section(half * c(*x), &|v| cylinder_drag(p, k, v, area));
        }
    }
    (force, torque)
}
