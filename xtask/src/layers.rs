//! The generator's module structure, checked (part of `cargo xtask check-deps`):
//!
//! - **Layers.** Every top-level module of `generator/src` belongs to a layer
//!   ([`GENERATOR_LAYERS`], lowest first), and uses modules of lower layers only (and its
//!   own): the derivation never reaches into the backend, the backend never into the
//!   review tooling, and so on up to `regenerate`.
//! - **No cycles.** Within each folder, no module uses a sibling that uses it back,
//!   directly or around a longer loop (a module's use of its parent, `super::X`, is no
//!   edge: the parent is the folder's own file).
//! - **Short functions.** No function longer than [`MAX_FN_LINES`] lines, unless a line
//!   `// over 120 lines: REASON` stands in the comments above it; checked in the runtime
//!   crates, the bindings and the xtask too ([`check_lengths`]).
//!
//! A module's uses are the paths its code names that start with `crate::`, `super::` or
//! `self::`, `use` trees with braces included, each resolved to the longest module path it
//! begins with; comments and string literals are left out first. Paths in `quote!` bodies
//! (the generated crate's `crate::model::...`) are read too, and name no generator module.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The generator's top-level modules by layer, lowest first.
pub const GENERATOR_LAYERS: &[&[&str]] = &[
    &["error", "algebra"],
    &["cost", "front"],
    &["models", "derive"],
    &["backend"],
    &["review"],
    &["regenerate"],
];

/// The longest a function may be without a reason written above it.
pub const MAX_FN_LINES: usize = 120;

/// The comment that gives a longer function its reason.
const LONG_REASON: &str = "// over 120 lines:";

/// One source file: its path below `src/` (`derive/kane/deriver.rs`) and its text.
pub struct Source {
    /// Path relative to the crate's `src/`, `/`-separated.
    pub path: String,
    /// The file's text.
    pub text: String,
}

/// What a passing check looked at.
#[derive(Debug, PartialEq, Eq)]
pub struct Counts {
    /// Modules read.
    pub modules: usize,
    /// Uses of other modules found.
    pub uses: usize,
    /// Functions measured.
    pub functions: usize,
}

/// The module path of a source file; `None` for a binary (`bin/`).
fn module_of(path: &str) -> Option<Vec<String>> {
    if path.starts_with("bin/") {
        return None;
    }
    let stem = path.strip_suffix(".rs")?;
    let mut parts: Vec<String> = stem.split('/').map(str::to_string).collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    Some(parts)
}

/// `text` with comments, string and character literals blanked out (lines kept).
fn code_only(text: &str) -> String {
    let b: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut k = 0;
    let blank = |out: &mut String, c: char| out.push(if c == '\n' { '\n' } else { ' ' });
    while k < b.len() {
        let c = b[k];
        let next = b.get(k + 1).copied();
        if c == '/' && next == Some('/') {
            while k < b.len() && b[k] != '\n' {
                blank(&mut out, b[k]);
                k += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while k < b.len() {
                if b[k] == '/' && b.get(k + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    k += 2;
                } else if b[k] == '*' && b.get(k + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    k += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    blank(&mut out, b[k]);
                    k += 1;
                }
            }
        } else if c == 'r' && (next == Some('"') || next == Some('#')) && raw_string_at(&b, k) {
            let mut open = k + 1;
            while b[open] == '#' {
                open += 1;
            }
            let hashes = open - k - 1;
            let mut end = open + 1;
            while end < b.len()
                && !(b[end] == '"' && (1..=hashes).all(|h| b.get(end + h) == Some(&'#')))
            {
                end += 1;
            }
            let stop = (end + hashes + 1).min(b.len());
            for &x in &b[k..stop] {
                blank(&mut out, x);
            }
            k = stop;
        } else if c == '"' {
            blank(&mut out, c);
            k += 1;
            while k < b.len() && b[k] != '"' {
                if b[k] == '\\' {
                    blank(&mut out, b[k]);
                    k += 1;
                }
                if k < b.len() {
                    blank(&mut out, b[k]);
                    k += 1;
                }
            }
            if k < b.len() {
                blank(&mut out, b[k]);
                k += 1;
            }
        } else if c == '\'' && char_literal_len(&b, k).is_some() {
            for _ in 0..char_literal_len(&b, k).unwrap_or(0) {
                blank(&mut out, b[k]);
                k += 1;
            }
        } else {
            out.push(c);
            k += 1;
        }
    }
    out
}

/// True when a raw string (`r"..."`, `r#"..."#`) starts at `k` (not `foo_r#` or `br`).
fn raw_string_at(b: &[char], k: usize) -> bool {
    let before_ok = k == 0 || !(b[k - 1].is_alphanumeric() || b[k - 1] == '_');
    let mut j = k + 1;
    while b.get(j) == Some(&'#') {
        j += 1;
    }
    before_ok && b.get(j) == Some(&'"')
}

/// The length of the character literal at `k` (`'a'`, `'\n'`, `'\''`, `'\u{..}'`), if one
/// is there rather than a lifetime.
fn char_literal_len(b: &[char], k: usize) -> Option<usize> {
    if b.get(k + 1) == Some(&'\\') {
        let close = (k + 3..(k + 12).min(b.len())).find(|&j| b[j] == '\'')?;
        return Some(close - k + 1);
    }
    (b.get(k + 2) == Some(&'\'')).then_some(3)
}

/// Every path starting with `crate::`, `super::` or `self::` in `code`, `use` groups
/// expanded: each as its segments (first segment `crate`, `super` or `self`).
fn paths(code: &str) -> Vec<Vec<String>> {
    let chars: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < chars.len() {
        let starts_word = k == 0 || !(chars[k - 1].is_alphanumeric() || chars[k - 1] == '_');
        if starts_word {
            for head in ["crate", "super", "self"] {
                let h: Vec<char> = head.chars().collect();
                if chars[k..].starts_with(&h) {
                    let mut j = k + h.len();
                    let after_word = chars
                        .get(j)
                        .is_none_or(|c| !(c.is_alphanumeric() || *c == '_'));
                    if after_word && skip_sep(&chars, &mut j) {
                        let mut found = Vec::new();
                        tree(&chars, &mut j, vec![head.to_string()], &mut found);
                        out.extend(found);
                        k = j;
                        break;
                    }
                }
            }
        }
        k += 1;
    }
    out
}

fn skip_ws(chars: &[char], j: &mut usize) {
    while *j < chars.len() && chars[*j].is_whitespace() {
        *j += 1;
    }
}

/// Skip `::` (with white space around it); false when there is none.
fn skip_sep(chars: &[char], j: &mut usize) -> bool {
    let mut i = *j;
    skip_ws(chars, &mut i);
    if chars.get(i) == Some(&':') && chars.get(i + 1) == Some(&':') {
        i += 2;
        skip_ws(chars, &mut i);
        *j = i;
        true
    } else {
        false
    }
}

fn ident(chars: &[char], j: &mut usize) -> Option<String> {
    let start = *j;
    while *j < chars.len() && (chars[*j].is_alphanumeric() || chars[*j] == '_') {
        *j += 1;
    }
    (*j > start).then(|| chars[start..*j].iter().collect())
}

/// The rest of a path after `prefix::`: an identifier (and more), or a `{...}` group.
fn tree(chars: &[char], j: &mut usize, prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
    if chars.get(*j) == Some(&'{') {
        *j += 1;
        loop {
            skip_ws(chars, j);
            match chars.get(*j) {
                Some('}') => {
                    *j += 1;
                    return;
                }
                Some(',') => *j += 1,
                Some(_) => {
                    let before = *j;
                    tree(chars, j, prefix.clone(), out);
                    if *j == before {
                        *j += 1;
                    }
                }
                None => return,
            }
        }
    }
    let Some(id) = ident(chars, j) else {
        out.push(prefix);
        return;
    };
    let mut path = prefix;
    path.push(id);
    if skip_sep(chars, j) {
        tree(chars, j, path, out);
    } else {
        out.push(path);
    }
}

/// The module a path names: the longest module path it begins with, seen from module
/// `here` (`super` from a file module is its folder's module).
fn resolve(
    path: &[String],
    here: &[String],
    modules: &BTreeSet<Vec<String>>,
) -> Option<Vec<String>> {
    let mut abs: Vec<String> = match path.first().map(String::as_str) {
        Some("crate") => Vec::new(),
        Some("self") => here.to_vec(),
        Some("super") => here[..here.len().saturating_sub(1)].to_vec(),
        _ => return None,
    };
    let mut rest = &path[1..];
    while rest.first().map(String::as_str) == Some("super") {
        abs.pop();
        rest = &rest[1..];
    }
    let mut best = None;
    for seg in rest {
        abs.push(seg.clone());
        if modules.contains(&abs) {
            best = Some(abs.clone());
        }
    }
    best
}

/// Every function longer than [`MAX_FN_LINES`] without a reason above it, as
/// `path:line: fn name (n lines): over ...`; and how many functions there were.
fn long_functions(path: &str, text: &str) -> (Vec<String>, usize) {
    let lines: Vec<&str> = text.lines().collect();
    let mut long = Vec::new();
    let mut count = 0;
    for (i, line) in lines.iter().enumerate() {
        let indent = line.len() - line.trim_start().len();
        let Some(name) = fn_name(line.trim_start()) else {
            continue;
        };
        // A declaration without a body (a trait's) ends in `;` before any `{`.
        let head_end = (i..lines.len())
            .find(|&j| lines[j].contains('{') || lines[j].trim_end().ends_with(';'));
        let Some(h) = head_end else { continue };
        if !lines[h].contains('{') {
            continue;
        }
        count += 1;
        let close = if lines[h].trim_end().ends_with('}')
            && h == i
            && !lines[h].trim_end().ends_with('{')
        {
            h
        } else {
            let closing = format!("{}}}", " ".repeat(indent));
            match (h + 1..lines.len()).find(|&j| lines[j].trim_end() == closing) {
                Some(c) => c,
                None => continue,
            }
        };
        let n = close - i + 1;
        if n <= MAX_FN_LINES {
            continue;
        }
        let reason = lines[..i]
            .iter()
            .rev()
            .map(|l| l.trim())
            .take_while(|l| l.starts_with("//") || l.starts_with("#["))
            .any(|l| l.starts_with(LONG_REASON));
        if !reason {
            long.push(format!(
                "{path}:{}: fn {name} ({n} lines): over {MAX_FN_LINES} lines, with no \
                 `{LONG_REASON} REASON` above it",
                i + 1
            ));
        }
    }
    (long, count)
}

/// The name of the function a (trimmed) line declares, if it does.
fn fn_name(line: &str) -> Option<&str> {
    let mut rest = line;
    for prefix in [
        "pub(crate) ",
        "pub(super) ",
        "pub ",
        "const ",
        "unsafe ",
        "async ",
    ] {
        rest = rest.strip_prefix(prefix).unwrap_or(rest);
    }
    let rest = rest.strip_prefix("fn ")?;
    let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_'))?;
    (end > 0).then(|| &rest[..end])
}

/// Check the sources of one crate against `layers`; the errors name every upward use,
/// every cycle and every long function.
pub fn check(sources: &[Source], layers: &[&[&str]]) -> Result<Counts, Vec<String>> {
    let mut errors = Vec::new();
    let modules: BTreeSet<Vec<String>> =
        sources.iter().filter_map(|s| module_of(&s.path)).collect();
    let rank = |top: &str| layers.iter().position(|l| l.contains(&top));
    // Every module's uses of other modules.
    let mut uses: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    let mut functions = 0;
    for s in sources {
        let (long, n) = long_functions(&s.path, &s.text);
        functions += n;
        errors.extend(long);
        let Some(here) = module_of(&s.path) else {
            continue;
        };
        let found: BTreeSet<Vec<String>> = paths(&code_only(&s.text))
            .iter()
            .filter_map(|p| resolve(p, &here, &modules))
            .filter(|m| *m != here && !m.is_empty())
            .collect();
        uses.insert(here, found);
    }
    let name = |m: &[String]| {
        if m.is_empty() {
            "crate".to_string()
        } else {
            m.join("::")
        }
    };
    // Layers.
    for top in modules.iter().filter(|m| m.len() == 1) {
        if rank(&top[0]).is_none() {
            errors.push(format!(
                "module `{}` is in no layer of the generator (xtask/src/layers.rs)",
                top[0]
            ));
        }
    }
    for (m, used) in &uses {
        let Some(top) = m.first() else { continue };
        for u in used {
            let Some(other) = u.first() else { continue };
            if other == top {
                continue;
            }
            if let (Some(a), Some(b)) = (rank(top), rank(other))
                && a <= b
            {
                let how = if a == b {
                    "the same layer"
                } else {
                    "a higher layer"
                };
                errors.push(format!(
                    "`{}` uses `{}`: `{other}` is in {how} than `{top}`",
                    name(m),
                    name(u)
                ));
            }
        }
    }
    // Cycles among the children of each folder.
    let folders: BTreeSet<Vec<String>> = modules
        .iter()
        .filter_map(|m| m.split_last().map(|(_, p)| p.to_vec()))
        .collect();
    for parent in &folders {
        let children: Vec<&Vec<String>> = modules
            .iter()
            .filter(|m| m.len() == parent.len() + 1 && m.starts_with(parent))
            .collect();
        let child_of = |m: &[String]| {
            children
                .iter()
                .position(|c| m.len() > parent.len() && m.starts_with(c))
        };
        let mut edges: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); children.len()];
        for (m, used) in &uses {
            let Some(a) = child_of(m) else { continue };
            for u in used {
                if let Some(b) = child_of(u)
                    && a != b
                {
                    edges[a].insert(b);
                }
            }
        }
        if let Some(cycle) = find_cycle(&edges) {
            let names: Vec<String> = cycle.iter().map(|&i| name(children[i])).collect();
            errors.push(format!(
                "a cycle among the modules of `{}`: {}",
                name(parent),
                names.join(" -> ")
            ));
        }
    }
    if errors.is_empty() {
        Ok(Counts {
            modules: modules.len(),
            uses: uses.values().map(BTreeSet::len).sum(),
            functions,
        })
    } else {
        Err(errors)
    }
}

/// A cycle of `edges` (node, ..., node), if there is one.
fn find_cycle(edges: &[BTreeSet<usize>]) -> Option<Vec<usize>> {
    fn visit(
        n: usize,
        edges: &[BTreeSet<usize>],
        state: &mut [u8],
        stack: &mut Vec<usize>,
    ) -> Option<Vec<usize>> {
        state[n] = 1;
        stack.push(n);
        for &m in &edges[n] {
            if state[m] == 1 {
                let from = stack.iter().position(|&x| x == m).unwrap_or(0);
                let mut cycle = stack[from..].to_vec();
                cycle.push(m);
                return Some(cycle);
            }
            if state[m] == 0
                && let Some(c) = visit(m, edges, state, stack)
            {
                return Some(c);
            }
        }
        stack.pop();
        state[n] = 2;
        None
    }
    let mut state = vec![0u8; edges.len()];
    for n in 0..edges.len() {
        if state[n] == 0
            && let Some(c) = visit(n, edges, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

/// The function lengths alone, for a crate with no layers checked here (the runtime's, the
/// bindings', the xtask's):
/// the long functions, or how many were measured.
pub fn check_lengths(sources: &[Source]) -> Result<usize, Vec<String>> {
    let mut errors = Vec::new();
    let mut functions = 0;
    for s in sources {
        let (long, n) = long_functions(&s.path, &s.text);
        functions += n;
        errors.extend(long);
    }
    if errors.is_empty() {
        Ok(functions)
    } else {
        Err(errors)
    }
}

/// The crates whose function lengths [`check_lengths`] checks (the generator's are checked
/// with its layers, [`check`]): every hand-written crate but the generator and `tests/`.
pub const LENGTH_CHECKED: &[&str] = &[
    "runtime/ode",
    "runtime/sim",
    "runtime/cli",
    "bindings/c",
    "bindings/fmi",
    "bindings/python",
    "xtask",
];

/// The sources of the [`LENGTH_CHECKED`] crates below `root`, each path from `root`
/// (`bindings/fmi/src/variables.rs`), without their `tests.rs` modules: those hold test
/// cases, which may be long tables.
pub fn read_length_checked(root: &Path) -> Result<Vec<Source>, String> {
    let mut out = Vec::new();
    for krate in LENGTH_CHECKED {
        let sources = read_sources(&root.join(krate).join("src"))?;
        out.extend(
            sources
                .into_iter()
                .filter(|s| s.path != "tests.rs" && !s.path.ends_with("/tests.rs"))
                .map(|s| Source {
                    path: format!("{krate}/src/{}", s.path),
                    text: s.text,
                }),
        );
    }
    Ok(out)
}

/// Every `.rs` file below `src`.
pub fn read_sources(src: &Path) -> Result<Vec<Source>, String> {
    let mut out = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let entries = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for e in entries {
            let path = e.map_err(|e| format!("{}: {e}", dir.display()))?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "rs") {
                let rel = path
                    .strip_prefix(src)
                    .map_err(|e| e.to_string())?
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect::<Vec<_>>()
                    .join("/");
                let text = std::fs::read_to_string(&path)
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                out.push(Source { path: rel, text });
            }
        }
    }
    out.sort_by(|a, b| a.path.cmp(&b.path));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn src(path: &str, text: &str) -> Source {
        Source {
            path: path.into(),
            text: text.into(),
        }
    }

    const LAYERS: &[&[&str]] = &[&["low"], &["mid"], &["high"]];

    fn tree() -> Vec<Source> {
        vec![
            src("lib.rs", "pub mod low;\npub mod mid;\npub mod high;\n"),
            src("low.rs", "pub fn f() {}\n"),
            src("mid/mod.rs", "mod a;\nmod b;\nuse crate::low::f;\n"),
            src("mid/a.rs", "use super::b::B;\nuse crate::{low, mid::b};\n"),
            src(
                "mid/b.rs",
                "pub struct B;\n// use super::a; (a comment)\nconst S: &str = \"crate::high::x\";\n",
            ),
            src(
                "high.rs",
                "use crate::mid::{self, a::{X, Y}};\nfn g() { crate::low::f() }\n",
            ),
        ]
    }

    #[test]
    fn a_layered_tree_passes() {
        let c = check(&tree(), LAYERS).unwrap();
        assert_eq!(c.modules, 6);
        assert!(c.uses >= 4, "{c:?}");
    }

    #[test]
    fn an_upward_use_fails() {
        let mut t = tree();
        t[1].text.push_str("fn up() { crate::high::g() }\n");
        let e = check(&t, LAYERS).unwrap_err();
        assert!(e.iter().any(|e| e.contains("`low` uses `high`")), "{e:?}");
        // A module in no layer is named too.
        let mut t = tree();
        t.push(src("stray.rs", ""));
        let e = check(&t, LAYERS).unwrap_err();
        assert!(
            e.iter().any(|e| e.contains("`stray` is in no layer")),
            "{e:?}"
        );
    }

    #[test]
    fn a_cycle_among_siblings_fails() {
        let mut t = tree();
        t[4].text.push_str("use super::a::A;\n");
        let e = check(&t, LAYERS).unwrap_err();
        assert!(
            e.iter()
                .any(|e| e.contains("cycle among the modules of `mid`")),
            "{e:?}"
        );
        // Through a `use` group and a nested module, the same.
        let mut t = tree();
        t[4].text.push_str("use crate::{low, mid::{a}};\n");
        assert!(check(&t, LAYERS).is_err());
    }

    #[test]
    fn a_long_function_needs_its_reason() {
        let body: String = (0..MAX_FN_LINES)
            .map(|i| format!("    let x{i} = {i};\n"))
            .collect();
        let long = format!("fn big() {{\n{body}}}\n");
        let mut t = tree();
        t[1].text.push_str(&long);
        let e = check(&t, LAYERS).unwrap_err();
        assert!(e.iter().any(|e| e.contains("fn big (122 lines)")), "{e:?}");
        let mut t = tree();
        t[1].text
            .push_str(&format!("{LONG_REASON} a table\n{long}"));
        assert!(check(&t, LAYERS).is_ok());
        // Trait declarations have no body.
        assert_eq!(
            long_functions("x.rs", "trait T {\n    fn f(&self);\n}\n").1,
            0
        );
    }

    #[test]
    fn literals_and_comments_name_nothing() {
        let code = code_only(
            "let a = \"crate::x\"; // crate::y\nlet c = 'c'; /* crate::z */ let l: &'a str = r#\"crate::w\"#; crate::v",
        );
        assert_eq!(
            paths(&code),
            vec![vec!["crate".to_string(), "v".to_string()]]
        );
    }

    #[test]
    fn the_generator_is_layered_and_a_planted_upward_use_fails() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let mut sources = read_sources(&root.join("generator/src")).unwrap();
        check(&sources, GENERATOR_LAYERS).unwrap();
        let derive = sources
            .iter_mut()
            .find(|s| s.path.starts_with("derive/"))
            .expect("a derive module");
        derive.text.push_str("\nuse crate::backend::optimize;\n");
        let e = check(&sources, GENERATOR_LAYERS).unwrap_err();
        assert!(e.iter().any(|e| e.contains("uses `backend")), "{e:?}");
    }

    #[test]
    fn the_other_crates_are_short_and_a_planted_long_function_fails() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let mut sources = read_length_checked(root).unwrap();
        check_lengths(&sources).unwrap();
        let body = "    let _ = 0;\n".repeat(MAX_FN_LINES);
        for krate in ["bindings/c", "bindings/fmi", "bindings/python", "xtask"] {
            let s = sources
                .iter_mut()
                .find(|s| s.path.starts_with(&format!("{krate}/src/")))
                .expect("the crate's sources are read");
            s.text.push_str(&format!("\nfn planted() {{\n{body}}}\n"));
            let path = format!("{}:", s.path);
            let e = check_lengths(&sources).unwrap_err();
            assert!(
                e.iter()
                    .any(|e| e.starts_with(&path) && e.contains("fn planted (122 lines)")),
                "{krate}: {e:?}"
            );
        }
    }
}
