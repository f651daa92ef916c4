//! Appearance along the traced centreline: the tube's width and colour every pixel of arc
//! length, for the junctions where they step (`junctions.rs`).
//!
//! The kept points are joined into a polyline and sampled every 1 px of arc length; across
//! each sample, along the normal of the polyline (its direction over ±1 point spacing), the
//! colour is read every 0.5 px out to ±`max_width`. The background is the mean of the two
//! sides' medians beyond `max_width/2 + 1`; the contrast profile is
//! `c(t) = ‖rgb(t) − background‖`; the core colour is the mean over |t| ≤ 1 and the width
//! the distance between the two crossings of half the core contrast. Samples over a long
//! gap of the trace (more than six point spacings dropped: an occlusion) are not valid.

use super::ColorImage;

/// The tube's appearance at one point of the centreline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppearanceSample {
    /// Arc length along the kept points from the first (px).
    pub arc_length: f64,
    /// The point (px).
    pub point: [f64; 2],
    /// Width: the distance between the half-contrast crossings (px).
    pub width: f64,
    /// Mean colour over the central ±1 px (RGB, [0, 1]).
    pub colour: [f32; 3],
    /// Background colour beside the tube (RGB).
    pub background: [f32; 3],
    /// Measured on the tube (not over a gap of the trace, contrast and width found).
    pub valid: bool,
}

/// Profile step (px).
const STEP: f64 = 0.5;

/// A gap of the trace longer than this many point spacings may leave the tube (an
/// occlusion): its samples are not valid. Shorter gaps are crossings and junctions, where
/// the ridge is ambiguous but the tube is still there to measure.
const LONG_GAP: f64 = 6.0;

/// Samples the tube's appearance along the polyline of `points` (ordered, about `spacing`
/// apart; a gap over six spacings is an occlusion).
///
/// ```
/// use geometry_fit::{sample_appearance, SceneSection, TubeScene};
/// let scene = TubeScene {
///     width: 120, height: 40, background: [0.1; 3], bands: Vec::new(), grid: None,
///     start: [5.0, 20.0], heading: 0.0,
///     sections: vec![SceneSection { curvature: 0.0, length: 110.0, width: 6.0, colour: [0.9, 0.7, 0.2] }],
///     occluders: Vec::new(), blur: 0.0, noise: 0.0, seed: 1,
/// };
/// let points: Vec<[f64; 2]> = (0..20).map(|i| [10.0 + 5.0 * i as f64, 20.0]).collect();
/// let samples = sample_appearance(&scene.render(), &points, 5.0, 12.0);
/// let mid = &samples[samples.len() / 2];
/// assert!(mid.valid && (mid.width - 6.0).abs() < 0.75 && (mid.colour[1] - 0.7).abs() < 1e-3);
/// ```
pub fn sample_appearance(
    image: &ColorImage,
    points: &[[f64; 2]],
    spacing: f64,
    max_width: f64,
) -> Vec<AppearanceSample> {
    if points.len() < 2 || !(spacing.is_finite() && spacing > 0.0) {
        return Vec::new();
    }
    let mut cumulative = Vec::with_capacity(points.len());
    let mut total = 0.0;
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            total += (p[0] - points[i - 1][0]).hypot(p[1] - points[i - 1][1]);
        }
        cumulative.push(total);
    }
    let at = |s: f64| -> ([f64; 2], usize) {
        let s = s.clamp(0.0, total);
        let i = cumulative
            .partition_point(|&c| c <= s)
            .clamp(1, points.len() - 1);
        let (a, b) = (points[i - 1], points[i]);
        let d = cumulative[i] - cumulative[i - 1];
        let f = if d > 0.0 {
            (s - cumulative[i - 1]) / d
        } else {
            0.0
        };
        ([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])], i)
    };
    let reach = max_width.max(2.0);
    let taps = (reach / STEP).round() as i64;
    let outer = 0.5 * max_width + 1.0;
    let mut out = Vec::with_capacity(total as usize + 1);
    let (mut left, mut right) = (Vec::new(), Vec::new());
    let mut contrast = Vec::with_capacity(2 * taps as usize + 1);
    let mut colours = Vec::with_capacity(2 * taps as usize + 1);
    let mut s = 0.0;
    while s <= total {
        let (point, segment) = at(s);
        let gap = cumulative[segment] - cumulative[segment - 1] > LONG_GAP * spacing;
        let (a, _) = at(s - spacing);
        let (b, _) = at(s + spacing);
        let (tx, ty) = (b[0] - a[0], b[1] - a[1]);
        let norm = tx.hypot(ty);
        let normal = if norm > 0.0 {
            [-ty / norm, tx / norm]
        } else {
            [0.0, 1.0]
        };
        colours.clear();
        left.clear();
        right.clear();
        let mut inside = true;
        for k in -taps..=taps {
            let t = k as f64 * STEP;
            match image.sample(point[0] + t * normal[0], point[1] + t * normal[1]) {
                Some(c) => {
                    colours.push((t, c));
                    if t <= -outer {
                        left.push(c);
                    } else if t >= outer {
                        right.push(c);
                    }
                }
                None => inside = false,
            }
        }
        let sample = if inside && !left.is_empty() && !right.is_empty() {
            measure_profile(
                s,
                point,
                &colours,
                &mut left,
                &mut right,
                &mut contrast,
                gap,
            )
        } else {
            AppearanceSample {
                arc_length: s,
                point,
                width: f64::NAN,
                colour: [0.0; 3],
                background: [0.0; 3],
                valid: false,
            }
        };
        out.push(sample);
        s += 1.0;
    }
    out
}

/// Width, core colour and background of one profile.
fn measure_profile(
    s: f64,
    point: [f64; 2],
    colours: &[(f64, [f32; 3])],
    left: &mut [[f32; 3]],
    right: &mut [[f32; 3]],
    contrast: &mut Vec<f64>,
    gap: bool,
) -> AppearanceSample {
    let median = |side: &mut [[f32; 3]], k: usize| {
        side.sort_by(|a, b| a[k].total_cmp(&b[k]));
        side[side.len() / 2][k]
    };
    let background = [0, 1, 2].map(|k| 0.5 * (median(left, k) + median(right, k)));
    contrast.clear();
    contrast.extend(colours.iter().map(|(_, c)| {
        let d = [0, 1, 2].map(|k| f64::from(c[k] - background[k]));
        (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
    }));
    let centre = colours.len() / 2;
    let core: Vec<usize> = (0..colours.len())
        .filter(|&i| colours[i].0.abs() <= 1.0)
        .collect();
    let n = core.len().max(1) as f32;
    let colour = [0, 1, 2].map(|k| core.iter().map(|&i| colours[i].1[k]).sum::<f32>() / n);
    let peak = core.iter().map(|&i| contrast[i]).sum::<f64>() / f64::from(n);
    let half = 0.5 * peak;
    let crossing = |direction: isize| -> Option<f64> {
        let mut i = centre as isize;
        loop {
            let next = i + direction;
            if next < 0 || next as usize >= contrast.len() {
                return None;
            }
            let (a, b) = (contrast[i as usize], contrast[next as usize]);
            if b < half {
                let f = if a > b { (a - half) / (a - b) } else { 0.5 };
                let (ta, tb) = (colours[i as usize].0, colours[next as usize].0);
                return Some(ta + f * (tb - ta));
            }
            i = next;
        }
    };
    let width = match (crossing(-1), crossing(1)) {
        (Some(l), Some(r)) if peak > 0.02 => r - l,
        _ => f64::NAN,
    };
    AppearanceSample {
        arc_length: s,
        point,
        width,
        colour,
        background,
        valid: !gap && width.is_finite(),
    }
}
