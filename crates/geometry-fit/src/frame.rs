//! Conditioning: points are fitted in a local frame centred on their centroid and scaled
//! by their RMS distance from it, so every moment is of order one whatever the units.

use nalgebra::{Point2, Vector2};

use crate::FitError;

/// Centroid and RMS spread of a point set.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    pub(crate) origin: Vector2<f64>,
    pub(crate) scale: f64,
    inverse: f64,
}

impl Frame {
    /// The frame of `points`, after checking there are at least `needed` finite points
    /// that are not all equal.
    pub(crate) fn of(points: &[Point2<f64>], needed: usize) -> Result<Self, FitError> {
        if points.len() < needed {
            return Err(FitError::TooFewPoints {
                found: points.len(),
                needed,
            });
        }
        if let Some(index) = points
            .iter()
            .position(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(FitError::NonFinite { index });
        }
        let n = points.len() as f64;
        // Scaled sums, so that neither 1e300 nor 1e-300 coordinates overflow or underflow.
        let origin = points.iter().map(|p| p.coords / n).sum::<Vector2<f64>>();
        let largest = points
            .iter()
            .map(|p| (p.coords - origin).amax())
            .fold(0.0_f64, f64::max);
        if !largest.is_finite() {
            return Err(FitError::Degenerate {
                reason: "the coordinates are too large to fit (their spread overflows)",
            });
        }
        if largest <= 0.0 {
            return Err(FitError::Degenerate {
                reason: "all points are equal",
            });
        }
        let spread = points
            .iter()
            .map(|p| ((p.coords - origin) / largest).norm_squared())
            .sum::<f64>()
            / n;
        let scale = largest * spread.sqrt();
        Ok(Self {
            origin,
            scale,
            inverse: 1.0 / scale,
        })
    }

    /// A point in local coordinates.
    pub(crate) fn local(&self, p: &Point2<f64>) -> Point2<f64> {
        Point2::from((p.coords - self.origin) * self.inverse)
    }

    /// A local point in the caller's coordinates.
    pub(crate) fn global(&self, p: &Point2<f64>) -> Point2<f64> {
        Point2::from(p.coords * self.scale + self.origin)
    }
}
