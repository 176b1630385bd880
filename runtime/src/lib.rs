//! `maarco-runtime`: the simulator for the MAARCO rover around the generated Kane's-method
//! equations (`maarco-generated`), and the `maarco` command-line tool.
//!
//! Layout: [`model`] (the trait a rover model implements), [`integrator`] (variable-order
//! Adams, Dormand-Prince 8(5,3) and 5(4)), [`attitude`] (Euler angles, quaternions), [`dynamics`] (`M u' = f` and
//! the kinematics as an ODE), [`spd6`] (the 6x6 block solve), [`sim`] (one simulation),
//! [`batch`] (independent simulations on several threads),
//! [`scenario`] (TOML scenario files and
//! input profiles), [`paper`] (the six paper cases), [`csv`], [`plot`], [`summary`],
//! [`outdir`] (safe output directories), [`eval`] (the JSON `eval` command), [`cli`].
//! [`rover`] adapts the generated MAARCO equations to [`model`].
#![warn(missing_docs)]

pub mod attitude;
pub mod batch;
pub mod cli;
pub mod csv;
pub mod dynamics;
pub mod eval;
pub mod integrator;
pub mod model;
pub mod outdir;
pub mod paper;
pub mod plot;
pub mod rover;
pub mod scenario;
pub mod sim;
pub mod spd6;
pub mod summary;
