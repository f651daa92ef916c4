//! RON configurations: parsing with RON's `implicit_some` extension, and every error placed
//! at its field's own line and column (the [`SpanIndex`] of the text). The text is
//! [`normalize`]d first: a byte-order mark is not a syntax error, and a lone `\r` ends a
//! line.

use std::fmt::Display;

use serde::de::DeserializeOwned;

use crate::text::{LOOK_ALIKE_MINUS, normalize, number_hint};
use crate::{InputError, Position, SpanIndex};

/// Parses RON `text` (from the file or fixture called `name`) into `T`; `what` says what the
/// file should contain. A syntax or type error names the line, the column and the innermost
/// field there (a type error is reported by the parser just past the field's colon, a
/// missing field at the closing bracket: both are moved to the field's own position).
///
/// # Errors
/// The text is empty, is not RON, or does not match `T`.
pub fn parse<T: DeserializeOwned>(name: &str, text: &str, what: &str) -> Result<T, InputError> {
    let text = &*normalize(text);
    if text.trim().is_empty() {
        return Err(InputError::new(
            name,
            format!("the file is empty; expected {what}"),
        ));
    }
    ::ron::Options::default()
        .with_default_extension(::ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str::<T>(text)
        .map_err(|err| {
            let position = Position {
                line: err.span.start.line,
                col: err.span.start.col,
            };
            // The characters where the parser stopped: a look-alike minus sign is named,
            // and the text indexed as if it were an ASCII '-' (the same positions), so that
            // the value's field is found.
            let hint = text
                .lines()
                .nth(position.line.saturating_sub(1))
                .map_or("", |l| {
                    let near: String = l
                        .chars()
                        .skip(position.col.saturating_sub(2))
                        .take(3)
                        .collect();
                    number_hint(&near)
                });
            let index = if hint.is_empty() {
                SpanIndex::new(text)
            } else {
                SpanIndex::new(&text.replace(LOOK_ALIKE_MINUS, "-"))
            };
            let field = index.path_at(position).filter(|path| !path.is_empty());
            let Position { line, col } = field
                .and_then(|path| index.locate(path))
                .unwrap_or(position);
            let located =
                |message: String| InputError::new(name, message).at(line as u64, col as u64);
            match field {
                Some(path) => located(format!("{path}: {}{hint}", err.code)).about(path),
                None => located(format!("{}{hint}", err.code)),
            }
        })
}

/// The error `message` placed at `field` (a path such as `tubes[1].inner_diameter`, as the
/// libraries' `field_path()` give it) in the RON `text` of the file called `name`: at the
/// field, or at the nearest enclosing value present, or at no position when none is.
///
/// ```
/// let text = "(\n  tubes: [\n    (od: 1.0),\n    (od: -2.0),\n  ],\n)";
/// let err = microkin_io::ron::at_field("robot.ron", text, Some("tubes[1].od"), "tubes[1].od: must be positive");
/// assert_eq!(err.to_string(), "robot.ron:4:6: tubes[1].od: must be positive");
/// ```
pub fn at_field(name: &str, text: &str, field: Option<&str>, message: impl Display) -> InputError {
    let error = InputError::new(name, message.to_string());
    let Some(field) = field else {
        return error;
    };
    match SpanIndex::new(&normalize(text)).locate(field) {
        Some(Position { line, col }) => error.at(line as u64, col as u64).about(field),
        None => error.about(field),
    }
}
