//! The configuration level, between the parameters and the state.
//!
//! The inputs the mass matrix depends on (for MAARCO the arm angles and the
//! sliding-mass positions) change rarely: a simulator keeps them fixed over
//! many calls and refactors `M` only when they move. Everything of `f` that
//! depends on them and the parameters only (their sines and cosines, the
//! products with geometry) is then also computed once per configuration, in
//! the generated `Configuration`, and the per-call part keeps the work that
//! involves the state and the fast inputs.

use crate::algebra::expr::symbols_of;
use crate::derive::kane::Equations;
use crate::front::{Model, SymbolKind, SymbolKinds};
use std::collections::HashSet;
use symbolica::prelude::*;

/// The configuration inputs of a model.
pub struct Configuration {
    /// Symbols that are constant for one configuration: the inputs' values and
    /// the sines and cosines of those that are angles.
    pub symbols: HashSet<Symbol>,
    /// The inputs, by field name, in the model's input order.
    pub inputs: Vec<String>,
}

/// The configuration of `model`: the inputs `M` depends on, when `M` depends
/// on nothing else that changes (no coordinate, speed or input derivative).
/// `None` when `M` depends on the state (as for a pendulum) or on no input.
pub fn configuration(
    model: &Model,
    eq: &Equations,
    mass: &[Atom],
    is_param: &dyn Fn(Symbol) -> bool,
) -> Option<Configuration> {
    let named: HashSet<Symbol> = eq.names.list.iter().map(|q| q.sym).collect();
    let mut base: HashSet<Symbol> = HashSet::new();
    for e in mass {
        base.extend(symbols_of(e));
    }
    for i in eq.names.closure(mass) {
        base.extend(symbols_of(&eq.names.list[i].def));
    }
    base.retain(|s| !named.contains(s) && *s != Symbol::PI && !is_param(*s));
    let mut symbols = HashSet::new();
    let mut values: HashSet<usize> = HashSet::new();
    let kinds = SymbolKinds::of(model);
    for s in base {
        let angle = eq
            .trig
            .iter()
            .find(|t| t.sin == s || t.cos == s)
            .map(|t| t.angle);
        for value in angle.map_or_else(|| vec![s], |a| base_angles(eq, a)) {
            // Only the value of a scalar input (the first of its chain) qualifies.
            let Some(SymbolKind::Input { input, order: 0 }) = kinds.get(value) else {
                return None;
            };
            values.insert(input);
            symbols.insert(value);
        }
        symbols.insert(s);
    }
    if values.is_empty() {
        return None;
    }
    // The sines and cosines of a configuration angle (or of a sum of them)
    // are configuration symbols too.
    for t in &eq.trig {
        if base_angles(eq, t.angle).iter().all(|a| symbols.contains(a)) {
            symbols.insert(t.sin);
            symbols.insert(t.cos);
        }
    }
    let inputs = (0..model.inputs.len())
        .filter(|k| values.contains(k))
        .map(|k| model.inputs[k].name.clone())
        .collect();
    Some(Configuration { symbols, inputs })
}

/// [`configuration`] of `model`'s `M` (its upper triangle), the parameters and the
/// constants counting as parameters.
pub fn of_model(model: &Model, eq: &Equations) -> Option<Configuration> {
    let kinds = SymbolKinds::of(model);
    configuration(model, eq, &eq.mass_upper(), &|x: Symbol| kinds.is_fixed(x))
}

/// The coordinates or inputs a (possibly derived) angle sums.
fn base_angles(eq: &Equations, angle: Symbol) -> Vec<Symbol> {
    match eq
        .trig
        .iter()
        .find(|t| t.angle == angle)
        .and_then(|t| t.sum)
    {
        Some((prev, step)) => {
            let mut v = base_angles(eq, prev);
            v.extend(base_angles(eq, step));
            v
        }
        None => vec![angle],
    }
}
