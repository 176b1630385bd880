//! Everything a model file imports: `use crate::front::prelude::*;`. The model
//! vocabulary, expression and vector helpers, quadrature rules; nothing of the
//! derivation.

pub use crate::algebra::expr::{frac, int, zero};
pub use crate::algebra::vector::{M3, V3, add, cross, diag, mul_tv, scale, sub, unit, v_zero};
pub use crate::front::frames::{angle, cos_of, dcm_of, quarter_turns, rx, ry, rz, sin_of};
pub use crate::front::quadrature::{GAUSS_CHEBYSHEV2_6, GAUSS_LEGENDRE_6, Rule};
pub use crate::front::{
    AddedMass, AddedMassLaw, Body, BodyKind, Domain, FluidMotion, ForceContext, FrameId, Model,
    Parameter, PointId, Section, Shape,
};
pub use symbolica::prelude::Atom;

use crate::front::Constant;
use symbolica::prelude::AtomCore;

/// Symbolica's exact constant `pi`, for formulas.
pub fn pi() -> Atom {
    Atom::var(symbolica::atom::Symbol::PI)
}

/// `x/2`, a frequent factor in the paper's geometry.
pub fn half(x: &Atom) -> Atom {
    x * &frac(1, 2)
}

/// `x^2`.
pub fn sq(x: &Atom) -> Atom {
    x * x
}

/// `x^(1/2)`.
pub fn sqrt(x: &Atom) -> Atom {
    x.pow(frac(1, 2))
}

/// `num / den`, taken as 0 where `num` and `den` vanish together (a drag law
/// at zero relative velocity): the emitted code adds the smallest positive
/// `f64` to `den`.
pub fn ratio_or_zero(num: Atom, den: Atom) -> Atom {
    num / (den + Constant::Tiny.atom())
}

/// The declared quantity (parameter, input, coordinate, speed) called `name`;
/// a name the model does not declare is reported when the model is derived.
pub fn symbol(name: &str) -> Atom {
    crate::algebra::expr::var(name)
}

/// [`symbol`] of each of `names`.
pub fn symbols<const N: usize>(names: [&str; N]) -> [Atom; N] {
    names.map(symbol)
}
