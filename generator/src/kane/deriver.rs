//! The derivation's working state: DCMs between any two frames (through the
//! chain, every composed entry named), positions and velocities of points,
//! partial velocities, and the [`ForceContext`] force laws see.

use super::frames::FrameKinematics;
use crate::expr::{name_of, sym};
use crate::model::{ForceContext, FrameId, Model, PointDef, PointId};
use crate::names::{Names, Simplify};
use crate::vector::{
    M3, V3, add, cross, m_identity, map_m, map_v, mul_m, mul_v, transpose, v_zero,
};
use std::collections::HashMap;
use symbolica::prelude::*;

/// Axis names, for naming vector components.
pub(super) const AXES: [&str; 3] = ["x", "y", "z"];

/// The derivation in progress: the model, its names, and caches of DCMs,
/// positions and velocities.
pub(super) struct Deriver<'m> {
    pub(super) model: &'m Model,
    pub(super) names: Names,
    /// `F[C]parent` as used in the equations (attitude frames: symbols).
    to_parent: Vec<M3>,
    /// `w_F/root` in F-components (explicit).
    pub(super) omega: Vec<V3>,
    dcm_cache: HashMap<(FrameId, FrameId), M3>,
    chain_cache: HashMap<(FrameId, FrameId), M3>,
    /// Per point: velocity in W (names).
    velocity: HashMap<PointId, V3>,
    /// Per point: position from its root point, W-components (names).
    position: HashMap<PointId, V3>,
    pub(super) w: FrameId,
}

impl<'m> Deriver<'m> {
    /// Start the derivation of `model` once its frames are known.
    pub(super) fn new(model: &'m Model, names: Names, frames: FrameKinematics) -> Deriver<'m> {
        Deriver {
            model,
            names,
            to_parent: frames.to_parent,
            omega: frames.omega,
            dcm_cache: HashMap::new(),
            chain_cache: HashMap::new(),
            velocity: HashMap::new(),
            position: HashMap::new(),
            w: model.working_frame,
        }
    }

    pub(super) fn ancestors(&self, f: FrameId) -> Vec<FrameId> {
        let mut v = vec![f];
        let mut cur = f;
        while let Some(p) = self.model.frames[cur.0].parent {
            v.push(p);
            cur = p;
        }
        v
    }

    /// `F[C]A` for an ancestor `A` of `F`: `F[C]P P[C]A`, every composed entry
    /// named, so a chain of n rotations costs n small products rather than
    /// one product whose expanded form doubles with every rotation.
    pub(super) fn chain(&mut self, f: FrameId, a: FrameId) -> M3 {
        if f == a {
            return m_identity();
        }
        if let Some(m) = self.chain_cache.get(&(f, a)) {
            return m.clone();
        }
        let p = self.model.frames[f.0]
            .parent
            .expect("a is an ancestor of f");
        let up = self.chain(p, a);
        let m = mul_m(&self.to_parent[f.0].clone(), &up);
        let name = format!(
            "C_{}_{}",
            self.model.frames[f.0].name, self.model.frames[a.0].name
        );
        let prev = std::mem::replace(&mut self.names.stage, "frames".into());
        let mut out: M3 = std::array::from_fn(|_| v_zero());
        for i in 0..3 {
            for j in 0..3 {
                // Short entries stay explicit: trigonometric simplification can
                // still see through them (e.g. c^2 + s^2 in a mass matrix).
                let e = self.names.trig.simplify(&m[i][j]);
                let terms = match e.as_view() {
                    AtomView::Add(a) => a.get_nargs(),
                    _ => 1,
                };
                out[i][j] = if terms <= 2 {
                    e
                } else {
                    self.names
                        .define(&format!("{name}_{}{}", i + 1, j + 1), &e, Simplify::Full)
                };
            }
        }
        self.names.stage = prev;
        self.chain_cache.insert((f, a), out.clone());
        out
    }

    /// `to[C]from`, through the lowest common ancestor, simplified.
    pub(super) fn dcm(&mut self, to: FrameId, from: FrameId) -> M3 {
        if to == from {
            return m_identity();
        }
        if let Some(m) = self.dcm_cache.get(&(to, from)) {
            return m.clone();
        }
        let up_to = self.ancestors(to);
        let up_from = self.ancestors(from);
        let lca = *up_to
            .iter()
            .find(|f| up_from.contains(f))
            .expect("one root");
        let to_lca = self.chain(to, lca);
        let from_lca = self.chain(from, lca);
        let m = mul_m(&to_lca, &transpose(&from_lca));
        let m = map_m(&m, |e| self.names.trig.simplify(e));
        self.dcm_cache.insert((to, from), m.clone());
        m
    }

    pub(super) fn express(&mut self, v: &V3, from: FrameId, to: FrameId) -> V3 {
        let c = self.dcm(to, from);
        map_v(&mul_v(&c, v), |e| self.names.trig.simplify(e))
    }

    /// `express`, going through the working frame with a name there: one
    /// rotation by the (symbolic) attitude instead of one per target frame.
    pub(super) fn express_via_w(&mut self, v: &V3, from: FrameId, to: FrameId) -> V3 {
        let w = self.w;
        if from == w || to == w || from == to {
            return self.express(v, from, to);
        }
        let in_w = self.express(v, from, w);
        let name = format!("{}_in_{}", "vec", self.model.frames[w.0].name);
        let in_w = self.define_v(&name, &in_w, Simplify::Full);
        self.express(&in_w, w, to)
    }

    pub(super) fn define_v(&mut self, name: &str, v: &V3, how: Simplify) -> V3 {
        let mut out = v_zero();
        for i in 0..3 {
            out[i] = self
                .names
                .define(&format!("{name}_{}", AXES[i]), &v[i], how);
        }
        out
    }

    pub(super) fn point_name(&self, p: PointId) -> String {
        self.model.points[p.0].name.clone()
    }

    /// Position of `p` from its root point, in W (named).
    pub(super) fn position(&mut self, p: PointId) -> V3 {
        if let Some(r) = self.position.get(&p) {
            return r.clone();
        }
        let r = match &self.model.points[p.0].def {
            PointDef::Fixed | PointDef::Speeds { .. } => v_zero(),
            PointDef::Offset {
                parent,
                frame,
                offset,
            } => {
                let (parent, frame, offset) = (*parent, *frame, offset.clone());
                let base = self.position(parent);
                let off = self.express(&offset, frame, self.w);
                let name = format!("r_{}", self.point_name(p));
                self.names.stage = "positions".into();
                self.define_v(&name, &add(&base, &off), Simplify::Full)
            }
        };
        self.position.insert(p, r.clone());
        r
    }

    pub(super) fn root_point(&self, mut p: PointId) -> PointId {
        while let PointDef::Offset { parent, .. } = &self.model.points[p.0].def {
            p = *parent;
        }
        p
    }

    /// Velocity of `p` in the root frame, W-components (named).
    pub(super) fn velocity(&mut self, p: PointId) -> V3 {
        if let Some(v) = self.velocity.get(&p) {
            return v.clone();
        }
        let root = self.root_point(p);
        let v_root = match &self.model.points[root.0].def {
            PointDef::Speeds { frame, velocity } => {
                let (frame, velocity) = (*frame, velocity.clone());
                self.express(&velocity, frame, self.w)
            }
            _ => v_zero(),
        };
        let v = if root == p {
            v_root
        } else {
            let r = self.position(p);
            self.names.stage = "position rates".into();
            let r_dt = map_v(&r, |e| self.names.dt(e));
            let w_w = self.omega[self.w.0].clone();
            let v = add(&add(&v_root, &cross(&w_w, &r)), &r_dt);
            self.names.stage = "velocities".into();
            let name = format!("v_{}", self.point_name(p));
            self.define_v(&name, &v, Simplify::Full)
        };
        self.velocity.insert(p, v.clone());
        v
    }

    /// Partial velocities `dv/du_r` (named), one vector per speed.
    pub(super) fn partials(&mut self, v: &V3, what: &str) -> Vec<V3> {
        self.names.stage = "partial velocities".into();
        let speeds: Vec<Symbol> = self.model.speeds.iter().map(|s| sym(s)).collect();
        speeds
            .iter()
            .map(|&u| {
                let d = map_v(v, |e| self.names.d(e, u));
                self.define_v(&format!("{what}_{}", name_of(u)), &d, Simplify::Full)
            })
            .collect()
    }

    /// Acceleration-like rate `d/dt|_root x` of a W-vector, with `u' = 0`.
    pub(super) fn rate_in_root(&mut self, x: &V3) -> V3 {
        let w_w = self.omega[self.w.0].clone();
        let x_dt = map_v(x, |e| self.names.dt(e));
        add(&x_dt, &cross(&w_w, x))
    }

    /// `Mt` or `I` of a body, written in W (named, symmetric).
    pub(super) fn dyadic_in_w(&mut self, name: &str, d: &M3, frame: FrameId) -> M3 {
        // Name the body-frame entries first, so the rotation works on symbols
        // (a parameter formula is computed once, not once per rotated entry).
        let mut body: M3 = std::array::from_fn(|_| v_zero());
        for i in 0..3 {
            for j in i..3 {
                let e = self.names.define(
                    &format!("{name}_body_{}{}", AXES[i], AXES[j]),
                    &d[i][j],
                    Simplify::Full,
                );
                body[i][j] = e.clone();
                body[j][i] = e;
            }
        }
        let c = self.dcm(self.w, frame);
        let m = mul_m(&mul_m(&c, &body), &transpose(&c));
        let mut out: M3 = std::array::from_fn(|_| v_zero());
        for i in 0..3 {
            for j in i..3 {
                let e = self.names.define(
                    &format!("{name}_{}{}", AXES[i], AXES[j]),
                    &m[i][j],
                    Simplify::Full,
                );
                out[i][j] = e.clone();
                out[j][i] = e;
            }
        }
        out
    }
}

/// The force laws' view of the derivation.
pub(super) struct Ctx<'a, 'm>(pub(super) &'a mut Deriver<'m>);

impl ForceContext for Ctx<'_, '_> {
    fn velocity(&mut self, point: PointId, frame: FrameId) -> V3 {
        let v = self.0.velocity(point);
        let w = self.0.w;
        self.0.express(&v, w, frame)
    }
    fn express(&mut self, v: &V3, from: FrameId, to: FrameId) -> V3 {
        self.0.express_via_w(v, from, to)
    }
    fn vector_in(&mut self, name: &str, v: &V3, from: FrameId, to: FrameId) -> V3 {
        let e = self.0.express_via_w(v, from, to);
        self.0.define_v(name, &e, Simplify::Full)
    }
    fn simplify(&mut self, e: &Atom) -> Atom {
        self.0.names.trig.simplify(e)
    }
    fn define(&mut self, name: &str, value: Atom) -> Atom {
        self.0.names.define(name, &value, Simplify::AsWritten)
    }
    fn angular_velocity(&mut self, frame: FrameId, components: FrameId) -> V3 {
        let w = self.0.omega[frame.0].clone();
        self.0.express(&w, frame, components)
    }
}
