//! Kane's equations assembled: resultant forces per point (applied forces and
//! inertia forces with `u' = 0`), `f_r = sum R . v_r + sum T* . w_r` by the
//! backward pass, and `M` by dot products of partial velocities or by columns
//! (docs/model.md section 8).

use super::bodies::{BodyTerms, Spin};
use super::composite::Composite;
use super::deriver::{Ctx, Deriver};
use super::generalized::{Tagged, generalized_forces, generalized_forces_local};
use super::local::{LocalAccelerations, LocalPartials, home_frame, partial_omegas, quadratic};
use crate::algebra::expr::{int, zero};
use crate::algebra::vector::{M3, V3, add, cross, dot, map_v, mul_v, scale, sub};
use crate::derive::names::Simplify;
use crate::front::{FrameId, Load, Model, PointId};
use symbolica::prelude::*;

/// A particle's partial velocities and mass.
pub(super) struct ParticleTerms {
    /// Its point.
    pub point: PointId,
    /// Partial velocities, one per speed.
    pub partial_v: Vec<V3>,
    /// Mass.
    pub mass: Atom,
}

/// The resultant force at each point that carries one, named, with the
/// partial velocities of those points.
pub(super) struct Resultants {
    /// `(point, resultant)` in order of first appearance.
    pub forces: Vec<(PointId, V3)>,
    /// Applied torques (named, W components) with the frame of the body each acts on.
    pub torques: Vec<(FrameId, V3)>,
    /// The applied forces as their laws gave them, in the components of the
    /// force's frame (for the pass in own frames).
    pub applied: Vec<Tagged<PointId>>,
    /// The applied torques as their laws gave them, on the body's frame, in
    /// the components of the torque's frame.
    pub applied_torques: Vec<Tagged<FrameId>>,
}

/// The force stage: applied forces, particle and body inertia forces, summed
/// per point and named.
pub(super) fn resultants(
    d: &mut Deriver<'_>,
    model: &Model,
    bodies: &[BodyTerms],
    grouped: &[String],
) -> (Resultants, Vec<ParticleTerms>) {
    let w = d.w;
    let mut resultant: Vec<(PointId, V3)> = Vec::new();
    let add_at = |p: PointId, f: V3, res: &mut Vec<(PointId, V3)>| {
        if let Some(e) = res.iter_mut().find(|(q, _)| *q == p) {
            e.1 = add(&e.1, &f);
        } else {
            res.push((p, f));
        }
    };
    // Forces first (a wrench's force among them), then torques, each in declaration
    // order: a wrench's law runs once, its torque kept for the second pass.
    let mut applied = Vec::new();
    let mut wrench_torques = Vec::new();
    for load in &model.loads {
        let (name, point, frame, comps) = match load {
            Load::Force(f) => {
                d.names.stage = format!("force {}", f.name);
                let owner = owner_at(model, f.point);
                (&f.name, f.point, f.frame, (f.law)(&mut Ctx::new(d, owner)))
            }
            Load::Wrench(w) => {
                d.names.stage = format!("force {}", w.name);
                let owner = owner_at(model, w.point);
                let (force, torque) = (w.law)(&mut Ctx::new(d, owner));
                wrench_torques.push(torque);
                (&w.name, w.point, w.frame, force)
            }
            Load::Torque(_) => continue,
        };
        applied.push((point, frame, comps.clone()));
        let in_w = d.express(&comps, frame, w);
        let named = d.define_v(&format!("F_{name}"), &in_w, Simplify::Full);
        add_at(point, named, &mut resultant);
    }
    let mut torques = Vec::new();
    let mut applied_torques = Vec::new();
    let mut wrench_torques = wrench_torques.into_iter();
    for load in &model.loads {
        let (name, body, frame, comps) = match load {
            Load::Torque(t) => {
                d.names.stage = format!("torque {}", t.name);
                let owner = owner_of(model, t.body);
                (&t.name, t.body, t.frame, (t.law)(&mut Ctx::new(d, owner)))
            }
            Load::Wrench(w) => {
                d.names.stage = format!("torque {}", w.name);
                let torque = wrench_torques.next().expect("one per wrench");
                (&w.name, w.body, w.frame, torque)
            }
            Load::Force(_) => continue,
        };
        applied_torques.push((body, frame, comps.clone()));
        let in_w = d.express(&comps, frame, w);
        let named = d.define_v(&format!("T_{name}"), &in_w, Simplify::Full);
        torques.push((body, named));
    }
    let mut particles = Vec::new();
    for p in &model.particles {
        let v = d.velocity(p.point);
        let partial_v = d.partials(&v, &format!("vr_{}", p.name));
        let accel = d.acceleration(p.point);
        add_at(p.point, scale(&-p.mass.clone(), &accel), &mut resultant);
        particles.push(ParticleTerms {
            point: p.point,
            partial_v,
            mass: p.mass.clone(),
        });
    }
    for (b, mb) in bodies.iter().zip(&model.bodies) {
        if grouped.contains(&mb.name) {
            continue;
        }
        let inertia_force = scale(&int(-1), &mul_v(&b.mt, &b.accel));
        add_at(b.cm, inertia_force, &mut resultant);
    }
    d.names.stage = "resultant forces (applied + inertia, u' = 0)".into();
    let mut forces = Vec::new();
    for (p, f) in &resultant {
        let name = format!("R_{}", d.point_name(*p));
        forces.push((*p, d.define_v(&name, f, Simplify::Full)));
    }
    let res = Resultants {
        forces,
        torques,
        applied,
        applied_torques,
    };
    (res, particles)
}

/// Whose quantities a load at `point` names: the body centred there, else the point.
fn owner_at(model: &Model, point: PointId) -> String {
    model
        .body_at(point)
        .map_or_else(|| model.points[point.0].name.clone(), |b| b.name.clone())
}

/// Whose quantities a torque on the body of `frame` names: the first body of
/// that frame, else the frame.
fn owner_of(model: &Model, frame: FrameId) -> String {
    model
        .bodies
        .iter()
        .find(|b| b.frame == frame)
        .map_or_else(|| model.frames[frame.0].name.clone(), |b| b.name.clone())
}

/// `f_r`: the resultants at their points, the applied torques, the spins'
/// inertia torques and the rigid groups' inertia wrenches (at their root
/// points, the moment on the working frame), by one backward pass
/// ([`generalized_forces`]).
pub(super) fn generalized_forcing(
    d: &mut Deriver<'_>,
    res: &Resultants,
    spins: &[Spin],
    composite: &[Composite],
) -> Vec<Atom> {
    let w = d.w;
    let mut forces = res.forces.clone();
    let mut torques = res.torques.clone();
    for sp in spins {
        torques.push((sp.frame, sp.torque.clone()));
    }
    for g in composite {
        forces.push((g.root, g.force.clone()));
        torques.push((w, g.moment.clone()));
    }
    generalized_forces(d, "fstar", &forces, &torques)
}

/// `f_r` by the pass in own frames ([`generalized_forces_local`]): the applied
/// forces and torques as their laws wrote them, the inertia forces of particles
/// and bodies from the accelerations in the points' home frames
/// ([`LocalAccelerations`]), the inertia torques in each body's axes (where
/// its inertia is the model's constant dyadic), and the rigid groups' wrenches
/// (W components, as the groups give them). `inline_carried`: see
/// [`generalized_forces_local`].
pub(super) fn generalized_forcing_local(
    d: &mut Deriver<'_>,
    model: &Model,
    res: &Resultants,
    composite: &[Composite],
    grouped: &[String],
    inline_carried: bool,
) -> Vec<Atom> {
    let w = d.w;
    let mut acc = LocalAccelerations::default();
    let mut forces = res.applied.clone();
    let mut torques = res.applied_torques.clone();
    for p in &model.particles {
        let a = acc.of(d, p.point);
        forces.push((p.point, home_frame(d, p.point), scale(&-p.mass.clone(), &a)));
    }
    // Bodies in one frame share one inertia torque (summed dyadic).
    let mut spins: Vec<(FrameId, M3)> = Vec::new();
    for mb in &model.bodies {
        if grouped.contains(&mb.name) {
            continue;
        }
        let a = acc.of(d, mb.cm);
        let a = d.express(&a, home_frame(d, mb.cm), mb.frame);
        d.names.stage = "mass and inertia dyadics in the body frames".into();
        let mt = d.dyadic_body(&format!("Mt_{}", mb.name), &mb.translational_mass);
        forces.push((mb.cm, mb.frame, scale(&int(-1), &mul_v(&mt, &a))));
        let inertia = d.dyadic_body(&format!("I_{}", mb.name), &mb.inertia);
        match spins.iter_mut().find(|(f, _)| *f == mb.frame) {
            Some((_, sum)) => {
                *sum = std::array::from_fn(|i| std::array::from_fn(|j| &sum[i][j] + &inertia[i][j]))
            }
            None => spins.push((mb.frame, inertia)),
        }
    }
    for (frame, inertia) in spins {
        let torque = inertia_torque_local(d, frame, &inertia);
        torques.push((frame, frame, torque));
    }
    for g in composite {
        forces.push((g.root, w, g.force.clone()));
        torques.push((w, w, g.moment.clone()));
    }
    generalized_forces_local(d, "fstarl", &forces, &torques, inline_carried)
}

/// `-(I alpha + w x I w)` of a frame in its own axes (`u' = 0`), named.
fn inertia_torque_local(d: &mut Deriver<'_>, frame: FrameId, inertia: &M3) -> V3 {
    let w_f = d.omega_own(frame);
    let alpha = map_v(&w_f, |e| d.names.dt(e));
    let iw = mul_v(inertia, &w_f);
    let torque = sub(&scale(&int(-1), &mul_v(inertia, &alpha)), &cross(&w_f, &iw));
    d.names.stage = "inertia torques (own frames)".into();
    let name = format!("Tstarl_{}", model_frame_name(d, frame));
    d.define_v(&name, &torque, Simplify::Full)
}

fn model_frame_name(d: &Deriver<'_>, frame: FrameId) -> String {
    d.model.frames[frame.0].name.clone()
}

/// `M_rs`: bodies rigid in a frame turning with the working frame contribute
/// their group's block (see [`Composite`]); the others and the particles by
/// their partial velocities, in each body's own frame (see `local`).
#[allow(clippy::needless_range_loop)] // (r, s) and (i, j) are matrix positions
pub(super) fn mass_matrix(
    d: &mut Deriver<'_>,
    model: &Model,
    particles: &[ParticleTerms],
    composite: &[Composite],
) -> Vec<Vec<Atom>> {
    let n = model.speeds.len();
    let in_group = |name: &str| composite.iter().any(|g| g.bodies.iter().any(|b| b == name));
    let mut mass_matrix = vec![vec![zero(); n]; n];
    let mut local = LocalPartials::default();
    let mut own = Vec::new();
    for mb in &model.bodies {
        if in_group(&mb.name) {
            own.push(Default::default());
            continue;
        }
        let pv = local.in_frame(d, mb.cm, mb.frame);
        let pw = partial_omegas(d, mb.frame);
        d.names.stage = "mass and inertia dyadics in the body frames".into();
        let mt = d.dyadic_body(&format!("Mt_{}", mb.name), &mb.translational_mass);
        let inertia = d.dyadic_body(&format!("I_{}", mb.name), &mb.inertia);
        own.push((pv, pw, mt, inertia));
    }
    // A particle's mass is isotropic: any frame will do, so its own.
    let own_particles: Vec<Vec<V3>> = particles.iter().map(|p| local.of(d, p.point).1).collect();
    for r in 0..n {
        for s in r..n {
            let mut m = zero();
            for (k, mb) in model.bodies.iter().enumerate() {
                if in_group(&mb.name) {
                    continue;
                }
                let (pv, pw, mt, inertia) = &own[k];
                m += quadratic(&pv[r], mt, &pv[s]);
                m += quadratic(&pw[r], inertia, &pw[s]);
            }
            for g in composite {
                m += g.m[r][s].clone();
            }
            for (p, pv) in particles.iter().zip(&own_particles) {
                m += &p.mass * &dot(&pv[r], &pv[s]);
            }
            let m = d.names.trig.simplify(&m);
            mass_matrix[r][s] = m.clone();
            mass_matrix[s][r] = m;
        }
    }
    mass_matrix
}

/// `M` by columns: column `s` is the generalized force of the inertia forces a
/// unit `u_s'` causes (`Mt v_k,s` at each centre, `I w_k,s` on each frame),
/// by the backward pass; O(N) per column where the dot products cost O(N^2).
#[allow(clippy::needless_range_loop)] // (r, s) are matrix positions
pub(super) fn mass_matrix_by_columns(
    d: &mut Deriver<'_>,
    model: &Model,
    bodies: &[BodyTerms],
    particles: &[ParticleTerms],
    composite: &[Composite],
) -> Vec<Vec<Atom>> {
    let n = model.speeds.len();
    let in_group = |name: &str| composite.iter().any(|g| g.bodies.iter().any(|b| b == name));
    let nonzero = |v: &V3| v.iter().any(|e| !e.is_zero());
    let mut mass_matrix = vec![vec![zero(); n]; n];
    for s in 0..n {
        let mut forces: Vec<(PointId, V3)> = Vec::new();
        let mut torques: Vec<(FrameId, V3)> = Vec::new();
        for (b, mb) in bodies.iter().zip(&model.bodies) {
            if in_group(&mb.name) {
                continue;
            }
            if nonzero(&b.partial_v[s]) {
                forces.push((b.cm, mul_v(&b.mt, &b.partial_v[s])));
            }
            if nonzero(&b.partial_w[s]) {
                torques.push((mb.frame, mul_v(&b.inertia, &b.partial_w[s])));
            }
        }
        for p in particles {
            if nonzero(&p.partial_v[s]) {
                forces.push((p.point, scale(&p.mass, &p.partial_v[s])));
            }
        }
        let col = generalized_forces(d, &format!("m{}", s + 1), &forces, &torques);
        for r in 0..=s {
            let mut m = col[r].clone();
            for g in composite {
                m += g.m[r][s].clone();
            }
            let m = d.names.trig.simplify(&m);
            mass_matrix[r][s] = m.clone();
            mass_matrix[s][r] = m;
        }
    }
    mass_matrix
}
