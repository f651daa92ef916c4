//! Residual statistics of a geometry on a measurement set (cross-validation on poses not
//! used for calibration). Residuals are the explicit ones of SPEC.md,
//! `‖R·B_i + t − A_i‖ − (q_i + L_i)`, in length units.

use crate::calibrate::check_finite;
use crate::error::CalibError;
use crate::measurement::{LEGS, LegParameters, Measurement};

/// Residuals of one leg.
#[derive(Debug, Clone, PartialEq)]
pub struct LegResiduals {
    /// Explicit residual at every pose.
    pub residuals: Vec<f64>,
    /// Root-mean-square residual.
    pub rms: f64,
    /// Largest absolute residual.
    pub max: f64,
}

/// Residuals of a geometry on a measurement set.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    /// RMS over all legs and poses.
    pub rms: f64,
    /// Largest absolute residual over all legs and poses.
    pub max: f64,
    /// Per leg, leg 1 first.
    pub legs: Vec<LegResiduals>,
}

/// Residuals of `legs` on `measurements`.
///
/// ```
/// use hexapod_calib::{LegParameters, Measurement, validate};
/// use nalgebra::{Isometry3, Point3};
/// let leg = LegParameters::new(1.0, Point3::new(3.0, 0.0, 0.0), Point3::origin());
/// let pose = Isometry3::translation(0.0, 0.0, 4.0); // every leg 5 long
/// let v = validate(&[Measurement::new(pose, [4.0, 4.0, 4.0, 4.0, 4.0, 3.5])], &[leg; 6])?;
/// assert!((v.legs[5].max - 0.5).abs() < 1e-12 && v.legs[0].max < 1e-12);
/// # Ok::<(), hexapod_calib::CalibError>(())
/// ```
pub fn validate(
    measurements: &[Measurement],
    legs: &[LegParameters; LEGS],
) -> Result<Validation, CalibError> {
    check_finite(measurements)?;
    let n = measurements.len();
    let per_leg: Vec<LegResiduals> = legs
        .iter()
        .enumerate()
        .map(|(i, leg)| {
            let residuals: Vec<f64> = measurements
                .iter()
                .map(|m| leg.residual(&m.pose, m.readings[i]))
                .collect();
            let ss: f64 = residuals.iter().map(|r| r * r).sum();
            LegResiduals {
                rms: if n > 0 { (ss / n as f64).sqrt() } else { 0.0 },
                max: residuals.iter().fold(0.0, |a, r| a.max(r.abs())),
                residuals,
            }
        })
        .collect();
    let total = n * LEGS;
    let ss: f64 = per_leg.iter().map(|l| l.rms * l.rms * n as f64).sum();
    Ok(Validation {
        rms: if total > 0 {
            (ss / total as f64).sqrt()
        } else {
            0.0
        },
        max: per_leg.iter().fold(0.0, |a, l| a.max(l.max)),
        legs: per_leg,
    })
}
