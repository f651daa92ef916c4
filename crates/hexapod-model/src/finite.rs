//! The range check every input number passes: finite, and small enough that its square
//! does not overflow ([`MAX_MAGNITUDE`]).

use crate::error::ModelError;

/// Largest magnitude accepted for a length or angle of the geometry: squares of larger
/// values overflow, so a leg length of a joint at 1e308 would be infinite.
pub const MAX_MAGNITUDE: f64 = 1e100;

/// Rejects a non-finite value, or one beyond [`MAX_MAGNITUDE`], naming the field.
pub(crate) fn finite(field: &str, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        Err(ModelError::NonFinite {
            field: field.to_owned(),
            value,
        })
    } else if value.abs() > MAX_MAGNITUDE {
        Err(ModelError::OutOfRange {
            field: field.to_owned(),
            value,
            expected: "of magnitude at most 1e100 (larger values overflow the leg lengths)",
        })
    } else {
        Ok(value)
    }
}
