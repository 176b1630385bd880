//! `modelDescription.xml`, written from the variable table ([`Variables`]) and the model
//! structure ([`Structure`]): both from the model's metadata and the core, nothing kept
//! by hand. The instantiation token is a hash of the description (without its model
//! structure, which costs a probe of the model to compute) and of this crate's version,
//! so a binary refuses a description that is not its own.

use crate::structure::Structure;
use crate::units::BASE_NAMES;
use crate::variables::{Causality, Variables};
use maarco_sim::vehicles::VehicleModel;
use std::fmt::Write;

/// The log categories the FMU knows (`<LogCategories>`; `fmi3SetDebugLogging`).
pub const LOG_CATEGORIES: [(&str, &str); 2] = [
    (
        "logEvents",
        "mode changes, the Co-Simulation integrator's settings and what each doStep took",
    ),
    (
        "logStatusError",
        "every call that fails, with what was wrong and where",
    ),
];

/// `&`, `<`, `>`, `"` and `'` escaped for an attribute value.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A double as XML Schema's `xs:double` reads it back exactly (shortest round trip).
fn number(x: f64) -> String {
    format!("{x:?}")
}

/// The description's variable part: everything up to `<ModelStructure>`, with `TOKEN`
/// where the instantiation token goes.
fn head(model: &dyn VehicleModel, vars: &Variables) -> String {
    let name = model.name();
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{name}" description="{}" generationTool="maarco-fmi {} (the MAARCO Kane generator, cargo xtask fmu)" instantiationToken="TOKEN" variableNamingConvention="structured">"#,
        escape(model.title()),
        env!("CARGO_PKG_VERSION")
    );
    let common = format!(
        r#"modelIdentifier="{name}" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="true""#
    );
    let _ = writeln!(
        x,
        r#"  <ModelExchange {common} needsCompletedIntegratorStep="false"/>"#
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation {common} canHandleVariableCommunicationStepSize="true" hasEventMode="false"/>"#
    );
    let _ = writeln!(x, "  <UnitDefinitions>");
    for (unit, dim) in vars.units.iter() {
        let mut base = String::new();
        for (n, e) in BASE_NAMES.iter().zip(dim.0) {
            if e != 0 {
                let _ = write!(base, r#" {n}="{e}""#);
            }
        }
        let _ = writeln!(
            x,
            r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#,
            escape(unit)
        );
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for (n, d) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            r#"    <Category name="{n}" description="{}"/>"#,
            escape(d)
        );
    }
    let _ = writeln!(x, "  </LogCategories>");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0.0" tolerance="{}"/>"#,
        number(crate::instance::DEFAULT_TOLERANCE)
    );
    let _ = writeln!(x, "  <ModelVariables>");
    for v in vars.all() {
        let mut a = format!(
            r#"name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
            escape(&v.name),
            v.vr,
            escape(&v.description),
            v.causality.name(),
            if v.fixed { "fixed" } else { "continuous" }
        );
        if let Some(i) = v.initial {
            let _ = write!(a, r#" initial="{}""#, i.name());
        }
        if let Some(u) = &v.unit {
            let _ = write!(a, r#" unit="{}""#, escape(u));
        }
        if let Some(m) = v.min {
            let _ = write!(a, r#" min="{}""#, number(m));
        }
        if let Some(s) = v.start
            && v.causality != Causality::Independent
        {
            let _ = write!(a, r#" start="{}""#, number(s));
        }
        if let Some(d) = v.derivative_of {
            let _ = write!(a, r#" derivative="{d}""#);
        }
        let _ = writeln!(x, "    <Float64 {a}/>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    x
}

/// The 128-bit FNV-1a hash of `bytes`, as a GUID-shaped string in braces.
fn token_of(bytes: &[u8]) -> String {
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for &b in bytes {
        h ^= u128::from(b);
        h = h.wrapping_mul(0x0000000001000000000000000000013B);
    }
    let s = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &s[0..8],
        &s[8..12],
        &s[12..16],
        &s[16..20],
        &s[20..32]
    )
}

/// The instantiation token of `model`'s FMU.
pub fn token(model: &dyn VehicleModel, vars: &Variables) -> String {
    let mut bytes = env!("CARGO_PKG_VERSION").as_bytes().to_vec();
    bytes.extend(head(model, vars).as_bytes());
    token_of(&bytes)
}

/// The whole `modelDescription.xml` of `model`'s FMU.
pub fn model_description(model: &dyn VehicleModel) -> Result<String, String> {
    let vars = Variables::of(model)?;
    let structure = Structure::of(model, &vars)?;
    let mut x = head(model, &vars).replacen("TOKEN", &token(model, &vars), 1);
    let list = |d: &[u32]| {
        d.iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let _ = writeln!(x, "  <ModelStructure>");
    for (tag, entries) in [
        ("Output", &structure.outputs),
        ("ContinuousStateDerivative", &structure.derivatives),
        ("InitialUnknown", &structure.initial_unknowns),
    ] {
        for (vr, deps) in entries {
            let _ = writeln!(
                x,
                r#"    <{tag} valueReference="{vr}" dependencies="{}"/>"#,
                list(deps)
            );
        }
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use maarco_sim::vehicles;

    #[test]
    fn descriptions_are_deterministic_and_name_every_variable() {
        for model in vehicles::all() {
            let a = model_description(model).unwrap();
            let b = model_description(model).unwrap();
            assert_eq!(a, b);
            let vars = Variables::of(model).unwrap();
            assert!(a.contains(&token(model, &vars)));
            for v in vars.all() {
                assert!(
                    a.contains(&format!(r#"name="{}""#, escape(&v.name))),
                    "{}",
                    v.name
                );
            }
            assert_eq!(a.matches("<Output ").count(), 13);
            assert_eq!(a.matches("<ContinuousStateDerivative ").count(), 13);
            // Initial unknowns: phi, theta, psi, the kinetic energy, the quaternion, the
            // derivatives.
            assert_eq!(a.matches("<InitialUnknown ").count(), 3 + 1 + 4 + 13);
        }
    }

    #[test]
    fn tokens_differ_between_models() {
        let t: Vec<String> = vehicles::all()
            .map(|m| token(m, &Variables::of(m).unwrap()))
            .collect();
        for i in 0..t.len() {
            for j in 0..i {
                assert_ne!(t[i], t[j]);
            }
        }
    }
}
