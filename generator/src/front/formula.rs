//! The defaults of a parameter table, read into exact expressions: decimal
//! numbers as the rationals they spell (`0.0127` is 127/10000, not the nearest
//! `f64`), formulas by a small recursive-descent reader (Symbolica's own parser
//! reads decimals as floats).

use crate::algebra::expr::{frac, var};
use symbolica::prelude::*;

/// `text` as an expression: a decimal number, or a formula of names in
/// `+ - * / ^`, parentheses, decimal numbers and `pi`. The error says what is
/// wrong and where.
pub fn read(text: &str) -> Result<Atom, String> {
    let mut r = Reader {
        text,
        at: 0,
        tokens: tokens(text)?,
    };
    let e = r.sum()?;
    match r.tokens.get(r.at) {
        None => Ok(e),
        Some((t, pos)) => Err(format!("unexpected `{t}` at column {}", pos + 1)),
    }
}

/// A token and its byte position.
type Token = (String, usize);

fn tokens(text: &str) -> Result<Vec<Token>, String> {
    let mut out = Vec::new();
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let mut k = 0;
    while k < chars.len() {
        let (pos, c) = chars[k];
        let start = k;
        if c.is_whitespace() {
            k += 1;
            continue;
        }
        if c.is_ascii_digit() || c == '.' {
            while k < chars.len() && (chars[k].1.is_ascii_digit() || chars[k].1 == '.') {
                k += 1;
            }
        } else if c.is_ascii_alphabetic() || c == '_' {
            while k < chars.len() && (chars[k].1.is_ascii_alphanumeric() || chars[k].1 == '_') {
                k += 1;
            }
        } else if "+-*/^()".contains(c) {
            k += 1;
        } else {
            return Err(format!("unexpected `{c}` at column {}", pos + 1));
        }
        let end = chars.get(k).map_or(text.len(), |x| x.0);
        out.push((text[chars[start].0..end].to_string(), pos));
    }
    Ok(out)
}

/// A decimal number as the exact rational it spells.
fn decimal(t: &str) -> Result<Atom, String> {
    let (whole, fraction) = t.split_once('.').unwrap_or((t, ""));
    let digits = format!("{whole}{fraction}");
    let bad = || format!("`{t}` is not a decimal number");
    if digits.is_empty() || fraction.contains('.') || fraction.len() > 18 {
        return Err(bad());
    }
    let n: i64 = digits.parse().map_err(|_| bad())?;
    Ok(frac(n, 10i64.pow(fraction.len() as u32)))
}

struct Reader<'a> {
    text: &'a str,
    at: usize,
    tokens: Vec<Token>,
}

impl Reader<'_> {
    fn peek(&self) -> Option<&str> {
        self.tokens.get(self.at).map(|t| t.0.as_str())
    }

    fn next(&mut self) -> Result<Token, String> {
        let t = self
            .tokens
            .get(self.at)
            .cloned()
            .ok_or_else(|| format!("`{}` ends too early", self.text))?;
        self.at += 1;
        Ok(t)
    }

    fn sum(&mut self) -> Result<Atom, String> {
        let mut e = self.product()?;
        while let Some(op @ ("+" | "-")) = self.peek() {
            let minus = op == "-";
            self.at += 1;
            let t = self.product()?;
            e = if minus { e - t } else { e + t };
        }
        Ok(e)
    }

    fn product(&mut self) -> Result<Atom, String> {
        let mut e = self.power()?;
        while let Some(op @ ("*" | "/")) = self.peek() {
            let divide = op == "/";
            self.at += 1;
            let f = self.power()?;
            e = if divide { e / f } else { e * f };
        }
        Ok(e)
    }

    fn power(&mut self) -> Result<Atom, String> {
        let base = self.atom()?;
        if self.peek() == Some("^") {
            self.at += 1;
            let exponent = self.atom()?;
            return Ok(base.pow(exponent));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Atom, String> {
        let (t, pos) = self.next()?;
        let first = t.chars().next().unwrap_or(' ');
        if t == "(" {
            let e = self.sum()?;
            return match self.next()? {
                (close, _) if close == ")" => Ok(e),
                (other, p) => Err(format!("expected `)` at column {}, found `{other}`", p + 1)),
            };
        }
        if t == "-" {
            return Ok(-self.power()?);
        }
        if first.is_ascii_digit() || first == '.' {
            return decimal(&t);
        }
        if t == "pi" {
            return Ok(Atom::var(Symbol::PI));
        }
        if first.is_ascii_alphabetic() || first == '_' {
            return Ok(var(&t));
        }
        Err(format!("unexpected `{t}` at column {}", pos + 1))
    }
}
