//! Where a point falls along a fitted chain, and the check that the points were given in
//! order along it.
//!
//! A point's *foot* is on the section whose arc holds it (the rule of the fit's point
//! assignment: before section j's start when `(x − P_j)·t_j < 0`, beyond its end when
//! `(x − P_{j+1})·t_{j+1} > 0`, else on it; the nearest section otherwise). Its arc length
//! along the chain is the section's start arc length plus the arc coordinate on the
//! section's circle.
//!
//! **Order.** Points ordered along the curve have feet that advance: a point whose foot
//! lies more than `6·RMS + 2·Δ` behind the furthest foot before it (Δ the median distance
//! between consecutive points; ≈ 6 σ of along-track scatter of noisy points closer than
//! their noise) means the points go back and forth, or are shuffled. The sections of such
//! points overlap, or are shorter than the points they hold, and no chain describes
//! them. Points more than 4 robust σ off the chain (gross outliers) are not judged. When a
//! chain of several sections fails the check but one section keeps the same points in
//! order, the chain is a poor local minimum (a numerical failure), not unordered input.

use nalgebra::Point2;

use super::ArcsFit;
use crate::FitError;

impl ArcsFit {
    /// The section holding the foot of `x`, the foot's arc length from the chain's start
    /// and the signed orthogonal distance of `x` from that section's circle.
    pub fn foot(&self, x: &Point2<f64>) -> (usize, f64, f64) {
        let last = self.sections.len() - 1;
        let mut best = (0, f64::INFINITY, 0.0);
        for (j, section) in self.sections.iter().enumerate() {
            let c = section.circle();
            let before = j > 0 && (x - c.anchor).dot(&c.tangent()) < 0.0;
            let next = self.sections.get(j + 1).map(|s| s.circle());
            let beyond = next
                .as_ref()
                .is_some_and(|e| j < last && (x - e.anchor).dot(&e.tangent()) > 0.0);
            let signed = c.signed_distance(x);
            let d = match (&next, before, beyond) {
                (_, true, _) => (x - c.anchor).norm(),
                (Some(e), false, true) => (x - e.anchor).norm(),
                _ => signed.abs(),
            };
            if d < best.1 {
                best = (j, d, signed);
            }
        }
        let (j, _, signed) = best;
        let section = &self.sections[j];
        let along = section.start_arc_length + section.circle().arc_coordinate(x);
        (j, along, signed)
    }
}

/// Checks that `points` (those fitted by `fit`, in order) advance along it; see the module
/// docs.
pub(super) fn check_order(fit: &ArcsFit, points: &[Point2<f64>]) -> Result<(), FitError> {
    let mut gaps: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let mut abs: Vec<f64> = fit.residuals.iter().map(|r| r.abs()).collect();
    let (Some(spacing), Some(median)) = (middle(&mut gaps), middle(&mut abs)) else {
        return Ok(());
    };
    let tolerance = 6.0 * fit.rms_residual + 2.0 * spacing;
    let gross = 4.0 * 1.4826 * median;
    let mut furthest = f64::NEG_INFINITY;
    for (index, (p, r)) in points.iter().zip(&fit.residuals).enumerate() {
        if gross > 0.0 && r.abs() > gross {
            continue;
        }
        let (_, along, _) = fit.foot(p);
        let behind = furthest - along;
        if behind > tolerance {
            return Err(FitError::Unordered { index, behind });
        }
        furthest = furthest.max(along);
    }
    Ok(())
}

/// The median of `values` (reordered); `None` when empty.
fn middle(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let k = values.len() / 2;
    Some(*values.select_nth_unstable_by(k, f64::total_cmp).1)
}
