//! The one error type of the application and its exit statuses (SPEC.md, Errors).

use std::fmt;

/// Why a command failed. The message is complete: it names the file, position and field
/// for bad input, and says what failed and what to try for numerical failures.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: unreadable file, syntax, unknown or missing field, non-physical value.
    Input(String),
    /// The input was valid but the computation failed (no convergence, unreachable…).
    Numerical(String),
}

impl Failure {
    /// A bad-input failure (exit status 2).
    pub fn input(message: impl Into<String>) -> Self {
        Self::Input(message.into())
    }

    /// A numerical failure (exit status 1).
    pub fn numerical(message: impl Into<String>) -> Self {
        Self::Numerical(message.into())
    }

    /// The process exit status of the command line for this failure: 2 bad input, 1
    /// numerical failure.
    pub fn exit_status(&self) -> u8 {
        match self {
            Self::Input(_) => 2,
            Self::Numerical(_) => 1,
        }
    }
}

impl From<microkin_io::InputError> for Failure {
    fn from(err: microkin_io::InputError) -> Self {
        Self::Input(err.to_string())
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input(message) | Self::Numerical(message) => f.write_str(message),
        }
    }
}
