//! Independent numeric verification of the MAARCO equations of motion.
//!
//! - [`reference`](mod@reference): a numeric implementation of the project's model
//!   statement, `docs/model.md` in the repository (`../docs/model.md` from this crate's
//!   root; "MODEL.md section N" in these docs means its section N): frame algebra
//!   generic over f64 and dual numbers, Kane's equations assembled numerically, both drag
//!   laws and exact Jacobians, sharing no code with the Symbolica generator;
//! - [`steady`]: closed-form terminal speeds of the paper's cases 5.1 and 5.2;
//! - [`integrate`], [`simulate`]: the reference's own integrators (RK4, and an adaptive
//!   Gragg-Bulirsch-Stoer extrapolation) and its simulation of a scenario (quaternion
//!   attitude, input profiles with breakpoints, noisy synthetic data as CSV), sharing
//!   nothing with the runtime;
//! - [`sampling`], [`linalg`]: deterministic test points and small dense algebra for
//!   the test suites in `tests/`.
//!
//! The cross-check against the generated crate lives in `tests/cross_check.rs`.

#![warn(missing_docs)]

pub mod integrate;
pub mod linalg;
pub mod reference;
pub mod sampling;
pub mod simulate;
pub mod steady;
