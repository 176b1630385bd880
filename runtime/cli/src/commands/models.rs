//! `maarco models`: every vehicle model's parameters and inputs with units, defaults and
//! domains, from the generated metadata, and what a first scenario meets with every
//! default (the net vertical force at rest, computed from the model).

use super::Streams;
use crate::Error;
use crate::models::{names, vehicle};
use maarco_generated::model::{DefaultValue, InputKind, ModelInfo, Vehicle, VehicleVisitor};
use maarco_sim::linear::{TrimOptions, trim};
use maarco_sim::mass::short;
use maarco_sim::model::Vec6;
use maarco_sim::{Rover, RoverModel};
use std::fmt::Write as _;

/// `maarco models`: the description on stdout.
pub fn run(io: Streams<'_>) -> Result<i32, Error> {
    write!(io.stdout, "{}", describe_all())
        .and_then(|()| io.stdout.flush())
        .map_err(Error::Stdout)?;
    Ok(0)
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
    if let Some(rest) = maarco_generated::with_vehicle(info.name, AtRest) {
        let _ = writeln!(s, "  {rest}");
    }
    s
}

/// What a first scenario meets: the net vertical force on the rover at rest with every
/// parameter and input at its default (computed from the model, `f` at `q = 0, u = 0`,
/// whose third component is along `k_O`, up), where that takes it (its trim point from
/// rest), and the inputs that balance it (those whose `df/dw` has a vertical part).
struct AtRest;

impl VehicleVisitor for AtRest {
    type Output = String;
    fn visit<V: Vehicle>(self) -> String {
        let model = Rover::<V>::with_defaults();
        let info = &V::INFO;
        let inputs = V::Inputs::default();
        let (q, u) = (Vec6::zeros(), Vec6::zeros());
        let up = model.forcing(&q, &u, &inputs)[2];
        let weight: f64 = info
            .params
            .iter()
            .zip(model.param_values())
            .filter(|(p, _)| p.unit == "kg")
            .map(|(_, v)| v)
            .sum();
        if up.abs() <= 1e-9 * weight.max(1.0) {
            return "at rest with every input at its default: neutrally buoyant (no net \
                    vertical force)"
                .into();
        }
        let way = if up < 0.0 { "sinks" } else { "rises" };
        let mut text = format!(
            "at rest with every input at its default: a net vertical force of {} N (along \
             k_O, up): the rover {way}",
            short(up)
        );
        if let Ok(t) = trim(&model, &q, &u, &inputs, &TrimOptions::default()) {
            text.push_str(&format!(
                ", to a steady {} m/s (`maarco trim`)",
                short(t.u[2].abs())
            ));
        }
        // The applied inputs that push along k_O at rest, and by how much per unit.
        let dw = model.jacobians(&q, &u, &inputs).df_dw;
        let vertical: Vec<(&str, f64)> = info
            .input_scalars
            .iter()
            .enumerate()
            .filter(|(_, sc)| info.inputs[sc.input].kind == InputKind::Applied)
            .map(|(k, sc)| (sc.name, dw[(2, k)]))
            .filter(|(_, d)| d.abs() > 1e-9)
            .collect();
        if let Some(&(_, d0)) = vertical.first() {
            let names: Vec<&str> = vertical.iter().map(|v| v.0).collect();
            if vertical
                .iter()
                .all(|v| (v.1 - d0).abs() <= 1e-12 * d0.abs())
            {
                text.push_str(&format!(
                    "; {} = {} N balances it",
                    names.join(" + "),
                    short(-up / d0)
                ));
            }
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::DEFAULT_MODEL;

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
