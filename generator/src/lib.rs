//! The MAARCO Kane generator: derives Kane's equations of motion of a model
//! described in the vocabulary of the paper (frames, points, bodies, forces)
//! with Symbolica, and emits them as flat, allocation-free `no_std` Rust.
//!
//! The pipeline, one module each:
//! [`front`] (the model vocabulary; the models in [`models`] import its prelude)
//! → [`kane`] (derivation, through [`names`] and
//! [`simplify`]) → [`hoist`] (parameter-only work out of the per-call part) →
//! [`optimize`] (Symbolica's evaluator, then [`passes`] over its instruction
//! list) → [`emit`], [`module`]
//! (Rust) → [`regenerate`] (files, `--check`). [`snapshot`] prints the
//! equations for review.
//!
//! All Symbolica work must run in one thread of one process (licence
//! restriction without a key).

#![warn(missing_docs)]

mod common_factors;
pub mod configuration;
mod constant_folding;
pub mod emit;
pub mod error;
pub mod expr;
mod flatten;
pub mod front;
pub mod hoist;
pub mod jacobian;
pub mod kane;
pub mod measure;
pub mod models;
pub mod module;
pub mod names;
pub mod optimize;
pub mod passes;
pub mod regenerate;
mod shared_pairs;
pub mod simplify;
mod slots;
pub mod snapshot;
mod value_numbering;
pub mod vector;
