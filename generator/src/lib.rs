//! The MAARCO Kane generator: derives Kane's equations of motion of a model
//! described in the vocabulary of the paper (frames, points, bodies, forces)
//! with Symbolica, and emits them as flat, allocation-free `no_std` Rust.
//!
//! The crate is layered; a module uses only the layers below its own (`cargo
//! xtask check-deps` checks it, and that no folder's modules use each other in
//! a circle):
//!
//! 1. [`error`], [`algebra`]: the error type; expressions and 3-vectors.
//! 2. [`front`]: the model vocabulary and the prelude a model file imports;
//!    [`cost`]: the one cost model (operations as written, and as compiled).
//! 3. [`models`]: the shipped model files and their registry,
//!    [`models::SHIPPED`]; [`derive`]: Kane's method, through named quantities,
//!    the configuration analysis and the Jacobians, offering candidate forms.
//! 4. [`backend`]: the choice between those forms, hoisting, Symbolica's
//!    optimizer and the passes over its instruction list, the emitted Rust.
//! 5. [`review`]: the equation snapshots and the experiments of
//!    `maarco-review` (operation counts, stage profiles).
//! 6. [`regenerate`]: the files `cargo xtask regenerate` writes, and `--check`.
//!
//! Two binaries: `maarco-generate` (regenerate, `--check`, the model list) and
//! `maarco-review` (the review experiments). All Symbolica work must run in one
//! thread of one process (its licence without a key).

#![warn(missing_docs)]

pub mod algebra;
pub mod backend;
pub mod cost;
pub mod derive;
pub mod error;
pub mod front;
pub mod models;
pub mod regenerate;
pub mod review;
