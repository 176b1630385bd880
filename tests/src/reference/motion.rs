//! Velocities and accelerations of every body and particle, by forward-mode
//! differentiation of the O-frame positions and DCMs along the motion
//! `q' = W(q) u`, `u' = udot`, prescribed inputs with their rates.
//!
//! Generic over the scalar `S` of the state and inputs: the time jets are
//! [`Jet<S>`], so with `S = Dual<f64>` every velocity and acceleration also carries
//! its derivative along a seeded state or input (see [`dual`](super::dual)).

use super::dual::{Dual, Jet, Scalar};
use super::frames::{M3, V3, add, cross, mm, mtv, tr};
use super::geometry::{Config, Layout, NB, layout, layout_at};
use super::inputs::Inputs;
use super::kinematics::qdot;
use super::params::Params;

/// Where the chassis is and how it is turned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pose<S> {
    /// `q = (x, y, z, phi, theta, psi)`, moving by the section 2 kinematics
    /// (singular at `|theta| = pi/2`).
    Euler([S; 6]),
    /// The attitude `R[C]O` alone, moving by Poisson's equation `C' = -w~ C` (regular
    /// everywhere); the chassis centre at the origin, since nothing depends on where it is.
    Attitude(M3<S>),
}

/// State of motion of one rigid body.
#[derive(Clone, Copy, Debug)]
pub struct BodyMotion<S> {
    /// Body DCM `Bk[C]O`.
    pub c_o: M3<S>,
    /// Centre-of-mass position, O-components.
    pub r: V3<S>,
    /// Centre-of-mass velocity in O, O-components.
    pub v: V3<S>,
    /// Centre-of-mass acceleration in O, O-components.
    pub a: V3<S>,
    /// Angular velocity in O, body components.
    pub w: V3<S>,
    /// Angular acceleration in O, body components (equals the body-frame
    /// derivative of `w`, since `w x w = 0`).
    pub alpha: V3<S>,
}

/// State of motion of one particle (O-components).
#[derive(Clone, Copy, Debug)]
pub struct PointMotion<S> {
    /// Position.
    pub r: V3<S>,
    /// Velocity in O.
    pub v: V3<S>,
    /// Acceleration in O.
    pub a: V3<S>,
}

/// Motion of the whole system at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Motion<S> {
    /// `R[C]O`.
    pub r_c_o: M3<S>,
    /// Bodies, index 0 = chassis, k = `Lk`.
    pub bodies: [BodyMotion<S>; NB],
    /// Particles `px`, `py`.
    pub particles: [PointMotion<S>; 2],
}

/// `q` and `q''` consistent with `u`, `u'`: `q'' = d/dt (W(q) u)`, taken by
/// one dual pass over the kinematic equations.
pub fn q_jets<S: Scalar>(q: &[S; 6], u: &[S; 6], udot: &[S; 6]) -> [Jet<S>; 6] {
    let qd = qdot(q, u);
    let qj: [Dual<S>; 6] = core::array::from_fn(|i| Dual::new(q[i], qd[i]));
    let uj: [Dual<S>; 6] = core::array::from_fn(|i| Dual::new(u[i], udot[i]));
    let qdd = qdot(&qj, &uj);
    core::array::from_fn(|i| Jet::jet(q[i], qd[i], qdd[i].eps))
}

/// Time jets of the prescribed configuration inputs.
pub fn config_jets<S: Scalar>(inp: &Inputs<S>) -> Config<Jet<S>> {
    Config {
        theta_a: Jet::jet(inp.theta_A, inp.theta_A_d, inp.theta_A_dd),
        theta_c: Jet::jet(inp.theta_C, inp.theta_C_d, inp.theta_C_dd),
        x_p: Jet::jet(inp.x_p, inp.x_p_d, inp.x_p_dd),
        y_p: Jet::jet(inp.y_p, inp.y_p_d, inp.y_p_dd),
    }
}

fn val3<S: Scalar>(v: &V3<Jet<S>>) -> V3<S> {
    v.map(|x| x.val())
}
fn d1_3<S: Scalar>(v: &V3<Jet<S>>) -> V3<S> {
    v.map(|x| x.d1())
}
fn d2_3<S: Scalar>(v: &V3<Jet<S>>) -> V3<S> {
    v.map(|x| x.d2())
}

/// Angular velocity and acceleration (body components) from the jet of `B[C]O`:
/// Poisson's equation `C' = -w~ C` gives `w~ = -C' C^T`; differentiating that
/// once more (dual arithmetic on `(C, C')` and `(C', C'')`) gives `alpha`.
fn omega<S: Scalar>(c: &M3<Jet<S>>) -> (V3<S>, V3<S>) {
    let c1: M3<Dual<S>> = c.map(|row| row.map(|x| x.re));
    let cdot: M3<Dual<S>> = c.map(|row| row.map(|x| x.eps));
    let wt = mm(&cdot, &tr(&c1));
    // w~ = -C' C^T; pick the skew entries (2,1), (0,2), (1,0).
    let w = [-wt[2][1], -wt[0][2], -wt[1][0]];
    (w.map(|x| x.re), w.map(|x| x.eps))
}

/// Time jets of the attitude `C = R[C]O` and of the chassis centre (from the origin)
/// when the chassis turns at `w = (u4, u5, u6)` and moves at `v = (u1, u2, u3)`
/// (R-components): `C' = -w~ C`, `C'' = -w'~ C - w~ C'`, `r' = C^T v`,
/// `r'' = C'^T v + C^T v'`.
pub fn attitude_jets<S: Scalar>(c: &M3<S>, u: &[S; 6], udot: &[S; 6]) -> (V3<Jet<S>>, M3<Jet<S>>) {
    let (v, w) = ([u[0], u[1], u[2]], [u[3], u[4], u[5]]);
    let (vd, wd) = ([udot[0], udot[1], udot[2]], [udot[3], udot[4], udot[5]]);
    // Column j of -w~ C is -(w x C e_j): the columns of C are O's unit vectors in R.
    let col = |m: &M3<S>, j: usize| [m[0][j], m[1][j], m[2][j]];
    let minus_cross = |a: &V3<S>, m: &M3<S>| -> M3<S> {
        let cols: [V3<S>; 3] = core::array::from_fn(|j| cross(a, &col(m, j)));
        core::array::from_fn(|i| core::array::from_fn(|j| -cols[j][i]))
    };
    let c1 = minus_cross(&w, c);
    let (a, b) = (minus_cross(&wd, c), minus_cross(&w, &c1));
    let c2: M3<S> = core::array::from_fn(|i| core::array::from_fn(|j| a[i][j] + b[i][j]));
    let r1 = mtv(c, &v);
    let r2 = add(&mtv(&c1, &v), &mtv(c, &vd));
    let z = S::cst(0.0);
    let origin = core::array::from_fn(|i| Jet::jet(z, r1[i], r2[i]));
    let att =
        core::array::from_fn(|i| core::array::from_fn(|j| Jet::jet(c[i][j], c1[i][j], c2[i][j])));
    (origin, att)
}

/// Motion of every body and particle at `(q, u, u')` with the inputs' values,
/// rates and accelerations.
pub fn motion<S: Scalar>(
    p: &Params<S>,
    q: &[S; 6],
    u: &[S; 6],
    udot: &[S; 6],
    inp: &Inputs<S>,
) -> Motion<S> {
    motion_at(p, &Pose::Euler(*q), u, udot, inp)
}

/// [`motion`] in the pose `pose`.
pub fn motion_at<S: Scalar>(
    p: &Params<S>,
    pose: &Pose<S>,
    u: &[S; 6],
    udot: &[S; 6],
    inp: &Inputs<S>,
) -> Motion<S> {
    // The parameters are constants in time: jets with zero rates.
    let pj = p.map(Jet::parameter);
    let cfg = config_jets(inp);
    let lay: Layout<Jet<S>> = match pose {
        Pose::Euler(q) => layout(&pj, &q_jets(q, u, udot), &cfg),
        Pose::Attitude(c) => {
            let (origin, att) = attitude_jets(c, u, udot);
            layout_at(&pj, &origin, &att, &cfg)
        }
    };
    let bodies = core::array::from_fn(|k| {
        let (w, alpha) = omega(&lay.c_o[k]);
        BodyMotion {
            c_o: lay.c_o[k].map(|row| row.map(|x| x.val())),
            r: val3(&lay.cm[k]),
            v: d1_3(&lay.cm[k]),
            a: d2_3(&lay.cm[k]),
            w,
            alpha,
        }
    });
    let particles = core::array::from_fn(|l| PointMotion {
        r: val3(&lay.particles[l]),
        v: d1_3(&lay.particles[l]),
        a: d2_3(&lay.particles[l]),
    });
    Motion {
        r_c_o: lay.r_c_o.map(|row| row.map(|x| x.val())),
        bodies,
        particles,
    }
}
