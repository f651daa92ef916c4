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
        // One pass: finiteness, the centroid (scaled sums, so that neither 1e300 nor
        // 1e-300 coordinates overflow or underflow) and the bounding box.
        let n = points.len() as f64;
        let inv_n = 1.0 / n;
        let mut origin = Vector2::zeros();
        let (mut lo, mut hi) = (points[0].coords, points[0].coords);
        for (index, p) in points.iter().enumerate() {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(FitError::NonFinite { index });
            }
            origin += p.coords * inv_n;
            lo = lo.inf(&p.coords);
            hi = hi.sup(&p.coords);
        }
        let largest = (hi - origin).abs().sup(&(lo - origin).abs()).max();
        if !largest.is_finite() {
            return Err(FitError::Degenerate {
                reason: "the coordinates are too large to fit (their spread overflows)",
            });
        }
        // Equal points: the centroid's own rounding (a few ulps of the coordinates) is all
        // the spread there is, and a "circle" through it would be rounding noise.
        let magnitude = lo.abs().sup(&hi.abs()).max();
        if largest <= 0.0 || hi == lo || largest <= 16.0 * f64::EPSILON * magnitude {
            return Err(FitError::Degenerate {
                reason: "all points are equal",
            });
        }
        let inv_largest = 1.0 / largest;
        let spread = points
            .iter()
            .map(|p| ((p.coords - origin) * inv_largest).norm_squared())
            .sum::<f64>()
            * inv_n;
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
