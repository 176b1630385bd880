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

/// `s` for a message: [`printable`], and cut after [`ECHO_CHARS`] characters with its
/// length said (`abc... (52428800 bytes)`). Costs memory in the size of the result only.
pub fn clip(s: &str) -> Cow<'_, str> {
    let long = s.char_indices().nth(ECHO_CHARS).map(|(i, _)| i);
    let head = &s[..long.unwrap_or(s.len())];
    match (long, printable(head)) {
        (None, Cow::Borrowed(_)) => Cow::Borrowed(s),
        (None, Cow::Owned(p)) => Cow::Owned(p),
        (Some(_), p) => Cow::Owned(format!("{p}... ({} bytes)", s.len())),
    }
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
    fn long_text_is_cut_with_its_length() {
        let long = "k".repeat(50 << 20);
        let c = clip(&long);
        assert!(c.len() < 100, "{}", c.len());
        assert!(c.starts_with(&"k".repeat(ECHO_CHARS)) && c.ends_with("... (52428800 bytes)"));
        assert_eq!(clip("short"), "short");
        // Cut on a character boundary, escapes applied to what is kept.
        let text = format!("{}\u{1b}{}", "é".repeat(10), "é".repeat(100));
        let c = clip(&text);
        assert!(c.contains("\\u{1b}") && c.ends_with(" bytes)"), "{c}");
    }
}
