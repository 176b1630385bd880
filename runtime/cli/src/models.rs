//! The vehicle models the tool can run, by name, and `maarco models`: every model's
//! parameters and inputs with units, defaults and domains, from the generated metadata.

use maarco_generated::model::{DefaultValue, InputKind, ModelInfo};
use std::fmt::Write as _;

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

/// `maarco models`: a plain-text description of every vehicle model.
pub fn describe_all() -> String {
    let mut out = String::new();
    for name in names() {
        let info = vehicle(name).expect("listed models exist");
        out.push_str(&describe(info));
        out.push('\n');
    }
    out
}

fn default_text(d: &DefaultValue) -> String {
    match d {
        DefaultValue::Number(x) => format!("{x}"),
        DefaultValue::Formula(f) => format!("= {f}"),
    }
}

/// One model: its title, parameters and inputs.
pub fn describe(info: &ModelInfo) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "model {}: {}", info.name, info.title);
    let _ = writeln!(
        s,
        "  parameters ([params] in a scenario, \"params\" in eval; a derived one defaults to its formula):"
    );
    let _ = writeln!(
        s,
        "    {:<10} {:<8} {:<14} {:<24} description",
        "name", "unit", "domain", "default"
    );
    for p in info.params {
        let _ = writeln!(
            s,
            "    {:<10} {:<8} {:<14} {:<24} {}",
            p.name,
            p.unit,
            p.domain.describe(),
            default_text(&p.default),
            p.description
        );
    }
    let _ = writeln!(s, "  inputs ([inputs] in a scenario, \"inputs\" in eval):");
    let _ = writeln!(
        s,
        "    {:<10} {:<8} {:<34} {:<8} description",
        "name", "unit", "kind", "default"
    );
    for i in info.inputs {
        let scalars = &info.input_scalars[i.first_scalar..i.first_scalar + i.scalar_count];
        let kind = match i.kind {
            InputKind::Applied => "applied".to_string(),
            InputKind::Prescribed { derivatives } => {
                let names: Vec<&str> = scalars[1..].iter().map(|s| s.name).collect();
                format!(
                    "prescribed, {derivatives} derivatives ({})",
                    names.join(", ")
                )
            }
            InputKind::Vector => {
                let names: Vec<&str> = scalars.iter().map(|s| s.name).collect();
                format!("3-vector in O ({})", names.join(", "))
            }
        };
        let _ = writeln!(
            s,
            "    {:<10} {:<8} {:<34} {:<8} {}",
            i.name, i.unit, kind, i.default, i.description
        );
    }
    let _ = writeln!(
        s,
        "  configuration (what M depends on): {}",
        info.configuration_inputs.join(", ")
    );
    let coords: Vec<String> = info
        .coordinates
        .iter()
        .map(|c| format!("{} [{}]", c.name, c.unit))
        .collect();
    let speeds: Vec<String> = info
        .speeds
        .iter()
        .map(|c| format!("{} [{}]", c.name, c.unit))
        .collect();
    let _ = writeln!(s, "  coordinates: {}", coords.join(", "));
    let _ = writeln!(s, "  speeds: {}", speeds.join(", "));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_vehicle_is_described_from_its_metadata() {
        let text = describe_all();
        for name in names() {
            let info = vehicle(name).unwrap();
            assert!(text.contains(&format!("model {name}:")), "{text}");
            for p in info.params {
                assert!(
                    text.contains(p.name) && text.contains(p.description),
                    "{}",
                    p.name
                );
            }
            for i in info.inputs {
                assert!(text.contains(i.description), "{}", i.name);
            }
        }
        assert!(
            text.contains("x_p_d, x_p_dd") && text.contains("vF_x, vF_y, vF_z"),
            "{text}"
        );
        for name in ["pendulum2", "pendulum4"] {
            assert!(vehicle(name).is_none(), "{name}: not a vehicle");
            assert!(
                maarco_generated::MODELS.iter().any(|m| m.name == name),
                "{name}"
            );
        }
        assert_eq!(vehicle(DEFAULT_MODEL).map(|m| m.name), Some("maarco"));
    }
}
