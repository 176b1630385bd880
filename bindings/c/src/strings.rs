//! The metadata's strings as C strings (the generated metadata's are Rust strings,
//! without a terminating NUL): one table for all models, built on first use and never
//! changed, so every pointer the library returns lives as long as the program.

use maarco_generated::model::DefaultValue;
use maarco_sim::vehicles;
use std::ffi::CString;
use std::sync::OnceLock;

/// A parameter's strings.
pub struct ParamStrings {
    /// Its name.
    pub name: CString,
    /// Its unit.
    pub unit: CString,
    /// Its description.
    pub description: CString,
    /// Its formula, for a derived one.
    pub formula: Option<CString>,
}

/// A scalar input's strings.
pub struct InputStrings {
    /// Its name.
    pub name: CString,
    /// Its unit.
    pub unit: CString,
}

/// One model's strings.
pub struct ModelStrings {
    /// Its name.
    pub name: CString,
    /// Its title.
    pub title: CString,
    /// Its parameters'.
    pub params: Vec<ParamStrings>,
    /// Its scalar inputs'.
    pub inputs: Vec<InputStrings>,
    /// Its coordinates' names.
    pub coordinates: Vec<CString>,
    /// Its speeds' names.
    pub speeds: Vec<CString>,
}

fn c(s: &str) -> CString {
    // A NUL inside metadata text is cut off there rather than refused: the generator
    // writes identifiers, units and plain sentences.
    CString::new(s.split('\0').next().unwrap_or("")).expect("no NUL left")
}

fn build(m: &dyn vehicles::VehicleModel) -> ModelStrings {
    let info = m.info();
    ModelStrings {
        name: c(info.name),
        title: c(info.title),
        params: info
            .params
            .iter()
            .map(|p| ParamStrings {
                name: c(p.name),
                unit: c(p.unit),
                description: c(p.description),
                formula: match p.default {
                    DefaultValue::Formula(f) => Some(c(f)),
                    DefaultValue::Number(_) => None,
                },
            })
            .collect(),
        inputs: info
            .input_scalars
            .iter()
            .map(|s| InputStrings {
                name: c(s.name),
                unit: c(s.unit),
            })
            .collect(),
        coordinates: info.coordinates.iter().map(|s| c(s.name)).collect(),
        speeds: info.speeds.iter().map(|s| c(s.name)).collect(),
    }
}

/// The strings of the model at registry position `i`.
pub fn model(i: usize) -> Option<&'static ModelStrings> {
    static TABLE: OnceLock<Vec<ModelStrings>> = OnceLock::new();
    TABLE
        .get_or_init(|| vehicles::all().map(build).collect())
        .get(i)
}
