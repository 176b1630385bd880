//! The model vocabulary: what a model file is written in. Parameters, inputs,
//! coordinates and speeds; frames, points, bodies and particles; loads (forces,
//! torques, and wrenches that give both from one law); the fluid's added mass and
//! the law it acts by.
//!
//! A model is plain data plus load laws. Nothing here knows about MAARCO; the
//! models in [`crate::models`] import [`prelude`] and nothing else, so that a
//! reviewer can hold them side by side with the paper. Nothing here derives
//! anything either: the derivation (`crate::derive::kane`) reads a [`Model`].

mod bodies;
pub mod constants;
mod fluid;
pub mod formula;
pub mod frames;
mod inputs;
mod loads;
mod model;
mod params;
mod points;
pub mod prelude;
pub mod quadrature;
mod symbols;

pub use bodies::{Body, BodyKind, Particle, Shape};
pub use constants::Constant;
pub use fluid::{AddedMass, AddedMassLaw, FluidMotion};
pub use frames::{Angle, AngularVelocity, Frame, FrameId, Rotation};
pub use inputs::{Input, InputKind};
pub use loads::{Force, ForceContext, ForceLaw, Load, Section, Torque, Wrench, WrenchLaw};
pub use model::Model;
pub use params::{Domain, Param, Parameter};
pub use points::{Point, PointDef, PointId};
pub use symbols::{SymbolKind, SymbolKinds};
