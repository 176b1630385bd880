//! Kane's method: velocities through the frame chain, partial velocities,
//! accelerations by the chain rule, generalized active and inertia forces, and
//! `M u' = f` (MODEL.md section 8), all as named, staged quantities.

use crate::expr::{int, name_of, sym, symbols_of, var, zero};
use crate::model::{Angle, AngularVelocity, ForceContext, FrameId, Model, PointDef, PointId};
use crate::names::{Names, Simplify};
use crate::simplify::TrigPairs;
use crate::vector::{
    M3, V3, add, cross, dot, m_identity, map_m, map_v, mul_m, mul_tv, mul_v, scale, sub, transpose,
    unit, v_zero,
};
use std::collections::HashMap;
use symbolica::prelude::*;

const AXES: [&str; 3] = ["x", "y", "z"];

/// A sine/cosine pair computed from an angle symbol in the emitted code.
#[derive(Clone, Debug)]
pub struct Trig {
    /// The angle (a coordinate or an input).
    pub angle: Symbol,
    /// Its sine symbol.
    pub sin: Symbol,
    /// Its cosine symbol.
    pub cos: Symbol,
}

/// An attitude: a DCM that `forcing_at_attitude` takes as nine numbers.
#[derive(Clone, Debug)]
pub struct Attitude {
    /// `frame[C]parent` entry symbols.
    pub symbols: [[Symbol; 3]; 3],
    /// The same DCM from the rotations, in trigonometric symbols of the coordinates.
    pub dcm: M3,
    /// Frame names (frame, parent).
    pub frames: (String, String),
}

/// The derived equations.
pub struct Equations {
    /// Named intermediate quantities.
    pub names: Names,
    /// `M`, in names.
    pub mass_matrix: Vec<Vec<Atom>>,
    /// `f`, in names.
    pub forcing: Vec<Atom>,
    /// `q'`.
    pub kinematics: Vec<Atom>,
    /// Sines and cosines needed.
    pub trig: Vec<Trig>,
    /// The attitude, when the model has one.
    pub attitude: Option<Attitude>,
}

/// A derivation error, naming the model element at fault.
#[derive(Debug, Clone)]
pub struct DeriveError(pub String);

impl std::fmt::Display for DeriveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DeriveError {}

fn trig_names(angle: &str) -> (String, String) {
    (format!("s_{angle}"), format!("c_{angle}"))
}

/// The sine symbol of the angle `name`: use it in kinematic equations.
pub fn sin_of(name: &str) -> Atom {
    var(&trig_names(name).0)
}

/// The cosine symbol of the angle `name`.
pub fn cos_of(name: &str) -> Atom {
    var(&trig_names(name).1)
}

/// Elementary DCM `R_axis(angle)` per MODEL.md section 1, with `c`, `s` given.
fn elementary(axis: usize, c: &Atom, s: &Atom) -> M3 {
    let (o, z) = (int(1), zero());
    let ns = -s.clone();
    match axis {
        0 => [
            [o, z.clone(), z.clone()],
            [z.clone(), c.clone(), s.clone()],
            [z, ns, c.clone()],
        ],
        1 => [
            [c.clone(), z.clone(), ns],
            [z.clone(), o, z.clone()],
            [s.clone(), z, c.clone()],
        ],
        _ => [
            [c.clone(), s.clone(), z.clone()],
            [ns, c.clone(), z.clone()],
            [z.clone(), z, o],
        ],
    }
}

fn angle_cs(a: &Angle) -> (Atom, Atom) {
    match a {
        Angle::QuarterTurns(k) => match k.rem_euclid(4) {
            0 => (int(1), int(0)),
            1 => (int(0), int(1)),
            2 => (int(-1), int(0)),
            _ => (int(0), int(-1)),
        },
        Angle::Var(n) => {
            let (s, c) = trig_names(n);
            (var(&c), var(&s))
        }
    }
}

struct Deriver<'m> {
    model: &'m Model,
    names: Names,
    /// `F[C]parent` as used in the equations (attitude frames: symbols).
    to_parent: Vec<M3>,
    /// `w_F/root` in F-components (explicit).
    omega: Vec<V3>,
    dcm_cache: HashMap<(FrameId, FrameId), M3>,
    chain_cache: HashMap<(FrameId, FrameId), M3>,
    /// Per point: velocity in W (names).
    velocity: HashMap<PointId, V3>,
    /// Per point: position from its root point, W-components (names).
    position: HashMap<PointId, V3>,
    w: FrameId,
}

impl<'m> Deriver<'m> {
    fn ancestors(&self, f: FrameId) -> Vec<FrameId> {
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
    fn chain(&mut self, f: FrameId, a: FrameId) -> M3 {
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
    fn dcm(&mut self, to: FrameId, from: FrameId) -> M3 {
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

    fn express(&mut self, v: &V3, from: FrameId, to: FrameId) -> V3 {
        let c = self.dcm(to, from);
        map_v(&mul_v(&c, v), |e| self.names.trig.simplify(e))
    }

    /// `express`, going through the working frame with a name there: one
    /// rotation by the (symbolic) attitude instead of one per target frame.
    fn express_via_w(&mut self, v: &V3, from: FrameId, to: FrameId) -> V3 {
        let w = self.w;
        if from == w || to == w || from == to {
            return self.express(v, from, to);
        }
        let in_w = self.express(v, from, w);
        let name = format!("{}_in_{}", "vec", self.model.frames[w.0].name);
        let in_w = self.define_v(&name, &in_w, Simplify::Full);
        self.express(&in_w, w, to)
    }

    fn define_v(&mut self, name: &str, v: &V3, how: Simplify) -> V3 {
        let mut out = v_zero();
        for i in 0..3 {
            out[i] = self
                .names
                .define(&format!("{name}_{}", AXES[i]), &v[i], how);
        }
        out
    }

    fn point_name(&self, p: PointId) -> String {
        self.model.points[p.0].name.clone()
    }

    /// Position of `p` from its root point, in W (named).
    fn position(&mut self, p: PointId) -> V3 {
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

    fn root_point(&self, mut p: PointId) -> PointId {
        while let PointDef::Offset { parent, .. } = &self.model.points[p.0].def {
            p = *parent;
        }
        p
    }

    /// Velocity of `p` in the root frame, W-components (named).
    fn velocity(&mut self, p: PointId) -> V3 {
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
    fn partials(&mut self, v: &V3, what: &str) -> Vec<V3> {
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
    fn rate_in_root(&mut self, x: &V3) -> V3 {
        let w_w = self.omega[self.w.0].clone();
        let x_dt = map_v(x, |e| self.names.dt(e));
        add(&x_dt, &cross(&w_w, x))
    }

    /// `Mt` or `I` of a body, written in W (named, symmetric).
    fn dyadic_in_w(&mut self, name: &str, d: &M3, frame: FrameId) -> M3 {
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

struct Ctx<'a, 'm>(&'a mut Deriver<'m>);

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
}

/// Derive `M`, `f` and `q'` of `model`.
pub fn derive(model: &Model) -> Result<Equations, DeriveError> {
    validate(model)?;
    // Trigonometric symbols of every time-varying angle of the frames and of
    // every angle whose sine or cosine the kinematic equations use.
    let mut angles: Vec<String> = Vec::new();
    for f in &model.frames {
        for r in &f.rotations {
            if let Angle::Var(n) = &r.angle
                && !angles.contains(n)
            {
                angles.push(n.clone());
            }
        }
    }
    let declared = model.declared_symbols();
    for k in &model.kinematics {
        for s in symbols_of(k) {
            let n = name_of(s);
            if let Some(a) = n.strip_prefix("s_").or_else(|| n.strip_prefix("c_"))
                && declared.iter().any(|d| d == a)
                && !angles.iter().any(|x| x == a)
            {
                angles.push(a.to_string());
            }
        }
    }
    let mut pairs = TrigPairs::default();
    let mut trig = Vec::new();
    for a in &angles {
        let (s, c) = trig_names(a);
        pairs.add(sym(&s), sym(&c));
        trig.push(Trig {
            angle: sym(a),
            sin: sym(&s),
            cos: sym(&c),
        });
    }
    let mut names = Names::new(pairs);

    // Rates of base symbols.
    for (q, k) in model.coordinates.iter().zip(&model.kinematics) {
        names.set_rate(sym(q), k.clone());
    }
    for u in &model.speeds {
        names.set_rate(sym(u), zero()); // u' = 0: the u' terms are the partial velocities
    }
    for i in &model.inputs {
        if i.vector {
            for c in &i.chain {
                names.set_no_rate(
                    sym(c),
                    &format!(
                        "input `{}` has no time derivative, but the equations need one",
                        i.name
                    ),
                );
            }
            continue;
        }
        for w in i.chain.windows(2) {
            names.set_rate(sym(&w[0]), var(&w[1]));
        }
        let last = i.chain.last().expect("non-empty chain");
        names.set_no_rate(
            sym(last),
            &format!("the equations need the time derivative of `{last}`: declare input `{}` with a higher derivative order", i.name),
        );
    }

    // Frames: DCMs to parent and angular velocities.
    let mut to_parent = Vec::new();
    let mut attitude = None;
    for f in &model.frames {
        let explicit = f.rotations.iter().fold(m_identity(), |m, r| {
            let (c, s) = angle_cs(&r.angle);
            mul_m(&m, &elementary(r.axis, &c, &s))
        });
        let explicit = map_m(&explicit, |e| names.trig.simplify(e));
        if f.attitude {
            let parent = &model.frames[f.parent.expect("validated").0].name;
            let symbols: [[Symbol; 3]; 3] = std::array::from_fn(|i| {
                std::array::from_fn(|j| sym(&format!("C_{}_{}_{}{}", f.name, parent, i + 1, j + 1)))
            });
            to_parent.push(std::array::from_fn(|i| {
                std::array::from_fn(|j| Atom::var(symbols[i][j]))
            }));
            attitude = Some(Attitude {
                symbols,
                dcm: explicit,
                frames: (f.name.clone(), parent.clone()),
            });
        } else {
            to_parent.push(explicit);
        }
    }
    for (t, a) in trig.iter().zip(&angles) {
        let rate = names.dt(&var(a));
        names.set_rate(t.sin, Atom::var(t.cos) * rate.clone());
        names.set_rate(t.cos, -(Atom::var(t.sin) * rate));
    }
    let mut omega: Vec<V3> = Vec::new();
    for (i, f) in model.frames.iter().enumerate() {
        let w = match (&f.angular_velocity, f.parent) {
            (_, None) => v_zero(),
            (AngularVelocity::Speeds(w), Some(_)) => w.clone(),
            (AngularVelocity::FromRotations, Some(p)) => {
                // w_F/P = sum_j a_j' (R1 ... R_{j-1}) e_axis(j), in F.
                let mut rel = v_zero();
                let mut m = m_identity();
                for r in &f.rotations {
                    if let Angle::Var(n) = &r.angle {
                        let rate = names.dt(&var(n));
                        rel = add(&rel, &scale(&rate, &mul_v(&m, &unit(r.axis))));
                    }
                    let (c, s) = angle_cs(&r.angle);
                    m = mul_m(&m, &elementary(r.axis, &c, &s));
                }
                let carried = mul_v(&to_parent[i], &omega[p.0]);
                map_v(&add(&carried, &rel), |e| names.trig.simplify(e))
            }
        };
        omega.push(w);
    }
    // Attitude symbols rotate with the frame: C' = -[w x] C, w = w_F/parent in F.
    if let Some(att) = &attitude {
        let fi = model
            .frames
            .iter()
            .position(|f| f.attitude)
            .expect("exists");
        let w = omega[fi].clone();
        for j in 0..3 {
            let col: V3 = std::array::from_fn(|i| Atom::var(att.symbols[i][j]));
            let rate = cross(&col, &w); // -(w x col)
            for (i, r) in rate.iter().enumerate() {
                names.set_rate(att.symbols[i][j], r.clone());
            }
        }
    }

    let mut d = Deriver {
        model,
        names,
        to_parent,
        omega,
        dcm_cache: HashMap::new(),
        chain_cache: HashMap::new(),
        velocity: HashMap::new(),
        position: HashMap::new(),
        w: model.working_frame,
    };
    let w = d.w;
    let n = model.speeds.len();

    // Bodies: velocities, partials, accelerations, mass dyadics.
    struct BodyTerms {
        cm: PointId,
        partial_v: Vec<V3>,
        partial_w: Vec<V3>,
        mt: M3,
        inertia: M3,
        accel: V3,
    }
    // Bodies that turn together (same angular velocity, e.g. the three bodies
    // of one arm) share their rotational terms: their inertias are summed and
    // one inertia torque serves them all.
    struct Spin {
        bodies: Vec<String>,
        w: V3,
        partial_w: Vec<V3>,
        inertia: M3,
        torque: V3,
    }
    // Rigid groups: their mass matrix and inertia forces come from their
    // spatial inertia (see `composite_groups`), not body by body.
    let composite = composite_groups(&mut d, model);
    let grouped: Vec<String> = composite.iter().flat_map(|g| g.bodies.clone()).collect();
    let mut bodies = Vec::new();
    let mut spins: Vec<Spin> = Vec::new();
    for b in &model.bodies {
        let v = d.velocity(b.cm);
        let partial_v = d.partials(&v, &format!("vr_{}", b.name));
        let w_b = d.express(&d.omega[b.frame.0].clone(), b.frame, w);
        d.names.stage = "angular velocities".into();
        let w_b = d.define_v(&format!("w_{}", b.name), &w_b, Simplify::Full);
        d.names.stage = "mass and inertia dyadics in the working frame".into();
        let mt = d.dyadic_in_w(&format!("Mt_{}", b.name), &b.translational_mass, b.frame);
        let inertia = d.dyadic_in_w(&format!("I_{}", b.name), &b.inertia, b.frame);
        d.names.stage = "accelerations (u' = 0)".into();
        let a = d.rate_in_root(&v);
        let accel = d.define_v(&format!("a_{}", b.name), &a, Simplify::Full);
        let partial_w = d.partials(&w_b, &format!("wr_{}", b.name));
        bodies.push(BodyTerms {
            cm: b.cm,
            partial_v,
            partial_w,
            mt,
            inertia: inertia.clone(),
            accel,
        });
        if grouped.contains(&b.name) {
            continue;
        }
        match spins.iter_mut().find(|s| s.w == w_b) {
            Some(s) => {
                s.bodies.push(b.name.clone());
                s.inertia = std::array::from_fn(|i| {
                    std::array::from_fn(|j| &s.inertia[i][j] + &inertia[i][j])
                });
            }
            None => spins.push(Spin {
                bodies: vec![b.name.clone()],
                w: w_b.clone(),
                partial_w: Vec::new(),
                inertia,
                torque: v_zero(),
            }),
        }
    }
    for sp in &mut spins {
        let label = sp.bodies.join("_");
        sp.partial_w = d.partials(&sp.w, &format!("wr_{label}"));
        if sp.bodies.len() > 1 {
            d.names.stage = "mass and inertia dyadics in the working frame".into();
            let mut sum: M3 = std::array::from_fn(|_| v_zero());
            for i in 0..3 {
                for j in i..3 {
                    let e = d.names.define(
                        &format!("I_{label}_{}{}", AXES[i], AXES[j]),
                        &sp.inertia[i][j],
                        Simplify::Full,
                    );
                    sum[i][j] = e.clone();
                    sum[j][i] = e;
                }
            }
            sp.inertia = sum;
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

    // Resultant force per point: applied forces minus the inertia force.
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
        let comps = (f.law)(&mut Ctx(&mut d));
        let in_w = d.express(&comps, f.frame, w);
        let named = d.define_v(&format!("F_{}", f.name), &in_w, Simplify::Full);
        add_at(f.point, named, &mut resultant);
    }
    let mut particles = Vec::new();
    for p in &model.particles {
        let v = d.velocity(p.point);
        let partial_v = d.partials(&v, &format!("vr_{}", p.name));
        d.names.stage = "accelerations (u' = 0)".into();
        let a = d.rate_in_root(&v);
        let accel = d.define_v(&format!("a_{}", p.name), &a, Simplify::Full);
        add_at(p.point, scale(&-p.mass.clone(), &accel), &mut resultant);
        particles.push((p.point, partial_v, p.mass.clone()));
    }
    for (b, mb) in bodies.iter().zip(&model.bodies) {
        if grouped.contains(&mb.name) {
            continue;
        }
        let inertia_force = scale(&int(-1), &mul_v(&b.mt, &b.accel));
        add_at(b.cm, inertia_force, &mut resultant);
    }
    d.names.stage = "resultant forces (applied + inertia, u' = 0)".into();
    let mut named_resultant = Vec::new();
    for (p, f) in &resultant {
        let name = format!("R_{}", d.point_name(*p));
        named_resultant.push((*p, d.define_v(&name, f, Simplify::Full)));
    }

    // Partial velocities of every point that carries a resultant.
    let mut partial_of_point: HashMap<PointId, Vec<V3>> = HashMap::new();
    for b in &bodies {
        partial_of_point.insert(b.cm, b.partial_v.clone());
    }
    for (pt, pv, _) in &particles {
        partial_of_point.insert(*pt, pv.clone());
    }
    for (p, _) in &named_resultant {
        if !partial_of_point.contains_key(p) {
            let v = d.velocity(*p);
            let pv = d.partials(&v, &format!("vr_{}", d.point_name(*p)));
            partial_of_point.insert(*p, pv);
        }
    }

    // f_r = sum_points R . v_r + sum_bodies T* . w_r ;  M_rs from partials.
    let mut forcing = Vec::new();
    #[allow(clippy::needless_range_loop)] // r indexes several parallel tables
    for r in 0..n {
        let mut fr = zero();
        for (p, res) in &named_resultant {
            fr += dot(res, &partial_of_point[p][r]);
        }
        for sp in &spins {
            fr += dot(&sp.torque, &sp.partial_w[r]);
        }
        for g in &composite {
            fr += dot(&g.force, &g.v0[r]) + dot(&g.moment, &g.w0[r]);
        }
        forcing.push(d.names.trig.simplify(&fr));
    }
    // M: bodies that are rigid in a frame turning with the working frame
    // contribute T^T S T, with S their 6x6 spatial inertia in that frame
    // (parameters only: it moves to the coefficients) and T the rotation;
    // the rest (and particles) by partial velocities.
    let mut mass_matrix = vec![vec![zero(); n]; n];
    let in_group = |name: &str| composite.iter().any(|g| g.bodies.iter().any(|b| b == name));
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
            for g in &composite {
                m += g.m[r][s].clone();
            }
            for (_, pv, mass) in &particles {
                m += mass * &dot(&pv[r], &pv[s]);
            }
            let m = d.names.trig.simplify(&m);
            mass_matrix[r][s] = m.clone();
            mass_matrix[s][r] = m;
        }
    }
    if let Some(e) = d.names.missing.take() {
        return Err(DeriveError(e.0));
    }
    let kinematics = model.kinematics.clone();
    let eq = Equations {
        names: d.names,
        mass_matrix,
        forcing,
        kinematics,
        trig,
        attitude,
    };
    check_symbols(model, &eq)?;
    Ok(eq)
}

fn validate(model: &Model) -> Result<(), DeriveError> {
    let err = |m: String| Err(DeriveError(format!("model `{}`: {m}", model.name)));
    let mut seen = std::collections::HashSet::new();
    for n in model.declared_symbols() {
        if !seen.insert(n.clone()) {
            return err(format!("the name `{n}` is declared twice"));
        }
    }
    if model.kinematics.len() != model.coordinates.len() {
        return err(format!(
            "{} kinematic equations for {} coordinates",
            model.kinematics.len(),
            model.coordinates.len()
        ));
    }
    for f in &model.frames {
        if f.attitude && f.parent != Some(model.root()) {
            return err(format!(
                "attitude frame `{}` must be a child of the root frame",
                f.name
            ));
        }
    }
    let w = model.working_frame;
    for b in &model.bodies {
        let mut cur = Some(b.frame);
        let mut ok = false;
        while let Some(c) = cur {
            if c == w {
                ok = true;
                break;
            }
            cur = model.frames[c.0].parent;
        }
        if !ok {
            return err(format!(
                "body `{}`: its frame must be the working frame `{}` or descend from it",
                b.name, model.frames[w.0].name
            ));
        }
    }
    for (i, p) in model.points.iter().enumerate() {
        if let PointDef::Offset { parent, .. } = p.def
            && parent.0 >= i
        {
            return err(format!("point `{}` is measured from a later point", p.name));
        }
    }
    Ok(())
}

/// Every symbol of the outputs must be declared, trigonometric, an attitude
/// entry, a name, `pi` or `tiny`: a typo in a model is an error here, not a
/// mysterious extra argument later.
fn check_symbols(model: &Model, eq: &Equations) -> Result<(), DeriveError> {
    let mut known: Vec<String> = model.declared_symbols();
    for t in &eq.trig {
        known.push(name_of(t.sin));
        known.push(name_of(t.cos));
    }
    if let Some(a) = &eq.attitude {
        for row in &a.symbols {
            for s in row {
                known.push(name_of(*s));
            }
        }
    }
    known.push(crate::TINY.to_string());
    let mut outputs: Vec<Atom> = eq.forcing.clone();
    for row in &eq.mass_matrix {
        outputs.extend(row.iter().cloned());
    }
    outputs.extend(eq.kinematics.iter().cloned());
    // The names' definitions (with the name they define), then the outputs.
    let closure = eq.names.closure(&outputs);
    let places = closure
        .iter()
        .map(|&i| (&eq.names.list[i].def, Some(eq.names.list[i].sym)))
        .chain(outputs.iter().map(|o| (o, None)));
    for (e, name) in places {
        for s in symbols_of(e) {
            let n = name_of(s);
            if eq.names.get(s).is_none() && !known.contains(&n) && s != Symbol::PI {
                let at = name
                    .map(|q| format!(" (in `{}`)", name_of(q)))
                    .unwrap_or_default();
                return Err(DeriveError(format!(
                    "model `{}`: `{n}`{at} is not a declared parameter, input, coordinate or speed",
                    model.name
                )));
            }
        }
    }
    Ok(())
}

/// The DCM of a product of elementary rotations, in trigonometric symbols.
pub fn dcm_of(rotations: &[crate::model::Rotation]) -> M3 {
    rotations.iter().fold(m_identity(), |m, r| {
        let (c, s) = angle_cs(&r.angle);
        mul_m(&m, &elementary(r.axis, &c, &s))
    })
}

/// A group of bodies rigid in one frame `F` whose mass-matrix contribution is
/// `G^T T^T S T G`: `S` the group's spatial inertia about the working-frame
/// origin in `F` axes, `T = diag(C, C)` with `C = F[C]W`, `G` the partials of
/// the root point's velocity and of the working frame's angular velocity.
struct Composite {
    bodies: Vec<String>,
    m: Vec<Vec<Atom>>,
    /// Inertia force and its moment about the root point (u' = 0), W components.
    force: V3,
    moment: V3,
    /// Partials of the root point's velocity and of the working frame's angular velocity.
    v0: Vec<V3>,
    w0: Vec<V3>,
}

/// Find the composite groups: bodies with the same `F[C]W` whose centre, seen
/// from the root point in `F` axes, depends on parameters only, and whose
/// partial velocities are exactly `v0_r + w_r x r` (checked symbolically).
#[allow(clippy::needless_range_loop)] // (i, j, k) are matrix indices
fn composite_groups(d: &mut Deriver<'_>, model: &Model) -> Vec<Composite> {
    let w = d.w;
    let n = model.speeds.len();
    let speeds: Vec<Symbol> = model.speeds.iter().map(|s| sym(s)).collect();
    let params: Vec<String> = model.params.iter().map(|p| p.name.clone()).collect();
    let pure = |e: &Atom| {
        symbols_of(e)
            .iter()
            .all(|s| *s == Symbol::PI || params.contains(&name_of(*s)))
    };
    let w_w = d.omega[w.0].clone();
    // (C, root, list of (body name, r in F, D, I in F))
    type Member = (String, V3, M3, M3);
    let mut groups: Vec<(M3, PointId, FrameId, Vec<Member>)> = Vec::new();
    for b in &model.bodies {
        let root = d.root_point(b.cm);
        let c = d.dcm(b.frame, w);
        let r_w = d.position(b.cm);
        // Cheap rejection before anything is flattened: a position that moves
        // with the coordinates is not rigid in the working frame.
        if moves_with_state(d, model, &r_w)
            || moves_with_state(d, model, &c.iter().flatten().cloned().collect::<Vec<_>>())
        {
            continue;
        }
        let r_w_flat = map_v(&r_w, |e| d.names.trig.simplify(&d.names.flatten(e)));
        let r_f = map_v(&mul_v(&c, &r_w_flat), |e| d.names.trig.simplify(e));
        if !r_f.iter().all(&pure) {
            continue;
        }
        // The partials must be those of a point rigid in F: v0_r + w_r x r.
        let v = d.velocity(b.cm);
        let v_root = d.velocity(root);
        let w_b = d.express(&d.omega[b.frame.0].clone(), b.frame, w);
        let mut rigid = true;
        for &u in &speeds {
            let dv = map_v(&v, |e| d.names.d(e, u));
            let v0 = map_v(&v_root, |e| d.names.d(e, u));
            let wr = map_v(&w_w, |e| d.names.d(e, u));
            let wb = map_v(&w_b, |e| d.names.d(e, u));
            let expect = add(&v0, &cross(&wr, &r_w));
            for i in 0..3 {
                let diff = d.names.flatten(&(&dv[i] - &expect[i]));
                let dw = d.names.flatten(&(&wb[i] - &wr[i]));
                if !d.names.trig.simplify(&diff).is_zero() || !d.names.trig.simplify(&dw).is_zero()
                {
                    rigid = false;
                }
            }
        }
        if !rigid {
            continue;
        }
        let member = (
            b.name.clone(),
            r_f,
            b.translational_mass.clone(),
            b.inertia.clone(),
        );
        match groups.iter_mut().find(|g| g.0 == c && g.1 == root) {
            Some(g) => g.3.push(member),
            None => groups.push((c, root, b.frame, vec![member])),
        }
    }
    let mut out = Vec::new();
    for (c, root, frame, members) in groups {
        let label: Vec<String> = members.iter().map(|m| m.0.clone()).collect();
        let label = label.join("_");
        // S = sum [[D, -D r~], [r~ D, I - r~ D r~]], in F axes, named (parameters only).
        let mut sp: Vec<Vec<Atom>> = vec![vec![zero(); 6]; 6];
        for (_, r, dm, im) in &members {
            let rx = skew(r);
            let dr = mul_m(dm, &rx);
            let rd = mul_m(&rx, dm);
            let rdr = mul_m(&rx, &dr);
            for i in 0..3 {
                for j in 0..3 {
                    sp[i][j] = &sp[i][j] + &dm[i][j];
                    sp[i][3 + j] = &sp[i][3 + j] - &dr[i][j];
                    sp[3 + i][j] = &sp[3 + i][j] + &rd[i][j];
                    sp[3 + i][3 + j] = &sp[3 + i][3 + j] + &im[i][j] - &rdr[i][j];
                }
            }
        }
        d.names.stage = "spatial inertias of rigid groups (parameters only)".into();
        let mut sn: Vec<Vec<Atom>> = vec![vec![zero(); 6]; 6];
        for i in 0..6 {
            for j in i..6 {
                let e = d.names.define(
                    &format!("S_{label}_{}{}", i + 1, j + 1),
                    &sp[i][j],
                    Simplify::Full,
                );
                sn[i][j] = e.clone();
                sn[j][i] = e;
            }
        }
        // P = T^T S T, T = diag(C, C).
        let t = |i: usize, j: usize| -> Atom {
            if (i < 3) == (j < 3) {
                c[i % 3][j % 3].clone()
            } else {
                zero()
            }
        };
        let mut st = vec![vec![zero(); 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                let mut e = zero();
                for k in 0..6 {
                    e += &sn[i][k] * &t(k, j);
                }
                st[i][j] = e;
            }
        }
        let mut pm = vec![vec![zero(); 6]; 6];
        for i in 0..6 {
            for j in i..6 {
                let mut e = zero();
                for k in 0..6 {
                    e += t(k, i) * &st[k][j];
                }
                let e = d.names.trig.simplify(&e);
                pm[i][j] = e.clone();
                pm[j][i] = e;
            }
        }
        // G: partials of the root point's velocity and of w_W (W components).
        let v_root = d.velocity(root);
        let v0: Vec<V3> = speeds
            .iter()
            .map(|&u| map_v(&v_root, |e| d.names.d(e, u)))
            .collect();
        let w0: Vec<V3> = speeds
            .iter()
            .map(|&u| map_v(&w_w, |e| d.names.d(e, u)))
            .collect();
        let g: Vec<[Atom; 6]> = v0
            .iter()
            .zip(&w0)
            .map(|(v, w)| {
                std::array::from_fn(|i| {
                    if i < 3 {
                        v[i].clone()
                    } else {
                        w[i - 3].clone()
                    }
                })
            })
            .collect();
        let mut m = vec![vec![zero(); n]; n];
        for r in 0..n {
            for s in 0..n {
                let mut e = zero();
                for i in 0..6 {
                    if g[r][i].is_zero() {
                        continue;
                    }
                    for j in 0..6 {
                        if !g[s][j].is_zero() {
                            e += &g[r][i] * &pm[i][j] * &g[s][j];
                        }
                    }
                }
                m[r][s] = e;
            }
        }
        // Inertia wrench of the group (u' = 0), in F axes, about the root point:
        // a_k = a_O + (alpha~ + w~ w~) r_k for every member (r_k constant in F).
        d.names.stage = format!("inertia wrench of rigid group {label}");
        let w_f = d.omega[frame.0].clone();
        let w_f = d.define_v(&format!("w_{label}_F"), &w_f, Simplify::Full);
        let alpha = map_v(&w_f, |e| d.names.dt(e));
        let alpha = d.define_v(&format!("alpha_{label}_F"), &alpha, Simplify::Full);
        let a_root = d.rate_in_root(&v_root);
        let a_root = d.define_v(
            &format!("a_{}", d.point_name(root)),
            &a_root,
            Simplify::Full,
        );
        let a_o = mul_v(&c, &a_root);
        let a_o = d.define_v(&format!("a0_{label}_F"), &a_o, Simplify::Full);
        let ws = skew(&w_f);
        let om = mul_m(&ws, &ws);
        let asw = skew(&alpha);
        let mut omega_m: M3 = std::array::from_fn(|_| v_zero());
        for i in 0..3 {
            for j in 0..3 {
                omega_m[i][j] = d.names.define(
                    &format!("Om_{label}_{}{}", i + 1, j + 1),
                    &(&asw[i][j] + &om[i][j]),
                    Simplify::Full,
                );
            }
        }
        let mut p = v_zero();
        let mut l = v_zero();
        let mut i_tot: M3 = std::array::from_fn(|_| v_zero());
        for (_, r, dm, im) in &members {
            let acc = add(&a_o, &mul_v(&omega_m, r));
            let f = mul_v(dm, &acc);
            l = add(&l, &cross(r, &f));
            p = add(&p, &f);
            i_tot = std::array::from_fn(|i| std::array::from_fn(|j| &i_tot[i][j] + &im[i][j]));
        }
        let iw = mul_v(&i_tot, &w_f);
        let tau = add(&mul_v(&i_tot, &alpha), &cross(&w_f, &iw));
        let p = d.define_v(&format!("P_{label}_F"), &p, Simplify::Full);
        let lt = d.define_v(&format!("L_{label}_F"), &add(&l, &tau), Simplify::Full);
        let force = scale(&int(-1), &mul_tv(&c, &p));
        let force = d.define_v(&format!("Fstar_{label}"), &force, Simplify::Full);
        let moment = scale(&int(-1), &mul_tv(&c, &lt));
        let moment = d.define_v(&format!("Mstar_{label}"), &moment, Simplify::Full);
        out.push(Composite {
            bodies: members.into_iter().map(|m| m.0).collect(),
            m,
            force,
            moment,
            v0,
            w0,
        });
    }
    out
}

/// True when `exprs` depend, through the names, on a coordinate or a speed
/// (or a sine or cosine of a coordinate).
fn moves_with_state(d: &Deriver<'_>, model: &Model, exprs: &[Atom]) -> bool {
    let state: Vec<String> = model
        .coordinates
        .iter()
        .flat_map(|q| [q.clone(), format!("s_{q}"), format!("c_{q}")])
        .chain(model.speeds.iter().cloned())
        .collect();
    let hit = |e: &Atom| symbols_of(e).iter().any(|s| state.contains(&name_of(*s)));
    exprs.iter().any(hit)
        || d.names
            .closure(exprs)
            .into_iter()
            .any(|i| hit(&d.names.list[i].def))
}

/// The cross-product matrix `[r x]`.
fn skew(r: &V3) -> M3 {
    [
        [zero(), -r[2].clone(), r[1].clone()],
        [r[2].clone(), zero(), -r[0].clone()],
        [-r[1].clone(), r[0].clone(), zero()],
    ]
}
