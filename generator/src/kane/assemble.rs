//! Kane's equations assembled: resultant forces per point (applied forces and
//! inertia forces with `u' = 0`), `f_r = sum R . v_r + sum T* . w_r` by the
//! backward pass, and `M` by dot products of partial velocities or by columns
//! (docs/model.md section 8).

use super::bodies::{BodyTerms, Spin};
use super::composite::Composite;
use super::deriver::{Ctx, Deriver};
use super::generalized::generalized_forces;
use super::local::{LocalPartials, partial_omegas, quadratic};
use crate::expr::{int, zero};
use crate::model::{FrameId, Model, PointId};
use crate::names::Simplify;
use crate::vector::{V3, add, dot, mul_v, scale};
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
    for f in &model.forces {
        d.names.stage = format!("force {}", f.name);
        let comps = (f.law)(&mut Ctx(d));
        let in_w = d.express(&comps, f.frame, w);
        let named = d.define_v(&format!("F_{}", f.name), &in_w, Simplify::Full);
        add_at(f.point, named, &mut resultant);
    }
    let mut torques = Vec::new();
    for t in &model.torques {
        d.names.stage = format!("torque {}", t.name);
        let comps = (t.law)(&mut Ctx(d));
        let in_w = d.express(&comps, t.frame, w);
        let named = d.define_v(&format!("T_{}", t.name), &in_w, Simplify::Full);
        torques.push((t.body, named));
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
    (Resultants { forces, torques }, particles)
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
