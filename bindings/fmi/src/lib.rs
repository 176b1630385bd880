//! `maarco-fmi`: the MAARCO vehicle models as FMI 3.0 FMUs, Model Exchange and
//! Co-Simulation in one, for Simulink, OpenModelica, Dymola, FMPy and any other FMI 3.0
//! importer. The crate is the FMU's binary (a `cdylib` exporting the FMI 3.0 C API,
//! [`api`]) and the writer of its `modelDescription.xml` ([`description`], run by the
//! `maarco-fmu` program that `cargo xtask fmu` calls to pack `target/fmu/NAME.fmu`).
//!
//! Everything comes from the generated metadata and goes through the core of
//! `maarco-sim` (the registry of vehicle models, parameter resolution, the
//! [`Workspace`](maarco_sim::vehicles::Workspace)): one binary serves every vehicle
//! model, the instantiation token says which; nothing here names a parameter or an input.
//!
//! - [`variables`]: the FMU's variables from `INFO` (the state is the simulator's
//!   quaternion layout; how the initial state is set).
//! - [`units`]: unit strings as FMI unit definitions.
//! - [`point`]: the state derivative, Euler angles and kinetic energy at one point.
//! - [`structure`]: the model structure (dependencies), probed from the core.
//! - [`description`]: `modelDescription.xml` and the instantiation token.
//! - [`derivatives`]: exact directional and adjoint derivatives from the generated
//!   Jacobians.
//! - [`instance`]: one instance: the state machine, values, `doStep`.
//! - [`snapshot`]: FMU states, saved and serialized.
//! - [`logger`], [`boundary`], [`types`], [`api`]: the C side.
//!
//! # Why the C ABI by hand, not `fmi-export`
//! `fmi-export` (rust-fmi) was tried (version 0.3.0, its Van der Pol example built here):
//! it needs `bindgen`, so libclang and clang's headers on every machine that builds the
//! FMU (two Debian packages a fresh machine lacks) and 188 crates, 2 min 52 s to build a
//! one-equation FMU; its variables are the fields of a struct known at compile time,
//! where ours come from the model's metadata; and its FMU-state and directional-derivative
//! functions are `todo!()` (a panic inside `extern "C"`: the importer aborts), with no
//! Co-Simulation integrator of its own. The FMI 3.0 ABI is 75 plain C functions: written
//! here against the standard's headers (3.0.2), they depend on nothing new, and every
//! one is exercised by FMPy and by a C program that loads the binary with `dlopen`.
#![warn(missing_docs)]

pub mod api;
pub mod boundary;
pub mod derivatives;
pub mod description;
pub mod instance;
pub mod logger;
pub mod point;
pub mod snapshot;
pub mod structure;
pub mod types;
pub mod units;
pub mod variables;
