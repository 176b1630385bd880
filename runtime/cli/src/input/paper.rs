//! The six simulation cases of the paper (docs/model.md section 10).
//!
//! The cases ARE the scenario files in `runtime/cli/scenarios/`, embedded at build time, so
//! `maarco paper` and `maarco simulate runtime/cli/scenarios/<case>.toml` cannot drift apart.

use super::scenario::{Overrides, parse_scenario_with};
use maarco_sim::Scenario;

/// `(name, file name, TOML source)` of each case, in paper order.
pub const CASES: [(&str, &str, &str); 6] = [
    (
        "forward_thrust",
        "forward_thrust.toml",
        include_str!("../../scenarios/forward_thrust.toml"),
    ),
    (
        "rise_buoyancy",
        "rise_buoyancy.toml",
        include_str!("../../scenarios/rise_buoyancy.toml"),
    ),
    (
        "yaw_thrust",
        "yaw_thrust.toml",
        include_str!("../../scenarios/yaw_thrust.toml"),
    ),
    (
        "roll_buoyancy",
        "roll_buoyancy.toml",
        include_str!("../../scenarios/roll_buoyancy.toml"),
    ),
    (
        "roll_sliding_mass",
        "roll_sliding_mass.toml",
        include_str!("../../scenarios/roll_sliding_mass.toml"),
    ),
    (
        "pitch_sliding_mass",
        "pitch_sliding_mass.toml",
        include_str!("../../scenarios/pitch_sliding_mass.toml"),
    ),
];

/// The six cases, with the duration and output interval overridden when given.
pub fn paper_cases(duration: Option<f64>, dt: Option<f64>) -> Vec<Scenario> {
    paper_cases_for(None, duration, dt).expect("embedded paper scenarios are valid")
}

/// The six cases run with the model `model` (the files' own, `maarco`, when `None`),
/// with the duration and output interval overridden when given (checked as the
/// scenario reader checks `--duration` and `--dt`). An error when `model` is not a
/// vehicle model, lacks a parameter or input the cases set, or an override is out of
/// range.
pub fn paper_cases_for(
    model: Option<&str>,
    duration: Option<f64>,
    dt: Option<f64>,
) -> Result<Vec<Scenario>, crate::Error> {
    CASES
        .iter()
        .map(|(_, file, src)| {
            let overrides = Overrides {
                duration,
                output_interval: dt,
                interval_is_default: true,
            };
            parse_scenario_with(file, src, model, &overrides)
        })
        .collect()
}

/// The paper's figure of a case and the coordinate it is about: `(figure, label, q index)`.
pub fn key_coordinate(case: &str) -> (&'static str, &'static str, usize) {
    match case {
        "forward_thrust" => ("Fig. 4", "x", 0),
        "rise_buoyancy" => ("Fig. 5", "z", 2),
        "yaw_thrust" => ("Fig. 6", "yaw psi", 5),
        "roll_buoyancy" => ("Fig. 7", "roll phi", 3),
        "roll_sliding_mass" => ("Fig. 8", "roll phi", 3),
        "pitch_sliding_mass" => ("Fig. 9", "pitch theta", 4),
        _ => ("", "yaw psi", 5),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_parse_and_are_named() {
        let c = paper_cases(None, None);
        assert_eq!(c.len(), 6);
        for (s, (name, ..)) in c.iter().zip(CASES.iter()) {
            assert_eq!(&s.name, name);
            assert_eq!(s.config.duration, 20.0);
            assert_eq!(s.config.output_interval, 0.05);
        }
        let c = paper_cases(Some(2.0), Some(0.1));
        assert_eq!(
            (c[0].config.duration, c[0].config.output_interval),
            (2.0, 0.1)
        );
        assert!(c.iter().all(|s| s.model == "maarco"));
        let strip = paper_cases_for(Some("maarco_strip"), None, None).unwrap();
        assert!(strip.iter().all(|s| s.model == "maarco_strip"));
        assert!(paper_cases_for(Some("nothing"), None, None).is_err());
    }
}
