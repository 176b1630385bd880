//!
//! Kane's equations of motion, emitted by the MAARCO generator as flat,
//! allocation-free, panic-free `f64` code. `no_std`, no dependencies by default.
//! With the default `std` feature, square roots and sines use the standard
//! library; on bare metal (`default-features = false, features = ["libm"]`) the
//! `libm` crate's, its one optional dependency ([`math`]).
//!
//! Each model module has `INFO` (its metadata: [`model::ModelInfo`]), `Params`
//! (`Params::builder()` sets parameters by name and derives the others),
//! `Inputs`, and `mass_matrix`, `forcing`, `kinematics` and `layout` from the
//! parameters: solve `M u' = f`, integrate `q' = W(q) u`. `Coefficients` holds
//! the parameter-only work, done once per parameter set, and its methods
//! (`k.mass_matrix(q, inputs)`, `k.forcing(q, u, inputs)`) do only the per-call
//! part; a model whose `M` depends on inputs only adds a `Configuration`, the
//! configuration-only work, with the same methods (`c.forcing(q, u, inputs)`).
//! A vehicle model's `Model` implements [`model::Vehicle`]; [`with_vehicle`]
//! picks one by name.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

pub mod math;
pub mod model;
