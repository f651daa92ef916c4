//! Starting values of the chain fit: the held breakpoints in local units, and the
//! parameters (θ₀, s₀, κ₁, b₁, …, κ_K) from a split of the points into contiguous ranges,
//! each range's Hyper circle oriented along the points and chained tangent-continuously.

use nalgebra::Point2;

use super::FixedBreak;
use super::chain::{break_index, kappa_index};
use crate::frame::Frame;
use crate::{Circle, FitError};

/// The held breakpoints in local units: (arc length, first point index after it, index
/// of the section it ends), checked to be increasing and inside the points' extent.
pub(super) fn held_breaks(
    local: &[Point2<f64>],
    frame: &Frame,
    breaks: &[FixedBreak],
) -> Result<Vec<(f64, usize, usize)>, FitError> {
    let mut arc = 0.0;
    let mut cumulative = Vec::with_capacity(local.len());
    for (i, q) in local.iter().enumerate() {
        if i > 0 {
            arc += (q - local[i - 1]).norm();
        }
        cumulative.push(arc);
    }
    let mut out = Vec::with_capacity(breaks.len());
    let mut previous = 0.0;
    for (j, b) in breaks.iter().enumerate() {
        let s = b.arc_length / frame.scale;
        let valid = b.arc_length.is_finite() && b.std.is_finite() && b.std >= 0.0;
        if !valid || s <= previous || s >= arc {
            return Err(FitError::InvalidOption {
                name: "held breakpoint",
                value: b.arc_length,
                expected: "increasing arc lengths inside the points' extent with a finite σ",
            });
        }
        let index = cumulative.partition_point(|&c| c < s);
        out.push((s, index, j));
        previous = s;
    }
    Ok(out)
}

/// Starting parameters from the split `cuts`, with held breakpoints at their arc length.
pub(super) fn initial(
    local: &[Point2<f64>],
    cuts: &[usize],
    fixed: &[(f64, usize, usize)],
) -> Result<Vec<f64>, FitError> {
    let k = cuts.len() + 1;
    let n = local.len();
    let bounds: Vec<(usize, usize)> = (0..k)
        .map(|j| {
            let a = if j == 0 { 0 } else { cuts[j - 1] };
            let b = cuts.get(j).copied().unwrap_or(n);
            (a, b)
        })
        .collect();
    // oriented circles of each range, anchored at the range's first point
    let mut circles = Vec::with_capacity(k);
    for &(a, b) in &bounds {
        let c = range_circle(&local[a..b], &local[a]).ok_or(FitError::Degenerate {
            reason: "a section's points do not determine a circle",
        })?;
        let forward = c.arc_coordinate(&local[b - 1]) >= 0.0;
        circles.push(if forward {
            c
        } else {
            Circle {
                anchor: c.anchor,
                heading: c.heading + std::f64::consts::PI,
                curvature: -c.curvature,
            }
        });
    }
    let mut p = vec![0.0; 2 * k + 1];
    let first = &circles[0];
    p[0] = first.heading;
    p[1] = (first.anchor - local[0]).dot(&first.normal());
    p[kappa_index(0)] = first.curvature;
    let mut start = first.anchor;
    let mut along = 0.0;
    for j in 1..k {
        let (_, b) = bounds[j - 1];
        let joint = Point2::from(0.5 * (local[b - 1].coords + local[b.min(n - 1)].coords));
        let own = &circles[j - 1];
        let c = Circle {
            anchor: start,
            heading: own.heading + own.curvature * own.arc_coordinate(&start),
            curvature: own.curvature,
        };
        let length = match fixed.iter().find(|f| f.2 == j - 1) {
            Some(f) => (f.0 - along).max(1e-6),
            None => c.arc_coordinate(&joint).max(1e-3),
        };
        along += length;
        p[break_index(j - 1)] = along;
        p[kappa_index(j)] = circles[j].curvature;
        start = c.point_at(length);
    }
    Ok(p)
}

/// The Hyper circle of `points`, anchored at the foot of `reference`.
fn range_circle(points: &[Point2<f64>], reference: &Point2<f64>) -> Option<Circle> {
    use crate::algebraic::{Constraint, Moments, constrained};
    let frame = Frame::of(points, 3).ok()?;
    let coefficients = constrained(&Moments::of(points, &frame), Constraint::Hyper)?;
    let local = Circle::from_algebraic(coefficients, &frame.local(reference))?;
    Some(Circle {
        anchor: frame.global(&local.anchor),
        heading: local.heading,
        curvature: local.curvature / frame.scale,
    })
}
