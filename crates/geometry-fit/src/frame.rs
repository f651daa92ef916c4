//! Conditioning: points are fitted in a local frame centred on their centroid and scaled
//! by their RMS distance from it, so every moment is of order one whatever the units.

use nalgebra::{Point2, Vector2};

use crate::FitError;

/// Points closer than this fraction of the points' RMS spread are the same location: more
/// than the rounding of any coordinate, less than any measurement's resolution.
pub const DISTINCT: f64 = 1e-9;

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
        // Equal points: tested on the coordinates themselves (centred, the test of a
        // spread against the coordinates' magnitude would call distinct points far from
        // the origin equal).
        if largest <= 0.0 || hi == lo {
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
        let frame = Self {
            origin,
            scale,
            inverse: 1.0 / scale,
        };
        let found = frame.distinct(points, needed);
        if found < needed {
            return Err(FitError::TooFewDistinct { found, needed });
        }
        Ok(frame)
    }

    /// The number of distinct locations among `points`, counting up to `most`: points
    /// closer than [`DISTINCT`] of the RMS spread are one location. O(n · most).
    fn distinct(&self, points: &[Point2<f64>], most: usize) -> usize {
        let mut seen: Vec<Point2<f64>> = Vec::with_capacity(most);
        for p in points {
            let q = self.local(p);
            if seen.iter().all(|s| (s - q).norm() > DISTINCT) {
                seen.push(q);
                if seen.len() >= most {
                    break;
                }
            }
        }
        seen.len()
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
