//! Rigid groups: bodies fixed in one frame that turns with the working frame
//! (for MAARCO the bodies of an arm at a given arm angle) contribute to `M`
//! through their 6x6 spatial inertia, which depends on the parameters only,
//! instead of body by body; their inertia forces come as one wrench.

use super::deriver::Deriver;
use crate::algebra::expr::{int, name_of, sym, symbols_of, zero};
use crate::algebra::vector::{M3, V3, add, cross, map_v, mul_m, mul_tv, mul_v, scale, v_zero};
use crate::derive::names::Simplify;
use crate::front::{FrameId, Model, PointId};
use symbolica::prelude::*;

/// A group of bodies rigid in one frame `F` whose mass-matrix contribution is
/// `G^T T^T S T G`: `S` the group's spatial inertia about the root point in `F`
/// axes, `T = diag(C, C)` with `C = F[C]W`, `G` the partials of the root point's
/// velocity and of the working frame's angular velocity.
pub(super) struct Composite {
    /// Names of the member bodies.
    pub bodies: Vec<String>,
    /// The root point the inertia force acts at.
    pub root: PointId,
    /// The group's contribution to `M`.
    pub m: Vec<Vec<Atom>>,
    /// Inertia force (u' = 0), W components.
    pub force: V3,
    /// Its moment about the root point, W components.
    pub moment: V3,
}

/// A body of a rigid group, seen from the group's frame.
struct Member {
    name: String,
    /// Centre of mass from the root point, `F` components (parameters only).
    r: V3,
    /// Translational mass dyadic, `F` components.
    mass: M3,
    /// Central inertia, `F` components.
    inertia: M3,
}

/// Bodies sharing `F[C]W` and a root point.
struct RigidGroup {
    /// `F[C]W`.
    c: M3,
    root: PointId,
    frame: FrameId,
    members: Vec<Member>,
}

impl RigidGroup {
    fn label(&self) -> String {
        let names: Vec<&str> = self.members.iter().map(|m| m.name.as_str()).collect();
        names.join("_")
    }
}

/// Find the composite groups and derive their mass-matrix blocks and inertia
/// wrenches.
pub(super) fn composite_groups(d: &mut Deriver<'_>, model: &Model) -> Vec<Composite> {
    rigid_groups(d, model)
        .into_iter()
        .map(|g| {
            let label = g.label();
            let s = spatial_inertia(d, &g, &label);
            let p = rotated(d, &s, &g.c);
            let (v0, w0) = root_partials(d, model, g.root);
            let m = group_mass_matrix(&p, &v0, &w0);
            let (force, moment) = inertia_wrench(d, &g, &label);
            Composite {
                bodies: g.members.into_iter().map(|m| m.name).collect(),
                root: g.root,
                m,
                force,
                moment,
            }
        })
        .collect()
}

/// Bodies with the same `F[C]W` whose centre, seen from the root point in `F`
/// axes, depends on parameters only, and whose partial velocities are exactly
/// `v0_r + w_r x r` (checked symbolically).
fn rigid_groups(d: &mut Deriver<'_>, model: &Model) -> Vec<RigidGroup> {
    let w = d.w;
    let speeds: Vec<Symbol> = model.speeds.iter().map(|s| sym(s)).collect();
    let kinds = d.kinds.clone();
    let pure = |e: &Atom| {
        symbols_of(e)
            .iter()
            .all(|s| *s == Symbol::PI || kinds.is_parameter(*s))
    };
    let w_w = d.omega[w.0].clone();
    let mut groups: Vec<RigidGroup> = Vec::new();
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
        let member = Member {
            name: b.name.clone(),
            r: r_f,
            mass: b.translational_mass.clone(),
            inertia: b.inertia.clone(),
        };
        match groups.iter_mut().find(|g| g.c == c && g.root == root) {
            Some(g) => g.members.push(member),
            None => groups.push(RigidGroup {
                c,
                root,
                frame: b.frame,
                members: vec![member],
            }),
        }
    }
    groups
}

/// `S = sum [[D, -D r~], [r~ D, I - r~ D r~]]` in `F` axes, every entry named
/// (parameters only, so it moves to the coefficients).
#[allow(clippy::needless_range_loop)] // (i, j) are matrix indices
fn spatial_inertia(d: &mut Deriver<'_>, g: &RigidGroup, label: &str) -> Vec<Vec<Atom>> {
    let mut sp: Vec<Vec<Atom>> = vec![vec![zero(); 6]; 6];
    for m in &g.members {
        let rx = skew(&m.r);
        let dr = mul_m(&m.mass, &rx);
        let rd = mul_m(&rx, &m.mass);
        let rdr = mul_m(&rx, &dr);
        for i in 0..3 {
            for j in 0..3 {
                sp[i][j] = &sp[i][j] + &m.mass[i][j];
                sp[i][3 + j] = &sp[i][3 + j] - &dr[i][j];
                sp[3 + i][j] = &sp[3 + i][j] + &rd[i][j];
                sp[3 + i][3 + j] = &sp[3 + i][3 + j] + &m.inertia[i][j] - &rdr[i][j];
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
    sn
}

/// `P = T^T S T`, `T = diag(C, C)`: the spatial inertia in working-frame axes.
#[allow(clippy::needless_range_loop)] // (r, s) and (i, j) are matrix positions
fn rotated(d: &mut Deriver<'_>, s: &[Vec<Atom>], c: &M3) -> Vec<Vec<Atom>> {
    let t = |i: usize, j: usize| -> Atom {
        if (i < 3) == (j < 3) {
            c[i % 3][j % 3].clone()
        } else {
            zero()
        }
    };
    let mut st = vec![vec![zero(); 6]; 6];
    for (i, row) in st.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            for k in 0..6 {
                *e += &s[i][k] * &t(k, j);
            }
        }
    }
    let mut pm = vec![vec![zero(); 6]; 6];
    for i in 0..6 {
        for j in i..6 {
            let mut e = zero();
            for (k, row) in st.iter().enumerate() {
                e += t(k, i) * &row[j];
            }
            let e = d.names.trig.simplify(&e);
            pm[i][j] = e.clone();
            pm[j][i] = e;
        }
    }
    pm
}

/// `G`: the partials of the root point's velocity and of `w_W` (W components).
fn root_partials(d: &mut Deriver<'_>, model: &Model, root: PointId) -> (Vec<V3>, Vec<V3>) {
    let speeds: Vec<Symbol> = model.speeds.iter().map(|s| sym(s)).collect();
    let w_w = d.omega[d.w.0].clone();
    let v_root = d.velocity(root);
    let v0 = speeds
        .iter()
        .map(|&u| map_v(&v_root, |e| d.names.d(e, u)))
        .collect();
    let w0 = speeds
        .iter()
        .map(|&u| map_v(&w_w, |e| d.names.d(e, u)))
        .collect();
    (v0, w0)
}

/// `G^T P G`.
fn group_mass_matrix(p: &[Vec<Atom>], v0: &[V3], w0: &[V3]) -> Vec<Vec<Atom>> {
    let g: Vec<[Atom; 6]> = v0
        .iter()
        .zip(w0)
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
    let n = g.len();
    let mut m = vec![vec![zero(); n]; n];
    for (r, row) in m.iter_mut().enumerate() {
        for (s, e) in row.iter_mut().enumerate() {
            for i in 0..6 {
                if g[r][i].is_zero() {
                    continue;
                }
                for j in 0..6 {
                    if !g[s][j].is_zero() {
                        *e += &g[r][i] * &p[i][j] * &g[s][j];
                    }
                }
            }
        }
    }
    m
}

/// The group's inertia wrench (u' = 0) about the root point, W components:
/// `a_k = a_O + (alpha~ + w~ w~) r_k` for every member (`r_k` constant in F).
fn inertia_wrench(d: &mut Deriver<'_>, g: &RigidGroup, label: &str) -> (V3, V3) {
    d.names.stage = format!("inertia wrench of rigid group {label}");
    let w_f = d.omega[g.frame.0].clone();
    let w_f = d.define_v(&format!("w_{label}_F"), &w_f, Simplify::Full);
    let alpha = map_v(&w_f, |e| d.names.dt(e));
    let alpha = d.define_v(&format!("alpha_{label}_F"), &alpha, Simplify::Full);
    let a_root = d.acceleration(g.root);
    let a_o = mul_v(&g.c, &a_root);
    let a_o = d.define_v(&format!("a0_{label}_F"), &a_o, Simplify::Full);
    let ws = skew(&w_f);
    let om = mul_m(&ws, &ws);
    let asw = skew(&alpha);
    let mut omega_m: M3 = std::array::from_fn(|_| v_zero());
    for (i, row) in omega_m.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e = d.names.define(
                &format!("Om_{label}_{}{}", i + 1, j + 1),
                &(&asw[i][j] + &om[i][j]),
                Simplify::Full,
            );
        }
    }
    let mut p = v_zero();
    let mut l = v_zero();
    let mut i_tot: M3 = std::array::from_fn(|_| v_zero());
    for m in &g.members {
        let acc = add(&a_o, &mul_v(&omega_m, &m.r));
        let f = mul_v(&m.mass, &acc);
        l = add(&l, &cross(&m.r, &f));
        p = add(&p, &f);
        i_tot = std::array::from_fn(|i| std::array::from_fn(|j| &i_tot[i][j] + &m.inertia[i][j]));
    }
    let iw = mul_v(&i_tot, &w_f);
    let tau = add(&mul_v(&i_tot, &alpha), &cross(&w_f, &iw));
    let p = d.define_v(&format!("P_{label}_F"), &p, Simplify::Full);
    let lt = d.define_v(&format!("L_{label}_F"), &add(&l, &tau), Simplify::Full);
    let force = scale(&int(-1), &mul_tv(&g.c, &p));
    let force = d.define_v(&format!("Fstar_{label}"), &force, Simplify::Full);
    let moment = scale(&int(-1), &mul_tv(&g.c, &lt));
    let moment = d.define_v(&format!("Mstar_{label}"), &moment, Simplify::Full);
    (force, moment)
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
