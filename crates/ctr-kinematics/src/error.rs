//! Errors of the arc-parameter model.

/// Why a set of arcs was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// A field of arc `index` is not finite, or a length is negative.
    #[error("arcs[{index}].{field}: expected {expected}, got {value}")]
    InvalidArc {
        /// 0-based position of the arc in the list.
        index: usize,
        /// The offending field (`curvature`, `bending_direction` or `length`).
        field: &'static str,
        /// The value found.
        value: f64,
        /// What was expected instead.
        expected: &'static str,
    },
}

impl KinematicsError {
    /// The input field the error is about, as a path into the arc list file
    /// (`arcs[2].length`); the CLI maps it to the field's line and column.
    pub fn field_path(&self) -> Option<String> {
        match self {
            Self::InvalidArc { index, field, .. } => Some(format!("arcs[{index}].{field}")),
        }
    }
}

impl KinematicsError {
    /// Whether the error is bad input (always, today: every variant rejects an arc).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Self::InvalidArc { .. } => true,
        }
    }
}
