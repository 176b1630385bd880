//! The change summary `cargo xtask regenerate` prints (and `--check` when it
//! fails): per model, which entries of `M`, `f`, `q'` and the Jacobians changed,
//! were added or removed, by equation rather than by line, and the operation
//! counts that moved, read against the files on disk before they are replaced.
//!
//! An entry changed when its own text did or any named quantity it reads,
//! directly or through other names, did: the snapshots are read as equations
//! (`name = definition` lines, sections `# title`), and each entry's meaning is
//! a hash of its text and of its names' meanings. So a change inside a named
//! quantity shows at every entry it reaches, and only there.

use super::OutFile;
use std::collections::{BTreeMap, HashMap};
use std::hash::{Hash, Hasher};
use std::path::Path;

/// The functions whose snapshots the summary reads, with the name of their
/// entries in the table.
const FUNCTIONS: [(&str, &str); 5] = [
    ("mass_matrix", "M"),
    ("forcing", "f"),
    ("kinematics", "q'"),
    ("jacobians", "jacobians"),
    ("param_sensitivities", "sensitivities"),
];

/// The sections of a snapshot whose lines are entries (the rest are named
/// quantities): the outputs, the Jacobians' and sensitivities' `d.../d...`, and
/// the sensitivities' chain rule of the derived parameters.
fn is_entry_section(title: &str) -> bool {
    title == "outputs" || title == "chain" || (title.starts_with('d') && title.contains('/'))
}

/// One model's equations as read from its snapshots.
#[derive(Default)]
struct Equations {
    /// Named quantities: name -> definition.
    names: HashMap<String, String>,
    /// Entries by table (`M`, `f`, `q'`, `df/dq`, ...): label -> definition.
    entries: BTreeMap<String, BTreeMap<String, String>>,
}

impl Equations {
    fn read(&mut self, table: &str, snapshot: &str) {
        let mut section = String::new();
        for line in snapshot.lines() {
            if let Some(t) = line.strip_prefix("# ") {
                section = t.to_string();
                continue;
            }
            let Some((lhs, rhs)) = line.split_once(" = ") else {
                continue;
            };
            if section.is_empty() {
                continue; // the title
            }
            if is_entry_section(&section) {
                let t = if section == "outputs" {
                    table.to_string()
                } else {
                    section.clone()
                };
                self.entries
                    .entry(t)
                    .or_default()
                    .insert(lhs.to_string(), rhs.to_string());
            } else {
                self.names.insert(lhs.to_string(), rhs.to_string());
            }
        }
    }

    /// The meaning of `text`: a hash of it and of every name it reads.
    fn meaning(&self, text: &str, memo: &mut HashMap<String, u64>) -> u64 {
        let mut h = std::hash::DefaultHasher::new();
        text.hash(&mut h);
        for token in text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')) {
            if let Some(def) = self.names.get(token) {
                let m = match memo.get(token) {
                    Some(&m) => m,
                    None => {
                        // Definitions come in order of computation: no cycles.
                        memo.insert(token.to_string(), 0);
                        let m = self.meaning(def, memo);
                        memo.insert(token.to_string(), m);
                        m
                    }
                };
                m.hash(&mut h);
            }
        }
        h.finish()
    }

    /// Every entry's meaning, by table and label.
    fn meanings(&self) -> BTreeMap<String, BTreeMap<String, u64>> {
        let mut memo = HashMap::new();
        self.entries
            .iter()
            .map(|(t, es)| {
                let m = es
                    .iter()
                    .map(|(l, d)| (l.clone(), self.meaning(d, &mut memo)))
                    .collect();
                (t.clone(), m)
            })
            .collect()
    }
}

/// The operation counts a generated module's header lists: function and level -> ops.
fn op_counts(module: &str) -> BTreeMap<String, u64> {
    let mut out = BTreeMap::new();
    for line in module.lines() {
        let Some(rest) = line.strip_prefix("//! - ") else {
            continue;
        };
        let Some(at) = rest.find(" ops (") else {
            continue;
        };
        let Some(colon) = rest[..at].rfind(": ") else {
            continue;
        };
        let Ok(n) = rest[colon + 2..at].parse::<u64>() else {
            continue;
        };
        // `mass_matrix`, per call (`Coefficients::...`; ...) -> `mass_matrix`, per call
        let key = rest[..colon].split(" (").next().unwrap_or(&rest[..colon]);
        out.insert(key.to_string(), n);
    }
    out
}

/// What one model's files say, old or new.
#[derive(Default)]
struct ModelFiles {
    equations: Equations,
    ops: BTreeMap<String, u64>,
    present: bool,
}

/// The model and function a snapshot path belongs to.
fn snapshot_of(path: &Path) -> Option<(String, &'static str)> {
    let name = path.file_name()?.to_str()?;
    let stem = name.strip_prefix("equations__")?.strip_suffix(".snap")?;
    FUNCTIONS.iter().find_map(|(f, table)| {
        stem.strip_suffix(&format!("_{f}"))
            .map(|m| (m.to_string(), *table))
    })
}

/// The model a generated module's path belongs to.
fn module_of(path: &Path) -> Option<String> {
    if path.parent()? != Path::new("generated/src") {
        return None;
    }
    let stem = path.file_stem()?.to_str()?;
    (!["lib", "model", "math"].contains(&stem)).then(|| stem.to_string())
}

/// The body of a snapshot file (after its insta header).
fn body(text: &str) -> &str {
    text.split_once("\n---\n").map_or(text, |(_, b)| b)
}

/// Reads `files` (new) and the same paths under `root` (old) into per-model tables.
fn read_all(root: &Path, files: &[OutFile]) -> BTreeMap<String, (ModelFiles, ModelFiles)> {
    let mut models: BTreeMap<String, (ModelFiles, ModelFiles)> = BTreeMap::new();
    for f in files {
        let old = std::fs::read_to_string(root.join(&f.path)).ok();
        if let Some((m, table)) = snapshot_of(&f.path) {
            let e = models.entry(m).or_default();
            if let Some(old) = &old {
                e.0.equations.read(table, body(old));
                e.0.present = true;
            }
            e.1.equations.read(table, body(&f.contents));
            e.1.present = true;
        } else if let Some(m) = module_of(&f.path) {
            let e = models.entry(m).or_default();
            if let Some(old) = &old {
                e.0.ops = op_counts(old);
                e.0.present = true;
            }
            e.1.ops = op_counts(&f.contents);
            e.1.present = true;
        }
    }
    models
}

/// At most `n` labels, then how many more.
fn some(labels: &[&String], n: usize) -> String {
    let mut s: Vec<String> = labels.iter().take(n).map(|l| l.to_string()).collect();
    if labels.len() > n {
        s.push(format!("... {} more", labels.len() - n));
    }
    s.join(" ")
}

/// The summary's lines: a table of what changed per model, against the files
/// under `root`; one line per model that did not change.
pub fn summary(root: &Path, files: &[OutFile]) -> Vec<String> {
    let mut out = vec![format!(
        "{:<14} {:<10} {:>7} {:>5} {:>7}  entries",
        "model", "table", "changed", "added", "removed"
    )];
    for (model, (old, new)) in read_all(root, files) {
        let mut rows = Vec::new();
        let (om, nm) = (old.equations.meanings(), new.equations.meanings());
        let mut tables: Vec<&String> = om.keys().chain(nm.keys()).collect();
        tables.sort();
        tables.dedup();
        let empty = BTreeMap::new();
        for t in tables {
            let (o, n) = (om.get(t).unwrap_or(&empty), nm.get(t).unwrap_or(&empty));
            let changed: Vec<&String> = n
                .iter()
                .filter(|(l, m)| o.get(*l).is_some_and(|x| x != *m))
                .map(|(l, _)| l)
                .collect();
            let added: Vec<&String> = n.keys().filter(|l| !o.contains_key(*l)).collect();
            let removed: Vec<&String> = o.keys().filter(|l| !n.contains_key(*l)).collect();
            if changed.is_empty() && added.is_empty() && removed.is_empty() {
                continue;
            }
            let mut list = Vec::new();
            for (what, ls) in [("", &changed), ("+", &added), ("-", &removed)] {
                if !ls.is_empty() {
                    list.push(format!("{what}{}", some(ls, 6)));
                }
            }
            rows.push(format!(
                "{model:<14} {t:<10} {:>7} {:>5} {:>7}  {}",
                changed.len(),
                added.len(),
                removed.len(),
                list.join("; ")
            ));
        }
        let mut deltas = Vec::new();
        for (k, n) in &new.ops {
            match old.ops.get(k) {
                Some(o) if o != n => {
                    deltas.push(format!("{k} {o} -> {n} ({:+})", *n as i64 - *o as i64))
                }
                None if old.present => deltas.push(format!("{k} new, {n}")),
                _ => {}
            }
        }
        if !old.present {
            out.push(format!("{model:<14} new model"));
        } else if rows.is_empty() && deltas.is_empty() {
            out.push(format!("{model:<14} unchanged"));
        }
        out.extend(rows);
        for d in deltas {
            out.push(format!("{model:<14} ops        {d}"));
        }
    }
    out
}
