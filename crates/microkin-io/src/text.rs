//! Whole files as UTF-8 text.

use std::path::Path;

use crate::InputError;

/// Reads the whole file at `path`; `what` says what the file should contain (for messages).
///
/// # Errors
/// The file cannot be read.
pub fn read_bytes(path: &Path, what: &str) -> Result<Vec<u8>, InputError> {
    std::fs::read(path).map_err(|err| {
        InputError::new(
            path.display().to_string(),
            format!("cannot read {what}: {err}"),
        )
    })
}

/// Reads the whole file at `path` as UTF-8 text.
///
/// # Errors
/// The file cannot be read or is not UTF-8 (see [`from_bytes`]).
pub fn read(path: &Path, what: &str) -> Result<String, InputError> {
    from_bytes(&path.display().to_string(), read_bytes(path, what)?, what)
}

/// `bytes` (from the file called `name`) as UTF-8 text.
///
/// ```
/// let err = microkin_io::text::from_bytes("a.csv", b"x\n\xff".to_vec(), "points").unwrap_err();
/// assert_eq!(err.to_string(), "a.csv:2: not UTF-8 text (byte 2); expected points");
/// ```
///
/// # Errors
/// The bytes are not UTF-8: the error names the line of the first invalid byte.
pub fn from_bytes(name: &str, bytes: Vec<u8>, what: &str) -> Result<String, InputError> {
    String::from_utf8(bytes).map_err(|err| {
        let at = err.utf8_error().valid_up_to();
        let line = 1 + err.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() as u64;
        InputError::new(name, format!("not UTF-8 text (byte {at}); expected {what}")).at_line(line)
    })
}
