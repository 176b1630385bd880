//!
//! Kane's equations of motion, emitted by the MAARCO generator as flat,
//! allocation-free, panic-free `f64` code. No dependencies; `no_std`. With the
//! default `std` feature, square roots and sines use the standard library;
//! without it, the portable implementations of [`math`].
//!
//! Each model module has `Params`, `Inputs`, `mass_matrix`, `forcing` and
//! `kinematics`: solve `M u' = f`, integrate `q' = W(q) u`. `Coefficients`
//! holds the parameter-only work, done once per parameter set; the `_with`
//! functions take it and do only the per-call part.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

pub mod math;
