//! A scenario: one complete simulation setup (name, parameters, inputs, run settings), as
//! a scenario file describes it; parsing such files is the command line's job.

use crate::profiles::InputProfiles;
use crate::sim::SimConfig;

/// A named, validated simulation setup.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Output base name (letters, digits, `_` and `-`).
    pub name: String,
    /// Free text.
    pub description: String,
    /// Duration, sampling, tolerances, attitude mode, initial state.
    pub config: SimConfig,
    /// The model it runs (a generated vehicle model's name, e.g. `maarco`).
    pub model: &'static str,
    /// Parameter values in the model's `INFO.params` order (`None` = default or derived).
    pub params: Vec<Option<f64>>,
    /// Input profiles.
    pub inputs: InputProfiles,
}
