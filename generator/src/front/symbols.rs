//! What each symbol of a model is: the one answer to "is this a parameter?"
//! that the derivation, the staging and the snapshots ask.

use crate::front::{Constant, Model};
use std::collections::HashMap;
use symbolica::prelude::*;

/// What a declared symbol stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SymbolKind {
    /// A parameter (its index in `Model::params`).
    Parameter(usize),
    /// A constant of the equations.
    Constant(Constant),
    /// An input's value (`order` 0) or one of its time derivatives.
    Input {
        /// The input's index in `Model::inputs`.
        input: usize,
        /// Which derivative.
        order: usize,
    },
    /// A component of a vector input.
    InputComponent {
        /// The input's index in `Model::inputs`.
        input: usize,
        /// The component (0, 1, 2).
        axis: usize,
    },
    /// A generalized coordinate (its index).
    Coordinate(usize),
    /// A generalized speed (its index).
    Speed(usize),
}

impl SymbolKind {
    /// Fixed for one parameter set: a parameter or a constant, what the
    /// generated `Coefficients` may compute once.
    pub fn is_fixed(self) -> bool {
        matches!(self, SymbolKind::Parameter(_) | SymbolKind::Constant(_))
    }
}

/// The kinds of a model's symbols, by name (looking a name up creates no symbol:
/// Symbolica orders terms by when symbols were created).
#[derive(Clone, Debug, Default)]
pub struct SymbolKinds {
    by_name: HashMap<String, SymbolKind>,
}

impl SymbolKinds {
    /// The kinds of `model`'s declared symbols and of the constants.
    pub fn of(model: &Model) -> SymbolKinds {
        let mut by_name = HashMap::new();
        for c in Constant::ALL {
            by_name.insert(c.name().to_string(), SymbolKind::Constant(c));
        }
        for (k, p) in model.params.iter().enumerate() {
            by_name.insert(p.name.clone(), SymbolKind::Parameter(k));
        }
        for (input, i) in model.inputs.iter().enumerate() {
            for (n, c) in i.chain.iter().enumerate() {
                let kind = if i.is_vector() {
                    SymbolKind::InputComponent { input, axis: n }
                } else {
                    SymbolKind::Input { input, order: n }
                };
                by_name.insert(c.clone(), kind);
            }
        }
        for (k, q) in model.coordinates.iter().enumerate() {
            by_name.insert(q.clone(), SymbolKind::Coordinate(k));
        }
        for (k, u) in model.speeds.iter().enumerate() {
            by_name.insert(u.clone(), SymbolKind::Speed(k));
        }
        SymbolKinds { by_name }
    }

    /// What `s` is; `None` for a symbol the model does not declare (a name of
    /// the derivation, a sine or cosine, an attitude entry, `pi`).
    pub fn get(&self, s: Symbol) -> Option<SymbolKind> {
        self.by_name.get(s.get_stripped_name()).copied()
    }

    /// True when `s` is fixed for a parameter set ([`SymbolKind::is_fixed`]).
    pub fn is_fixed(&self, s: Symbol) -> bool {
        self.get(s).is_some_and(SymbolKind::is_fixed)
    }

    /// True when `s` is a parameter.
    pub fn is_parameter(&self, s: Symbol) -> bool {
        matches!(self.get(s), Some(SymbolKind::Parameter(_)))
    }
}

impl Model {
    /// What each symbol of this model is: `model.symbol_kinds().get(s)`.
    pub fn symbol_kinds(&self) -> SymbolKinds {
        SymbolKinds::of(self)
    }
}
