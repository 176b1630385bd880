//! Velocities and accelerations of every body and particle, by forward-mode
//! differentiation of the O-frame positions and DCMs along the motion
//! `q' = W(q) u`, `u' = udot`, prescribed inputs with their rates.
//!
//! Generic over the scalar `S` of the state and inputs: the time jets are
//! [`Jet<S>`], so with `S = Dual<f64>` every velocity and acceleration also carries
//! its derivative along a seeded state or input (see [`dual`](super::dual)).

use super::dual::{Dual, Jet, Scalar};
use super::frames::{M3, V3, mm, tr};
use super::geometry::{Config, Layout, NB, layout};
use super::inputs::Inputs;
use super::kinematics::qdot;
use super::params::RefParams;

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

/// Motion of every body and particle at `(q, u, u')` with the inputs' values,
/// rates and accelerations.
pub fn motion<S: Scalar>(
    p: &RefParams,
    q: &[S; 6],
    u: &[S; 6],
    udot: &[S; 6],
    inp: &Inputs<S>,
) -> Motion<S> {
    let lay: Layout<Jet<S>> = layout(p, &q_jets(q, u, udot), &config_jets(inp));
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
