//! Generalized forces by one backward pass over the point and frame trees:
//! the recursive Newton-Euler idea inside Kane's method.
//!
//! `f_r = sum_P R_P . v_P,r + sum_F T_F . w_F,r` taken term by term costs a dot
//! product per force and speed, and for a chain every point sees every speed
//! above it: O(N^2). A force at `P = O + d` (`d` fixed in `F` up to its own
//! rates) acts as the same force at `O` plus the moment `d x R` on `F`, since
//! `v_P,r = v_O,r + w_F,r x d + (d/dt)_F d,r`; a moment on `F` acts on `F`'s
//! parent plus `T . (w_F,r - w_parent,r)`. Passed down the trees, each speed
//! meets only what has accumulated where it enters: O(N).

use super::deriver::Deriver;
use super::local::home_frame;
use crate::algebra::expr::{sym, zero};
use crate::algebra::vector::{V3, add, cross, dot, map_v, sub, v_zero};
use crate::derive::names::Simplify;
use crate::front::{FrameId, PointDef, PointId};
use symbolica::prelude::*;

fn accumulate(slot: &mut Option<V3>, v: &V3) {
    *slot = Some(match slot.take() {
        Some(a) => add(&a, v),
        None => v.clone(),
    });
}

/// The generalized forces of `forces` (at points, W components) and `torques`
/// (on frames, W components), one per speed; accumulated forces and moments are
/// named `<label>_F_<point>`, `<label>_M_<frame>`.
pub(super) fn generalized_forces(
    d: &mut Deriver<'_>,
    label: &str,
    forces: &[(PointId, V3)],
    torques: &[(FrameId, V3)],
) -> Vec<Atom> {
    let model = d.model;
    let speeds: Vec<Symbol> = model.speeds.iter().map(|s| sym(s)).collect();
    let mut out = vec![zero(); speeds.len()];
    let mut at_point: Vec<Option<V3>> = vec![None; model.points.len()];
    let mut on_frame: Vec<Option<V3>> = vec![None; model.frames.len()];
    for (p, f) in forces {
        accumulate(&mut at_point[p.0], f);
    }
    for (fr, t) in torques {
        accumulate(&mut on_frame[fr.0], t);
    }
    // Points are defined after the points they are measured from, frames after
    // their parents: reverse order visits every child before its parent.
    for i in (0..model.points.len()).rev() {
        let Some(r) = at_point[i].take() else {
            continue;
        };
        let p = PointId(i);
        d.names.stage = format!("{label}: forces passed down the points");
        let r = d.define_v(
            &format!("{label}_F_{}", d.point_name(p)),
            &r,
            Simplify::Full,
        );
        match &model.points[i].def {
            PointDef::Offset { .. } => {
                let o = d.offset(p);
                for (k, &u) in speeds.iter().enumerate() {
                    let dr = map_v(&o.rel1, |e| d.names.d(e, u));
                    out[k] += dot(&r, &dr);
                }
                accumulate(&mut on_frame[o.frame.0], &cross(&o.d, &r));
                accumulate(&mut at_point[o.parent.0], &r);
            }
            PointDef::Speeds { .. } => {
                let v = d.velocity(p);
                for (k, &u) in speeds.iter().enumerate() {
                    let dv = map_v(&v, |e| d.names.d(e, u));
                    out[k] += dot(&r, &dv);
                }
            }
            PointDef::Fixed => {}
        }
    }
    for i in (0..model.frames.len()).rev() {
        let Some(m) = on_frame[i].take() else {
            continue;
        };
        let f = FrameId(i);
        d.names.stage = format!("{label}: moments passed down the frames");
        let m = d.define_v(
            &format!("{label}_M_{}", model.frames[i].name),
            &m,
            Simplify::Full,
        );
        let parent = model.frames[i].parent;
        let w_f = d.omega_in_w(f);
        let w_p = match parent {
            Some(pf) => d.omega_in_w(pf),
            None => v_zero(),
        };
        let rel = sub(&w_f, &w_p);
        for (k, &u) in speeds.iter().enumerate() {
            let dw = map_v(&rel, |e| d.names.d(e, u));
            out[k] += dot(&m, &dw);
        }
        if let Some(pf) = parent {
            accumulate(&mut on_frame[pf.0], &m);
        }
    }
    out.iter().map(|e| d.names.trig.simplify(e)).collect()
}

/// A force or moment with the frame its components are written in.
pub(super) type Tagged<T> = (T, FrameId, V3);

/// Forces at one point, summed per frame of their components.
type Groups = Vec<(FrameId, V3)>;

fn add_to_group(groups: &mut Groups, frame: FrameId, v: &V3) {
    match groups.iter_mut().find(|(f, _)| *f == frame) {
        Some((_, a)) => *a = add(a, v),
        None => groups.push((frame, v.clone())),
    }
}

/// [`generalized_forces`] in the model's own axes. Forces at a point are
/// summed per frame of their components: those in the point's
/// [`home_frame`] (inertia forces, transported by the relative DCM of one
/// joint to the parent's home frame), and those in another frame (gravity in
/// the root, written once and passed down the points unrotated, expressed into
/// a point's frame only for the moment `d x R` there). Moments are kept in
/// each frame's own axes and move to the parent frame by the relative DCM.
/// Offsets, offset rates and relative angular velocities are then met in the
/// components the model writes them in: for a chain, products of single joint
/// angles (which fold, `cos q2`) rather than of absolute angles
/// (`c12 c1 + s12 s1`, which do not). Accumulated quantities are named
/// `<label>_Fl_<point>[_<frame>]`, `<label>_Ml_<frame>`; with `inline_carried`
/// the sums carried unrotated (gravity) stay written out instead, so that the
/// moments they make at consecutive points of one frame combine into one
/// product (a short chain: fewer operations; a long one: more).
pub(super) fn generalized_forces_local(
    d: &mut Deriver<'_>,
    label: &str,
    forces: &[Tagged<PointId>],
    torques: &[Tagged<FrameId>],
    inline_carried: bool,
) -> Vec<Atom> {
    let model = d.model;
    let speeds: Vec<Symbol> = model.speeds.iter().map(|s| sym(s)).collect();
    let mut out = vec![zero(); speeds.len()];
    let mut at_point: Vec<Groups> = vec![Vec::new(); model.points.len()];
    let mut on_frame: Vec<Option<V3>> = vec![None; model.frames.len()];
    for (p, fr, f) in forces {
        add_to_group(&mut at_point[p.0], *fr, f);
    }
    for (body, fr, t) in torques {
        let t = d.express(t, *fr, *body);
        accumulate(&mut on_frame[body.0], &t);
    }
    for i in (0..model.points.len()).rev() {
        let groups = std::mem::take(&mut at_point[i]);
        if groups.is_empty() {
            continue;
        }
        let p = PointId(i);
        let home = home_frame(d, p);
        d.names.stage = format!("{label}: forces passed down the points (own frames)");
        let groups: Groups = groups
            .into_iter()
            .map(|(fr, r)| {
                let mut name = format!("{label}_Fl_{}", d.point_name(p));
                if fr != home {
                    name = format!("{name}_{}", model.frames[fr.0].name);
                }
                if fr != home && inline_carried {
                    return (fr, map_v(&r, |e| d.names.trig.simplify(e)));
                }
                (fr, d.define_v_sums(&name, &r))
            })
            .collect();
        match model.points[i].def.clone() {
            PointDef::Offset {
                parent,
                frame,
                offset,
            } => {
                let rel1 = map_v(&offset, |e| d.names.dt(e));
                let rates: Vec<V3> = speeds
                    .iter()
                    .map(|&u| map_v(&rel1, |e| d.names.d(e, u)))
                    .collect();
                let to = home_frame(d, parent);
                for (fr, r) in &groups {
                    let r_here = d.express(r, *fr, frame);
                    for (k, dr) in rates.iter().enumerate() {
                        out[k] += dot(&r_here, dr);
                    }
                    accumulate(&mut on_frame[frame.0], &cross(&offset, &r_here));
                    if *fr == frame {
                        let r_parent = d.express(r, frame, to);
                        add_to_group(&mut at_point[parent.0], to, &r_parent);
                    } else {
                        add_to_group(&mut at_point[parent.0], *fr, r);
                    }
                }
            }
            PointDef::Speeds { frame, velocity } => {
                for (fr, r) in &groups {
                    let r_here = d.express(r, *fr, frame);
                    for (k, &u) in speeds.iter().enumerate() {
                        let dv = map_v(&velocity, |e| d.names.d(e, u));
                        out[k] += dot(&r_here, &dv);
                    }
                }
            }
            PointDef::Fixed => {}
        }
    }
    for i in (0..model.frames.len()).rev() {
        let Some(m) = on_frame[i].take() else {
            continue;
        };
        let f = FrameId(i);
        let Some(parent) = model.frames[i].parent else {
            continue; // the root does not turn
        };
        d.names.stage = format!("{label}: moments passed down the frames (own frames)");
        let m = d.define_v(
            &format!("{label}_Ml_{}", model.frames[i].name),
            &m,
            Simplify::Full,
        );
        // w_F/parent in F: w_F minus the parent's angular velocity carried over.
        let w_p = d.omega[parent.0].clone();
        let w_p = d.express(&w_p, parent, f);
        let rel = map_v(&sub(&d.omega[i].clone(), &w_p), |e| {
            d.names.trig.simplify(e)
        });
        for (k, &u) in speeds.iter().enumerate() {
            let dw = map_v(&rel, |e| d.names.d(e, u));
            out[k] += dot(&m, &dw);
        }
        let m_parent = d.express(&m, f, parent);
        accumulate(&mut on_frame[parent.0], &m_parent);
    }
    out.iter().map(|e| d.names.trig.simplify(e)).collect()
}
