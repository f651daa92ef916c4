//! What a calibration reads: rows of commanded actuation, each with the tracked tip
//! position (tracker frame, m) and/or the curvature of the section at an arc length
//! (1/m, with its standard deviation), as the camera-and-grid method of the course measures
//! it.

use nalgebra::Vector3;

use crate::error::CalibError;
use crate::parameters::RobotState;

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

/// Checks every row against the robot: one finite value per tube, finite measurements,
/// positive curvature σ.
pub(crate) fn check_rows(robot: &RobotState, rows: &[MeasurementRow]) -> Result<(), CalibError> {
    let n = robot.robot.len();
    for (row, r) in rows.iter().enumerate() {
        for (field, values) in [
            ("rotations", &r.rotations),
            ("translations", &r.translations),
        ] {
            if values.len() != n {
                return Err(CalibError::TubeCount {
                    row,
                    field,
                    expected: n,
                    found: values.len(),
                });
            }
            if let Some(&value) = values.iter().find(|v| !v.is_finite()) {
                return Err(CalibError::InvalidValue {
                    row,
                    field,
                    value,
                    expected: "a finite number",
                });
            }
        }
        if let Some(tip) = r.tip {
            if let Some(&value) = tip.iter().find(|v| !v.is_finite()) {
                return Err(CalibError::InvalidValue {
                    row,
                    field: "x,y,z",
                    value,
                    expected: "a finite tip position (m)",
                });
            }
        }
        if let Some(c) = r.curvature {
            for (field, value, ok) in [
                ("s", c.s, c.s.is_finite()),
                ("curvature", c.curvature, c.curvature.is_finite()),
                ("curvature_std", c.std, c.std.is_finite() && c.std > 0.0),
            ] {
                if !ok {
                    return Err(CalibError::InvalidValue {
                        row,
                        field,
                        value,
                        expected: "a finite number (curvature_std > 0)",
                    });
                }
            }
        }
        robot
            .actuation(&r.rotations, &r.translations)
            .map_err(|error| CalibError::Actuation { row, error })?;
    }
    Ok(())
}
