//! The one error of every reader: bad input, located.

use crate::escape::printable;

/// Why an input was rejected: the file, where in it (when known) and what was expected.
///
/// Displayed as `file:LINE:COLUMN: message` (RON), `file:LINE: message` (CSV, UTF-8) or
/// `file: message` (no position).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
/// File name and message have their control characters escaped ([`printable`]): what
/// the message echoes is shown, never obeyed, by a terminal.
#[error("{}{}: {}", printable(file), position(*.line, *.column), printable(message))]
pub struct InputError {
    /// The file or fixture name, as given by the caller.
    pub file: String,
    /// The 1-based line, when the error is at one.
    pub line: Option<u64>,
    /// The 1-based column (in characters), when known.
    pub column: Option<u64>,
    /// The field path the error is about (`tubes[1].inner_diameter`, `x`), when known.
    pub field: Option<String>,
    /// The message after the position: what is wrong and what was expected.
    pub message: String,
}

impl InputError {
    /// An error about the whole file `file`.
    pub fn new(file: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            line: None,
            column: None,
            field: None,
            message: message.into(),
        }
    }

    /// The same error at `line`.
    #[must_use]
    pub fn at_line(mut self, line: u64) -> Self {
        self.line = Some(line);
        self
    }

    /// The same error at `line` and `column`.
    #[must_use]
    pub fn at(mut self, line: u64, column: u64) -> Self {
        self.line = Some(line);
        self.column = Some(column);
        self
    }

    /// The same error, about `field`.
    #[must_use]
    pub fn about(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }
    /// The field path the error is about (`tubes[1].inner_diameter`, `x`), when known.
    pub fn field_path(&self) -> Option<String> {
        self.field.clone()
    }
}

/// `:LINE:COLUMN`, `:LINE` or nothing, for the message.
fn position(line: Option<u64>, column: Option<u64>) -> String {
    match (line, column) {
        (Some(line), Some(column)) => format!(":{line}:{column}"),
        (Some(line), None) => format!(":{line}"),
        (None, _) => String::new(),
    }
}
