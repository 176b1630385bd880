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

use crate::algebra::expr::{name_of, symbols_of};
use crate::algebra::vector::{M3, V3};
use crate::derive::names::Names;
use crate::error::{Error, Result};
use crate::front::{Constant, Model, PointDef};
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

/// The derived equations, one form each (the backend's choice among a
/// [`Derivation`]'s candidates).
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
}

impl Equations {
    /// The upper triangle of `M`, row by row: what the generated code computes (and
    /// mirrors).
    pub fn mass_upper(&self) -> Vec<Atom> {
        upper(&self.mass_matrix)
    }
}

/// The upper triangle of a symmetric matrix, row by row.
pub fn upper(m: &[Vec<Atom>]) -> Vec<Atom> {
    (0..m.len()).flat_map(|r| m[r][r..].to_vec()).collect()
}

/// What the derivation offers: `M` and `f` in every form it derived, each the
/// cheapest for some kind of model, for the backend to choose from
/// (`crate::backend::choose`); the rest as for [`Equations`].
pub struct Derivation {
    /// Named intermediate quantities, of every candidate.
    pub names: Names,
    /// `M` three ways: dot products of partial velocities in the bodies' own
    /// frames; the same with each entry written flat where that stays small (a
    /// short chain's entries reduce to their closed form); by columns through the
    /// backward pass (O(N^2) where the dot products are O(N^3): it wins on long
    /// chains).
    pub mass_matrix: Vec<Vec<Vec<Atom>>>,
    /// `f`: by the backward pass in working-frame components, and, for a small
    /// `f`, the same in each point's and frame's own axes, with the forces carried
    /// unrotated named or written out (a short chain hanging off a fixed point is
    /// cheaper in its own axes; a vehicle whose forces are written in its working
    /// frame, and a long chain, in the working frame).
    pub forcing: Vec<Vec<Atom>>,
    /// `q'`.
    pub kinematics: Vec<Atom>,
    /// Sines and cosines needed.
    pub trig: Vec<Trig>,
    /// The attitude, when the model has one.
    pub attitude: Option<Attitude>,
    /// Where the bodies and particles are, for drawing.
    pub layout: Layout,
}

impl Derivation {
    /// The equations with form `m` of `M` and form `f` of `f`.
    pub fn into_equations(self, m: usize, f: usize) -> Equations {
        Equations {
            names: self.names,
            mass_matrix: self.mass_matrix.into_iter().nth(m).expect("a form of M"),
            forcing: self.forcing.into_iter().nth(f).expect("a form of f"),
            kinematics: self.kinematics,
            trig: self.trig,
            attitude: self.attitude,
            layout: self.layout,
        }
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

/// Derive `M`, `f` and `q'` of `model`, in their candidate forms.
pub fn derive(model: &Model) -> Result<Derivation> {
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
    let mass_matrix = mass_matrices(&mut d, model, &bodies, &particles, &composite);
    let loads = Loads {
        res: &res,
        spins: &spins,
        composite: &composite,
        grouped: &grouped,
    };
    let forcing = forcings(&mut d, model, &loads);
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
    let derivation = Derivation {
        names: d.names,
        mass_matrix,
        forcing,
        kinematics: model.kinematics.clone(),
        trig,
        attitude,
        layout,
    };
    check_symbols(model, &derivation)?;
    Ok(derivation)
}

/// `M`'s candidate forms (see [`Derivation::mass_matrix`]).
fn mass_matrices(
    d: &mut deriver::Deriver<'_>,
    model: &Model,
    bodies: &[bodies::BodyTerms],
    particles: &[assemble::ParticleTerms],
    composite: &[composite::Composite],
) -> Vec<Vec<Vec<Atom>>> {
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
    vec![dots, flat, columns]
}

/// What the passes that give `f` start from: the resultants, the inertia torques,
/// the rigid groups and their bodies.
struct Loads<'a> {
    res: &'a assemble::Resultants,
    spins: &'a [bodies::Spin],
    composite: &'a [composite::Composite],
    grouped: &'a [String],
}

/// `f`'s candidate forms (see [`Derivation::forcing`]). Only a small `f` gets the
/// own-axes forms: past a few hundred operations (the longer pendulums, both
/// MAARCO variants) they always compiled larger, since their single-angle DCMs pay
/// off on a short chain off a fixed point, whose `f` is small, and deriving and
/// compiling two more forms of a large `f` costs more regeneration time than any
/// other stage.
fn forcings(d: &mut deriver::Deriver<'_>, model: &Model, l: &Loads<'_>) -> Vec<Vec<Atom>> {
    /// The largest `f` (working-frame pass, operations as written over its names)
    /// for which the own-axes forms are derived.
    const TRY_OWN_AXES: usize = 250;
    let in_w = assemble::generalized_forcing(d, l.res, l.spins, l.composite);
    if d.names.cost_as_written(&in_w) > TRY_OWN_AXES {
        return vec![in_w];
    }
    let own = assemble::generalized_forcing_local(d, model, l.res, l.composite, l.grouped, false);
    let own_inline =
        assemble::generalized_forcing_local(d, model, l.res, l.composite, l.grouped, true);
    vec![in_w, own, own_inline]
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
fn check_symbols(model: &Model, eq: &Derivation) -> Result<()> {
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
    let mut outputs: Vec<Atom> = eq.forcing.iter().flatten().cloned().collect();
    for m in &eq.mass_matrix {
        outputs.extend(m.iter().flatten().cloned());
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
