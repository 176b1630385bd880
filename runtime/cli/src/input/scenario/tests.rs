use super::*;
use crate::models::vehicle;
use maarco_sim::AttitudeMode;
use maarco_sim::profiles::{InputProfile, Profile};
use std::fmt;

/// The parts of a scenario error, and its message.
struct E {
    file: String,
    line: usize,
    column: usize,
    key: String,
    message: String,
    text: String,
}

impl fmt::Display for E {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

fn err(src: &str) -> E {
    let e = parse_scenario("bad.toml", src).unwrap_err();
    let text = e.to_string();
    match e {
        Error::Scenario {
            file,
            line,
            column,
            key,
            message,
        } => E {
            file,
            line,
            column,
            key,
            message,
            text,
        },
        other => panic!("not a scenario error: {other}"),
    }
}

#[test]
fn full_example_parses() {
    let s = parse_scenario(
        "dir/my_case.toml",
        r#"
description = "test"
duration = 5
output_interval = 0.1
rtol = 1e-8
atol = 1e-11
integrator = "dop853"
attitude = "euler"
[initial]
q = [0, 0, -1, 0, 0, 0.5]
u = [0.1, 0, 0, 0, 0, 0]
[params]
m_px = 0.6
rho = 1000
[inputs]
T2 = 10
T5 = { step = [[0, 10], [2.5, 5]] }
B2 = { table = [[0, 0], [1, 4.905]] }
B5 = { sine = { amplitude = 1, frequency = 0.5, offset = 4.905 } }
x_p = { smooth = [[0, 0], [2, -0.0762]] }
y_p = { constant = 0.01 }
vF = [0, { sine = { amplitude = 0.1, frequency = 1 } }, 0]
"#,
    )
    .unwrap();
    assert_eq!(s.name, "my_case");
    assert_eq!(s.config.duration, 5.0);
    assert_eq!(s.config.attitude, AttitudeMode::Euler);
    assert_eq!(s.config.options.method, Method::Dop853);
    assert_eq!(
        (s.config.options.rtol, s.config.options.atol),
        (1e-8, 1e-11)
    );
    assert_eq!(s.config.q0[2], -1.0);
    let info = vehicle("maarco").unwrap();
    assert_eq!(s.model, "maarco");
    assert_eq!(s.params[info.param_index("m_px").unwrap()], Some(0.6));
    assert_eq!(
        s.inputs.inputs()[info.input_index("T5").unwrap()],
        InputProfile::Scalar(Profile::Step(vec![(0.0, 10.0), (2.5, 5.0)]))
    );
    assert!(matches!(
        &s.inputs.inputs()[info.input_index("vF").unwrap()],
        InputProfile::Vector([_, Profile::Sine { .. }, _])
    ));
}

#[test]
fn unknown_key_names_key_and_line() {
    let e = err("duration = 1\n\n[inputs]\nT3 = 4\n");
    assert_eq!((e.file.as_str(), e.line), ("bad.toml", 4), "{e}");
    assert!(e.to_string().contains("T3"), "{e}");
    let e = err("duration = 1\nspeed = 2\n");
    assert_eq!(e.line, 2, "{e}");
    assert!(e.to_string().contains("speed"), "{e}");
    let e = err("duration = 1\n[params]\nmass = 2\n");
    assert_eq!(e.line, 3);
    assert!(
        e.to_string().contains("params.mass") && e.to_string().contains("unknown parameter"),
        "{e}"
    );
}

#[test]
fn wrong_type_names_key_and_line() {
    let e = err("duration = \"long\"\n");
    assert_eq!(e.line, 1, "{e}");
    assert!(e.to_string().contains("duration"), "{e}");
    let e = err("duration = 1\n[inputs]\nT2 = \"ten\"\n");
    assert_eq!(e.line, 3, "{e}");
    assert!(
        e.key == "inputs.T2" && e.message.contains("found string"),
        "{e}"
    );
    let e = err("duration = 1\n[params]\nrho = \"water\"\n");
    assert_eq!(e.line, 3, "{e}");
    assert!(e.to_string().contains("rho"), "{e}");
}

#[test]
fn non_finite_rejected() {
    let e = err("duration = 1\n[params]\ng = nan\n");
    assert!(
        e.line == 3 && e.key == "params.g" && e.message.contains("non-finite"),
        "{e}"
    );
    let e = err("duration = inf\n");
    assert!(e.line == 1 && e.message.contains("non-finite"), "{e}");
    let e = err("duration = 1\n[inputs]\nT2 = { step = [[0, 1], [1, -inf]] }\n");
    assert!(
        e.line == 3 && e.key == "inputs.T2.step[1]" && e.message.contains("non-finite"),
        "{e}"
    );
    let e = err("duration = 1\n[initial]\nu = [0, 0, nan, 0, 0, 0]\n");
    assert!(e.line == 3 && e.key == "initial.u[2]", "{e}");
}

#[test]
fn ranges_checked() {
    let e = err("duration = -2\n");
    assert!(e.key == "duration" && e.message.contains("positive"), "{e}");
    let e = err("duration = 1\nrtol = 2\n");
    assert!(
        e.line == 2 && e.key == "rtol" && e.message.contains("out of range"),
        "{e}"
    );
    let e = err("duration = 1\natol = 0\n");
    assert!(e.line == 2 && e.key == "atol", "{e}");
    let e = err("duration = 1\noutput_interval = 3\n");
    assert!(e.key == "output_interval", "{e}");
    let e = err("duration = 1\n[params]\nd2 = -0.1\n");
    assert!(
        e.key == "params.d2" && e.message.contains("positive"),
        "{e}"
    );
    let e = err("duration = 1\nrtol = 1e-9\nintegrator = \"rk4\"\n");
    assert!(
        e.file == "bad.toml"
            && e.line == 3
            && e.column == 14
            && e.key == "integrator"
            && e.message.contains("unknown integrator \"rk4\"")
            && e.message.contains("\"dopri5\", \"dop853\" or \"adams\""),
        "{e}"
    );
    let e = err("duration = 1\n\nintegrator = 853\n");
    assert!(
        e.line == 3 && e.key == "integrator" && e.to_string().starts_with("bad.toml:3:"),
        "{e}"
    );
    let e = err("duration = 1\n[initial]\nq = [0, 0]\n");
    assert!(
        e.key == "initial.q" && e.message.contains("expected 6"),
        "{e}"
    );
}

#[test]
fn prescribed_motion_must_be_smooth() {
    let e = err("duration = 1\n[inputs]\ny_p = { step = [[0, 0], [1, 0.07]] }\n");
    assert!(
        e.line == 3 && e.key == "inputs.y_p" && e.message.contains("derivatives"),
        "{e}"
    );
    let e = err("duration = 1\n[inputs]\nx_p = { wobble = 1 }\n");
    assert!(
        e.key == "inputs.x_p.wobble" && e.message.contains("unknown profile kind"),
        "{e}"
    );
    let e = err("duration = 1\n[inputs]\nT2 = { step = [[1, 0], [0, 1]] }\n");
    assert!(e.message.contains("increasing"), "{e}");
}

#[test]
fn integrator_key() {
    let m = |src: &str| parse_scenario("x.toml", src).unwrap().config.options.method;
    assert_eq!(m("duration = 1\n"), Options::default().method);
    assert_eq!(m("duration = 1\nintegrator = \"dopri5\"\n"), Method::Dopri5);
    assert_eq!(m("duration = 1\nintegrator = \"dop853\"\n"), Method::Dop853);
    assert_eq!(m("duration = 1\nintegrator = \"adams\"\n"), Method::Adams);
    // Names are exact (case-sensitive), and the message lists every one.
    let e = err("duration = 1\nintegrator = \"DOP853\"\n");
    assert_eq!(
        e.message,
        r#"unknown integrator "DOP853", expected "dopri5", "dop853" or "adams""#
    );
}

#[test]
fn the_model_is_named_and_checked() {
    let s = parse_scenario("x.toml", "model = \"maarco_strip\"\nduration = 1\n").unwrap();
    assert_eq!(s.model, "maarco_strip");
    let e = err("model = \"maarco_wide\"\nduration = 1\n");
    assert!(
        e.line == 1 && e.key == "model" && e.message.contains("maarco_strip"),
        "{e}"
    );
    let e = err("duration = 1\n[inputs]\nx_p_d = 0.1\n");
    assert!(
        e.line == 3 && e.key == "inputs.x_p_d" && e.message.contains("derivatives come from it"),
        "{e}"
    );
    // An override wins over the file (maarco paper --model).
    let s = parse_scenario_for("x.toml", "duration = 1\n", Some("maarco_strip")).unwrap();
    assert_eq!(s.model, "maarco_strip");
}

#[test]
fn duplicate_keys_are_named() {
    let e = err("duration = 1\n[params]\nrho = 1000\nrho = 2\n");
    assert!(e.line == 4 && e.key == "params.rho", "{e}");
    let e = err("duration = 1\n[inputs]\nT2 = { step = [[0, 1]], step = [[0, 2]] }\n");
    assert!(
        e.key == "inputs.T2.step" && e.message.contains("twice"),
        "{e}"
    );
    let e = err("[inputs]\nT2 = 1\n[inputs]\nduration = 1\n");
    assert!(e.key == "inputs" && e.message.contains("[inputs]"), "{e}");
}

#[test]
fn missing_duration() {
    let e = err("rtol = 1e-9\n");
    assert!(e.message.contains("duration"), "{e}");
}
