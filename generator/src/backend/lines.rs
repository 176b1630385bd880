//! Straight-line statements as text. The optimizer's assignments are most of a
//! generated module, and syn's parse of the module's text was the largest part
//! of formatting it. So the emitter writes them as text and the module's tokens
//! hold a placeholder statement for each run of them ([`Lines::hold`]); after
//! prettyplease has formatted the module, each placeholder line becomes its
//! statements at its indentation ([`Lines::place`]). A statement that does not
//! fit on its line is formatted by prettyplease alone, at that indentation, so
//! the file is the one prettyplease would have written from the whole module.

use crate::error::{Error, Result};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The macro name of a placeholder statement (never a real macro: every one is
/// replaced before the text is written).
const PLACEHOLDER: &str = "__maarco_lines";

/// The widest line prettyplease leaves unbroken (its margin). A line this long
/// or shorter is kept whole; a longer one goes through prettyplease.
const MARGIN: usize = 88;

/// The runs of statements a module's tokens stand for, by placeholder number.
#[derive(Debug, Default)]
pub struct Lines {
    runs: Vec<Vec<String>>,
}

impl Lines {
    /// The placeholder statement that stands for `stmts` (each one statement's
    /// text, with its `;`) until [`Lines::place`].
    pub fn hold(&mut self, stmts: Vec<String>) -> TokenStream {
        let name = proc_macro2::Ident::new(PLACEHOLDER, proc_macro2::Span::call_site());
        let n = Literal::usize_unsuffixed(self.runs.len());
        self.runs.push(stmts);
        quote!(#name!(#n);)
    }

    /// `formatted` (prettyplease's text of the tokens) with every placeholder
    /// line replaced by its statements.
    pub fn place(&self, formatted: &str) -> Result<String> {
        let mut out = String::with_capacity(formatted.len() + 64 * self.len());
        for line in formatted.lines() {
            let Some(run) = self.run_of(line)? else {
                out.push_str(line);
                out.push('\n');
                continue;
            };
            let indent = line.len() - line.trim_start().len();
            for stmt in run {
                if indent + stmt.len() <= MARGIN {
                    out.extend(std::iter::repeat_n(' ', indent));
                    out.push_str(stmt);
                    out.push('\n');
                } else {
                    out.push_str(&wrapped(stmt, indent)?);
                }
            }
        }
        Ok(out)
    }

    /// The number of statements held.
    fn len(&self) -> usize {
        self.runs.iter().map(Vec::len).sum()
    }

    /// The run a placeholder line stands for; `None` for any other line.
    fn run_of(&self, line: &str) -> Result<Option<&[String]>> {
        let Some(rest) = line.trim_start().strip_prefix(PLACEHOLDER) else {
            return Ok(None);
        };
        let n = rest
            .strip_prefix("!(")
            .and_then(|r| r.strip_suffix(");"))
            .and_then(|n| n.parse::<usize>().ok());
        match n.and_then(|n| self.runs.get(n)) {
            Some(run) => Ok(Some(run)),
            None => Err(Error::emit(format!(
                "a statement placeholder out of place: `{line}`"
            ))),
        }
    }
}

/// `stmt` formatted by prettyplease at `indent` spaces, each line ended: in as
/// many blocks inside a function as make that indentation.
fn wrapped(stmt: &str, indent: usize) -> Result<String> {
    if indent < 4 || !indent.is_multiple_of(4) {
        return Err(Error::emit(format!(
            "statements at an indentation of {indent} spaces: `{stmt}`"
        )));
    }
    let depth = indent / 4 - 1;
    let text = format!(
        "fn f() {{{} {stmt} {}}}",
        "{".repeat(depth),
        "}".repeat(depth)
    );
    let file: syn::File = syn::parse_str(&text).map_err(|e| {
        Error::emit(format!(
            "an emitted statement does not parse: {e}: `{stmt}`"
        ))
    })?;
    let formatted = prettyplease::unparse(&file);
    let lines: Vec<&str> = formatted.lines().collect();
    // The function's line and `depth` block openings before, as many closings after.
    let inner = lines
        .get(1 + depth..lines.len().saturating_sub(1 + depth))
        .filter(|inner| !inner.is_empty())
        .ok_or_else(|| {
            Error::emit(format!(
                "prettyplease printed a statement in an unexpected shape: `{stmt}`"
            ))
        })?;
    let mut out = String::new();
    for l in inner {
        out.push_str(l);
        out.push('\n');
    }
    Ok(out)
}
