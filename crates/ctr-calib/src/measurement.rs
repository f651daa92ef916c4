//! What a calibration reads: rows of commanded actuation, each with the tracked tip
//! position (tracker frame, m) and/or the curvature of the section at an arc length
//! (1/m, with its standard deviation), as the camera-and-grid method of the course measures
//! it.

use nalgebra::Vector3;

/// A section curvature read at one actuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvatureReading {
    /// Arc length from the front plate, inside the measured section (m).
    pub s: f64,
    /// Measured curvature κ (1/m).
    pub curvature: f64,
    /// Its standard deviation (1/m, > 0).
    pub std: f64,
}

/// One row: a commanded actuation and what was measured there.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurementRow {
    /// Commanded rotations α_i (rad), one per tube, before the rotation offsets.
    pub rotations: Vec<f64>,
    /// Commanded translations β_i (m), one per tube, before the translation offsets.
    pub translations: Vec<f64>,
    /// The tracked tip (m, tracker frame).
    pub tip: Option<Vector3<f64>>,
    /// A measured section curvature.
    pub curvature: Option<CurvatureReading>,
}

impl MeasurementRow {
    /// A tip row.
    pub fn tip(rotations: &[f64], translations: &[f64], tip: Vector3<f64>) -> Self {
        Self {
            rotations: rotations.to_vec(),
            translations: translations.to_vec(),
            tip: Some(tip),
            curvature: None,
        }
    }

    /// A curvature row.
    pub fn curvature(rotations: &[f64], translations: &[f64], reading: CurvatureReading) -> Self {
        Self {
            rotations: rotations.to_vec(),
            translations: translations.to_vec(),
            tip: None,
            curvature: Some(reading),
        }
    }

    /// Scalar residuals the row contributes (3 per tip, 1 per curvature).
    pub(crate) fn residuals(&self) -> usize {
        3 * usize::from(self.tip.is_some()) + usize::from(self.curvature.is_some())
    }
}
