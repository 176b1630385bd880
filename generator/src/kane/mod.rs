//! Kane's method: velocities and accelerations transported along the point
//! offsets, partial velocities, generalized active and inertia forces by a
//! backward pass over the point and frame trees, and `M u' = f` (docs/model.md
//! section 8), all as named, staged quantities.
//!
//! [`derive`](fn@derive) runs the stages in order, one module each: [`frames`] (DCMs,
//! angular velocities, rates of the base symbols), `deriver` (positions,
//! velocities and accelerations by transport along the offsets, partial
//! velocities, the view force laws get), `composite` (rigid groups), `bodies`
//! (per-body terms and shared inertia torques), `assemble` (resultants, `f`,
//! `M`), `generalized` (the backward pass that turns forces into `f` and,
//! for long chains, `M` by columns; in working-frame or in own-frame
//! components), `local` (partial velocities in the bodies' own frames, for `M`
//! by dot products, and accelerations in the points' own frames, for `f`).

mod assemble;
mod bodies;
mod composite;
mod deriver;
pub mod frames;
mod generalized;
mod local;

use crate::error::{Error, Result};
use crate::expr::{name_of, symbols_of};
use crate::front::{Constant, Model, PointDef};
use crate::names::Names;
use crate::vector::{M3, V3};
use symbolica::prelude::*;

/// A sine/cosine pair computed from an angle symbol in the emitted code.
#[derive(Clone, Debug)]
pub struct Trig {
    /// The angle (a coordinate or an input).
    pub angle: Symbol,
    /// Its sine symbol.
    pub sin: Symbol,
    /// Its cosine symbol.
    pub cos: Symbol,
    /// For a derived angle (the angle of a chain of rotations about one axis),
    /// `(previous, step)`: it is `previous + step`, emitted as one addition
    /// after `previous`; `None` for a coordinate or an input.
    pub sum: Option<(Symbol, Symbol)>,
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
    /// Where the bodies and particles are, for drawing.
    pub layout: Layout,
    /// The first derivatives, for a vehicle model
    /// ([`crate::jacobian::derive_with_jacobians`]).
    pub jacobians: Option<crate::jacobian::Jacobians>,
}

impl Equations {
    /// The upper triangle of `M`, row by row: what the generated code computes (and
    /// mirrors).
    pub fn mass_upper(&self) -> Vec<Atom> {
        let nu = self.mass_matrix.len();
        (0..nu)
            .flat_map(|r| (r..nu).map(move |s| (r, s)))
            .map(|(r, s)| self.mass_matrix[r][s].clone())
            .collect()
    }
}

/// Where every body and particle is relative to the working frame and its
/// point's root (for a vehicle: the chassis centre), in names.
pub struct Layout {
    /// Per body: centre of mass, working-frame components.
    pub positions: Vec<V3>,
    /// Per body: `B[C]W`.
    pub rotations: Vec<M3>,
    /// Per particle: position, working-frame components.
    pub particles: Vec<V3>,
}

fn model_error(model: &Model, message: String) -> Error {
    Error::Model {
        model: model.name.clone(),
        message,
    }
}

/// Derive `M`, `f` and `q'` of `model`.
pub fn derive(model: &Model) -> Result<Equations> {
    validate(model)?;
    let (trig, pairs) = frames::trig_table(model);
    let mut names = Names::new(pairs);
    frames::declare_rates(model, &mut names);
    let kinematics = frames::frame_kinematics(model, &mut names, &trig);
    let attitude = kinematics.attitude.clone();
    let mut d = deriver::Deriver::new(model, names, kinematics);
    let composite = composite::composite_groups(&mut d, model);
    let grouped: Vec<String> = composite.iter().flat_map(|g| g.bodies.clone()).collect();
    let bodies = bodies::body_terms(&mut d, model);
    let spins = bodies::spins(&mut d, model, &bodies, &grouped);
    let (res, particles) = assemble::resultants(&mut d, model, &bodies, &grouped);
    let mass_matrix = mass_matrix(&mut d, model, &bodies, &particles, &composite);
    let forcing = forcing(
        &mut d,
        model,
        &trig,
        &mass_matrix,
        &res,
        &spins,
        &composite,
        &grouped,
    )?;
    if let Some(why) = d.names.missing.take() {
        return Err(model_error(model, why));
    }
    if let Some(why) = d.problems.first() {
        return Err(model_error(model, why.clone()));
    }
    // After the equations: the layout's names never enter M or f.
    d.names.stage = "layout (for drawing)".into();
    let w = d.w;
    let layout = Layout {
        positions: model.bodies.iter().map(|b| d.position(b.cm)).collect(),
        rotations: model.bodies.iter().map(|b| d.dcm(b.frame, w)).collect(),
        particles: model
            .particles
            .iter()
            .map(|p| d.position(p.point))
            .collect(),
    };
    let mut trig = trig;
    trig.append(&mut d.derived_trig);
    let eq = Equations {
        names: d.names,
        mass_matrix,
        forcing,
        kinematics: model.kinematics.clone(),
        trig,
        attitude,
        layout,
        jacobians: None,
    };
    check_symbols(model, &eq)?;
    Ok(eq)
}

/// `M` three ways, the smallest kept (by its operation count as written, over
/// every name it needs; the choice is deterministic): dot products of partial
/// velocities in the bodies' own frames, the same with each entry written flat
/// where that stays small (a short chain's entries reduce to their closed
/// form), and by columns through the backward pass (O(N^2) where the dot
/// products are O(N^3): it wins on long chains).
fn mass_matrix(
    d: &mut deriver::Deriver<'_>,
    model: &Model,
    bodies: &[bodies::BodyTerms],
    particles: &[assemble::ParticleTerms],
    composite: &[composite::Composite],
) -> Vec<Vec<Atom>> {
    /// Terms an entry may have at every step of its flattening.
    const FLAT_TERMS: usize = 20;
    let dots = assemble::mass_matrix(d, model, particles, composite);
    let flat: Vec<Vec<Atom>> = dots
        .iter()
        .map(|row| {
            row.iter()
                .map(|e| local::flat_if_small(&d.names, e, FLAT_TERMS).unwrap_or_else(|| e.clone()))
                .collect()
        })
        .collect();
    let columns = assemble::mass_matrix_by_columns(d, model, bodies, particles, composite);
    let cost = |m: &[Vec<Atom>]| {
        let entries: Vec<Atom> = m
            .iter()
            .enumerate()
            .flat_map(|(r, row)| row[r..].to_vec())
            .collect();
        cost_as_written(&d.names, &entries)
    };
    let costs = [cost(&dots), cost(&flat), cost(&columns)];
    let best = (0..3).min_by_key(|&i| costs[i]).expect("three");
    [dots, flat, columns].into_iter().nth(best).expect("three")
}

/// `f` three ways, the one whose program with `M` (upper triangle) compiles to
/// fewer operations kept (the count the emitted `mass_matrix_and_forcing`
/// has; deterministic): the backward pass in working-frame components, and the
/// same in each point's and frame's own axes (relative DCMs, single joint
/// angles; see `generalized::generalized_forces_local`), with the forces
/// carried unrotated named or written out. A short chain hanging
/// off a fixed point is cheaper in its own axes; a vehicle whose forces are
/// written in its working frame, and a long chain, in the working frame. Only
/// a small `f` gets the other two tried (see `TRY_OWN_AXES`): a large one
/// would cost regeneration hundreds of milliseconds for candidates that lose.
#[allow(clippy::too_many_arguments)] // the stages' outputs it chooses between
fn forcing(
    d: &mut deriver::Deriver<'_>,
    model: &Model,
    trig: &[Trig],
    mass_matrix: &[Vec<Atom>],
    res: &assemble::Resultants,
    spins: &[bodies::Spin],
    composite: &[composite::Composite],
    grouped: &[String],
) -> Result<Vec<Atom>> {
    /// The largest `f` (working-frame pass, operations as written over its
    /// names) for which the other two are tried. Deriving them and compiling
    /// three programs costs ~20 ms at 135 ops (pendulum4) but ~250 ms at
    /// 6600 (maarco_strip), and past ~300 ops (pendulum8 and up, maarco,
    /// maarco_strip) the own-axes candidates always compiled larger: their
    /// single-angle DCMs pay off on a short chain off a fixed point, whose
    /// `f` is small.
    const TRY_OWN_AXES: usize = 250;
    let in_w = assemble::generalized_forcing(d, res, spins, composite);
    if cost_as_written(&d.names, &in_w) > TRY_OWN_AXES {
        return Ok(in_w);
    }
    let own = assemble::generalized_forcing_local(d, model, res, composite, grouped, false);
    let own_inline = assemble::generalized_forcing_local(d, model, res, composite, grouped, true);
    let mut trig = trig.to_vec();
    trig.extend(d.derived_trig.iter().cloned());
    let upper: Vec<Atom> = (0..mass_matrix.len())
        .flat_map(|r| mass_matrix[r][r..].to_vec())
        .collect();
    let cost = |f: &[Atom]| -> Result<usize> {
        let outputs: Vec<Atom> = upper.iter().chain(f).cloned().collect();
        let settings = crate::optimize::Settings::default();
        let c = crate::optimize::compile("forcing choice", &d.names, &outputs, settings)?;
        Ok(crate::measure::count_with_trig(&c, &trig)?.total())
    };
    // The first of the cheapest, so a tie keeps the working frame.
    let mut best = (cost(&in_w)?, in_w);
    for f in [own, own_inline] {
        let c = cost(&f)?;
        if c < best.0 {
            best = (c, f);
        }
    }
    Ok(best.1)
}

/// The operations of `entries` as written, over every name they need (before
/// common-subexpression elimination): what the choices between derivations
/// compare.
fn cost_as_written(names: &Names, entries: &[Atom]) -> usize {
    let named: usize = names
        .closure(entries)
        .iter()
        .map(|&i| crate::snapshot::cost(&names.list[i].def))
        .sum();
    named + entries.iter().map(crate::snapshot::cost).sum::<usize>()
}

fn validate(model: &Model) -> Result<()> {
    let err = |m: String| Err(model_error(model, m));
    if let Some(why) = model.problems.first() {
        return err(why.clone());
    }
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
fn check_symbols(model: &Model, eq: &Equations) -> Result<()> {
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
    known.extend(Constant::ALL.map(|c| c.name().to_string()));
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
                return Err(model_error(
                    model,
                    format!("`{n}`{at} is not a declared parameter, input, coordinate or speed"),
                ));
            }
        }
    }
    Ok(())
}
