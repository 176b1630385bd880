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
use crate::expr::{sym, zero};
use crate::model::{FrameId, PointDef, PointId};
use crate::names::Simplify;
use crate::vector::{V3, add, cross, dot, map_v, sub, v_zero};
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
