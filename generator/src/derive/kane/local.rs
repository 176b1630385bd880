//! Partial velocities in each body's own frame, for the mass matrix.
//!
//! `M_rs = sum_k v_k,r . Mt_k v_k,s + w_k,r . I_k w_k,s` is frame-independent,
//! so it is taken where it is cheapest: in the body's own axes, where `Mt_k`
//! and `I_k` are the constant dyadics of the model (no rotation of a dyadic
//! at all) and the partial velocities are carried down the chain by the
//! relative DCMs, one joint angle each: `v_P,r = C_FG v_O,r + w_F,r x d +
//! d(d')/du_r` for `P = O + d` (`d` in `F`, `v_O` in `G`). Products of sines
//! and cosines of single joint angles are what the trigonometric reduction
//! folds (|v|^2 of a link: `l1^2 + l1 l2 cos q2 + l2^2/4`), which it cannot
//! do with the absolute angles of the working frame.

use super::deriver::Deriver;
use crate::algebra::expr::{int, name_of, sym, zero};
use crate::algebra::vector::{V3, add, cross, map_v, mul_v, scale, v_zero};
use crate::derive::names::{Names, Simplify};
use crate::front::{FrameId, PointDef, PointId};
use std::collections::HashMap;
use symbolica::prelude::*;

/// Partial velocities of points in the frame of each point's offset.
#[derive(Default)]
pub(super) struct LocalPartials {
    cache: HashMap<PointId, (FrameId, Vec<V3>)>,
}

impl LocalPartials {
    /// `(F, [v_p,r in F])`: the partial velocities of `p`, one per speed, in the
    /// frame `F` its offset is written in (a root point: its velocity's frame).
    pub(super) fn of(&mut self, d: &mut Deriver<'_>, p: PointId) -> (FrameId, Vec<V3>) {
        if let Some(v) = self.cache.get(&p) {
            return v.clone();
        }
        let speeds: Vec<Symbol> = d.model.speeds.iter().map(|s| sym(s)).collect();
        let out = match d.model.points[p.0].def.clone() {
            PointDef::Fixed => (d.model.root(), vec![v_zero(); speeds.len()]),
            PointDef::Speeds { frame, velocity } => {
                let pv = speeds
                    .iter()
                    .map(|&u| map_v(&velocity, |e| d.names.d(e, u)))
                    .collect();
                (frame, pv)
            }
            PointDef::Offset {
                parent,
                frame,
                offset,
            } => {
                let (g, pv_o) = self.of(d, parent);
                let c = d.dcm(frame, g);
                let w_f = d.omega[frame.0].clone();
                let rel1 = map_v(&offset, |e| d.names.dt(e));
                let name = d.point_name(p);
                d.names.stage = "partial velocities (own frames)".into();
                let pv = speeds
                    .iter()
                    .zip(&pv_o)
                    .map(|(&u, v_o)| {
                        let w_r = map_v(&w_f, |e| d.names.d(e, u));
                        let rel_r = map_v(&rel1, |e| d.names.d(e, u));
                        let v = add(&add(&mul_v(&c, v_o), &cross(&w_r, &offset)), &rel_r);
                        d.define_v(&format!("vl_{name}_{}", name_of(u)), &v, Simplify::Full)
                    })
                    .collect();
                (frame, pv)
            }
        };
        self.cache.insert(p, out.clone());
        out
    }

    /// The partial velocities of `p` in `frame` (rotated there when they are
    /// known in another frame).
    pub(super) fn in_frame(&mut self, d: &mut Deriver<'_>, p: PointId, frame: FrameId) -> Vec<V3> {
        let (f, pv) = self.of(d, p);
        if f == frame {
            return pv;
        }
        pv.iter().map(|v| d.express(v, f, frame)).collect()
    }
}

/// The partial angular velocities of `frame`, in its own axes.
pub(super) fn partial_omegas(d: &mut Deriver<'_>, frame: FrameId) -> Vec<V3> {
    let speeds: Vec<Symbol> = d.model.speeds.iter().map(|s| sym(s)).collect();
    let w = d.omega[frame.0].clone();
    speeds
        .iter()
        .map(|&u| map_v(&w, |e| d.names.d(e, u)))
        .collect()
}

/// `a . D b` for a symmetric dyadic `D` given in full, skipping zeros.
pub(super) fn quadratic(a: &V3, dy: &[[Atom; 3]; 3], b: &V3) -> Atom {
    let mut out = zero();
    for i in 0..3 {
        if a[i].is_zero() {
            continue;
        }
        for j in 0..3 {
            if !b[j].is_zero() && !dy[i][j].is_zero() {
                out += &a[i] * &dy[i][j] * &b[j];
            }
        }
    }
    out
}

/// `e` with every name substituted and reduced, when that stays within
/// `max_terms` terms at every step (`None` otherwise): small mass-matrix
/// entries of a chain fold to their closed form this way (the sines and
/// cosines of the joint angles reduce once the names no longer hide them),
/// while a long chain's entries, which would grow without bound, stay in names.
pub(super) fn flat_if_small(names: &Names, e: &Atom, max_terms: usize) -> Option<Atom> {
    let mut out = e.clone();
    loop {
        let named: Vec<Symbol> = crate::algebra::expr::symbols_of(&out)
            .into_iter()
            .filter(|s| names.get(*s).is_some())
            .collect();
        if named.is_empty() {
            return Some(out);
        }
        for s in named {
            let def = names.get(s).expect("a name").def.clone();
            out = out.replace(Atom::var(s)).with(def);
        }
        out = names.trig.simplify(&out);
        let terms = match out.as_view() {
            AtomView::Add(a) => a.get_nargs(),
            _ => 1,
        };
        if terms > max_terms {
            return None;
        }
    }
}

/// The frame a point's motion is naturally written in: its offset's frame, the
/// frame of its velocity for a point moved by speeds, the root for a fixed one.
pub(super) fn home_frame(d: &Deriver<'_>, p: PointId) -> FrameId {
    match &d.model.points[p.0].def {
        PointDef::Offset { frame, .. } | PointDef::Speeds { frame, .. } => *frame,
        PointDef::Fixed => d.model.root(),
    }
}

/// Accelerations (`u' = 0`) of points in their [`home_frame`]s, by transport
/// along the offsets with the relative DCMs: `a_P = C_FG a_O + alpha_F x d +
/// w_F x (w_F x d) + 2 w_F x d' + d''` with `d` and `w_F` in `F` (as the model
/// writes them) and `a_O` in `G`. The products of sines and cosines are then of
/// single joint angles, as in recursive Newton-Euler, not of absolute angles.
#[derive(Default)]
pub(super) struct LocalAccelerations {
    cache: HashMap<PointId, V3>,
}

impl LocalAccelerations {
    /// The acceleration of `p` in its home frame (named).
    pub(super) fn of(&mut self, d: &mut Deriver<'_>, p: PointId) -> V3 {
        if let Some(a) = self.cache.get(&p) {
            return a.clone();
        }
        let a = match d.model.points[p.0].def.clone() {
            PointDef::Fixed => v_zero(),
            PointDef::Speeds { frame, velocity } => {
                // (d/dt)_N v = (d/dt)_G v + w_G x v, in G components.
                let w_g = d.omega_own(frame);
                let rate = map_v(&velocity, |e| d.names.dt(e));
                add(&rate, &cross(&w_g, &velocity))
            }
            PointDef::Offset {
                parent,
                frame,
                offset,
            } => {
                let a_o = self.of(d, parent);
                let g = home_frame(d, parent);
                let a_o = d.express(&a_o, g, frame);
                let w_f = d.omega_own(frame);
                d.names.stage = "accelerations in own frames (u' = 0)".into();
                // In F's own components (d/dt)_N w_F = (d/dt)_F w_F.
                let alpha = map_v(&w_f, |e| d.names.dt(e));
                let fname = d.model.frames[frame.0].name.clone();
                let alpha = d.define_v(&format!("alphal_{fname}"), &alpha, Simplify::Full);
                let name = d.point_name(p);
                let wd = d.define_v_sums(&format!("wxdl_{name}"), &cross(&w_f, &offset));
                let rel1 = map_v(&offset, |e| d.names.dt(e));
                let rel2 = map_v(&rel1, |e| d.names.dt(e));
                let mut a = add(&a_o, &cross(&alpha, &offset));
                a = add(&a, &cross(&w_f, &wd));
                a = add(&a, &scale(&int(2), &cross(&w_f, &rel1)));
                add(&a, &rel2)
            }
        };
        d.names.stage = "accelerations in own frames (u' = 0)".into();
        let a = d.define_v_sums(&format!("al_{}", d.point_name(p)), &a);
        self.cache.insert(p, a.clone());
        a
    }
}
