//! Sections a person can trust: how many constant-curvature sections ordered points
//! support, where they break and how well each is known, for points whose errors are
//! correlated along the curve (a traced centreline: neighbouring points share pixels).
//!
//! 1. **Outliers** (optional): points more than `t` robust σ (1.4826·MAD of every point's
//!    residual to the latest fit, the σ at least 10⁻⁹ of the points' spread, the distance
//!    at least `outlier_floor`; never half of the points or more) off a fit of the asked
//!    sections (for `Auto`, the held breakpoints plus one free one: a more flexible chain
//!    would absorb the very stretches to be removed) are removed and the fit redone, up
//!    to three times.
//! 2. **Correlation.** τ, the integrated autocorrelation time of the residuals in order
//!    ([`correlation_inflation`]²) of the closest fit tried (the least RMS residual:
//!    normally the most flexible, but not one stuck in a poor local minimum), gives the effective
//!    number of points `n_eff = n/τ`; every σ is multiplied by √τ.
//! 3. **Count.** For K = K₀, K₀ + 1, … (K₀ = held breakpoints + 1) the chain is fitted
//!    ([`fit_arcs_with`]) and scored by `BIC = n_eff ln(RSS/n) + m ln n_eff`, m the free
//!    parameters. A candidate is admissible when every section is at least `min_length`
//!    long and every free breakpoint separates curvatures that differ significantly:
//!    `|κ_j − κ_{j+1}| ≥ z·√τ·σ(κ_j − κ_{j+1})`, the σ of the difference from the fit's
//!    covariance. The admissible candidate of least BIC wins; the search stops after two
//!    K in a row that do not improve on it. K = K₀ is always admissible.
//! 4. **Held breakpoints** ([`FixedBreak`], junctions seen in the image) are kept only
//!    when the curvatures on their two sides also differ significantly; otherwise the
//!    least significant is released (its sections merge) and the count chosen again.
//!
//! With a fixed count the chain is fitted as asked (the first K − 1 held breakpoints
//! held, the others dropped); only step 1 and the √τ inflation apply.
//!
//! The minimum length also bounds the breakpoint search, so that no split puts a sliver
//! of three points (which a circle fits exactly) at an end. Correlated-residual BIC:
//! the usual large-sample argument with n replaced by the effective sample size (Jones
//! 2011, "Bayesian information criterion for longitudinal and clustered data").

mod count;

use nalgebra::Point2;

use crate::frame::Frame;
use crate::robust::{SCALE_FLOOR, mad_scale, within};
use crate::{ArcsFit, ArcsOptions, FitError, FixedBreak, correlation_inflation, fit_arcs_with};
use count::{choose, held_significance};

/// How many sections to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionCount {
    /// Exactly this many.
    Fixed(usize),
    /// As many as the points support, at most `max`.
    Auto {
        /// The most sections tried.
        max: usize,
    },
}

/// Options of [`fit_sections`].
#[derive(Debug, Clone, PartialEq)]
pub struct SectionOptions {
    /// How many sections.
    pub count: SectionCount,
    /// The shortest section (the points' unit): e.g. a few tube widths.
    pub min_length: f64,
    /// z: how many σ apart neighbouring curvatures must be for their breakpoint to stand.
    pub significance: f64,
    /// Remove points more than this many robust σ off the fit (`None`: keep every point).
    pub outlier_threshold: Option<f64>,
    /// The smallest distance called an outlier (the points' unit).
    pub outlier_floor: f64,
    /// Breakpoints to hold where the curvature agrees, most important first; arc
    /// lengths along the polyline of the input points from the first.
    pub breaks: Vec<FixedBreak>,
    /// Whether `Auto` may add breakpoints of its own besides the held ones.
    pub free_breaks: bool,
}

impl Default for SectionOptions {
    fn default() -> Self {
        Self {
            count: SectionCount::Auto { max: 6 },
            min_length: 0.0,
            significance: 3.0,
            outlier_threshold: None,
            outlier_floor: 0.0,
            breaks: Vec::new(),
            free_breaks: true,
        }
    }
}

/// Why a candidate count was not chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rejection {
    /// A section is shorter than the minimum length.
    Short {
        /// 0-based section.
        section: usize,
        /// Its length.
        length: f64,
    },
    /// A free breakpoint separates curvatures that do not differ significantly.
    NotSignificant {
        /// 0-based section after the breakpoint.
        section: usize,
        /// `|Δκ|/σ(Δκ)`, with σ inflated by √τ.
        z: f64,
    },
    /// The fit did not determine a curvature's σ.
    Undetermined,
    /// The chain could not be fitted.
    Failed,
}

/// One candidate count and its score.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Number of sections.
    pub sections: usize,
    /// Correlation-aware BIC (`NaN` when the fit failed).
    pub bic: f64,
    /// Why it was not admissible; `None` when it was.
    pub rejected: Option<Rejection>,
}

/// The chosen sections.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionFit {
    /// The fit, every σ inflated by `inflation`.
    pub fit: ArcsFit,
    /// The points fitted (the input without the outliers), in order.
    pub points: Vec<Point2<f64>>,
    /// 0-based input indices of the points removed as outliers.
    pub outliers: Vec<usize>,
    /// √τ, the factor applied to every σ.
    pub inflation: f64,
    /// For each of the options' breakpoints, whether it was held.
    pub held: Vec<bool>,
    /// The counts tried (empty for a fixed count).
    pub candidates: Vec<Candidate>,
}

/// Fits the sections the points support: see the module docs.
///
/// ```
/// use geometry_fit::{fit_sections, SectionOptions};
/// use nalgebra::Point2;
/// // 30 units straight, then 40 at curvature 0.03, points every 0.5 with ±0.01 wiggle
/// let points: Vec<_> = (0..=140)
///     .map(|i| {
///         let s = 0.5 * i as f64;
///         let wiggle = 0.01 * (1.7 * i as f64).sin();
///         if s <= 30.0 {
///             Point2::new(s, wiggle)
///         } else {
///             let a = 0.03 * (s - 30.0);
///             Point2::new(30.0 + a.sin() / 0.03, (1.0 - a.cos()) / 0.03 + wiggle)
///         }
///     })
///     .collect();
/// let found = fit_sections(&points, &SectionOptions::default()).unwrap();
/// let sections = &found.fit.sections;
/// assert_eq!(sections.len(), 2);
/// assert!((sections[1].curvature - 0.03).abs() < 3.0 * sections[1].curvature_std.unwrap());
/// assert!((sections[1].start_arc_length - 30.0).abs() < 0.5);
/// ```
pub fn fit_sections(
    points: &[Point2<f64>],
    options: &SectionOptions,
) -> Result<SectionFit, FitError> {
    check(options)?;
    let min_points = min_points(points, options.min_length);
    let (kept, outliers) = remove_outliers(points, options, min_points)?;
    let breaks = rebase(points, &kept, &options.breaks);
    let options = &SectionOptions {
        breaks,
        ..options.clone()
    };
    let points = kept;
    let mut held = vec![true; options.breaks.len()];
    match options.count {
        SectionCount::Fixed(k) => {
            let used = k.saturating_sub(1).min(options.breaks.len());
            held.iter_mut().skip(used).for_each(|h| *h = false);
            let breaks = &options.breaks[..used];
            let mut fit = fit_arcs_with(&points, &arcs_options(k, breaks, min_points))?;
            let inflation = correlation_inflation(&fit.residuals);
            fit.inflate_uncertainty(inflation);
            Ok(SectionFit {
                fit,
                points,
                outliers,
                inflation,
                held,
                candidates: Vec::new(),
            })
        }
        SectionCount::Auto { max } => loop {
            let breaks: Vec<FixedBreak> = options
                .breaks
                .iter()
                .zip(&held)
                .filter(|(_, h)| **h)
                .map(|(b, _)| *b)
                .collect();
            let (mut fit, candidates, inflation) = choose(
                &points,
                &breaks,
                max.max(breaks.len() + 1),
                options,
                min_points,
            )?;
            // a held breakpoint stands only where the curvature agrees
            let weakest = held_significance(&fit, inflation)
                .into_iter()
                .filter(|&(_, z)| z < options.significance)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((at, _)) = weakest {
                // the held breakpoint at that arc length
                let index = (0..held.len()).filter(|&i| held[i]).min_by(|&a, &b| {
                    let d = |i: usize| (options.breaks[i].arc_length - at).abs();
                    d(a).total_cmp(&d(b))
                });
                if let Some(i) = index {
                    held[i] = false;
                    continue;
                }
            }
            fit.inflate_uncertainty(inflation);
            break Ok(SectionFit {
                fit,
                points,
                outliers,
                inflation,
                held,
                candidates,
            });
        },
    }
}

fn check(options: &SectionOptions) -> Result<(), FitError> {
    let invalid = |name, value: f64, expected| {
        Err(FitError::InvalidOption {
            name,
            value,
            expected,
        })
    };
    let max = match options.count {
        SectionCount::Fixed(k) | SectionCount::Auto { max: k } => k,
    };
    if !(1..=20).contains(&max) {
        return invalid("sections", max as f64, "1 to 20 sections");
    }
    if !(options.min_length.is_finite() && options.min_length >= 0.0) {
        return invalid("minimum section length", options.min_length, "a length ≥ 0");
    }
    if !(options.significance.is_finite() && options.significance >= 0.0) {
        return invalid("significance", options.significance, "a number of σ ≥ 0");
    }
    if let Some(t) = options.outlier_threshold {
        if !(t.is_finite() && t > 0.0) {
            return invalid("outlier threshold", t, "a positive number of robust σ");
        }
    }
    if !(options.outlier_floor.is_finite() && options.outlier_floor >= 0.0) {
        return invalid("outlier floor", options.outlier_floor, "a distance ≥ 0");
    }
    Ok(())
}

/// The fewest points in `min_length` of curve (at the median spacing), at least 3.
fn min_points(points: &[Point2<f64>], min_length: f64) -> usize {
    if min_length <= 0.0 || points.len() < 2 {
        return 3;
    }
    let mut gaps: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let k = gaps.len() / 2;
    let (_, spacing, _) = gaps.select_nth_unstable_by(k, f64::total_cmp);
    if *spacing > 0.0 {
        ((min_length / *spacing).ceil() as usize).clamp(3, points.len())
    } else {
        3
    }
}

fn arcs_options(k: usize, breaks: &[FixedBreak], min_points: usize) -> ArcsOptions {
    let mut fixed_breaks = breaks.to_vec();
    fixed_breaks.sort_by(|a, b| a.arc_length.total_cmp(&b.arc_length));
    ArcsOptions {
        sections: k,
        fixed_breaks,
        min_points,
    }
}

/// The breakpoints' arc lengths along the `kept` points' polyline, for arc lengths along
/// `original`'s: each at the same place, projected on the nearest kept segment.
fn rebase(
    original: &[Point2<f64>],
    kept: &[Point2<f64>],
    breaks: &[FixedBreak],
) -> Vec<FixedBreak> {
    if kept.len() == original.len() || kept.len() < 2 {
        return breaks.to_vec();
    }
    let place = |s: f64| {
        let mut along = 0.0;
        for w in original.windows(2) {
            let d = (w[1] - w[0]).norm();
            if along + d >= s && d > 0.0 {
                return w[0] + (w[1] - w[0]) * ((s - along) / d);
            }
            along += d;
        }
        original[original.len() - 1]
    };
    breaks
        .iter()
        .map(|b| {
            let p = place(b.arc_length);
            let (mut best, mut along) = ((f64::INFINITY, 0.0), 0.0);
            for w in kept.windows(2) {
                let v = w[1] - w[0];
                let d2 = v.norm_squared();
                let f = if d2 > 0.0 {
                    ((p - w[0]).dot(&v) / d2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let distance = (p - (w[0] + v * f)).norm();
                if distance < best.0 {
                    best = (distance, along + f * d2.sqrt());
                }
                along += d2.sqrt();
            }
            FixedBreak {
                arc_length: best.1,
                std: b.std,
            }
        })
        .collect()
}

/// Step 1: the points without outliers, and the input indices removed. Every point's
/// residual, kept or not, is taken to the latest fit, so that the robust scale does not
/// shrink with each removal; the scale has the floor of [`crate::fit_circle_robust`] and
/// no round drops half of the points.
fn remove_outliers(
    points: &[Point2<f64>],
    options: &SectionOptions,
    min_points: usize,
) -> Result<(Vec<Point2<f64>>, Vec<usize>), FitError> {
    let Some(threshold) = options.outlier_threshold else {
        return Ok((points.to_vec(), Vec::new()));
    };
    let k = match options.count {
        SectionCount::Fixed(k) => k,
        SectionCount::Auto { max } => (options.breaks.len() + 2).min(max),
    };
    let breaks = &options.breaks[..k.saturating_sub(1).min(options.breaks.len())];
    let flexible = |p: &[Point2<f64>]| fit_arcs_with(p, &arcs_options(k, breaks, min_points));
    let mut fit = match flexible(points) {
        Ok(fit) => fit,
        // too few points for the flexible chain, or no good fit of it: nothing to compare
        // against (the count's own fits report)
        Err(err) if matches!(err, FitError::TooFewPoints { .. }) || !err.is_bad_input() => {
            return Ok((points.to_vec(), Vec::new()));
        }
        Err(err) => return Err(err),
    };
    let floor = SCALE_FLOOR * Frame::of(points, 1).map_or(0.0, |f| f.scale);
    let mut keep = vec![true; points.len()];
    for _ in 0..3 {
        let residuals: Vec<f64> = points.iter().map(|p| fit.foot(p).2).collect();
        let limit = (threshold * mad_scale(&residuals, floor)).max(options.outlier_floor);
        let Some(next) = within(&residuals, limit) else {
            break;
        };
        if next == keep {
            break;
        }
        let kept = subset(points, &next);
        let Ok(refit) = flexible(&kept) else {
            break;
        };
        keep = next;
        fit = refit;
    }
    let outliers = (0..points.len()).filter(|&i| !keep[i]).collect();
    Ok((subset(points, &keep), outliers))
}

/// The points whose flag is set, in order.
fn subset(points: &[Point2<f64>], keep: &[bool]) -> Vec<Point2<f64>> {
    points
        .iter()
        .zip(keep)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect()
}
