//! Which lines of an edited model's snapshots a model edit may change
//! (`cargo xtask model-change-check`): the edit's new symbols (its
//! parameters and inputs), the named quantities and entries whose definition
//! reads them directly or through other names (the new forces, the sums they
//! join, the entries of `f` and of the Jacobians that depend on them), and new
//! entries named after them (`df1/dF_ext_x`). Any other changed line is noise
//! a reviewer would have to read past, and fails the check.
//!
//! The snapshots are read as equations: `# section` lines, then `name = definition`
//! lines; names are identifiers (`[A-Za-z0-9_]`).

use std::collections::{BTreeMap, BTreeSet};

/// A snapshot's equations: left-hand side -> definition, and its other lines.
#[derive(Debug, Default)]
pub struct Snapshot {
    /// `name = definition` lines of every section.
    pub equations: BTreeMap<String, String>,
    /// Lines that are not equations (title, section headers).
    pub other: BTreeSet<String>,
}

impl Snapshot {
    /// Read a snapshot file (insta header included).
    pub fn read(text: &str) -> Snapshot {
        let mut s = Snapshot::default();
        let body = text.split_once("\n---\n").map_or(text, |(_, b)| b);
        for line in body.lines() {
            match line.split_once(" = ") {
                Some((l, r)) if !line.starts_with('#') => {
                    s.equations.insert(l.to_string(), r.to_string());
                }
                _ => {
                    s.other.insert(line.to_string());
                }
            }
        }
        s
    }
}

fn identifiers(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|t| t.chars().next().is_some_and(|c| c.is_ascii_alphabetic()))
}

/// The lines of `new` (one model's snapshots after the edit, file -> text) the
/// edit could not have changed, compared with `old`, as messages naming file
/// and line; empty when every change is reachable from the edit.
pub fn unreachable(old: &BTreeMap<String, String>, new: &BTreeMap<String, String>) -> Vec<String> {
    let read = |m: &BTreeMap<String, String>| -> BTreeMap<String, Snapshot> {
        m.iter()
            .map(|(f, t)| (f.clone(), Snapshot::read(t)))
            .collect()
    };
    let (old, new) = (read(old), read(new));
    // Every name the model defines, in any of its snapshots (the Jacobians read
    // the names of `M` and `f`).
    let defs = |s: &BTreeMap<String, Snapshot>| -> BTreeMap<String, String> {
        s.values()
            .flat_map(|x| x.equations.iter())
            .filter(|(l, _)| !l.contains(['[', '/', '\'']))
            .map(|(l, r)| (l.clone(), r.clone()))
            .collect()
    };
    let new_defs = defs(&new);
    let old_ids: BTreeSet<&str> = old
        .values()
        .flat_map(|s| s.equations.iter())
        .flat_map(|(l, r)| identifiers(l).chain(identifiers(r)))
        .collect();
    // The edit's symbols: read by the new equations, defined by none, new.
    let fresh: BTreeSet<String> = new
        .values()
        .flat_map(|s| s.equations.values())
        .flat_map(|r| identifiers(r))
        .filter(|t| !new_defs.contains_key(*t) && !old_ids.contains(t))
        .map(str::to_string)
        .collect();
    let mut memo: BTreeMap<String, bool> = BTreeMap::new();
    let mut messages = Vec::new();
    if fresh.is_empty() {
        messages.push("the edit added no symbol the snapshots read".to_string());
    }
    for (file, n) in &new {
        let o = old.get(file);
        let empty = BTreeMap::new();
        let oe = o.map(|o| &o.equations).unwrap_or(&empty);
        for (lhs, rhs) in &n.equations {
            if oe.get(lhs) == Some(rhs) {
                continue;
            }
            // `df1/dF_ext_0`: a derivative by a new symbol.
            let named_after = identifiers(lhs).any(|t| {
                fresh.contains(t) || t.strip_prefix('d').is_some_and(|t| fresh.contains(t))
            });
            if !named_after && !reaches(rhs, &new_defs, &fresh, &mut memo) {
                messages.push(format!(
                    "{file}: `{lhs} = ...` changed, but reads nothing the edit added ({})",
                    if oe.contains_key(lhs) {
                        "changed"
                    } else {
                        "added"
                    }
                ));
            }
        }
        for lhs in oe.keys() {
            if !n.equations.contains_key(lhs) {
                messages.push(format!("{file}: `{lhs} = ...` was removed"));
            }
        }
        // A new section header names a new stage (`# force R_axial_drag`); any
        // other line that is no equation must stay.
        if let Some(o) = o {
            for line in o.other.difference(&n.other) {
                messages.push(format!("{file}: line `{line}` was removed"));
            }
            for line in n.other.difference(&o.other) {
                if !line.starts_with("# ") {
                    messages.push(format!("{file}: line `{line}` was added"));
                }
            }
        }
    }
    messages
}

/// True when `text` reads one of `fresh`, directly or through the names `defs`.
fn reaches(
    text: &str,
    defs: &BTreeMap<String, String>,
    fresh: &BTreeSet<String>,
    memo: &mut BTreeMap<String, bool>,
) -> bool {
    for t in identifiers(text) {
        if fresh.contains(t) {
            return true;
        }
        let Some(def) = defs.get(t) else {
            continue;
        };
        let r = match memo.get(t) {
            Some(&r) => r,
            None => {
                memo.insert(t.to_string(), false); // definitions are acyclic
                let r = reaches(def, defs, fresh, memo);
                memo.insert(t.to_string(), r);
                r
            }
        };
        if r {
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snap(body: &str) -> String {
        format!("---\nsource: x\nexpression: y\n---\nTitle.\n{body}")
    }

    #[test]
    fn only_what_reads_the_new_symbols_may_change() {
        let old = BTreeMap::from([(
            "f.snap".to_string(),
            snap("\n# velocities\nv = u1+u2\nF = -c*v\n\n# outputs\nf[1] = F\nf[2] = v\n"),
        )]);
        let good = BTreeMap::from([(
            "f.snap".to_string(),
            snap(
                "\n# velocities\nv = u1+u2\nG = -k_new*v\nF = -c*v+G\n\n# outputs\nf[1] = F\nf[2] = v\n",
            ),
        )]);
        assert_eq!(unreachable(&old, &good), Vec::<String>::new());
        // A new Jacobian entry, by the new symbol, reads only old ones.
        let mut jac = good.clone();
        jac.insert("j.snap".into(), snap("\n# df/dw\ndf1/dk_new = -v\n"));
        let mut jac_old = old.clone();
        jac_old.insert("j.snap".into(), snap("\n# df/dw\n"));
        assert_eq!(unreachable(&jac_old, &jac), Vec::<String>::new());
        // The same edit with an unrelated reordering of `v`: `v` and `f[2]` read
        // nothing new.
        let noisy = BTreeMap::from([(
            "f.snap".to_string(),
            snap(
                "\n# velocities\nv = u2+u1\nG = -k_new*v\nF = -c*v+G\n\n# outputs\nf[1] = F\nf[2] = v\n",
            ),
        )]);
        let m = unreachable(&old, &noisy);
        assert_eq!(m.len(), 1, "{m:?}");
        assert!(m[0].contains("`v = ...`"), "{m:?}");
        // A removed equation is never the edit's.
        let removed = BTreeMap::from([(
            "f.snap".to_string(),
            snap("\n# velocities\nv = u1+u2\nF = -c*v-k_new\n\n# outputs\nf[1] = F\n"),
        )]);
        let m = unreachable(&old, &removed);
        assert!(
            m.iter().any(|x| x.contains("`f[2] = ...` was removed")),
            "{m:?}"
        );
    }
}
