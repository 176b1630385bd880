//! Inputs ("specified" quantities): applied scalars, prescribed motions with
//! their time derivatives, and 3-vectors in the root frame.

use symbolica::prelude::*;

/// How an input enters the equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// An applied quantity (a force, a thrust): its value only.
    Applied,
    /// A prescribed motion, with this many time derivatives.
    Prescribed(usize),
    /// A 3-vector of applied quantities in the root frame (components `_x`, `_y`, `_z`).
    Vector,
}

/// An input: a scalar with its time derivatives, or a 3-vector.
#[derive(Clone, Debug)]
pub struct Input {
    /// Field name in the generated `Inputs` (for vector inputs, the vector's name).
    pub name: String,
    /// Symbols of the value and its time derivatives, in order (value, first,
    /// second...); for a vector input, its three components.
    pub chain: Vec<String>,
    /// How it enters the equations.
    pub kind: InputKind,
    /// Default value of the value (its derivatives default to zero).
    pub default: Atom,
    /// Unit (SI) of the value.
    pub unit: String,
    /// One-line description, without the unit.
    pub doc: String,
}

impl Input {
    /// True for a 3-vector input.
    pub fn is_vector(&self) -> bool {
        self.kind == InputKind::Vector
    }
}
