//! Junctions along the tube: where its appearance ([`super::sample_appearance`]) steps, an outer
//! tube ending and an inner one emerging.
//!
//! The signals are the core colour (three channels) and ln(width). Around each sample s,
//! over a window of ±`window` (a few tube widths) less a guard of ±2 px, each signal is
//! fitted by least squares with a line plus a step at s, `y = a + b·u + Δ·H(u)` (on the
//! valid samples there, at least a quarter window on each side); the line absorbs gradual
//! changes (a highlight sliding along the tube, a slow change of focus), so that only an
//! abrupt change counts. Each channel's `z_c = Δ_c/SE(Δ_c)`; the step's significance is
//! `z = √(Σ z_c²)/√τ`, τ the correlation time of the signals along the tube (neighbouring
//! samples share pixels). A junction is a local maximum of z over ±window with
//! `z ≥ significance`, a colour step of at least `min_colour_step` or a width ratio of at
//! least `min_width_ratio`, and a uniform background there: the median background colour
//! after may differ from the median before by less than half the tube's colour step, and
//! the background's robust spread over the window (1.4826 MAD) must stay below a quarter
//! of it (both at least `min_colour_step`; medians, so that a grid line crossing behind
//! the tube counts as the bump it is). At the edge of a plate behind the tube the tube's
//! measured colour and width shift too, but there the background changes as much or more.
//! Its position is refined by a parabola through z², with σ `1/√(−ℓ'')`, ℓ = z²/2 the
//! profile log-likelihood of the step position.

use super::AppearanceSample;
use crate::correlation_inflation;
use nalgebra::{Matrix3, Vector3};

/// A step of the tube's appearance along the centreline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Junction {
    /// Arc length along the kept points from the first (px).
    pub arc_length: f64,
    /// Its standard deviation (px).
    pub arc_length_std: f64,
    /// The point (px).
    pub point: [f64; 2],
    /// Median width before and after (px).
    pub width_before: f64,
    /// Median width after (px).
    pub width_after: f64,
    /// Median colour before (RGB).
    pub colour_before: [f32; 3],
    /// Median colour after (RGB).
    pub colour_after: [f32; 3],
    /// Significance of the step (see the module docs).
    pub z: f64,
}

/// Options of [`find_junctions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JunctionOptions {
    /// Smallest step significance z.
    pub significance: f64,
    /// Half-window of the step test, in tube widths.
    pub window_widths: f64,
    /// Smallest colour step ‖Δrgb‖ (RGB in [0, 1]).
    pub min_colour_step: f64,
    /// Smallest width ratio (≥ 1).
    pub min_width_ratio: f64,
}

impl Default for JunctionOptions {
    fn default() -> Self {
        Self {
            significance: 7.0,
            window_widths: 4.0,
            min_colour_step: 0.05,
            min_width_ratio: 1.2,
        }
    }
}

/// Half-window of the guard around a step (px): the blurred transition.
const GUARD: usize = 2;

/// The fewest valid samples on either side of a step test.
const MIN_SIDE: usize = 4;

/// The junctions along `samples` (from [`super::sample_appearance`]): see the module docs.
///
/// ```
/// use geometry_fit::{find_junctions, sample_appearance, JunctionOptions, SceneSection, TubeScene};
/// // a gold 8-px tube for 150 px, then a thinner pink one
/// let gold = SceneSection { curvature: 0.0, length: 150.0, width: 8.0, colour: [0.9, 0.75, 0.3] };
/// let pink = SceneSection { curvature: 0.0, length: 150.0, width: 4.5, colour: [0.8, 0.55, 0.55] };
/// let scene = TubeScene {
///     width: 320, height: 60, background: [0.2, 0.17, 0.16], bands: Vec::new(), grid: None,
///     start: [10.0, 30.0], heading: 0.0, sections: vec![gold, pink],
///     occluders: Vec::new(), blur: 1.0, noise: 0.02, seed: 3,
/// };
/// let points: Vec<[f64; 2]> = (0..=75).map(|i| scene.point_at(4.0 * i as f64)).collect();
/// let samples = sample_appearance(&scene.render(), &points, 4.0, 12.0);
/// let junctions = find_junctions(&samples, &JunctionOptions::default());
/// assert_eq!(junctions.len(), 1);
/// let j = &junctions[0];
/// assert!((j.arc_length - 150.0).abs() < 2.0 * 8.0);
/// assert!(j.width_before > 1.2 * j.width_after);
/// ```
pub fn find_junctions(samples: &[AppearanceSample], options: &JunctionOptions) -> Vec<Junction> {
    let valid: Vec<&AppearanceSample> = samples.iter().filter(|s| s.valid).collect();
    if valid.len() < 20 {
        return Vec::new();
    }
    let mut widths: Vec<f64> = valid.iter().map(|s| s.width).collect();
    let typical = median(&mut widths);
    let window = ((options.window_widths * typical).round() as usize).max(GUARD + 4);
    let n = samples.len();
    // signals: core colour and ln(width); the background beside
    let signal = |s: &AppearanceSample| {
        [
            f64::from(s.colour[0]),
            f64::from(s.colour[1]),
            f64::from(s.colour[2]),
            s.width.max(0.1).ln(),
        ]
    };
    let tau = correlation_time(samples, window, &signal);
    let mut z = vec![0.0_f64; n];
    let mut steps = vec![[0.0_f64; 4]; n];
    let mut background_steps = vec![0.0_f64; n];
    for j in window..n.saturating_sub(window) {
        if !samples[j].valid {
            continue;
        }
        let Some((dz, step)) = step_test(samples, j, window, &signal) else {
            continue;
        };
        let bg = background_step(samples, j, window);
        z[j] = dz / tau.sqrt();
        steps[j] = step;
        background_steps[j] = bg;
    }
    let mut out = Vec::new();
    for j in window..n.saturating_sub(window) {
        let lo = j.saturating_sub(window);
        let hi = (j + window).min(n - 1);
        let peak = (lo..=hi).all(|i| z[i] < z[j] || (z[i] <= z[j] && i >= j));
        if !peak || z[j] < options.significance {
            continue;
        }
        let d = steps[j];
        let colour_step = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let ratio = d[3].abs().exp();
        let distinct = colour_step >= options.min_colour_step || ratio >= options.min_width_ratio;
        // at the edge of a plate behind the tube the background changes too
        let floor = colour_step.max(options.min_colour_step);
        let uniform = background_steps[j] < 0.5 * floor
            && background_spread(samples, j, window) < 0.25 * floor;
        if !distinct || !uniform {
            continue;
        }
        out.push(junction(samples, &z, j, window));
    }
    out
}

/// The fitted step at sample `j`: `(√Σ z_c², Δ per channel)`.
fn step_test(
    samples: &[AppearanceSample],
    j: usize,
    window: usize,
    signal: &dyn Fn(&AppearanceSample) -> [f64; 4],
) -> Option<(f64, [f64; 4])> {
    let mut ata = Matrix3::zeros();
    let mut aty = [Vector3::zeros(); 4];
    let mut yy = [0.0_f64; 4];
    let mut count = [0_usize; 2];
    for (i, s) in samples.iter().enumerate().take(j + window).skip(j - window) {
        let u = i as f64 - j as f64 + 0.5;
        if !s.valid || u.abs() <= GUARD as f64 {
            continue;
        }
        count[usize::from(u > 0.0)] += 1;
        let row = Vector3::new(1.0, u / window as f64, if u > 0.0 { 1.0 } else { 0.0 });
        ata += row * row.transpose();
        for (c, y) in signal(s).iter().enumerate() {
            aty[c] += row * *y;
            yy[c] += y * y;
        }
    }
    // a quarter window a side: a junction just before a crossing of the trace (its
    // samples not valid) is still tested, on the samples there are
    if count[0] < MIN_SIDE.max(window / 4) || count[1] < MIN_SIDE.max(window / 4) {
        return None;
    }
    let inverse = ata.try_inverse()?;
    let dof = (count[0] + count[1]) as f64 - 3.0;
    let mut z2 = 0.0;
    let mut step = [0.0; 4];
    for c in 0..4 {
        let coef = inverse * aty[c];
        let rss = (yy[c] - coef.dot(&aty[c])).max(0.0);
        let s2 = (rss / dof).max(1e-12);
        step[c] = coef.z;
        z2 += coef.z * coef.z / (s2 * inverse[(2, 2)]);
    }
    Some((z2.sqrt(), step))
}

/// `‖median after − median before‖` of the background colour around `j` (medians: a grid
/// line crossing behind the tube is a bump, not a step).
fn background_step(samples: &[AppearanceSample], j: usize, window: usize) -> f64 {
    let side = |range: std::ops::Range<usize>| {
        let chosen: Vec<&AppearanceSample> = samples[range].iter().filter(|s| s.valid).collect();
        [0, 1, 2].map(|k| {
            let mut v: Vec<f64> = chosen.iter().map(|s| f64::from(s.background[k])).collect();
            median(&mut v)
        })
    };
    let (before, after) = (
        side(j - window..j - GUARD),
        side(j + GUARD + 1..j + window + 1),
    );
    let d: Vec<f64> = (0..3).map(|k| after[k] - before[k]).collect();
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// Robust spread of the background colour over the window around `j`: the norm over the
/// channels of 1.4826 × the median absolute deviation.
fn background_spread(samples: &[AppearanceSample], j: usize, window: usize) -> f64 {
    let lo = j.saturating_sub(window);
    let hi = (j + window).min(samples.len() - 1);
    let chosen: Vec<&AppearanceSample> = samples[lo..=hi].iter().filter(|s| s.valid).collect();
    let mut total = 0.0;
    for k in 0..3 {
        let mut v: Vec<f64> = chosen.iter().map(|s| f64::from(s.background[k])).collect();
        let m = median(&mut v);
        let mut d: Vec<f64> = v.iter().map(|x| (x - m).abs()).collect();
        let mad = 1.4826 * median(&mut d);
        total += mad * mad;
    }
    total.sqrt()
}

/// τ of the signals along the tube: the mean over channels of the squared correlation
/// inflation of their deviations from a running median (±window).
fn correlation_time(
    samples: &[AppearanceSample],
    window: usize,
    signal: &dyn Fn(&AppearanceSample) -> [f64; 4],
) -> f64 {
    let valid: Vec<[f64; 4]> = samples.iter().filter(|s| s.valid).map(signal).collect();
    let n = valid.len();
    let mut total = 0.0;
    let mut buffer = Vec::with_capacity(2 * window + 1);
    for c in 0..4 {
        let deviations: Vec<f64> = (0..n)
            .map(|i| {
                buffer.clear();
                let (lo, hi) = (i.saturating_sub(window), (i + window + 1).min(n));
                buffer.extend(valid[lo..hi].iter().map(|v| v[c]));
                valid[i][c] - median(&mut buffer)
            })
            .collect();
        total += correlation_inflation(&deviations).powi(2);
    }
    (total / 4.0).max(1.0)
}

fn junction(samples: &[AppearanceSample], z: &[f64], j: usize, window: usize) -> Junction {
    let (zm, z0, zp) = (z[j - 1].powi(2), z[j].powi(2), z[j + 1].powi(2));
    let curvature = 0.5 * (zm - 2.0 * z0 + zp);
    let (offset, std) = if curvature < 0.0 {
        (
            (0.5 * (zm - zp) / (zm - 2.0 * z0 + zp)).clamp(-0.5, 0.5),
            (1.0 / (-curvature).sqrt()).clamp(0.25, window as f64),
        )
    } else {
        (0.0, 1.0)
    };
    let side = |range: std::ops::Range<usize>| {
        let chosen: Vec<&AppearanceSample> = samples[range].iter().filter(|s| s.valid).collect();
        let mut w: Vec<f64> = chosen.iter().map(|s| s.width).collect();
        let colour = [0, 1, 2].map(|k| {
            let mut c: Vec<f64> = chosen.iter().map(|s| f64::from(s.colour[k])).collect();
            median(&mut c) as f32
        });
        (median(&mut w), colour)
    };
    let (width_before, colour_before) = side(j - window..j - GUARD);
    let (width_after, colour_after) = side(j + GUARD + 1..j + window + 1);
    // the point `offset` samples from j, toward the neighbour on that side
    let neighbour = if offset < 0.0 {
        j - 1
    } else {
        (j + 1).min(samples.len() - 1)
    };
    let (a, b) = (samples[j].point, samples[neighbour].point);
    let g = offset.abs();
    Junction {
        arc_length: samples[j].arc_length + offset,
        arc_length_std: std,
        point: [a[0] + g * (b[0] - a[0]), a[1] + g * (b[1] - a[1])],
        width_before,
        width_after,
        colour_before,
        colour_after,
        z: z[j],
    }
}

/// Median of the values (reorders them); NaN when empty.
fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let k = values.len() / 2;
    let (_, m, _) = values.select_nth_unstable_by(k, f64::total_cmp);
    *m
}
