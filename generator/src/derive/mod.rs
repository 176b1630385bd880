//! The derivation: Kane's method on a [`crate::front::Model`] ([`kane`]), through
//! named quantities and calculus through them ([`names`], reduced by [`simplify`]),
//! the configuration analysis ([`configuration`]: what `M` depends on) and the first
//! derivatives of a vehicle's equations ([`jacobian`]; with respect to its parameters,
//! [`sensitivity`]).
//!
//! The derivation offers candidate forms of `M` and `f` ([`kane::Derivation`]); the
//! backend, which can compile them, chooses ([`crate::backend::choose`]). Nothing here
//! compiles or emits code.

pub mod configuration;
pub mod jacobian;
pub mod kane;
pub mod names;
pub mod sensitivity;
pub mod simplify;
