//! Kane's equations assembled: resultant forces per point (applied forces and
//! inertia forces with `u' = 0`), `f_r = sum R . v_r + sum T* . w_r`, and `M`
//! from the partial velocities (MODEL.md section 8).

use super::bodies::{BodyTerms, Spin};
use super::composite::Composite;
use super::deriver::{Ctx, Deriver};
use crate::expr::{int, zero};
use crate::model::{Model, PointId};
use crate::names::Simplify;
use crate::vector::{V3, add, dot, mul_v, scale};
use std::collections::HashMap;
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
    /// Applied torques (named, W components) with the partial angular
    /// velocities of the body each acts on.
    pub torques: Vec<(V3, Vec<V3>)>,
    /// Partial velocities of every point in `forces`.
    pub partials: HashMap<PointId, Vec<V3>>,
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
        let partial_w = match bodies.iter().find(|b| b.frame == t.body) {
            Some(b) => b.partial_w.clone(),
            None => {
                let w_f = d.omega[t.body.0].clone();
                let w_w = d.express(&w_f, t.body, w);
                let label = format!("wr_{}", d.model.frames[t.body.0].name);
                d.partials(&w_w, &label)
            }
        };
        torques.push((named, partial_w));
    }
    let mut particles = Vec::new();
    for p in &model.particles {
        let v = d.velocity(p.point);
        let partial_v = d.partials(&v, &format!("vr_{}", p.name));
        d.names.stage = "accelerations (u' = 0)".into();
        let a = d.rate_in_root(&v);
        let accel = d.define_v(&format!("a_{}", p.name), &a, Simplify::Full);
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
    let mut partials: HashMap<PointId, Vec<V3>> = HashMap::new();
    for b in bodies {
        partials.insert(b.cm, b.partial_v.clone());
    }
    for pt in &particles {
        partials.insert(pt.point, pt.partial_v.clone());
    }
    for (p, _) in &forces {
        if !partials.contains_key(p) {
            let v = d.velocity(*p);
            let pv = d.partials(&v, &format!("vr_{}", d.point_name(*p)));
            partials.insert(*p, pv);
        }
    }
    (
        Resultants {
            forces,
            torques,
            partials,
        },
        particles,
    )
}

/// `f_r = sum_points R . v_r + sum_torques T . w_r + sum_spins T* . w_r
/// + sum_groups (F* . v0_r + M* . w0_r)`.
pub(super) fn generalized_forcing(
    d: &mut Deriver<'_>,
    n: usize,
    res: &Resultants,
    spins: &[Spin],
    composite: &[Composite],
) -> Vec<Atom> {
    (0..n)
        .map(|r| {
            let mut fr = zero();
            for (p, f) in &res.forces {
                fr += dot(f, &res.partials[p][r]);
            }
            for (t, partial_w) in &res.torques {
                fr += dot(t, &partial_w[r]);
            }
            for sp in spins {
                fr += dot(&sp.torque, &sp.partial_w[r]);
            }
            for g in composite {
                fr += dot(&g.force, &g.v0[r]) + dot(&g.moment, &g.w0[r]);
            }
            d.names.trig.simplify(&fr)
        })
        .collect()
}

/// `M_rs`: bodies rigid in a frame turning with the working frame contribute
/// their group's block (see [`Composite`]); the others and the particles by
/// their partial velocities.
#[allow(clippy::needless_range_loop)] // (r, s) and (i, j) are matrix positions
pub(super) fn mass_matrix(
    d: &mut Deriver<'_>,
    model: &Model,
    bodies: &[BodyTerms],
    particles: &[ParticleTerms],
    composite: &[Composite],
) -> Vec<Vec<Atom>> {
    let n = model.speeds.len();
    let in_group = |name: &str| composite.iter().any(|g| g.bodies.iter().any(|b| b == name));
    let mut mass_matrix = vec![vec![zero(); n]; n];
    for r in 0..n {
        for s in r..n {
            let mut m = zero();
            for (b, mb) in bodies.iter().zip(&model.bodies) {
                if in_group(&mb.name) {
                    continue;
                }
                m += dot(&b.partial_v[r], &mul_v(&b.mt, &b.partial_v[s]));
                m += dot(&b.partial_w[r], &mul_v(&b.inertia, &b.partial_w[s]));
            }
            for g in composite {
                m += g.m[r][s].clone();
            }
            for p in particles {
                m += &p.mass * &dot(&p.partial_v[r], &p.partial_v[s]);
            }
            let m = d.names.trig.simplify(&m);
            mass_matrix[r][s] = m.clone();
            mass_matrix[s][r] = m;
        }
    }
    mass_matrix
}
