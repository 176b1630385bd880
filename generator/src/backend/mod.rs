//! The backend: from equations in names to Rust. It chooses between the derivation's
//! candidate forms ([`choose`]), hoists the work that depends on parameters only (or
//! on the configuration) out of the per-call part ([`hoist`]), compiles with
//! Symbolica's evaluator ([`optimize`]) and improves its instruction list ([`passes`]),
//! writes the statements ([`emit`], their text placed by [`lines`]) and the model's
//! module ([`module`]).
//!
//! [`equations`] runs the derivation and the choice for a model: what the module, the
//! snapshots and the review tooling start from.

pub mod choose;
pub mod emit;
pub mod hoist;
pub mod lines;
pub mod module;
pub mod optimize;
pub mod passes;

use crate::derive::jacobian::{Jacobians, vehicle_jacobians};
use crate::derive::kane::{Equations, derive};
use crate::error::Result;
use crate::front::Model;
use optimize::Settings;

/// The equations of `model` (derived, the cheapest candidates chosen) and, for a
/// vehicle, their first derivatives (with respect to the state, the inputs and the
/// parameters).
pub fn equations(model: &Model, settings: Settings) -> Result<(Equations, Option<Jacobians>)> {
    let derivation = derive(model)?;
    let mut eq = choose::choose(derivation, settings)?;
    let mut jacobians = vehicle_jacobians(model, &mut eq);
    if let Some(j) = jacobians.as_mut() {
        j.parameters = Some(crate::derive::sensitivity::sensitivities(model, &mut eq)?);
    }
    Ok((eq, jacobians))
}
