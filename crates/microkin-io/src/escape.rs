//! Input echoed in messages, made safe for a terminal: control characters and
//! bidirectional overrides written as Rust escapes.

use std::borrow::Cow;
use std::fmt::Write as _;

/// `text` with its control characters (escape, carriage return, newline, delete, C1 and
/// the bidirectional overrides) written as Rust escapes (`\u{1b}`, `\r`), so that input
/// echoed in a message is shown, never obeyed, by the terminal. Borrowed when clean.
///
/// ```
/// use microkin_io::text::printable;
/// assert_eq!(printable("x\u{1b}[31m\ry"), "x\\u{1b}[31m\\ry");
/// assert_eq!(printable("1.5 µm"), "1.5 µm");
/// ```
pub fn printable(text: &str) -> Cow<'_, str> {
    let unsafe_char = |c: char| {
        c.is_control()
            || matches!(c, '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
    };
    if !text.chars().any(unsafe_char) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if c.is_control() {
            let _ = write!(out, "{}", c.escape_debug());
        } else if unsafe_char(c) {
            let _ = write!(out, "{}", c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}
