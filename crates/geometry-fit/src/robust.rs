//! Robust circle fitting: gross outliers (bad clicks) must not move the answer.
//!
//! 1. **LMedS** (Rousseeuw 1984) over circles through 3 points: every triple when there
//!    are at most `trials` of them, otherwise `trials` triples drawn by a seeded
//!    [`SplitMix64`]; the circle with the least median squared orthogonal residual wins.
//! 2. Its robust scale `σ̂ = 1.4826 (1 + 5/(N − 3)) √median` (Rousseeuw & Leroy 1987)
//!    keeps the points with `|δ| ≤ 2.5 σ̂`.
//! 3. A geometric fit on those points, then again on the points within `threshold · σ̂`
//!    of it, `σ̂ = 1.4826 · median|δ|` (the MAD scale), until the set stops changing.
//!
//!
//! Every robust scale here and in [`crate::fit_sections`] is at least [`SCALE_FLOOR`] of
//! the points' RMS spread (exact points leave residuals of rounding size, and a threshold
//! on those would call most of them outliers), and no step drops half of the points or
//! more ([`within`]): when a threshold would, the model, not the data, is wrong, and the
//! previous inlier set stands. Deterministic: the same points and options give the same
//! answer.

use nalgebra::{Matrix3, Point2};

use crate::fit::{CircleFit, Method, fit_circle};
use crate::frame::Frame;
use crate::{Circle, FitError, SplitMix64};

/// Options of [`fit_circle_robust`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustOptions {
    /// Seed of the triple sampling.
    pub seed: u64,
    /// Number of 3-point circles tried (all of them when there are fewer).
    pub trials: usize,
    /// Outlier threshold in robust standard deviations.
    pub threshold: f64,
}

impl Default for RobustOptions {
    fn default() -> Self {
        Self {
            seed: 0x5EED,
            trials: 1000,
            threshold: 3.5,
        }
    }
}

/// A robust fit: the geometric fit on the inliers and the rows left out.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustFit {
    /// The geometric fit on the inliers (its statistics are over the inliers).
    pub fit: CircleFit,
    /// 0-based indices of the outliers, ascending.
    pub outliers: Vec<usize>,
    /// The robust residual scale σ̂ of the final fit.
    pub scale: f64,
}

/// Fits a circle to `points` ignoring gross outliers.
///
/// ```
/// use geometry_fit::{fit_circle_robust, RobustOptions};
/// use nalgebra::Point2;
/// let mut points: Vec<_> = (0..20)
///     .map(|i| { let a = 0.05 * i as f64; Point2::new(10.0 * a.cos(), 10.0 * a.sin()) })
///     .collect();
/// points[7].x += 3.0;
/// let robust = fit_circle_robust(&points, &RobustOptions::default()).unwrap();
/// assert_eq!(robust.outliers, vec![7]);
/// assert!((robust.fit.radius.unwrap() - 10.0).abs() < 1e-9);
/// ```
pub fn fit_circle_robust(
    points: &[Point2<f64>],
    options: &RobustOptions,
) -> Result<RobustFit, FitError> {
    let frame = Frame::of(points, 3)?;
    let n = points.len();
    if n < 5 {
        let fit = fit_circle(points, Method::Geometric)?;
        let scale = fit.rms_residual;
        return Ok(RobustFit {
            fit,
            outliers: Vec::new(),
            scale,
        });
    }
    let best = least_median(points, &frame, options).ok_or(FitError::Degenerate {
        reason: "no three points define a circle",
    })?;
    let mut residuals: Vec<f64> = points
        .iter()
        .map(|p| best.0.signed_distance(&frame.local(p)).abs() * frame.scale)
        .collect();
    let floor = SCALE_FLOOR * frame.scale;
    let sigma = (1.4826 * (1.0 + 5.0 / (n - 3) as f64) * best.1.sqrt() * frame.scale).max(floor);
    let mut inlier: Vec<bool> = residuals.iter().map(|r| *r <= 2.5 * sigma).collect();
    let mut selected = Vec::with_capacity(n);
    for _ in 0..20 {
        selected.clear();
        selected.extend(
            points
                .iter()
                .zip(&inlier)
                .filter(|(_, keep)| **keep)
                .map(|(p, _)| *p),
        );
        let fit = fit_circle(&selected, Method::Geometric)?;
        for (r, p) in residuals.iter_mut().zip(points) {
            *r = fit.curve.signed_distance(p).abs();
        }
        let scale = mad_scale(&residuals, floor);
        match within(&residuals, options.threshold * scale) {
            Some(next) if next != inlier => inlier = next,
            _ => {
                let outliers = (0..n).filter(|&i| !inlier[i]).collect();
                return Ok(RobustFit {
                    fit,
                    outliers,
                    scale,
                });
            }
        }
    }
    Err(FitError::NotConverged {
        what: "robust circle fit (the inlier set kept changing)",
        iterations: 20,
        rms: 0.0,
    })
}

/// The 3-point circle (local frame) of least median squared residual, and that median.
fn least_median(
    points: &[Point2<f64>],
    frame: &Frame,
    options: &RobustOptions,
) -> Option<(Circle, f64)> {
    let n = points.len();
    let local: Vec<Point2<f64>> = points.iter().map(|p| frame.local(p)).collect();
    let mut scratch = vec![0.0; n];
    let mut best: Option<(Circle, f64)> = None;
    let mut consider = |i: usize, j: usize, k: usize, best: &mut Option<(Circle, f64)>| {
        let Some(circle) = through(&local[i], &local[j], &local[k]) else {
            return;
        };
        for (r, p) in scratch.iter_mut().zip(&local) {
            *r = circle.signed_distance(p).powi(2);
        }
        let m = *scratch.select_nth_unstable_by(n / 2, f64::total_cmp).1;
        if m.is_finite() && best.as_ref().is_none_or(|b| m < b.1) {
            *best = Some((circle, m));
        }
    };
    let all = n * (n - 1) * (n - 2) / 6;
    if all <= options.trials {
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    consider(i, j, k, &mut best);
                }
            }
        }
    } else {
        let mut rng = SplitMix64::new(options.seed);
        for _ in 0..options.trials {
            let i = rng.below(n);
            let j = rng.below(n);
            let k = rng.below(n);
            if i != j && j != k && i != k {
                consider(i, j, k, &mut best);
            }
        }
    }
    best
}

/// The circle (or line) through three points, from the cofactors of the rows
/// `(x² + y², x, y, 1)`.
fn through(a: &Point2<f64>, b: &Point2<f64>, c: &Point2<f64>) -> Option<Circle> {
    let rows = [a, b, c].map(|p| [p.x * p.x + p.y * p.y, p.x, p.y, 1.0]);
    let minor = |skip: usize| {
        let cols = [0, 1, 2].map(|s| if s < skip { s } else { s + 1 });
        Matrix3::from_fn(|r, s| rows[r][cols[s]]).determinant()
    };
    let coefficients = [minor(0), -minor(1), minor(2), -minor(3)];
    Circle::from_algebraic(coefficients, a)
}

/// The smallest robust scale, as a fraction of the points' RMS spread (see the module docs).
pub(crate) const SCALE_FLOOR: f64 = 1e-9;

/// The MAD scale `1.4826 · median |r|` of `residuals`, at least `floor`.
pub(crate) fn mad_scale(residuals: &[f64], floor: f64) -> f64 {
    let abs: Vec<f64> = residuals.iter().map(|r| r.abs()).collect();
    (1.4826 * median(&abs)).max(floor)
}

/// Which residuals are within `limit`; `None` when that keeps half of them or fewer (a
/// robust fit never drops most of the data).
pub(crate) fn within(residuals: &[f64], limit: f64) -> Option<Vec<bool>> {
    let keep: Vec<bool> = residuals.iter().map(|r| r.abs() <= limit).collect();
    (2 * keep.iter().filter(|k| **k).count() > residuals.len()).then_some(keep)
}

/// The median of `values` (the mean of the two middle ones for an even count).
fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => sorted[n / 2],
        _ => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}
