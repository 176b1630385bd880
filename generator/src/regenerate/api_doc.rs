//! The generated region of `docs/generated-api.md`: each model's `Inputs` fields
//! and derived parameters, from the model files.

use crate::front::Model;
use symbolica::prelude::*;

/// The page of the generated crate's API: its lists of inputs and derived
/// parameters are a generated region.
pub const API_DOC: &str = "docs/generated-api.md";

/// The generated region of [`API_DOC`] from each model's name and
/// [`model_lists`]: per model, the fields of its `Inputs` and its derived
/// parameters with their formulas; models with the same lists share one entry.
pub fn region(lists: &[(String, String)]) -> String {
    let mut entries: Vec<(Vec<String>, String)> = Vec::new();
    for (name, text) in lists {
        match entries.iter_mut().find(|(_, t)| t == text) {
            Some((names, _)) => names.push(name.clone()),
            None => entries.push((vec![name.clone()], text.clone())),
        }
    }
    let mut out = String::new();
    for (names, text) in entries {
        let names: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
        out.push_str(&format!("\n### {}\n\n{text}", names.join(", ")));
    }
    out.push('\n');
    out
}

/// One model's `Inputs` fields and derived parameters, as Markdown.
pub fn model_lists(m: &Model) -> String {
    let shown = |e: &Atom| e.to_string().replace('𝜋', "pi");
    let mut t = String::new();
    if m.inputs.is_empty() {
        t.push_str("`Inputs` has no fields.\n");
    } else {
        t.push_str(
            "| `Inputs` field | type | unit | default | description |\n|---|---|---|---|---|\n",
        );
        for i in &m.inputs {
            if i.is_vector() {
                t.push_str(&format!(
                    "| `{}` | `[f64; 3]` | {} | 0 | {} (`[x, y, z]`) |\n",
                    i.name, i.unit, i.doc
                ));
                continue;
            }
            for (k, c) in i.chain.iter().enumerate() {
                let (unit, default, doc) = match k {
                    0 => (i.unit.clone(), shown(&i.default), i.doc.clone()),
                    1 => (
                        format!("{}/s", i.unit),
                        "0".into(),
                        format!("first time derivative of `{}`", i.name),
                    ),
                    _ => (
                        format!("{}/s^{k}", i.unit),
                        "0".into(),
                        format!("second time derivative of `{}`", i.name),
                    ),
                };
                t.push_str(&format!("| `{c}` | `f64` | {unit} | {default} | {doc} |\n"));
            }
        }
    }
    let derived: Vec<&crate::front::Param> = m.params.iter().filter(|p| p.derived).collect();
    if derived.is_empty() {
        t.push_str("\nNo parameter is derived from others.\n");
    } else {
        t.push_str("\n| derived parameter | unit | default, unless given |\n|---|---|---|\n");
        for p in derived {
            t.push_str(&format!(
                "| `{}` | {} | `{}` |\n",
                p.name,
                p.unit,
                shown(&p.default)
            ));
        }
    }
    t
}
