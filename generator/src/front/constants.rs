//! The numbers the generator writes into the equations as symbols of their
//! own, so that the derivation keeps them apart from the model's quantities:
//! they are fixed like parameters, but no user sets them.

use crate::algebra::expr::{sym, var};
use symbolica::prelude::*;

/// A constant of the equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Constant {
    /// The smallest positive `f64`, added to a squared speed where it divides,
    /// so that zero relative velocity gives zero drag rather than `0/0`
    /// ([`crate::front::prelude::ratio_or_zero`]).
    Tiny,
    /// `1e-150`, which the derivatives add where a square root vanishes, so that
    /// the derivative of `|v| v` at `v = 0` is its limit, 0 (its reciprocal
    /// square, `1e300`, stays finite).
    Guard,
}

impl Constant {
    /// Every constant.
    pub const ALL: [Constant; 2] = [Constant::Tiny, Constant::Guard];

    /// Its symbol's name.
    pub fn name(self) -> &'static str {
        match self {
            Constant::Tiny => "tiny",
            Constant::Guard => "tiny_d",
        }
    }

    /// Its symbol.
    pub fn symbol(self) -> Symbol {
        sym(self.name())
    }

    /// It as an expression.
    pub fn atom(self) -> Atom {
        var(self.name())
    }

    /// The Rust expression of its value in the emitted code.
    pub fn rust(self) -> &'static str {
        match self {
            Constant::Tiny => "f64::MIN_POSITIVE",
            Constant::Guard => "1e-150",
        }
    }

    /// The constant called `name`, if one is.
    pub fn named(name: &str) -> Option<Constant> {
        Constant::ALL.into_iter().find(|c| c.name() == name)
    }
}
