//! `cargo xtask check-deps`: the crate graph that `cargo metadata` resolves must match the
//! invariants of ARCHITECTURE.md ("Invariants"). Every violation is reported as the chain
//! of dependency edges that leads to it.
//!
//! What is checked, per workspace crate ([`RULES`]):
//! - its dependencies on workspace crates are the allowed ones (layering);
//! - where given, its direct external dependencies are from an allowed list;
//! - certain crates never appear among its dependencies, direct or transitive.
//!
//! Normal and build dependencies are what a crate is built with and links, so all three
//! rules apply to them, transitively. Dev-dependencies (tests, benchmarks, examples) never
//! reach the library or binary, so they may use anything external; but they obey the
//! workspace layering too (no crate dev-depends on the generator or on a crate above it),
//! and Symbolica is kept out of every crate's dev closure as well, so testing a runtime
//! crate never builds it. The graph is the one resolved with default features (what
//! `cargo build` builds); an optional dependency behind a feature is not in it.

use crate::json::Value;
use std::collections::{BTreeMap, BTreeSet, VecDeque};

/// The file formats and the command-line machinery: only the CLI crate may use them.
const FORMATS: &[&str] = &[
    "clap",
    "serde",
    "serde_json",
    "serde_path_to_error",
    "toml",
    "plotters",
    "indicatif",
    "csv",
];

/// What one workspace crate may depend on.
pub struct Rule {
    /// The crate.
    pub krate: &'static str,
    /// Workspace crates it may depend on (normal and build dependencies).
    pub ours: &'static [&'static str],
    /// Workspace crates its dev-dependencies may name (besides `ours`).
    pub ours_dev: &'static [&'static str],
    /// The external crates it may depend on directly; `None`: any.
    pub direct: Option<&'static [&'static str]>,
    /// Crates that may not be among its normal dependencies, direct or transitive.
    pub never: &'static [&'static str],
}

/// ARCHITECTURE.md's invariants, crate by crate.
pub const RULES: &[Rule] = &[
    Rule {
        krate: "maarco-generator",
        ours: &[],
        ours_dev: &[],
        direct: None,
        never: &[],
    },
    Rule {
        krate: "maarco-generated",
        ours: &[],
        ours_dev: &[],
        direct: Some(&[]),
        never: &[],
    },
    Rule {
        krate: "maarco-ode",
        ours: &[],
        ours_dev: &[],
        direct: Some(&["nalgebra"]),
        never: FORMATS,
    },
    Rule {
        krate: "maarco-sim",
        ours: &["maarco-ode", "maarco-generated"],
        ours_dev: &[],
        direct: Some(&["nalgebra", "thiserror"]),
        never: FORMATS,
    },
    Rule {
        krate: "maarco-cli",
        ours: &["maarco-sim", "maarco-ode", "maarco-generated"],
        ours_dev: &[],
        direct: None,
        never: &[],
    },
    Rule {
        krate: "maarco-fmi",
        ours: &["maarco-sim", "maarco-ode", "maarco-generated"],
        ours_dev: &[],
        direct: Some(&[]),
        never: FORMATS,
    },
    Rule {
        krate: "maarco-c",
        ours: &["maarco-sim", "maarco-generated", "maarco-ode"],
        ours_dev: &["maarco-tests", "maarco-cli"],
        direct: Some(&[]),
        never: FORMATS,
    },
    Rule {
        krate: "maarco-examples",
        ours: &["maarco-generated"],
        ours_dev: &["maarco-cli"],
        direct: Some(&[]),
        never: FORMATS,
    },
    Rule {
        krate: "maarco-python",
        ours: &["maarco-cli", "maarco-sim", "maarco-ode", "maarco-generated"],
        ours_dev: &[],
        direct: None,
        never: &[],
    },
    Rule {
        krate: "maarco-tests",
        ours: &[],
        ours_dev: &["maarco-generated", "maarco-ode", "maarco-sim", "maarco-cli"],
        direct: Some(&[]),
        never: &[],
    },
    Rule {
        krate: "xtask",
        ours: &[],
        ours_dev: &[],
        direct: None,
        never: &[],
    },
];

/// Only this crate may link Symbolica (it runs at regenerate time only).
const SYMBOLICA_USER: &str = "maarco-generator";

/// One resolved package: its name and its dependency edges.
struct Node {
    name: String,
    /// (dependency id, normal or build edge, dev edge)
    deps: Vec<(String, bool, bool)>,
}

fn field<'a>(v: &'a Value, key: &str) -> Result<&'a Value, String> {
    v.get(key)
        .ok_or_else(|| format!("cargo metadata: no `{key}` where expected"))
}

fn str_field<'a>(v: &'a Value, key: &str) -> Result<&'a str, String> {
    field(v, key)?
        .as_str()
        .ok_or_else(|| format!("cargo metadata: `{key}` is not a string"))
}

fn array_field<'a>(v: &'a Value, key: &str) -> Result<&'a [Value], String> {
    field(v, key)?
        .as_array()
        .ok_or_else(|| format!("cargo metadata: `{key}` is not an array"))
}

/// The resolved graph and the workspace members' ids.
fn graph(meta: &Value) -> Result<(BTreeMap<String, Node>, Vec<String>), String> {
    let mut names = BTreeMap::new();
    for p in array_field(meta, "packages")? {
        names.insert(str_field(p, "id")?.to_string(), str_field(p, "name")?);
    }
    let name_of = |id: &str| {
        names
            .get(id)
            .map(|n| n.to_string())
            .ok_or_else(|| format!("cargo metadata: unknown package id {id}"))
    };
    let resolve = field(meta, "resolve")?;
    if resolve == &Value::Null {
        return Err("cargo metadata: no resolved graph (was --no-deps given?)".into());
    }
    let mut nodes = BTreeMap::new();
    for n in array_field(resolve, "nodes")? {
        let id = str_field(n, "id")?.to_string();
        let mut deps = Vec::new();
        for d in array_field(n, "deps")? {
            let (mut normal, mut dev) = (false, false);
            for k in array_field(d, "dep_kinds")? {
                match field(k, "kind")? {
                    Value::Null => normal = true,
                    Value::String(s) if s == "build" => normal = true,
                    Value::String(s) if s == "dev" => dev = true,
                    other => {
                        return Err(format!("cargo metadata: unknown dependency kind {other:?}"));
                    }
                }
            }
            deps.push((str_field(d, "pkg")?.to_string(), normal, dev));
        }
        nodes.insert(
            id.clone(),
            Node {
                name: name_of(&id)?,
                deps,
            },
        );
    }
    let members = array_field(meta, "workspace_members")?
        .iter()
        .map(|m| {
            m.as_str()
                .map(str::to_string)
                .ok_or_else(|| "cargo metadata: a workspace member is not a string".to_string())
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((nodes, members))
}

/// Every package reachable from `start` whose first edge is of the kind `dev` says (then
/// normal and build edges), with the chain of names that reaches it first.
fn closure(nodes: &BTreeMap<String, Node>, start: &str, dev: bool) -> Vec<(String, Vec<String>)> {
    let mut seen = BTreeSet::new();
    let mut queue = VecDeque::new();
    let first = &nodes[start];
    for (id, normal, is_dev) in &first.deps {
        if ((dev && *is_dev) || (!dev && *normal)) && seen.insert(id.clone()) {
            queue.push_back((id.clone(), vec![first.name.clone(), nodes[id].name.clone()]));
        }
    }
    let mut out = Vec::new();
    while let Some((id, path)) = queue.pop_front() {
        for (next, normal, _) in &nodes[&id].deps {
            if *normal && seen.insert(next.clone()) {
                let mut p = path.clone();
                p.push(nodes[next].name.clone());
                queue.push_back((next.clone(), p));
            }
        }
        out.push((id, path));
    }
    out
}

/// What the check looked at, for the success message.
#[derive(Debug, PartialEq)]
pub struct Checked {
    /// Workspace crates.
    pub crates: usize,
    /// Packages in the resolved graph.
    pub packages: usize,
}

/// Check `cargo metadata --format-version 1` output against [`RULES`]; every violation,
/// each naming its dependency chain, or what was checked.
pub fn check(meta: &Value) -> Result<Checked, Vec<String>> {
    let (nodes, members) = graph(meta).map_err(|e| vec![e])?;
    let ours: BTreeSet<&str> = members.iter().map(|id| nodes[id].name.as_str()).collect();
    let mut errors = Vec::new();
    for id in &members {
        let name = nodes[id].name.as_str();
        let Some(rule) = RULES.iter().find(|r| r.krate == name) else {
            errors.push(format!(
                "{name}: a workspace crate without a rule; say in ARCHITECTURE.md what it may depend on, and add it to xtask/src/deps.rs"
            ));
            continue;
        };
        for dev in [false, true] {
            let kind = if dev { "dev-dependency" } else { "dependency" };
            for (dep, path) in closure(&nodes, id, dev) {
                let dep_name = nodes[&dep].name.as_str();
                let chain = path.join(" -> ");
                let direct = path.len() == 2;
                if dep_name == "symbolica" && name != SYMBOLICA_USER {
                    errors.push(format!(
                        "{chain} ({kind}): only {SYMBOLICA_USER} may depend on Symbolica"
                    ));
                }
                if direct && ours.contains(dep_name) {
                    let allowed =
                        rule.ours.contains(&dep_name) || (dev && rule.ours_dev.contains(&dep_name));
                    if !allowed {
                        errors.push(format!(
                            "{chain} ({kind}): {name} may not depend on {dep_name} (ARCHITECTURE.md, Invariants)"
                        ));
                    }
                }
                if dev {
                    continue;
                }
                if let Some(list) = rule.direct
                    && direct
                    && !ours.contains(dep_name)
                    && !list.contains(&dep_name)
                {
                    errors.push(format!(
                        "{chain} ({kind}): {name} may depend directly only on {}",
                        if list.is_empty() {
                            "nothing".to_string()
                        } else {
                            list.join(", ")
                        }
                    ));
                }
                if rule.never.contains(&dep_name) {
                    errors.push(format!(
                        "{chain} ({kind}): {dep_name} is for the CLI crate only; {name} does no I/O"
                    ));
                }
            }
        }
    }
    if errors.is_empty() {
        Ok(Checked {
            crates: members.len(),
            packages: nodes.len(),
        })
    } else {
        Err(errors)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::json::parse;

    /// A `cargo metadata` text for `edges` (`from to kind`, kind `normal`, `dev` or
    /// `build`); the crates named in RULES are the workspace.
    fn metadata(edges: &[(&str, &str, &str)]) -> Value {
        let mut names: BTreeSet<&str> = RULES.iter().map(|r| r.krate).collect();
        for (a, b, _) in edges {
            names.insert(a);
            names.insert(b);
        }
        let id = |n: &str| format!("\"id-{n}\"");
        let packages: Vec<String> = names
            .iter()
            .map(|n| format!("{{\"id\": {}, \"name\": \"{n}\"}}", id(n)))
            .collect();
        let nodes: Vec<String> = names
            .iter()
            .map(|n| {
                let deps: Vec<String> = edges
                    .iter()
                    .filter(|e| e.0 == *n)
                    .map(|(_, b, k)| {
                        let kind = if *k == "normal" {
                            "null".to_string()
                        } else {
                            format!("\"{k}\"")
                        };
                        format!(
                            "{{\"pkg\": {}, \"dep_kinds\": [{{\"kind\": {kind}, \"target\": null}}]}}",
                            id(b)
                        )
                    })
                    .collect();
                format!("{{\"id\": {}, \"deps\": [{}]}}", id(n), deps.join(", "))
            })
            .collect();
        let members: Vec<String> = RULES.iter().map(|r| id(r.krate)).collect();
        parse(&format!(
            "{{\"packages\": [{}], \"resolve\": {{\"nodes\": [{}]}}, \"workspace_members\": [{}]}}",
            packages.join(", "),
            nodes.join(", "),
            members.join(", ")
        ))
        .unwrap()
    }

    /// The graph as it is meant to be.
    const GOOD: &[(&str, &str, &str)] = &[
        ("maarco-generator", "symbolica", "normal"),
        ("maarco-ode", "nalgebra", "normal"),
        ("nalgebra", "num-traits", "normal"),
        ("maarco-sim", "maarco-ode", "normal"),
        ("maarco-sim", "maarco-generated", "normal"),
        ("maarco-sim", "nalgebra", "normal"),
        ("maarco-cli", "maarco-sim", "normal"),
        ("maarco-cli", "clap", "normal"),
        ("maarco-cli", "serde", "normal"),
        ("maarco-cli", "differential-equations", "dev"),
        ("maarco-tests", "maarco-cli", "dev"),
        ("maarco-tests", "criterion", "dev"),
        ("criterion", "serde", "normal"),
    ];

    fn errors(extra: (&str, &str, &str)) -> Vec<String> {
        let mut edges = GOOD.to_vec();
        edges.push(extra);
        check(&metadata(&edges)).unwrap_err()
    }

    #[test]
    fn the_intended_graph_passes() {
        assert!(check(&metadata(GOOD)).is_ok());
    }

    #[test]
    fn forbidden_edges_are_named() {
        let e = errors(("maarco-sim", "clap", "normal"));
        assert!(
            e.iter()
                .any(|m| m.starts_with("maarco-sim -> clap (dependency)")),
            "{e:?}"
        );
        // Through another crate: the whole chain.
        let e = errors(("num-traits", "serde", "normal"));
        assert!(
            e.iter()
                .any(|m| m.starts_with("maarco-ode -> nalgebra -> num-traits -> serde")),
            "{e:?}"
        );
        let e = errors(("maarco-generated", "libm", "normal"));
        assert!(e.iter().any(|m| m.contains("only on nothing")), "{e:?}");
        let e = errors(("maarco-sim", "maarco-cli", "dev"));
        assert!(
            e.iter().any(|m| m.contains("may not depend on maarco-cli")),
            "{e:?}"
        );
        let e = errors(("maarco-tests", "maarco-generator", "dev"));
        assert!(
            e.iter()
                .any(|m| m.contains("may not depend on maarco-generator")),
            "{e:?}"
        );
        let e = errors(("criterion", "symbolica", "normal"));
        assert!(
            e.iter()
                .any(|m| m
                    .starts_with("maarco-tests -> criterion -> symbolica (dev-dependency): only")),
            "{e:?}"
        );
        let e = errors(("maarco-tests", "nalgebra", "normal"));
        assert!(
            e.iter().any(|m| m.starts_with("maarco-tests -> nalgebra")),
            "{e:?}"
        );
        // Build dependencies count as dependencies.
        let e = errors(("maarco-ode", "cc", "build"));
        assert!(e.iter().any(|m| m.starts_with("maarco-ode -> cc")), "{e:?}");
    }

    #[test]
    fn dev_dependencies_may_use_anything_external() {
        let mut edges = GOOD.to_vec();
        edges.push(("maarco-sim", "serde_json", "dev"));
        assert!(check(&metadata(&edges)).is_ok());
    }

    #[test]
    fn an_unknown_workspace_crate_needs_a_rule() {
        let mut meta = metadata(GOOD);
        let Value::Object(m) = &mut meta else {
            unreachable!()
        };
        let Some(Value::Array(members)) = m.get_mut("workspace_members") else {
            unreachable!()
        };
        members.push(Value::String("id-nalgebra".into()));
        let e = check(&meta).unwrap_err();
        assert!(
            e.iter()
                .any(|m| m.starts_with("nalgebra: a workspace crate without a rule")),
            "{e:?}"
        );
    }
}
