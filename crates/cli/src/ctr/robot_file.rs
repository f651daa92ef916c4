//! Loading a CTR configuration (SPEC.md's `tubes`, `rotations`, `translations` file) and
//! turning validation errors into messages that name the file, the line and the field.

use ctr_mechanics::{Actuation, Configuration, MechanicsError, Robot};

use crate::failure::Failure;
use crate::load;

/// What a CTR configuration file is, for messages.
pub(crate) const WHAT: &str =
    "a CTR configuration `( tubes: [...], rotations: [...], translations: [...] )`";

/// Parses and validates a configuration from RON text read from `name`.
pub(crate) fn robot_from_ron(name: &str, text: &str) -> Result<(Robot, Actuation), Failure> {
    let config: Configuration = load::ron_str(name, text, WHAT)?;
    config
        .validate()
        .map_err(|err| Failure::input(located(name, text, &err)))
}

/// `name:LINE: message`, the line found from the field the error names (the n-th
/// occurrence of `field:` for tube n), or `name: message` when it cannot be found.
pub(crate) fn located(name: &str, text: &str, err: &MechanicsError) -> String {
    let (field, occurrence) = match err {
        MechanicsError::InvalidTube { index, field, .. } => (*field, *index),
        MechanicsError::TubeDoesNotFit { inner, .. } => ("outer_diameter", *inner),
        // The tube has no `density:` line: point at the tube's entry.
        MechanicsError::MissingDensity { index } => ("outer_diameter", *index),
        MechanicsError::CountMismatch { field, .. }
        | MechanicsError::InvalidActuation { field, .. } => (*field, 0),
        MechanicsError::BaseInFront { .. } | MechanicsError::TipBehind { .. } => {
            ("translations", 0)
        }
        _ => ("tubes", 0),
    };
    match field_line(text, field, occurrence) {
        Some(line) => format!("{name}:{line}: {err}"),
        None => format!("{name}: {err}"),
    }
}

/// The line (1-based) of the `occurrence`-th (0-based) `field:` outside comments.
fn field_line(text: &str, field: &str, occurrence: usize) -> Option<usize> {
    let mut seen = 0;
    for (number, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(at) = rest.find(field) {
            let before_ok = rest[..at]
                .chars()
                .next_back()
                .is_none_or(|c| !(c.is_alphanumeric() || c == '_'));
            let after = rest[at + field.len()..].trim_start();
            if before_ok && after.starts_with(':') {
                if seen == occurrence {
                    return Some(number + 1);
                }
                seen += 1;
            }
            rest = &rest[at + field.len()..];
        }
    }
    None
}
