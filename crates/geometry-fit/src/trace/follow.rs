//! Following the tube beyond a ridge piece to its visible ends, across changes of
//! background and through occlusions.
//!
//! A piece found by [`super::find_tube`] stops where the ridge changes character: at the
//! edge of a plate behind the tube, where a grid line crosses, where something covers the
//! tube. From each end the tube is followed along its own predicted course: the circle
//! fitted to the last ≈ 200 px of the path (less its last 10 px, where a piece that
//! stopped may have turned off the tube) gives the heading and curvature; one pixel at a
//! time the prediction moves along that circle, and across it (±0.75 px while on the
//! tube, widening by 0.1 px per pixel of coast up to ±(2σ + 2), σ the ridge scale) the
//! strongest ridge sample that is a local maximum, has a normal within 30° of the
//! predicted one, is line-like (anisotropy ≤ 0.5) and has at least a fifth of the piece's
//! typical response is accepted and corrects the course: the heading moves 30 % of the way
//! to the chord from an accepted point 20 px back (plus the circle's lag κd/2), so that a
//! structure beside the tube cannot swing it. Where nothing is accepted the
//! prediction coasts; a gap longer than `max_gap` (a few tube widths: an occlusion or the
//! tube's end) stops the search, and the last accepted point is the end. So is the image
//! border.

use nalgebra::Point2;

use super::RidgeMap;
use crate::{RobustOptions, fit_circle_robust};

/// Arc length of the path end used to predict the course (px): long enough that a
/// tube's curvature shows above the pixel steps (sagitta κL²/8 ≈ 5 px at κ = 1/1000 px).
const PREDICTION_LENGTH: f64 = 200.0;
/// The last stretch of a piece left out of the prediction (px).
const TRIM: f64 = 10.0;
/// The heading is corrected from the chord to an accepted point this far back (px)...
const CHORD: f64 = 40.0;
/// ...by this fraction of the difference at each accepted step.
const SMOOTHING: f64 = 0.05;
const COS_30: f64 = 0.866_025_403_784_438_6;

/// The path extended from its last point (`path` ordered toward the end to extend),
/// appended point by point; returns the accepted points beyond the end.
pub(super) fn extend(ridge: &RidgeMap, path: &[[f64; 2]], max_gap: f64) -> Vec<[f64; 2]> {
    let Some(&end) = path.last() else {
        return Vec::new();
    };
    // the path's last PREDICTION_LENGTH px, from the end inward
    let mut tail = vec![end];
    let mut length = 0.0;
    let mut trimmed = 0;
    for w in path.windows(2).rev() {
        length += (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        tail.push(w[0]);
        if length <= TRIM {
            trimmed = tail.len();
        }
        if length >= PREDICTION_LENGTH {
            break;
        }
    }
    if tail.len() < trimmed + 5 {
        return Vec::new();
    }
    // the course from the tail less its last TRIM px (where a piece that stopped may have
    // turned off the tube), carried to the end
    let Some((start, mut heading, curvature)) = course(&tail[trimmed..]) else {
        return Vec::new();
    };
    let mut responses: Vec<f64> = tail
        .iter()
        .take(60)
        .filter_map(|p| ridge.sample(p[0], p[1]).map(|s| s.response))
        .collect();
    responses.sort_by(f64::total_cmp);
    let typical = responses[responses.len() / 2];
    let scale = ridge.sample(end[0], end[1]).map_or(2.0, |s| s.scale);
    let wide = 2.0 * scale + 2.0;
    let (w, h) = (ridge.width() as f64, ridge.height() as f64);
    let mut accepted: Vec<[f64; 2]> = Vec::new();
    let mut history: Vec<[f64; 2]> = Vec::new();
    let mut p = start;
    let mut gap = 0.0;
    let limit = 4 * (ridge.width() + ridge.height());
    for _ in 0..limit {
        let q = [
            p[0] + heading.cos() + 0.5 * curvature * -heading.sin(),
            p[1] + heading.sin() + 0.5 * curvature * heading.cos(),
        ];
        heading += curvature;
        if !(q[0] >= 0.0 && q[1] >= 0.0 && q[0] <= w - 1.0 && q[1] <= h - 1.0) {
            break;
        }
        let normal = [-heading.sin(), heading.cos()];
        // a narrow search while on the tube, wider the longer the coast
        let reach = (0.75_f64 + 0.1 * gap).min(wide);
        match best_across(ridge, q, normal, reach, 0.2 * typical) {
            Some(found) => {
                accepted.push(found);
                history.push(found);
                p = found;
                gap = 0.0;
                // the heading from the chord to a point ≥ CHORD back
                if let Some(back) = history
                    .iter()
                    .rev()
                    .find(|b| (b[0] - found[0]).hypot(b[1] - found[1]) >= CHORD)
                {
                    let (dx, dy) = (found[0] - back[0], found[1] - back[1]);
                    let chord = dy.atan2(dx) + 0.5 * curvature * dx.hypot(dy);
                    let turn = (chord - heading + std::f64::consts::PI)
                        .rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI;
                    heading += SMOOTHING * turn;
                }
            }
            None => {
                p = q;
                gap += 1.0;
                if gap > max_gap {
                    break;
                }
            }
        }
    }
    accepted
}

/// The robust circle of `tail` (ordered from the end inward; pixels off the tube, such
/// as a bridge to another ridge, are its outliers) at the foot of its outermost inlier:
/// the point, the heading pointing outward and the signed curvature along it (a line
/// through the ends when no circle fits).
fn course(tail: &[[f64; 2]]) -> Option<([f64; 2], f64, f64)> {
    let points: Vec<Point2<f64>> = tail.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let inner = points[points.len() - 1];
    match fit_circle_robust(&points, &RobustOptions::default()) {
        Ok(robust) => {
            let c = robust.fit.curve;
            let outer = (0..points.len())
                .find(|i| robust.outliers.binary_search(i).is_err())
                .map_or(points[0], |i| points[i]);
            let (uo, ui) = (c.arc_coordinate(&outer), c.arc_coordinate(&inner));
            let foot = c.point_at(uo);
            let heading = c.heading + c.curvature * uo;
            let curvature = c.curvature.clamp(-0.05, 0.05);
            Some(if uo >= ui {
                ([foot.x, foot.y], heading, curvature)
            } else {
                ([foot.x, foot.y], heading + std::f64::consts::PI, -curvature)
            })
        }
        Err(_) => {
            let outer = points[0];
            let (dx, dy) = (outer.x - inner.x, outer.y - inner.y);
            (dx.hypot(dy) > 0.0).then(|| ([outer.x, outer.y], dy.atan2(dx), 0.0))
        }
    }
}

/// The accepted ridge point across `q` along `normal`, if any.
fn best_across(
    ridge: &RidgeMap,
    q: [f64; 2],
    normal: [f64; 2],
    reach: f64,
    threshold: f64,
) -> Option<[f64; 2]> {
    let taps = (reach / 0.5).round() as i64;
    let sample = |k: i64| {
        let t = k as f64 * 0.5;
        ridge.sample(q[0] + t * normal[0], q[1] + t * normal[1])
    };
    let mut best: Option<(f64, i64)> = None;
    for k in -taps..=taps {
        let Some(s) = sample(k) else {
            continue;
        };
        if s.response < threshold || s.anisotropy > 0.5 {
            continue;
        }
        let agree = (s.normal[0] * normal[0] + s.normal[1] * normal[1]).abs();
        if agree < COS_30 {
            continue;
        }
        let neighbours = [sample(k - 1), sample(k + 1)];
        let peak = neighbours
            .iter()
            .all(|n| n.is_none_or(|n| n.response <= s.response));
        if peak && best.is_none_or(|b| s.response > b.0) {
            best = Some((s.response, k));
        }
    }
    best.map(|(_, k)| {
        let t = k as f64 * 0.5;
        [q[0] + t * normal[0], q[1] + t * normal[1]]
    })
}
