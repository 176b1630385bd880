//! User text on its way out: control characters never reach a
//! figure or the page as they are (both SVGs stay well-formed XML), a user's long name is
//! echoed cut, and `--at -0` is the initial state, shown as 0.

use super::*;

/// Every character XML 1.0 allows (`Char`): what a browser needs to show an SVG.
fn xml_chars(text: &str) -> Result<(), (usize, char)> {
    match text.char_indices().find(|&(_, c)| {
        !(matches!(c, '\t' | '\n' | '\r') || (c >= ' ' && c != '\u{fffe}' && c != '\u{ffff}'))
    }) {
        Some(bad) => Err(bad),
        None => Ok(()),
    }
}

#[test]
fn control_characters_never_reach_a_figure_or_the_page() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    fs::write(
        d.join("s.toml"),
        "duration = 0.2\ndescription = \"a\\u000b b\\u001b[31m c\\u0000 d\\u007f\\uffff\"\n",
    )
    .unwrap();
    let (code, _, e) = maarco_in(d, &["simulate", "@/s.toml", "--out", "@/out", "-q"]);
    assert_eq!(code, 0, "{e}");
    for f in ["s.svg", "s.dynamics.svg"] {
        let text = fs::read_to_string(d.join("out").join(f)).unwrap();
        assert_eq!(xml_chars(&text), Ok(()), "{f}");
        assert!(
            text.contains("a\\u{b} b\\u{1b}[31m c\\u{0} d\\u{7f}\\u{ffff}"),
            "{f}: shown as escapes"
        );
    }
    // The page: no control character anywhere (the view's JSON included), the text shown
    // with the same escapes.
    let page = fs::read_to_string(d.join("out/index.html")).unwrap();
    let control = page
        .char_indices()
        .find(|&(_, c)| c.is_control() && !matches!(c, '\t' | '\n' | '\r'));
    assert_eq!(control, None, "index.html");
    assert!(page.contains("a\\u{b} b\\u{1b}[31m c\\u{0} d\\u{7f}"));
}

#[test]
fn long_user_text_is_echoed_cut() {
    let long = "m".repeat(10 << 20);
    for (what, args, stdin) in [
        (
            "a model name in eval",
            vec!["maarco", "eval"],
            format!(r#"{{"model": "{long}", "q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0]}}"#),
        ),
        (
            "an unknown input in eval",
            vec!["maarco", "eval"],
            format!(r#"{{"q": [0,0,0,0,0,0], "u": [0,0,0,0,0,0], "inputs": {{"{long}": 1}}}}"#),
        ),
    ] {
        let (mut o, mut e) = (Vec::new(), Vec::new());
        let code = maarco_cli::run(args, &mut stdin.as_bytes(), &mut o, &mut e);
        let e = String::from_utf8_lossy(&e);
        assert_eq!(code, 2, "{what}");
        assert!(
            e.len() < 400 && e.contains("(10485760 bytes)"),
            "{what}: {} bytes",
            e.len()
        );
    }
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    let long = "m".repeat(8 << 20);
    for (what, text) in [
        (
            "a model name",
            format!("duration = 1\nmodel = \"{long}\"\n"),
        ),
        ("an unknown key", format!("duration = 1\n{long} = 1\n")),
        (
            "an unknown parameter",
            format!("duration = 1\n[params]\n{long} = 1\n"),
        ),
        (
            "an unknown input",
            format!("duration = 1\n[inputs]\n{long} = 1\n"),
        ),
        (
            "an integrator",
            format!("duration = 1\nintegrator = \"{long}\"\n"),
        ),
        (
            "an attitude",
            format!("duration = 1\nattitude = \"{long}\"\n"),
        ),
    ] {
        fs::write(d.join("s.toml"), text).unwrap();
        let (code, _, e) = maarco_in(d, &["simulate", "@/s.toml", "--out", "@/out"]);
        assert_eq!(code, 2, "{what}");
        assert!(
            e.len() < 1500 && e.contains("... (83886"),
            "{what}: {} bytes: {}",
            e.len(),
            &e[..e.len().min(300)]
        );
    }
}

#[test]
fn at_minus_zero_is_the_initial_state() {
    let sandbox = tempfile::tempdir().unwrap();
    let d = sandbox.path();
    fs::write(d.join("s.toml"), "duration = 1\n").unwrap();
    let (code, o, table) = maarco_in(d, &["linearize", "@/s.toml", "--at", "-0", "--out", "-"]);
    assert_eq!(code, 0, "{table}");
    assert!(table.contains("linearized at t = 0 s"), "{table}");
    let v: serde_json::Value = serde_json::from_slice(&o).unwrap();
    assert_eq!(v["t"].to_string(), "0.0");
}
