//! Independent numeric verification of the MAARCO equations of motion.
//!
//! - [`reference`](mod@reference): a plain-f64 implementation of `/work/shared/MODEL.md`
//!   (dual-number differentiation, Kane's equations assembled numerically),
//!   sharing no code with the Symbolica generator;
//! - [`steady`]: closed-form terminal speeds of the paper's cases 5.1 and 5.2;
//! - [`sampling`], [`linalg`], [`integrate`]: deterministic test points, small
//!   dense algebra and RK4 for the test suites in `tests/`.
//!
//! The cross-check against the generated crate lives in `tests/cross_check.rs`.

#![warn(missing_docs)]

pub mod integrate;
pub mod linalg;
pub mod reference;
pub mod sampling;
pub mod steady;
