//! The travel limits of the platform: per-axis ranges of each pose coordinate minus
//! home's (checked in `limits`).

use serde::{Deserialize, Serialize};

/// Per-axis travel from home, `[min, max]` of each pose coordinate minus home's (length
/// units, degrees); an absent axis is not limited.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Travel {
    /// Range of tx − home.tx.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tx: Option<(f64, f64)>,
    /// Range of ty − home.ty.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ty: Option<(f64, f64)>,
    /// Range of tz − home.tz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tz: Option<(f64, f64)>,
    /// Range of rx − home.rx, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rx: Option<(f64, f64)>,
    /// Range of ry − home.ry, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ry: Option<(f64, f64)>,
    /// Range of rz − home.rz, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rz: Option<(f64, f64)>,
}

impl Travel {
    /// The six ranges in the order tx, ty, tz, rx, ry, rz.
    pub fn axes(&self) -> [Option<(f64, f64)>; 6] {
        [self.tx, self.ty, self.tz, self.rx, self.ry, self.rz]
    }
}
