//! The one error type of the application and its exit statuses (docs/formats.md).

use std::fmt;

/// Why a command failed. The message is complete: it names the file, position and field
/// for bad input, and says what failed and what to try for numerical failures.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: unreadable file, syntax, unknown or missing field, non-physical value.
    Input(String),
    /// The input was valid but the computation failed (no convergence, unreachable…).
    Numerical(String),
    /// The input was valid and the answer is no (a move that leaves the limits): exit
    /// status 1 as a numerical failure, but the outputs that show why (the move's 3-D
    /// scene) are complete and are written.
    Refused(String),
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

    /// A refusal whose staged outputs show why (exit status 1).
    pub fn refused(message: impl Into<String>) -> Self {
        Self::Refused(message.into())
    }

    /// The process exit status of the command line for this failure: 2 bad input, 1
    /// numerical failure or refusal.
    pub fn exit_status(&self) -> u8 {
        match self {
            Self::Input(_) => 2,
            Self::Numerical(_) | Self::Refused(_) => 1,
        }
    }

    /// Whether the command's staged outputs are written all the same: they are for a
    /// refusal, whose outputs were staged only because they describe it.
    pub fn keeps_outputs(&self) -> bool {
        matches!(self, Self::Refused(_))
    }
}

impl From<microkin_io::InputError> for Failure {
    fn from(err: microkin_io::InputError) -> Self {
        Self::Input(err.to_string())
    }
}

impl fmt::Display for Failure {
    /// The message with its control characters escaped: input it echoes (a CSV cell, an
    /// option, a file name) is shown, never obeyed, by the terminal.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input(message) | Self::Numerical(message) | Self::Refused(message) => {
                f.write_str(&microkin_io::text::printable(message))
            }
        }
    }
}
