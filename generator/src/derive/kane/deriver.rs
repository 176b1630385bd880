//! The derivation's working state: DCMs between any two frames (through the
//! chain, every composed entry named), positions and velocities of points,
//! partial velocities, and the [`ForceContext`] load laws see.

use super::Trig;
use super::frames::FrameKinematics;
use crate::algebra::expr::{int, name_of, sym, symbols_of, var, zero};
use crate::algebra::vector::{
    M3, V3, add, cross, m_identity, map_m, map_v, mul_m, mul_v, scale, transpose, unit, v_zero,
};
use crate::derive::names::{Names, Simplify};
use crate::front::frames::{elementary, trig_names};
use crate::front::quadrature::Rule;
use crate::front::{Angle, ForceContext, FrameId, Model, PointDef, PointId, Section, SymbolKinds};
use std::collections::HashMap;
use symbolica::prelude::*;

/// Axis names, for naming vector components.
pub(super) const AXES: [&str; 3] = ["x", "y", "z"];

/// The derivation in progress: the model, its names, and caches of DCMs,
/// positions and velocities.
pub(super) struct Deriver<'m> {
    pub(super) model: &'m Model,
    /// What each of the model's symbols is.
    pub(super) kinds: SymbolKinds,
    pub(super) names: Names,
    /// `F[C]parent` as used in the equations (attitude frames: symbols).
    to_parent: Vec<M3>,
    /// `w_F/root` in F-components (explicit).
    pub(super) omega: Vec<V3>,
    dcm_cache: HashMap<(FrameId, FrameId), M3>,
    chain_cache: HashMap<(FrameId, FrameId), M3>,
    /// `F[C]A` as one elementary rotation `(axis, angles summed)`, when it is one.
    chain_angle: HashMap<(FrameId, FrameId), (usize, Vec<String>)>,
    /// The derived angles (sums along a chain) met so far, with their symbols.
    pub(super) derived_trig: Vec<Trig>,
    /// Per point: velocity in W (names).
    velocity: HashMap<PointId, V3>,
    /// Per point: acceleration (u' = 0) in W (names).
    acceleration: HashMap<PointId, V3>,
    /// Per point: position from its root point, W-components (names).
    position: HashMap<PointId, V3>,
    pub(super) w: FrameId,
    /// What a load law asked that the model cannot give (reported by `derive`).
    pub(super) problems: Vec<String>,
}

impl<'m> Deriver<'m> {
    /// Start the derivation of `model` once its frames are known.
    pub(super) fn new(model: &'m Model, names: Names, frames: FrameKinematics) -> Deriver<'m> {
        Deriver {
            model,
            kinds: model.symbol_kinds(),
            names,
            to_parent: frames.to_parent,
            omega: frames.omega,
            dcm_cache: HashMap::new(),
            chain_cache: HashMap::new(),
            chain_angle: HashMap::new(),
            derived_trig: Vec::new(),
            velocity: HashMap::new(),
            acceleration: HashMap::new(),
            position: HashMap::new(),
            w: model.working_frame,
            problems: Vec::new(),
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
        if let Some(m) = self.angle_sum_chain(f, p, a) {
            self.chain_cache.insert((f, a), m.clone());
            return m;
        }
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

    /// `F[C]A = R_k(a) P[C]A` when `P[C]A = R_k(b)` is a rotation about the
    /// same axis: `R_k(b + a)`, in the sine and cosine of the sum as new
    /// symbols. The product would expand into sums of sine-cosine products that
    /// the simplifier cannot fold back (3 to 8 operations per link of a chain);
    /// the emitted code computes the sum by one addition and takes `sin_cos`.
    fn angle_sum_chain(&mut self, f: FrameId, p: FrameId, a: FrameId) -> Option<M3> {
        let single = |fr: FrameId| -> Option<(usize, String)> {
            let fd = &self.model.frames[fr.0];
            match (fd.attitude, fd.rotations.as_slice()) {
                (false, [r]) => match &r.angle {
                    Angle::Var(n) => Some((r.axis, n.clone())),
                    Angle::QuarterTurns(_) => None,
                },
                _ => None,
            }
        };
        let (axis, angle_f) = single(f)?;
        let (prev, angles) = if p == a {
            (None, vec![angle_f.clone()])
        } else {
            let (ax, mut list) = self.chain_angle.get(&(p, a))?.clone();
            if ax != axis {
                return None;
            }
            let prev = derived_angle_name(&list);
            list.push(angle_f.clone());
            (Some(prev), list)
        };
        self.chain_angle.insert((f, a), (axis, angles.clone()));
        let prev = prev?; // the frame's own rotation: nothing derived
        let name = derived_angle_name(&angles);
        let (sn, cn) = trig_names(&name);
        let (ss, cs) = (sym(&sn), sym(&cn));
        if !self.derived_trig.iter().any(|t| t.sin == ss) {
            self.names.trig.add(ss, cs);
            let mut rate = zero();
            for x in &angles {
                rate += self.names.dt(&var(x));
            }
            self.names.set_rate(ss, Atom::var(cs) * rate.clone());
            self.names.set_rate(cs, -(Atom::var(ss) * rate));
            self.derived_trig.push(Trig {
                angle: sym(&name),
                sin: ss,
                cos: cs,
                sum: Some((sym(&prev), sym(&angle_f))),
            });
        }
        Some(elementary(axis, &Atom::var(cs), &Atom::var(ss)))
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

    /// [`Deriver::define_v`] for the passes in own frames: each component is
    /// first written with the names it uses substituted (one level) when that
    /// is cheaper than the names and the component together (a rotation back
    /// by a joint angle cancels the `s c` terms its child's acceleration
    /// brought, which the names would hide); a component that is a single
    /// product stays written out, so the simplifier sees its factors where it
    /// meets other terms and the optimizer shares the product.
    pub(super) fn define_v_sums(&mut self, name: &str, v: &V3) -> V3 {
        let mut out = v_zero();
        for i in 0..3 {
            let e = self.unfold_if_cheaper(&self.names.trig.simplify(&v[i]));
            out[i] = match e.as_view() {
                AtomView::Add(_) => {
                    self.names
                        .define(&format!("{name}_{}", AXES[i]), &e, Simplify::Full)
                }
                _ => e,
            };
        }
        out
    }

    /// `e` with its names replaced by their definitions and reduced, when that
    /// costs fewer operations than `e` and those definitions together.
    fn unfold_if_cheaper(&self, e: &Atom) -> Atom {
        let cost = crate::cost::as_written;
        let mut flat = e.clone();
        let mut inlined = 0;
        for s in crate::algebra::expr::symbols_of(e) {
            if let Some(q) = self.names.get(s) {
                inlined += cost(&q.def);
                flat = flat.replace(Atom::var(s)).with(q.def.clone());
            }
        }
        if inlined == 0 {
            return e.clone();
        }
        let flat = self.names.trig.simplify(&flat);
        if cost(&flat) < cost(e) + inlined {
            flat
        } else {
            e.clone()
        }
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
            PointDef::Offset { parent, .. } => {
                let parent = *parent;
                let base = self.position(parent);
                let off = self.offset(p).d;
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

    /// `w_F/root` of `frame` in W components (named).
    pub(super) fn omega_in_w(&mut self, frame: FrameId) -> V3 {
        let w = self.w;
        let om = self.omega[frame.0].clone();
        let e = self.express(&om, frame, w);
        let name = format!("w_{}", self.model.frames[frame.0].name);
        let prev = std::mem::replace(&mut self.names.stage, "angular velocities".into());
        let out = self.define_v(&name, &e, Simplify::Full);
        self.names.stage = prev;
        out
    }

    /// `w_F/root` of `frame` in its own components, each sum named
    /// (`wl_<frame>`): the cross products of the passes in own frames then keep
    /// `(u1 + u2) l` factored instead of expanding it into `u1 l + u2 l`.
    pub(super) fn omega_own(&mut self, frame: FrameId) -> V3 {
        let om = self.omega[frame.0].clone();
        let name = format!("wl_{}", self.model.frames[frame.0].name);
        let prev = std::mem::replace(
            &mut self.names.stage,
            "angular velocities (own frames)".into(),
        );
        let mut out = v_zero();
        for i in 0..3 {
            let e = self.names.trig.simplify(&om[i]);
            out[i] = match e.as_view() {
                AtomView::Add(_) => {
                    self.names
                        .define(&format!("{name}_{}", AXES[i]), &e, Simplify::Full)
                }
                _ => e,
            };
        }
        self.names.stage = prev;
        out
    }

    /// The offset of the point `p = parent + d` (`d` written in `frame`):
    /// `d` in W components (named), and its first and second rates relative
    /// to `frame` (non-zero when the offset follows an input), in W components.
    pub(super) fn offset(&mut self, p: PointId) -> Offset {
        let PointDef::Offset {
            parent,
            frame,
            offset,
        } = self.model.points[p.0].def.clone()
        else {
            unreachable!("an offset point")
        };
        let w = self.w;
        let prev = std::mem::replace(&mut self.names.stage, "offsets".into());
        let d = self.express(&offset, frame, w);
        let d = self.define_v(&format!("d_{}", self.point_name(p)), &d, Simplify::Full);
        self.names.stage = prev;
        let rel1 = map_v(&offset, |e| self.names.dt(e));
        let rel2 = map_v(&rel1, |e| self.names.dt(e));
        let rel1 = self.express(&rel1, frame, w);
        let rel2 = self.express(&rel2, frame, w);
        Offset {
            parent,
            frame,
            d,
            rel1,
            rel2,
        }
    }

    /// Velocity of `p` in the root frame, W-components (named), by transport
    /// along the offsets: `v_P = v_O + w_F x d + (d/dt)_F d`. Differentiating
    /// the position instead expands the rates of every DCM entry into long sums.
    pub(super) fn velocity(&mut self, p: PointId) -> V3 {
        if let Some(v) = self.velocity.get(&p) {
            return v.clone();
        }
        let v = match &self.model.points[p.0].def {
            PointDef::Fixed => v_zero(),
            PointDef::Speeds { frame, velocity } => {
                let (frame, velocity) = (*frame, velocity.clone());
                self.express(&velocity, frame, self.w)
            }
            PointDef::Offset { .. } => {
                let o = self.offset(p);
                let v_par = self.velocity(o.parent);
                let w_f = self.omega_in_w(o.frame);
                let v = add(&add(&v_par, &cross(&w_f, &o.d)), &o.rel1);
                self.names.stage = "velocities".into();
                let name = format!("v_{}", self.point_name(p));
                self.define_v(&name, &v, Simplify::Full)
            }
        };
        self.velocity.insert(p, v.clone());
        v
    }

    /// Acceleration of `p` with `u' = 0` (named), by transport:
    /// `a_P = a_O + alpha_F x d + w_F x (w_F x d) + 2 w_F x d' + d''`.
    pub(super) fn acceleration(&mut self, p: PointId) -> V3 {
        if let Some(a) = self.acceleration.get(&p) {
            return a.clone();
        }
        let a = match &self.model.points[p.0].def {
            PointDef::Offset { .. } => {
                let o = self.offset(p);
                let a_par = self.acceleration(o.parent);
                let w_f = self.omega_in_w(o.frame);
                self.names.stage = "accelerations (u' = 0)".into();
                let alpha = self.rate_in_root(&w_f);
                let frame = self.model.frames[o.frame.0].name.clone();
                let alpha = self.define_v(&format!("alpha_{frame}"), &alpha, Simplify::Full);
                let wd = cross(&w_f, &o.d);
                let wd = self.define_v(&format!("wxd_{}", self.point_name(p)), &wd, Simplify::Full);
                let mut a = add(&a_par, &cross(&alpha, &o.d));
                a = add(&a, &cross(&w_f, &wd));
                a = add(&a, &scale(&int(2), &cross(&w_f, &o.rel1)));
                add(&a, &o.rel2)
            }
            _ => {
                let v = self.velocity(p);
                self.rate_in_root(&v)
            }
        };
        self.names.stage = "accelerations (u' = 0)".into();
        let a = self.define_v(&format!("a_{}", self.point_name(p)), &a, Simplify::Full);
        self.acceleration.insert(p, a.clone());
        a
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

    /// A symmetric dyadic in its body's frame, every entry named
    /// (`<name>_body_xy`; parameter-only, so they move to the coefficients).
    pub(super) fn dyadic_body(&mut self, name: &str, d: &M3) -> M3 {
        self.define_symmetric(&format!("{name}_body"), d)
    }

    /// The symmetric `m` with its upper triangle named `<name>_xy` (row by row).
    pub(super) fn define_symmetric(&mut self, name: &str, m: &M3) -> M3 {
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

    /// `Mt` or `I` of a body, written in W (named, symmetric).
    pub(super) fn dyadic_in_w(&mut self, name: &str, d: &M3, frame: FrameId) -> M3 {
        // An isotropic dyadic (a rigid body's plain mass, m 1) is the same in
        // every frame: rotating it would cost products of DCM entries that no
        // simplifier sees summing to one.
        let off_zero = (0..3).all(|i| (0..3).all(|j| i == j || d[i][j].is_zero()));
        if off_zero && d[0][0] == d[1][1] && d[1][1] == d[2][2] {
            let e = self
                .names
                .define(&format!("{name}_iso"), &d[0][0], Simplify::Full);
            return std::array::from_fn(|i| {
                std::array::from_fn(|j| if i == j { e.clone() } else { zero() })
            });
        }
        // Name the body-frame entries first, so the rotation works on symbols
        // (a parameter formula is computed once, not once per rotated entry).
        let body = self.dyadic_body(name, d);
        let c = self.dcm(self.w, frame);
        let m = mul_m(&mul_m(&c, &body), &transpose(&c));
        self.define_symmetric(name, &m)
    }
}

/// A point's offset from its parent (see [`Deriver::offset`]).
pub(super) struct Offset {
    /// The point it is measured from.
    pub parent: PointId,
    /// The frame the offset is fixed in (up to its own rates).
    pub frame: FrameId,
    /// The offset, W components (named).
    pub d: V3,
    /// Its rate relative to `frame`, W components.
    pub rel1: V3,
    /// Its second rate relative to `frame`, W components.
    pub rel2: V3,
}

/// The name of the angle of a chain of rotations about one axis by `angles`:
/// the angle itself for one, `th_a_b_...` for a sum.
fn derived_angle_name(angles: &[String]) -> String {
    match angles {
        [one] => one.clone(),
        _ => format!("th_{}", angles.join("_")),
    }
}

/// The load laws' view of the derivation, for one load: the quantities its
/// law names are `<what>_<owner>` (and `_<section>` inside [`ForceContext::along`]).
pub(super) struct Ctx<'a, 'm> {
    d: &'a mut Deriver<'m>,
    owner: String,
    section: Option<usize>,
}

impl<'a, 'm> Ctx<'a, 'm> {
    /// The context of a load whose quantities belong to `owner`.
    pub(super) fn new(d: &'a mut Deriver<'m>, owner: String) -> Ctx<'a, 'm> {
        Ctx {
            d,
            owner,
            section: None,
        }
    }

    fn label(&self, what: &str) -> String {
        match self.section {
            Some(j) => format!("{what}_{}_{j}", self.owner),
            None => format!("{what}_{}", self.owner),
        }
    }

    /// The model's vector input whose components `v` are.
    fn input_name(&self, v: &V3) -> Option<String> {
        let AtomView::Var(first) = v[0].as_view() else {
            return None;
        };
        let first = name_of(first.get_symbol());
        self.d
            .model
            .inputs
            .iter()
            .find(|i| i.is_vector() && i.chain.first() == Some(&first))
            .map(|i| i.name.clone())
    }
}

impl ForceContext for Ctx<'_, '_> {
    fn velocity(&mut self, point: PointId, frame: FrameId) -> V3 {
        let v = self.d.velocity(point);
        let w = self.d.w;
        self.d.express(&v, w, frame)
    }
    fn angular_velocity(&mut self, frame: FrameId, components: FrameId) -> V3 {
        let w = self.d.omega[frame.0].clone();
        self.d.express(&w, frame, components)
    }
    fn express(&mut self, v: &V3, from: FrameId, to: FrameId) -> V3 {
        self.d.express_via_w(v, from, to)
    }
    fn input_in(&mut self, input: &V3, frame: FrameId) -> V3 {
        let name = self.input_name(input).unwrap_or_else(|| {
            self.d.problems.push(format!(
                "a load of `{}` asks for `{:?}` as a vector input, which it is not",
                self.owner, input
            ));
            "input".into()
        });
        let e = self.d.express_via_w(input, self.d.model.root(), frame);
        let name = format!("{name}_{}", self.d.model.frames[frame.0].name);
        self.d.define_v(&name, &e, Simplify::Full)
    }
    fn axis_fixed_in(&mut self, frame: FrameId, axis: usize, other: FrameId) -> bool {
        let row = self.d.dcm(frame, other)[axis].clone();
        row.iter().all(|e| {
            symbols_of(&self.d.names.flatten(e))
                .into_iter()
                .all(|s| s == Symbol::PI || self.d.kinds.is_fixed(s))
        })
    }
    fn quantity(&mut self, what: &str, value: Atom) -> Atom {
        let name = self.label(what);
        self.d.names.define(&name, &value, Simplify::AsWritten)
    }
    fn vector(&mut self, what: &str, v: &V3) -> V3 {
        let name = self.label(what);
        std::array::from_fn(|i| {
            self.d
                .names
                .define(&format!("{name}_{}", AXES[i]), &v[i], Simplify::AsWritten)
        })
    }
    fn along(
        &mut self,
        axis: usize,
        half_length: &Atom,
        rule: &Rule,
        section: &mut dyn FnMut(&mut dyn ForceContext, Section<'_>) -> V3,
    ) -> (V3, V3) {
        let e = unit(axis);
        let (mut force, mut torque) = (v_zero(), v_zero());
        for j in 0..rule.nodes.len() {
            let (t, w) = rule.node(j);
            self.section = Some(j);
            let s = self.quantity("s", half_length * &t);
            let ds = half_length * &w;
            let df = section(self, Section { s: &s, ds: &ds });
            torque = add(&torque, &cross(&scale(&s, &e), &df));
            force = add(&force, &df);
        }
        self.section = None;
        (force, torque)
    }
}
