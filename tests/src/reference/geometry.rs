//! Where everything is (MODEL.md sections 1 and 3): body DCMs and centre-of-mass
//! positions, generic over the scalar so the same code yields time derivatives
//! when fed dual numbers.
//!
//! Body index convention used throughout the reference: 0 = chassis `R`,
//! `k` = 1..=6 = `Lk`. Particle index: 0 = `px`, 1 = `py`.

use super::dual::Scalar;
use super::frames::{M3, V3, add, l1_c_r, l4_c_r, mm, mtv, r_c_o};
use super::params::Params;

/// Number of rigid bodies (chassis + six links/drives).
pub const NB: usize = 7;

/// The prescribed configuration inputs (angles and sliding-mass positions).
#[derive(Clone, Copy, Debug)]
pub struct Config<T> {
    /// A-B arm angle (`theta_B = theta_A`).
    pub theta_a: T,
    /// C-D arm angle (`theta_D = theta_C`).
    pub theta_c: T,
    /// Sliding mass along `i_R`.
    pub x_p: T,
    /// Sliding mass along `j_R`.
    pub y_p: T,
}

/// Body DCMs relative to `R`: `[I, L1, L2, L3, L4, L5, L6][C]R`.
pub fn body_c_r<T: Scalar>(cfg: &Config<T>) -> [M3<T>; NB] {
    let (o, z) = (T::cst(1.0), T::cst(0.0));
    let id = [[o, z, z], [z, o, z], [z, z, o]];
    let l1 = l1_c_r(cfg.theta_a);
    let l4 = l4_c_r(cfg.theta_c);
    [id, l1, l1, l1, l4, l4, l4]
}

/// Centres of mass relative to the chassis centre, R-components
/// (index 0 is the chassis itself, at the origin). The parameters are of the same
/// scalar as the configuration (constants in a time jet, or seeded for a parameter
/// derivative).
pub fn cm_in_r<T: Scalar>(p: &Params<T>, cfg: &Config<T>) -> [V3<T>; NB] {
    let c = |x: f64| T::cst(x);
    let z = c(0.0);
    let dcm = body_c_r(cfg);
    // A vector given in Lk components, rewritten in R components.
    let in_r = |k: usize, v: [T; 3]| mtv(&dcm[k], &v);
    let half = |x: T| x / c(2.0);
    let hinge_a = [-p.b, z, z];
    let hinge_d = [p.b, z, z];
    let cm1 = add(&hinge_a, &in_r(1, [z, -p.l1 / c(2.0), z]));
    let cm2 = add(&cm1, &in_r(2, [half(p.d1) + half(p.l2), -p.l1 / c(2.0), z]));
    let cm3 = add(&cm2, &in_r(3, [half(p.d3) + half(p.l2), half(p.l3), z]));
    let cm6 = add(&hinge_d, &in_r(6, [z, -p.l6 / c(2.0), z]));
    let cm5 = add(&cm6, &in_r(5, [half(p.d6) + half(p.l5), -p.l6 / c(2.0), z]));
    let cm4 = add(&cm5, &in_r(4, [half(p.d4) + half(p.l5), half(p.l4), z]));
    [[z, z, z], cm1, cm2, cm3, cm4, cm5, cm6]
}

/// Sliding-mass positions relative to the chassis centre, R-components (20, 21).
pub fn particles_in_r<T: Scalar>(cfg: &Config<T>) -> [V3<T>; 2] {
    let z = T::cst(0.0);
    [[cfg.x_p, z, z], [z, cfg.y_p, z]]
}

/// Everything placed in `O`.
#[derive(Clone, Copy, Debug)]
pub struct Layout<T> {
    /// `R[C]O`.
    pub r_c_o: M3<T>,
    /// Body DCMs `Bk[C]O`.
    pub c_o: [M3<T>; NB],
    /// Centres of mass relative to `O`, O-components.
    pub cm: [V3<T>; NB],
    /// Sliding masses relative to `O`, O-components.
    pub particles: [V3<T>; 2],
}

/// Place the rover at `q = (x, y, z, phi, theta, psi)` in configuration `cfg`.
pub fn layout<T: Scalar>(p: &Params<T>, q: &[T; 6], cfg: &Config<T>) -> Layout<T> {
    layout_at(p, &[q[0], q[1], q[2]], &r_c_o(q[3], q[4], q[5]), cfg)
}

/// Place the rover with its centre at `origin` (O-components) and the attitude
/// `rco = R[C]O` in configuration `cfg`: [`layout`] without the Euler angles.
pub fn layout_at<T: Scalar>(
    p: &Params<T>,
    origin: &V3<T>,
    rco: &M3<T>,
    cfg: &Config<T>,
) -> Layout<T> {
    let to_o = |v: &V3<T>| add(origin, &mtv(rco, v));
    let c_r = body_c_r(cfg);
    let cm_r = cm_in_r(p, cfg);
    let pr = particles_in_r(cfg);
    Layout {
        r_c_o: *rco,
        c_o: core::array::from_fn(|k| mm(&c_r[k], rco)),
        cm: core::array::from_fn(|k| to_o(&cm_r[k])),
        particles: [to_o(&pr[0]), to_o(&pr[1])],
    }
}
