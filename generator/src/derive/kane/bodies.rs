//! Per body: velocity, partial velocities, angular velocity and its partials,
//! mass dyadics and acceleration in the working frame; bodies that turn
//! together share one inertia torque.

use super::deriver::Deriver;
use crate::algebra::expr::int;
use crate::algebra::vector::{M3, V3, cross, mul_v, scale, sub, v_zero};
use crate::derive::names::Simplify;
use crate::front::{FrameId, Model, PointId};

/// What Kane's method needs of one rigid body, in the working frame.
pub(super) struct BodyTerms {
    /// Its centre of mass.
    pub cm: PointId,
    /// Partial velocities of the centre of mass, one per speed.
    pub partial_v: Vec<V3>,
    /// Partial angular velocities, one per speed.
    pub partial_w: Vec<V3>,
    /// Translational (added-)mass dyadic.
    pub mt: M3,
    /// Central inertia.
    pub inertia: M3,
    /// Acceleration of the centre of mass with `u' = 0`.
    pub accel: V3,
    /// Angular velocity.
    pub w: V3,
}

/// Bodies that turn together (same angular velocity, e.g. the three bodies
/// of one arm): their inertias are summed and one inertia torque serves them all.
pub(super) struct Spin {
    /// Names of the bodies.
    pub bodies: Vec<String>,
    /// The frame of the first of them (all turn with it).
    pub frame: FrameId,
    /// Their common angular velocity.
    pub w: V3,
    /// Summed central inertia.
    pub inertia: M3,
    /// `-(I alpha + w x I w)`.
    pub torque: V3,
}

/// The body stage: every body's terms, in model order.
pub(super) fn body_terms(d: &mut Deriver<'_>, model: &Model) -> Vec<BodyTerms> {
    let mut bodies = Vec::new();
    for b in &model.bodies {
        let v = d.velocity(b.cm);
        let partial_v = d.partials(&v, &format!("vr_{}", b.name));
        let w_b = d.omega_in_w(b.frame);
        d.names.stage = "mass and inertia dyadics in the working frame".into();
        let mt = d.dyadic_in_w(&format!("Mt_{}", b.name), &b.translational_mass, b.frame);
        let inertia = d.dyadic_in_w(&format!("I_{}", b.name), &b.inertia, b.frame);
        let accel = d.acceleration(b.cm);
        let partial_w = d.partials(&w_b, &format!("wr_{}", b.name));
        bodies.push(BodyTerms {
            cm: b.cm,
            partial_v,
            partial_w,
            mt,
            inertia,
            accel,
            w: w_b,
        });
    }
    bodies
}

/// The spin stage: bodies outside rigid groups, gathered by angular velocity,
/// with their inertia torque.
pub(super) fn spins(
    d: &mut Deriver<'_>,
    model: &Model,
    bodies: &[BodyTerms],
    grouped: &[String],
) -> Vec<Spin> {
    let mut spins: Vec<Spin> = Vec::new();
    for (b, mb) in bodies.iter().zip(&model.bodies) {
        if grouped.contains(&mb.name) {
            continue;
        }
        match spins.iter_mut().find(|s| s.w == b.w) {
            Some(s) => {
                s.bodies.push(mb.name.clone());
                s.inertia = std::array::from_fn(|i| {
                    std::array::from_fn(|j| &s.inertia[i][j] + &b.inertia[i][j])
                });
            }
            None => spins.push(Spin {
                bodies: vec![mb.name.clone()],
                frame: mb.frame,
                w: b.w.clone(),
                inertia: b.inertia.clone(),
                torque: v_zero(),
            }),
        }
    }
    for sp in &mut spins {
        let label = sp.bodies.join("_");
        if sp.bodies.len() > 1 {
            d.names.stage = "mass and inertia dyadics in the working frame".into();
            sp.inertia = d.define_symmetric(&format!("I_{label}"), &sp.inertia);
        }
        d.names.stage = "accelerations (u' = 0)".into();
        let alpha = d.rate_in_root(&sp.w);
        let alpha = d.define_v(&format!("alpha_{label}"), &alpha, Simplify::Full);
        d.names.stage = "inertia torques".into();
        let iw = mul_v(&sp.inertia, &sp.w);
        let torque = sub(
            &scale(&int(-1), &mul_v(&sp.inertia, &alpha)),
            &cross(&sp.w, &iw),
        );
        sp.torque = d.define_v(&format!("Tstar_{label}"), &torque, Simplify::Full);
    }
    spins
}
