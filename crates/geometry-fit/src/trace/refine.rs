//! From a pixel path to sub-pixel centreline points: refinement across the ridge, the
//! weak/ambiguous filter and equal-spacing resampling.
//!
//! - **Refinement.** At a path pixel p with ridge normal n the response is sampled at
//!   p + t·n, t = −3…3; around the largest sample t₀ a parabola through ln r(t₀−1),
//!   ln r(t₀), ln r(t₀+1) (exact for a Gaussian profile) gives the offset
//!   δ = (ln r₋ − ln r₊) / (2(ln r₋ − 2 ln r₀ + ln r₊)), and the point p + (t₀ + δ)·n.
//! - **Filter.** A point is *weak* when its response is below both `weak_fraction` × and
//!   4 MADs (×1.4826) under the median of its ±30 neighbours along the path; *ambiguous*
//!   when the anisotropy |λ₂|/|λ₁| exceeds `max_anisotropy` (another line crosses), when its
//!   normal is more than `max_normal_angle` off the perpendicular of the path direction,
//!   or when the maximum is at the edge of the search window. Each flag is widened by
//!   2σ + 1 px of arc length either way, σ the point's ridge scale, so the influence zone of
//!   a crossing line goes too.
//! - **Clear ridge.** The kept points must cover at least a quarter of the traced length
//!   (and be three at least); otherwise the trace is no tube's ([`FitError::WeakRidge`]).
//! - **Resampling.** Each run of kept points is cut into bins of `spacing` px of arc length;
//!   a bin's points are averaged into one output point (the averaging bias on an arc of
//!   curvature κ is ≈ κΔ²/12 px, 10⁻⁵ of the radius at Δ = 5 px, κ = 1/500 px⁻¹).

use super::RidgeMap;
use super::path::MinimalPath;
use crate::FitError;

/// Settings of [`trace_centreline`].
#[derive(Debug, Clone, PartialEq)]
pub struct TraceOptions {
    /// Output point spacing (pixels, at least 2); `None`: 2σ of the median ridge scale.
    pub spacing: Option<f64>,
    /// A point whose response is below this fraction of its neighbours' median is weak.
    pub weak_fraction: f64,
    /// A point with |λ₂|/|λ₁| above this is ambiguous.
    pub max_anisotropy: f64,
    /// A point whose normal is further than this (radians) from the path's perpendicular
    /// is ambiguous.
    pub max_normal_angle: f64,
}

impl Default for TraceOptions {
    fn default() -> Self {
        Self {
            spacing: None,
            weak_fraction: 0.5,
            max_anisotropy: 0.4,
            max_normal_angle: 25_f64.to_radians(),
        }
    }
}

/// A traced centreline.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Kept points, resampled, in order from the first waypoint to the last (pixels).
    pub points: Vec<[f64; 2]>,
    /// Every refined path point, in order (pixels).
    pub centreline: Vec<[f64; 2]>,
    /// Refined points that were dropped as weak or ambiguous (pixels).
    pub dropped: Vec<[f64; 2]>,
    /// Spacing of `points` (pixels).
    pub spacing: f64,
    /// Median ridge scale σ along the kept points (pixels); the line is ≈ 2σ wide.
    pub scale: f64,
}

/// Traces the ridge from the first waypoint through the others to the last.
///
/// ```
/// use geometry_fit::{ridge_map, trace_centreline, GrayImage, TraceOptions};
/// // a 3-px bright horizontal line at y = 20
/// let mut g = GrayImage::new(80, 40);
/// for x in 0..80 { for y in 19..22 { g.data_mut()[y * 80 + x] = 1.0; } }
/// let ridge = ridge_map(&g, &[1.5]);
/// let t = trace_centreline(&ridge, &[[5.0, 18.0], [75.0, 22.0]], &TraceOptions::default()).unwrap();
/// assert!(t.points.iter().all(|p| (p[1] - 20.0).abs() < 1e-3));
/// ```
pub fn trace_centreline(
    ridge: &RidgeMap,
    waypoints: &[[f64; 2]],
    options: &TraceOptions,
) -> Result<Trace, FitError> {
    if waypoints.len() < 2 {
        return Err(FitError::TooFewWaypoints {
            given: waypoints.len(),
        });
    }
    for p in waypoints {
        if !ridge.contains(p[0].round(), p[1].round()) {
            return Err(FitError::PointOutside {
                x: p[0],
                y: p[1],
                width: ridge.width(),
                height: ridge.height(),
            });
        }
    }
    // the same pixel twice in a row: a leg of no length
    let same = |a: f64, b: f64| (a.round() - b.round()).abs() < 0.5;
    for (index, w) in waypoints.windows(2).enumerate() {
        if same(w[0][0], w[1][0]) && same(w[0][1], w[1][1]) {
            return Err(FitError::CoincidentWaypoints {
                index: index + 1,
                point: w[1],
            });
        }
    }
    let mut search = MinimalPath::new(ridge);
    let mut pixels: Vec<[usize; 2]> = Vec::new();
    for leg in waypoints.windows(2) {
        let path = search.find(leg[0], leg[1])?;
        let skip = usize::from(!pixels.is_empty());
        pixels.extend(path.into_iter().skip(skip));
    }
    let refined: Vec<Refined> = pixels.iter().map(|&p| refine(ridge, p)).collect();
    let keep = filter(&refined, options);
    let centreline: Vec<[f64; 2]> = refined.iter().map(|r| r.point).collect();
    let mut scales: Vec<f64> = refined
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(r, _)| r.scale)
        .collect();
    let scale = median(&mut scales).unwrap_or(1.0);
    let spacing = options
        .spacing
        .filter(|s| s.is_finite())
        .unwrap_or(2.0 * scale)
        .max(MIN_SPACING);
    let (points, keep) = resample(&centreline, &keep, spacing);
    let dropped = centreline
        .iter()
        .zip(&keep)
        .filter(|(_, k)| !**k)
        .map(|(p, _)| *p)
        .collect();
    let traced: f64 = cumulative_length(&centreline)
        .last()
        .copied()
        .unwrap_or(0.0);
    if points.len() < 3 || (points.len() as f64) * spacing < MIN_KEPT * traced {
        return Err(FitError::WeakRidge {
            kept: points.len(),
            traced: centreline.len(),
        });
    }
    Ok(Trace {
        points,
        centreline,
        dropped,
        spacing,
        scale,
    })
}

/// One refined path point.
#[derive(Debug, Clone, Copy)]
struct Refined {
    point: [f64; 2],
    response: f64,
    normal: [f64; 2],
    anisotropy: f64,
    scale: f64,
    /// The response maximum was inside the search window.
    found: bool,
}

const REACH: i32 = 3;
/// The least fraction of the traced length the kept points must cover: below it the path
/// is not along a ridge (noise, or end points off the tube).
const MIN_KEPT: f64 = 0.25;
/// Smallest output spacing (pixels): closer points would repeat the same pixels.
const MIN_SPACING: f64 = 2.0;

fn refine(ridge: &RidgeMap, pixel: [usize; 2]) -> Refined {
    let (x, y) = (pixel[0] as f64, pixel[1] as f64);
    let i = ridge.index(pixel[0], pixel[1]);
    let n = ridge.normal_at(i);
    let n = [f64::from(n[0]), f64::from(n[1])];
    let at = |t: f64| {
        ridge
            .sample(x + t * n[0], y + t * n[1])
            .map_or(0.0, |s| s.response)
    };
    let samples: Vec<f64> = (-REACH..=REACH).map(|t| at(f64::from(t))).collect();
    let (k0, r0) =
        samples
            .iter()
            .copied()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |best, (k, r)| {
                if r > best.1 { (k, r) } else { best }
            });
    let found = k0 > 0 && k0 + 1 < samples.len() && r0 > 0.0;
    let mut t = k0 as f64 - f64::from(REACH);
    if found {
        let (rm, rp) = (samples[k0 - 1], samples[k0 + 1]);
        let delta = if rm > 0.0 && rp > 0.0 {
            let (lm, l0, lp) = (rm.ln(), r0.ln(), rp.ln());
            let curv = lm - 2.0 * l0 + lp;
            if curv < 0.0 {
                0.5 * (lm - lp) / curv
            } else {
                0.0
            }
        } else {
            let curv = rm - 2.0 * r0 + rp;
            if curv < 0.0 {
                0.5 * (rm - rp) / curv
            } else {
                0.0
            }
        };
        t += delta.clamp(-0.5, 0.5);
    }
    let point = [x + t * n[0], y + t * n[1]];
    let s = ridge.sample(point[0], point[1]);
    Refined {
        point,
        response: s.map_or(0.0, |s| s.response),
        normal: s.map_or(n, |s| s.normal),
        anisotropy: s.map_or(1.0, |s| s.anisotropy),
        scale: s.map_or(1.0, |s| s.scale),
        found,
    }
}

/// Half-width (points) of the neighbourhood for the local median response.
const NEIGHBOURS: usize = 30;
/// Half-distance (points) for the path direction.
const TANGENT: usize = 3;

/// `true` for the points kept.
fn filter(points: &[Refined], options: &TraceOptions) -> Vec<bool> {
    let n = points.len();
    let max_dot = options.max_normal_angle.sin();
    let mut bad = vec![false; n];
    let mut window = Vec::with_capacity(2 * NEIGHBOURS + 1);
    for (i, p) in points.iter().enumerate() {
        let lo = i.saturating_sub(NEIGHBOURS);
        let hi = (i + NEIGHBOURS + 1).min(n);
        window.clear();
        window.extend(points[lo..hi].iter().map(|q| q.response));
        let med = median(&mut window).unwrap_or(0.0);
        for v in &mut window {
            *v = (*v - med).abs();
        }
        let mad = 1.4826 * median(&mut window).unwrap_or(0.0);
        let weak =
            p.response < (options.weak_fraction * med).min(med - 4.0 * mad) || p.response <= 0.0;
        let a = &points[i.saturating_sub(TANGENT)].point;
        let b = &points[(i + TANGENT).min(n - 1)].point;
        let (tx, ty) = (b[0] - a[0], b[1] - a[1]);
        let len = tx.hypot(ty);
        let off_axis = len > 0.0 && ((tx * p.normal[0] + ty * p.normal[1]) / len).abs() > max_dot;
        bad[i] = weak || off_axis || !p.found || p.anisotropy > options.max_anisotropy;
    }
    // widen each flag by 2σ + 1 px of arc length either way
    let arc = cumulative_length(&points.iter().map(|p| p.point).collect::<Vec<_>>());
    let mut keep = vec![true; n];
    for i in (0..n).filter(|&i| bad[i]) {
        let reach = 2.0 * points[i].scale + 1.0;
        let mut j = i;
        while j > 0 && arc[i] - arc[j - 1] <= reach {
            j -= 1;
        }
        let mut k = i;
        while k + 1 < n && arc[k + 1] - arc[i] <= reach {
            k += 1;
        }
        keep[j..=k].fill(false);
    }
    keep
}

fn cumulative_length(points: &[[f64; 2]]) -> Vec<f64> {
    let mut s = 0.0;
    let mut out = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            let q = points[i - 1];
            s += (p[0] - q[0]).hypot(p[1] - q[1]);
        }
        out.push(s);
    }
    out
}

/// Bins each run of kept points by `spacing` px of arc length and averages each bin; runs
/// shorter than one spacing are dropped. Returns the points and the updated keep flags.
fn resample(points: &[[f64; 2]], keep: &[bool], spacing: f64) -> (Vec<[f64; 2]>, Vec<bool>) {
    let mut keep = keep.to_vec();
    let arc = cumulative_length(points);
    let mut out = Vec::new();
    let mut i = 0;
    while i < points.len() {
        if !keep[i] {
            i += 1;
            continue;
        }
        let start = i;
        while i < points.len() && keep[i] {
            i += 1;
        }
        let run = start..i;
        let length = arc[i - 1] - arc[start];
        let bins = (length / spacing).floor() as usize;
        if bins == 0 {
            keep[run].fill(false);
            continue;
        }
        // centre the whole bins on the run; the points outside them are dropped
        let offset = arc[start] + 0.5 * (length - bins as f64 * spacing);
        let mut sums = vec![[0.0, 0.0, 0.0]; bins];
        for j in run {
            let b = ((arc[j] - offset) / spacing).floor();
            if b >= 0.0 && (b as usize) < bins {
                let s = &mut sums[b as usize];
                s[0] += points[j][0];
                s[1] += points[j][1];
                s[2] += 1.0;
            } else {
                keep[j] = false;
            }
        }
        out.extend(
            sums.iter()
                .filter(|s| s[2] > 0.0)
                .map(|s| [s[0] / s[2], s[1] / s[2]]),
        );
    }
    (out, keep)
}

/// Median of finite values (reorders them); `None` when empty.
pub(super) fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let k = values.len() / 2;
    let (_, m, _) = values.select_nth_unstable_by(k, f64::total_cmp);
    Some(*m)
}
