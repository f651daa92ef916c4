//! Points of a computed backbone.

use nalgebra::{Isometry3, Point3};

/// One sample of a backbone: arc length and the Bishop frame there (base frame at s = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackbonePoint {
    /// Arc length from the front plate (m).
    pub s: f64,
    /// The twist-free frame: position on the backbone, z along the tangent.
    pub frame: Isometry3<f64>,
}

impl BackbonePoint {
    /// The backbone point.
    pub fn position(&self) -> Point3<f64> {
        Point3::from(self.frame.translation.vector)
    }
}
