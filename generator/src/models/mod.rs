//! The models this generator ships.

pub mod maarco;
pub mod pendulum;
