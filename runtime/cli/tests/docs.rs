//! The documents and the runtime crates' sources keep no list of the models' parameter or input
//! names: those come from the generated metadata (`INFO`, printed by `maarco models`), so a
//! model change needs no edit of them. The physics document (`docs/model.md`),
//! the history notebooks, the generator, the generated crate and the independent reference
//! in `tests/` are the places that may name them all.

use maarco_generated::MODELS;
use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// A line naming this many distinct parameters (or scalar inputs) is a hand-kept list.
const LIST: usize = 6;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every parameter name and every scalar input name (value, derivative, component, and
/// the vector inputs themselves) of every model, of two characters or more (single letters
/// such as `a`, `b`, `g` are ordinary words).
fn names() -> (BTreeSet<&'static str>, BTreeSet<&'static str>) {
    let mut params = BTreeSet::new();
    let mut inputs = BTreeSet::new();
    for m in MODELS {
        params.extend(m.params.iter().map(|p| p.name));
        inputs.extend(m.input_scalars.iter().map(|s| s.name));
        inputs.extend(m.inputs.iter().map(|i| i.name));
    }
    params.retain(|n| n.len() > 1);
    inputs.retain(|n| n.len() > 1);
    (params, inputs)
}

/// The files checked: every Markdown file but the physics document and the notebooks, and
/// the runtime crates' sources (not their tests, whose cases may well set many inputs).
fn files() -> Vec<PathBuf> {
    let root = root();
    let mut out = Vec::new();
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        for e in fs::read_dir(&dir).unwrap() {
            let path = e.unwrap().path();
            let rel = path
                .strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            if [
                ".git",
                "target",
                "generator",
                "generated",
                "tests",
                "docs/model.md",
                "docs/notebooks",
            ]
            .iter()
            .any(|skip| rel == *skip)
            {
                continue;
            }
            if path.is_dir() {
                stack.push(path);
            } else if rel.ends_with(".md")
                || (rel.ends_with(".rs") && rel.starts_with("runtime/") && rel.contains("/src/"))
            {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The lines of `text` that name at least [`LIST`] distinct entries of `names`, with
/// their numbers and the names found.
fn lists(text: &str, names: &BTreeSet<&str>) -> Vec<(usize, Vec<String>)> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let found: BTreeSet<&str> = line
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .filter(|w| names.contains(w))
            .collect();
        if found.len() >= LIST {
            out.push((k + 1, found.into_iter().map(String::from).collect()));
        }
    }
    out
}

#[test]
fn no_document_or_runtime_source_lists_the_parameters_or_inputs_by_hand() {
    let (params, inputs) = names();
    assert!(
        params.contains("CD_basic") && inputs.contains("theta_A_dd") && inputs.contains("vF_x")
    );
    let files = files();
    for f in [
        "README.md",
        "runtime/cli/SCENARIOS.md",
        "docs/generated-api.md",
        "runtime/cli/src/input/cases.rs",
    ] {
        assert!(files.contains(&root().join(f)), "{f} is not checked");
    }
    let mut found = Vec::new();
    for f in &files {
        let text = fs::read_to_string(f).unwrap();
        for (what, set) in [("parameters", &params), ("inputs", &inputs)] {
            for (line, names) in lists(&text, set) {
                found.push(format!(
                    "{}:{line}: {} {what} listed by hand ({}); point to `maarco models` or the metadata instead",
                    f.strip_prefix(root()).unwrap().display(),
                    names.len(),
                    names.join(" ")
                ));
            }
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn a_hand_kept_list_is_found() {
    let (params, inputs) = names();
    let old = "m_px = 0.5  # rho g d1..d6 l1..l6 a b m1..m6 m_rov m_px m_py CD_basic CA0 Cdn cm_x";
    assert_eq!(lists(old, &params).len(), 1);
    let header = "t,x,y,z,T2,T5,B2,B5,x_p,x_p_d,x_p_dd,vF_x";
    assert_eq!(lists(header, &inputs).len(), 1);
    assert!(lists("T2 = 10, T5 = 10, B2 = 4.905, B5 = 4.905, x_p = 0", &inputs).is_empty());
}

/// The scenario example of SCENARIOS.md is a valid scenario: every parameter and input it
/// names is one of the default model's, of the right kind.
#[test]
fn the_scenario_example_is_a_valid_scenario() {
    let doc = fs::read_to_string(root().join("runtime/cli/SCENARIOS.md")).unwrap();
    let start = doc
        .find("```toml\n")
        .expect("SCENARIOS.md has a TOML example")
        + 8;
    let example = &doc[start..start + doc[start..].find("```").unwrap()];
    let s = maarco_cli::input::scenario::parse_scenario("SCENARIOS.md", example)
        .unwrap_or_else(|e| panic!("the example of SCENARIOS.md: {e}"));
    assert_eq!(s.name, "my_case");
    assert!(example.contains("m_px = 0.5") && example.contains("vF = ["));
}

/// Every module of every workspace crate is named in its crate's section of ARCHITECTURE.md
/// (as `` `name` `` or `` `name/` ``), so the code map a newcomer reads leaves none out.
#[test]
fn the_code_map_names_every_module() {
    let root = root();
    let map = fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let mut missing = Vec::new();
    for krate in [
        "generator",
        "generated",
        "runtime/ode",
        "runtime/sim",
        "runtime/cli",
        "bindings/c",
        "bindings/fmi",
        "bindings/python",
        "examples",
        "tests",
        "xtask",
    ] {
        let heading = format!("### `{krate}/`");
        let start = map.find(&heading).unwrap_or_else(|| panic!("no {heading}"));
        let end = map[start + 1..]
            .find("\n### ")
            .map_or(map.len(), |e| start + 1 + e);
        let section = &map[start..end];
        let mut stack = vec![root.join(krate).join("src")];
        while let Some(dir) = stack.pop() {
            for e in fs::read_dir(&dir).unwrap() {
                let path = e.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                    continue;
                }
                let file = path.file_name().unwrap().to_string_lossy().into_owned();
                let Some(stem) = file.strip_suffix(".rs") else {
                    continue;
                };
                let name = if stem == "mod" {
                    dir.file_name().unwrap().to_string_lossy().into_owned()
                } else {
                    stem.to_string()
                };
                if ["lib", "main", "tests"].contains(&name.as_str()) {
                    continue;
                }
                if !section.contains(&format!("`{name}`"))
                    && !section.contains(&format!("`{name}/`"))
                {
                    missing.push(format!("{krate}: {}", path.display()));
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "modules ARCHITECTURE.md does not name:\n{}",
        missing.join("\n")
    );
}
