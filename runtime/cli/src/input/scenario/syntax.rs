//! A scenario's TOML text into its raw shape ([`RawScenario`]: every key the format
//! has, each value with its place in the file), and the parser's errors in the file's
//! terms: file, line, column, the dotted key, no Rust type names.

use super::values::{Ctx, line_col};
use crate::Error;
use crate::args::Attitude;
use crate::text::{clip, clip_quoted};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use toml::Spanned;

/// The most values (numbers, strings, arrays, tables) a scenario file may hold: 200 000
/// `[time, value]` knots. The TOML parser keeps about 200 bytes per value, so this bounds
/// a scenario's memory (about 120 MB) where the 16 MiB file limit alone would allow a
/// gigabyte.
pub const MAX_VALUES: usize = 600_000;

/// The values of a TOML text, counted on the lexer's tokens (no tree is built): every
/// number, string, date, `[` and `{`.
fn count_values(src: &str) -> usize {
    use toml_parser::lexer::TokenKind as K;
    toml_parser::Source::new(src)
        .lex()
        .filter(|t| {
            matches!(
                t.kind(),
                K::Atom
                    | K::BasicString
                    | K::LiteralString
                    | K::MlBasicString
                    | K::MlLiteralString
                    | K::LeftSquareBracket
                    | K::LeftCurlyBracket
            )
        })
        .count()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    pub(super) model: Option<Spanned<String>>,
    pub(super) name: Option<Spanned<String>>,
    pub(super) description: Option<String>,
    pub(super) duration: Spanned<f64>,
    pub(super) output_interval: Option<Spanned<f64>>,
    pub(super) rtol: Option<Spanned<f64>>,
    pub(super) atol: Option<Spanned<f64>>,
    pub(super) max_steps: Option<Spanned<toml::Value>>,
    pub(super) integrator: Option<Spanned<String>>,
    pub(super) attitude: Option<Attitude>,
    pub(super) initial: Option<RawInitial>,
    pub(super) params: Option<BTreeMap<String, Spanned<toml::Value>>>,
    pub(super) inputs: Option<BTreeMap<String, Spanned<toml::Value>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawInitial {
    pub(super) q: Option<Spanned<Vec<f64>>>,
    pub(super) u: Option<Spanned<Vec<f64>>>,
}

/// The raw scenario of the text `cx.src`, refused when it holds more than [`MAX_VALUES`]
/// values or is not a scenario's TOML.
pub(super) fn read(cx: &Ctx<'_>) -> Result<RawScenario, Error> {
    let (file, src) = (cx.file, cx.src);
    let values = count_values(src);
    if values > MAX_VALUES {
        return Err(Error::message(format!(
            "{file}: {values} values (numbers, strings, arrays, tables), more than the \
             {MAX_VALUES} a scenario may hold ({} [time, value] knots): split the run, or \
             thin the profile",
            MAX_VALUES / 3
        )));
    }
    let de = toml::Deserializer::parse(src).map_err(|e| toml_error(cx, &e, String::new()))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        // Spanned<T> shows up as an internal path segment; drop it.
        let path = e
            .path()
            .to_string()
            .replace(".$__serde_spanned_private_value", "");
        toml_error(
            cx,
            e.inner(),
            if path == "." { String::new() } else { path },
        )
    })
}

fn toml_error(cx: &Ctx<'_>, e: &toml::de::Error, path: String) -> Error {
    let (line, column) = e.span().map_or((0, 0), |s| line_col(cx.src, s.start));
    let mut key = if path.is_empty() {
        "(top level)".to_string()
    } else {
        path
    };
    let mut message = plain(e.message());
    if let (true, Some(span)) = (e.message().contains("duplicate key"), e.span()) {
        let (k, table) = duplicate(cx.src, span);
        message = if table {
            format!("the table [{k}] is given twice: merge them into one")
        } else {
            format!("`{k}` is given twice: keep one")
        };
        key = k;
    }
    Error::Scenario {
        file: cx.file.to_string(),
        line,
        column,
        key: clip(&key).into_owned(),
        message: clip_quoted(&message),
    }
}

/// The dotted key a duplicate-key error's span points at, and whether it is a table
/// header: the key as written, prefixed by the table it is in.
fn duplicate(src: &str, span: Range<usize>) -> (String, bool) {
    let start = span.start.min(src.len());
    let end = span.end.clamp(start, src.len());
    let word = src
        .get(start..end)
        .unwrap_or("")
        .trim()
        .trim_matches(['"', '\'', '[', ']'])
        .to_string();
    let line_start = src[..start].rfind('\n').map_or(0, |i| i + 1);
    if src[line_start..].trim_start().starts_with('[') {
        return (word, true);
    }
    let table = src[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(['[', ']']).trim().to_string());
    // Inside an inline table (`T2 = { step = ..., step = ... }`): the line's own key too.
    let before = &src[line_start..start];
    let word = match before.split_once('=') {
        Some((key, rest)) if rest.contains('{') => format!("{}.{word}", key.trim()),
        _ => word,
    };
    match table {
        Some(t) if !t.is_empty() => (format!("{t}.{word}"), false),
        _ => (word, false),
    }
}

/// A serde message in the file's terms: no Rust type names (`struct RawInitial`, `f64`,
/// `a map`), "expected ..., found ..." in that order.
fn plain(message: &str) -> String {
    let mut m = message.to_string();
    for (from, to) in [
        ("a sequence", "an array"),
        ("a map", "a table"),
        ("wanted string or table", "expected a string"),
    ] {
        m = m.replace(from, to);
    }
    if let Some(i) = m.find("expected struct ") {
        let end = m[i + 16..].find([' ', ',']).map_or(m.len(), |j| i + 16 + j);
        m.replace_range(i..end, "expected a table");
    }
    for (from, to) in [
        ("expected f64", "expected a number"),
        ("expected i64", "expected an integer"),
    ] {
        m = m.replace(from, to);
    }
    if let Some(rest) = m.strip_prefix("invalid type: ")
        && let Some((found, expected)) = rest.split_once(", ")
    {
        return format!("{expected}, found {found}");
    }
    m
}
