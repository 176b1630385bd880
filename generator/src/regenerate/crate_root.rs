//! The files of `generated/` that are not a model's module: the crate root (the
//! templates' text, the model modules, the list of every model and the dispatch to a
//! vehicle model by name), the metadata types and the math.

/// The crate root of `generated/`, after its generated-file line; the model
/// modules are appended. A real file, so editors and rustfmt see Rust.
pub const LIB_RS: &str = include_str!("../../templates/lib.rs");
/// `generated/src/math.rs` after its generated-file line.
pub const MATH_RS: &str = include_str!("../../templates/math.rs");
/// `generated/src/model.rs` (the metadata types and the `Vehicle` trait) after
/// its generated-file line.
pub const MODEL_RS: &str = include_str!("../../templates/model.rs");

/// The crate root's list of every model (`models`, by name) and the dispatch to a
/// vehicle model by name.
pub fn registry(models: &[String], vehicles: &[String]) -> String {
    let infos: Vec<String> = models.iter().map(|m| format!("&{m}::INFO")).collect();
    let arms: String = vehicles
        .iter()
        .map(|v| format!("        \"{v}\" => Some(visitor.visit::<{v}::Model>()),\n"))
        .collect();
    let names: Vec<String> = vehicles.iter().map(|v| format!("\"{v}\"")).collect();
    format!(
        "\n/// Every model of this crate.\npub const MODELS: [&model::ModelInfo; {}] = [{}];\n\n\
/// The vehicle models (those implementing [`model::Vehicle`]), by name.\npub const VEHICLES: [&str; {}] = [{}];\n\n\
/// Run `visitor` with the vehicle model called `name`; `None` when there is no such model.\n\
pub fn with_vehicle<V: model::VehicleVisitor>(name: &str, visitor: V) -> Option<V::Output> {{\n    match name {{\n{arms}        _ => None,\n    }}\n}}\n",
        infos.len(),
        infos.join(", "),
        names.len(),
        names.join(", ")
    )
}
