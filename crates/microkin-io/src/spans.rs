//! A span index over RON text: where each value sits, by its field path.
//!
//! ```
//! use microkin_io::{Position, SpanIndex};
//! let index = SpanIndex::new("(\n  tubes: [\n    (od: 1.0, density: 6450),\n  ],\n)");
//! assert_eq!(index.locate("tubes[0].density"), Some(Position { line: 3, col: 15 }));
//! assert_eq!(index.path_at(Position { line: 3, col: 25 }), Some("tubes[0].density"));
//! ```
//!
//! The libraries name the field an error is about as a path into the file
//! (`tubes[1].inner_diameter`, `arcs[2].length`, `base_joints[3].z`); [`SpanIndex::locate`]
//! maps such a path to the field's own line and column, and [`SpanIndex::path_at`] maps a
//! position reported by the RON parser (a type error, a missing field) back to the innermost
//! field there, so that every message names both.
//!
//! Paths: struct fields are joined with `.` (`home.tx`), list and tuple elements are
//! `[i]` (0-based), map entries `[key]` with the key as written. A named struct field is
//! located at its name; any other value at its first character. Lines and columns are
//! counted as the RON parser counts them (1-based; a line ends at `\n`; columns in
//! characters), so the two kinds of position agree.
//!
//! The index is built by a small scanner that never fails: on text that is not valid RON it
//! stops where it cannot go on and keeps what it found (the RON parser reports the syntax
//! error itself). Nesting deeper than [`MAX_DEPTH`] is not indexed.

/// Deepest nesting indexed (the RON parser rejects deeper files anyway).
pub const MAX_DEPTH: usize = 128;

/// A position in the text: 1-based line and column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Position {
    /// The line, from 1.
    pub line: usize,
    /// The column in characters, from 1.
    pub col: usize,
}

/// One indexed value: its path, where it is named (or starts) and where it ends.
#[derive(Debug, Clone)]
struct Entry {
    path: String,
    start: Position,
    end: Position,
}

/// Every value of a RON text, by field path.
#[derive(Debug, Clone, Default)]
pub struct SpanIndex {
    entries: Vec<Entry>,
}

impl SpanIndex {
    /// Indexes `text`.
    pub fn new(text: &str) -> Self {
        let mut scanner = Scanner {
            chars: text.chars().collect(),
            at: 0,
            position: Position { line: 1, col: 1 },
            entries: Vec::new(),
        };
        scanner.document();
        Self {
            entries: scanner.entries,
        }
    }

    /// Where the value at `path` is, or the nearest enclosing value found (the path is
    /// shortened one segment at a time). `x`, `y`, `z` address the elements of a
    /// positional tuple `(x, y, z)`.
    pub fn locate(&self, path: &str) -> Option<Position> {
        let mut path = path.to_owned();
        loop {
            if let Some(entry) = self.find(&path) {
                return Some(entry.start);
            }
            if let Some(aliased) = tuple_alias(&path)
                && let Some(entry) = self.find(&aliased)
            {
                return Some(entry.start);
            }
            let cut = path.rfind(['.', '['])?;
            path.truncate(cut);
        }
    }

    /// The path of the innermost value whose span holds `position` (a span ends before the
    /// character that follows the value).
    pub fn path_at(&self, position: Position) -> Option<&str> {
        self.entries
            .iter()
            .filter(|e| e.start <= position && position < e.end)
            .max_by_key(|e| e.start)
            .map(|e| e.path.as_str())
    }

    fn find(&self, path: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.path == path)
    }
}

/// `a[1].x` → `a[1][0]` (and `.y` → `[1]`, `.z` → `[2]`).
fn tuple_alias(path: &str) -> Option<String> {
    let (head, last) = path.rsplit_once('.')?;
    let index = ["x", "y", "z"].iter().position(|&axis| axis == last)?;
    Some(format!("{head}[{index}]"))
}

struct Scanner {
    chars: Vec<char>,
    at: usize,
    position: Position,
    entries: Vec<Entry>,
}

impl Scanner {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.at).copied()
    }

    fn peek_at(&self, ahead: usize) -> Option<char> {
        self.chars.get(self.at + ahead).copied()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.at += 1;
        if c == '\n' {
            self.position.line += 1;
            self.position.col = 1;
        } else {
            self.position.col += 1;
        }
        Some(c)
    }

    /// Skips whitespace, `// …` and nested `/* … */` comments.
    fn skip_trivia(&mut self) {
        loop {
            match (self.peek(), self.peek_at(1)) {
                (Some(c), _) if c.is_whitespace() => {
                    self.bump();
                }
                (Some('/'), Some('/')) => {
                    while self.peek().is_some_and(|c| c != '\n') {
                        self.bump();
                    }
                }
                (Some('/'), Some('*')) => {
                    let mut depth = 0_usize;
                    while let Some(c) = self.bump() {
                        if c == '/' && self.peek() == Some('*') {
                            self.bump();
                            depth += 1;
                        } else if c == '*' && self.peek() == Some('/') {
                            self.bump();
                            depth -= 1;
                            if depth == 0 {
                                break;
                            }
                        }
                    }
                }
                _ => return,
            }
        }
    }

    /// Inner attributes `#![enable(…)]`, then one value.
    fn document(&mut self) {
        loop {
            self.skip_trivia();
            if self.peek() != Some('#') {
                break;
            }
            while let Some(c) = self.bump() {
                if c == ']' {
                    break;
                }
            }
        }
        self.value(String::new(), None, 0);
    }

    /// Scans one value at `path`; `named_at` is where its field name started, if any.
    /// Returns false when the text cannot be scanned further.
    fn value(&mut self, path: String, named_at: Option<Position>, depth: usize) -> bool {
        self.skip_trivia();
        let start = named_at.unwrap_or(self.position);
        let ok = match self.peek() {
            None => false,
            Some('(') => self.parenthesised(&path, depth),
            Some('[') => self.sequence(&path, ']', depth),
            Some('{') => self.map(&path, depth),
            Some('"') => self.string(),
            Some('\'') => self.char_literal(),
            Some(c) if c == 'r' && matches!(self.peek_at(1), Some('"' | '#')) => self.raw_string(),
            Some(c) if c == 'b' && self.peek_at(1) == Some('"') => {
                self.bump();
                self.string()
            }
            Some(c) if is_word(c) => {
                while self.peek().is_some_and(is_word) {
                    self.bump();
                }
                self.skip_trivia();
                // A named struct or an enum variant with contents: `Name( … )`.
                if self.peek() == Some('(') {
                    self.parenthesised(&path, depth)
                } else {
                    true
                }
            }
            Some(_) => false,
        };
        if !path.is_empty() || ok {
            self.entries.push(Entry {
                path,
                start,
                end: self.position,
            });
        }
        ok
    }

    /// `( field: value, … )` or `( value, … )`.
    fn parenthesised(&mut self, path: &str, depth: usize) -> bool {
        if depth >= MAX_DEPTH {
            return false;
        }
        self.bump(); // (
        self.skip_trivia();
        if self.at_field_name() {
            self.fields(path, depth)
        } else {
            self.elements(path, ')', depth)
        }
    }

    /// Whether an identifier followed by a single `:` comes next.
    fn at_field_name(&self) -> bool {
        let mut k = self.at;
        if self.chars.get(k) == Some(&'r') && self.chars.get(k + 1) == Some(&'#') {
            k += 2;
        }
        let begin = k;
        while self
            .chars
            .get(k)
            .is_some_and(|&c| c.is_alphanumeric() || c == '_')
        {
            k += 1;
        }
        if k == begin || self.chars[begin].is_ascii_digit() {
            return false;
        }
        while self.chars.get(k).is_some_and(|c| c.is_whitespace()) {
            k += 1;
        }
        self.chars.get(k) == Some(&':') && self.chars.get(k + 1) != Some(&':')
    }

    fn fields(&mut self, path: &str, depth: usize) -> bool {
        loop {
            self.skip_trivia();
            if self.peek() == Some(')') {
                self.bump();
                return true;
            }
            if !self.at_field_name() {
                return false;
            }
            let named_at = self.position;
            if self.peek() == Some('r') && self.peek_at(1) == Some('#') {
                self.bump();
                self.bump();
            }
            let mut name = String::new();
            while let Some(c) = self.peek().filter(|&c| c.is_alphanumeric() || c == '_') {
                name.push(c);
                self.bump();
            }
            self.skip_trivia();
            self.bump(); // :
            let child = if path.is_empty() {
                name
            } else {
                format!("{path}.{name}")
            };
            if !self.value(child, Some(named_at), depth + 1) || !self.separator(')') {
                return false;
            }
        }
    }

    /// `value, value, … close` (after the opening bracket).
    fn elements(&mut self, path: &str, close: char, depth: usize) -> bool {
        let mut index = 0;
        loop {
            self.skip_trivia();
            if self.peek() == Some(close) {
                self.bump();
                return true;
            }
            if !self.value(format!("{path}[{index}]"), None, depth + 1) || !self.separator(close) {
                return false;
            }
            index += 1;
        }
    }

    fn sequence(&mut self, path: &str, close: char, depth: usize) -> bool {
        if depth >= MAX_DEPTH {
            return false;
        }
        self.bump();
        self.elements(path, close, depth)
    }

    /// `{ key: value, … }`, each entry at `path[key]`.
    fn map(&mut self, path: &str, depth: usize) -> bool {
        if depth >= MAX_DEPTH {
            return false;
        }
        self.bump(); // {
        loop {
            self.skip_trivia();
            if self.peek() == Some('}') {
                self.bump();
                return true;
            }
            let key_start = self.at;
            let named_at = self.position;
            if !self.value(String::new(), None, depth + 1) {
                return false;
            }
            // The key's own entry (recorded with an empty path) is not a field.
            self.entries.pop();
            let key: String = self.chars[key_start..self.at].iter().collect();
            self.skip_trivia();
            if self.bump() != Some(':') {
                return false;
            }
            let child = format!("{path}[{}]", key.trim());
            if !self.value(child, Some(named_at), depth + 1) || !self.separator('}') {
                return false;
            }
        }
    }

    /// After a value: `,` (consumed) or the closing bracket (left for the caller).
    fn separator(&mut self, close: char) -> bool {
        self.skip_trivia();
        match self.peek() {
            Some(',') => {
                self.bump();
                true
            }
            Some(c) => c == close,
            None => false,
        }
    }

    fn string(&mut self) -> bool {
        self.bump(); // "
        while let Some(c) = self.bump() {
            match c {
                '\\' => {
                    self.bump();
                }
                '"' => return true,
                _ => {}
            }
        }
        false
    }

    fn raw_string(&mut self) -> bool {
        self.bump(); // r
        let mut hashes = 0;
        while self.peek() == Some('#') {
            self.bump();
            hashes += 1;
        }
        if self.bump() != Some('"') {
            return false;
        }
        while let Some(c) = self.bump() {
            if c == '"' {
                let mut closing = 0;
                while closing < hashes && self.peek() == Some('#') {
                    self.bump();
                    closing += 1;
                }
                if closing == hashes {
                    return true;
                }
            }
        }
        false
    }

    fn char_literal(&mut self) -> bool {
        self.bump(); // '
        while let Some(c) = self.bump() {
            match c {
                '\\' => {
                    self.bump();
                }
                '\'' => return true,
                '\n' => return false,
                _ => {}
            }
        }
        false
    }
}

/// Characters of numbers, booleans, identifiers and unit values.
fn is_word(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '.' | '+' | '-' | '#')
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(line: usize, col: usize) -> Option<Position> {
        Some(Position { line, col })
    }

    const ROBOT: &str = "// a robot\n(\n  tubes: [\n    (od: 1.0, density: 6450),\n    (od: 2.0),\n    (od: 3.0, s: r#\"x)\"#, id: 4),\n  ],\n  rotations: [0.5, /* c ( */ 1e3],\n)\n";

    #[test]
    fn fields_are_located_at_their_name() {
        let index = SpanIndex::new(ROBOT);
        assert_eq!(index.locate("tubes"), at(3, 3));
        assert_eq!(index.locate("tubes[0].density"), at(4, 15));
        assert_eq!(index.locate("tubes[2].od"), at(6, 6));
        assert_eq!(index.locate("rotations[1]"), at(8, 30));
    }

    #[test]
    fn a_missing_field_falls_back_to_its_parent() {
        let index = SpanIndex::new(ROBOT);
        assert_eq!(index.locate("tubes[1].density"), at(5, 5));
        assert_eq!(index.locate("nothing.here"), None);
    }

    #[test]
    fn positions_map_back_to_the_innermost_path() {
        let index = SpanIndex::new(ROBOT);
        assert_eq!(
            index.path_at(Position { line: 4, col: 24 }),
            Some("tubes[0].density")
        );
        assert_eq!(index.path_at(Position { line: 5, col: 4 }), Some("tubes"));
        assert_eq!(index.path_at(Position { line: 9, col: 1 }), Some(""));
    }

    #[test]
    fn tuple_axes_and_named_structs() {
        let text = "Geometry(\n base_joints: [(1, 2, 3), (4, 5,\n 6)],\n home: Pose(tx: 1),\n)";
        let index = SpanIndex::new(text);
        assert_eq!(index.locate("base_joints[1].z"), at(3, 2));
        assert_eq!(index.locate("home.tx"), at(4, 13));
    }

    #[test]
    fn garbage_and_deep_nesting_do_not_panic() {
        for text in [
            "(((",
            "[1, 2",
            "(a: \"unterminated",
            "{1: 2, 3",
            "'",
            "r#\"",
            "/*",
        ] {
            let _ = SpanIndex::new(text);
        }
        let deep = "[".repeat(100_000);
        let _ = SpanIndex::new(&deep);
    }
}
