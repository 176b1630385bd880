//! The vehicle models the tool can run, by name (the generated registry,
//! `maarco_generated::VEHICLES`), and the one a scenario or a case uses when it names
//! none.

use maarco_generated::model::ModelInfo;

/// The model a scenario, a paper run or an eval case uses when it names none.
pub const DEFAULT_MODEL: &str = "maarco";

/// The vehicle model called `name`.
pub fn vehicle(name: &str) -> Option<&'static ModelInfo> {
    maarco_generated::MODELS
        .iter()
        .copied()
        .find(|m| m.name == name && maarco_generated::VEHICLES.contains(&name))
}

/// The names of the vehicle models.
pub fn names() -> Vec<&'static str> {
    maarco_generated::VEHICLES.to_vec()
}
