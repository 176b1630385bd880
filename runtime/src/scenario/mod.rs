//! Scenario files (TOML, see `runtime/SCENARIOS.md`) and the input profiles they describe.

pub mod format;
pub mod profiles;

pub use format::{Scenario, ScenarioError, parse_scenario};
pub use profiles::{InputProfiles, Profile};
