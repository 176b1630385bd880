//! Expressions and vectors: the algebra every layer above is written in (Symbolica
//! atoms by name, numbers, 3-vectors and 3x3 matrices of them).

pub mod expr;
pub mod vector;
