//! Residual statistics of a geometry on a measurement set (cross-validation on poses not
//! used for calibration). Residuals are the explicit ones of docs/formats.md,
//! `‖R·B_i + t − A_i‖ − (q_i + L_i)`, in length units; with the geometry's strut twist
//! (docs/models.md §6b) the model's reading minus the measured one ([`hexapod_model::Leg`]).

use hexapod_model::Geometry;

use crate::calibrate::{check_finite, check_lengths};
use crate::error::CalibError;
use crate::measurement::Measurement;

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

/// Residuals of `geometry` on `measurements`.
///
/// ```
/// use hexapod_calib::{Measurement, validate};
/// use hexapod_model::{Pose, SymmetricLayout};
/// let g = SymmetricLayout::bora_nominal().build()?;
/// let pose = Pose::new(1.0, 2.0, 145.0, 3.0, 0.0, 5.0).to_isometry();
/// let mut q = g.readings(&pose);
/// q[5] -= 0.5;
/// let v = validate(&[Measurement::new(pose, q)], &g)?;
/// assert!((v.legs[5].max - 0.5).abs() < 1e-12 && v.legs[0].max < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn validate(
    measurements: &[Measurement],
    geometry: &Geometry,
) -> Result<Validation, CalibError> {
    check_finite(measurements)?;
    check_lengths(measurements, (0..6).map(|i| (i, geometry.leg(i).offset)))?;
    let n = measurements.len();
    let per_leg: Vec<LegResiduals> = geometry
        .legs()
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
    let total = n * 6;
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
