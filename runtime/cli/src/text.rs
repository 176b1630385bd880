//! User text on its way into a message, a figure or a page: bounded and printable.
//!
//! - [`clip`]: a name, key or value a user wrote, echoed in a message: at most
//!   [`ECHO_CHARS`] characters (a 50 MB key is not printed whole), control characters
//!   shown as escapes (no terminal sequences reach stderr).
//! - [`printable`]: text for an SVG or HTML document: control characters, which XML
//!   forbids and browsers refuse, become visible escapes (`\u{1b}`), line breaks and tabs
//!   spaces.

use std::borrow::Cow;
use std::fmt::Write as _;

/// The most characters of a user's text a message repeats.
pub const ECHO_CHARS: usize = 64;

/// Whether `c` cannot stand in an XML document or a one-line message as it is.
fn unprintable(c: char) -> bool {
    c.is_control() || c == '\u{fffe}' || c == '\u{ffff}'
}

fn push_escaped(out: &mut String, c: char) {
    match c {
        '\n' | '\r' | '\t' => out.push(' '),
        c if unprintable(c) => {
            let _ = write!(out, "\\u{{{:x}}}", c as u32);
        }
        c => out.push(c),
    }
}

/// `s` with every control character replaced: line breaks and tabs by a space, the others
/// by a visible escape `\u{XX}`. Borrowed when there is none.
pub fn printable(s: &str) -> Cow<'_, str> {
    if !s.chars().any(unprintable) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        push_escaped(&mut out, c);
    }
    Cow::Owned(out)
}

/// Text up to this many characters is echoed whole; longer text is cut at
/// [`ECHO_CHARS`]. The margin keeps text that was cut once as it is (cutting is
/// idempotent: the length said is always the original's).
const ECHO_WHOLE: usize = ECHO_CHARS + 32;

/// `s` for a message: [`printable`], and when longer than a line cut after
/// [`ECHO_CHARS`] characters with its length said (`abc... (52428800 bytes)`). Costs
/// memory in the size of the result only.
pub fn clip(s: &str) -> Cow<'_, str> {
    if s.char_indices().nth(ECHO_WHOLE).is_none() {
        return printable(s);
    }
    let cut = s.char_indices().nth(ECHO_CHARS).map_or(s.len(), |(i, _)| i);
    Cow::Owned(format!("{}... ({} bytes)", printable(&s[..cut]), s.len()))
}

/// The longest message of another library (serde, toml) repeated whole.
const MAX_MESSAGE: usize = 1000;

/// A message of another library that may repeat the user's text (`unknown field
/// \`...\``, `invalid type: string "..."`): every part between backticks or double
/// quotes [`clip`]ped, the rest made [`printable`], the whole at most a thousand
/// characters.
pub fn clip_quoted(message: &str) -> String {
    let mut out = String::new();
    let mut rest = message;
    while let Some(open) = rest.find(['`', '"']) {
        let quote = rest[open..].chars().next().expect("found");
        out.push_str(&printable(&rest[..open]));
        out.push(quote);
        let inside = &rest[open + 1..];
        match inside.find(quote) {
            Some(close) => {
                out.push_str(&clip(&inside[..close]));
                out.push(quote);
                rest = &inside[close + 1..];
            }
            None => {
                out.push_str(&clip(inside));
                rest = "";
            }
        }
    }
    out.push_str(&printable(rest));
    if let Some((cut, _)) = out.char_indices().nth(MAX_MESSAGE) {
        let n = out.len();
        out.truncate(cut);
        out.push_str(&format!("... (a message of {n} bytes)"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_become_visible() {
        assert_eq!(printable("plain é"), "plain é");
        assert!(matches!(printable("plain"), Cow::Borrowed(_)));
        assert_eq!(printable("a\u{b} b\u{1b}[31m"), "a\\u{b} b\\u{1b}[31m");
        assert_eq!(printable("two\nlines\tand\r"), "two lines and ");
        assert_eq!(printable("\u{7f}\u{85}\u{ffff}"), "\\u{7f}\\u{85}\\u{ffff}");
    }

    #[test]
    fn quoted_parts_of_a_message_are_cut() {
        let key = "k".repeat(1 << 20);
        let m = clip_quoted(&format!(
            "unknown field `{key}`, expected one of `model`, `name`"
        ));
        assert!(m.len() < 200, "{}", m.len());
        assert!(
            m.ends_with("... (1048576 bytes)`, expected one of `model`, `name`"),
            "{m}"
        );
        // A part cut before stays as it was: its length is the original's.
        let m = clip_quoted(&format!("unknown key `{}`", clip(&key)));
        assert!(m.ends_with("(1048576 bytes)`"), "{m}");
        let m = clip_quoted(&format!("invalid type: string \"{key}"));
        assert!(
            m.len() < 200 && m.starts_with("invalid type: string \"kkk"),
            "{m}"
        );
        assert_eq!(clip_quoted("plain `a` and \"b\""), "plain `a` and \"b\"");
        assert!(clip_quoted(&"x ".repeat(5000)).ends_with("(a message of 10000 bytes)"));
    }

    #[test]
    fn long_text_is_cut_with_its_length() {
        let long = "k".repeat(50 << 20);
        let c = clip(&long);
        assert!(c.len() < 100, "{}", c.len());
        assert!(c.starts_with(&"k".repeat(ECHO_CHARS)) && c.ends_with("... (52428800 bytes)"));
        assert_eq!(clip("short"), "short");
        let cut = clip(&long);
        assert_eq!(clip(&cut), cut, "cutting twice is cutting once");
        // Cut on a character boundary, escapes applied to what is kept.
        let text = format!("{}\u{1b}{}", "é".repeat(10), "é".repeat(100));
        let c = clip(&text);
        assert!(c.contains("\\u{1b}") && c.ends_with(" bytes)"), "{c}");
    }
}
