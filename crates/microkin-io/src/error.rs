//! The one error of every reader: bad input, located.

use std::fmt;

use crate::text::printable;

/// Why an input was rejected: the file, where in it (when known) and what was expected.
///
/// Displayed as `file:LINE:COLUMN: message` (RON), `file:LINE: message` (CSV, UTF-8) or
/// `file: message` (no position).
#[derive(Debug, Clone, PartialEq, Eq)]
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
}

impl fmt::Display for InputError {
    /// The error with its control characters escaped ([`crate::text::printable`]): the file
    /// name and any input the message echoes are shown, never obeyed, by a terminal.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&printable(&self.file))?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(column) = self.column {
                write!(f, ":{column}")?;
            }
        }
        write!(f, ": {}", printable(&self.message))
    }
}

impl std::error::Error for InputError {}
