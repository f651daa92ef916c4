//! Piecewise constant-curvature curves: a tangent-continuous chain of K planar arcs fitted
//! to points ordered along it (a tube traced in an image: straight then curved, or two
//! curvatures).
//!
//! **Parameterisation** (2K + 1 numbers): the start heading θ₀, the offset `s₀` of the
//! start point `P₀ = q₀ + s₀·n(θ₀)` along the normal from the first data point `q₀` (so
//! `P₀` is the foot of `q₀`), the curvatures κ₁…κ_K and the breakpoints b₁ < … < b_{K−1},
//! the arc lengths from `P₀` at which each section but the last ends. Section j starts
//! where section j − 1 ends,
//!
//! ```text
//! P_{j+1} = P_j + (sin κℓ / κ) t_j + ((1 − cos κℓ)/κ) n_j,    θ_{j+1} = θ_j + κ_j ℓ_j,
//! ```
//!
//! with `ℓ_j = b_j − b_{j−1}` (exact through κ = 0); the first section extends backward
//! and the last forward without end, and the last one's reported length runs to the foot
//! of the last point. A breakpoint can be held at a given arc length ([`FixedBreak`]: a
//! junction seen in the image); it is then no parameter.
//!
//! **Fit**: every point is assigned to the section whose arc holds its foot (the nearest
//! one otherwise) and its residual is its signed orthogonal distance from that section's
//! circle ([`crate::Circle`]); Levenberg–Marquardt minimises the sum of squares over the
//! free parameters, re-assigning the points at every step, on the conditioned local frame.
//! The Jacobian is by forward differences with the assignment held, accumulated straight
//! into the normal equations: memory O(n + K²), no n × (2K + 1) matrix. Breakpoints
//! start from a coarse-to-fine dynamic-programming search over contiguous point ranges,
//! each costed in O(1) by prefix sums of the algebraic fit's moments (`split.rs`).
//!
//! **Uncertainty**: `σ²(JᵀJ)⁻¹` over the m free parameters, `σ² = RSS/(N − m)`, which
//! gives every curvature's σ and every free breakpoint's σ along the tube. **Number of
//! sections**: see [`crate::fit_sections`], which chooses K for correlated points; the
//! [`ArcsFit::bic`] here, `N ln(RSS/N) + m ln N`, counts every point as independent.

mod chain;
mod order;
mod solve;
mod split;
mod start;
mod summary;

use nalgebra::{DMatrix, Point2};

use crate::frame::Frame;
use crate::{Circle, FitError};
use chain::{Chain, MAX_PARAMETERS, break_index, kappa_index};
use split::{Prefix, best_cuts};
use start::{held_breaks, initial};
use summary::summarise;

/// The fewest points a fitted section may hold (three determine a circle).
const MIN_SECTION_POINTS: usize = 3;

/// One fitted section of an arc chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcSection {
    /// Signed curvature (positive turning counter-clockwise).
    pub curvature: f64,
    /// Standard deviation of the curvature (`None` when not determined).
    pub curvature_std: Option<f64>,
    /// Arc length of the section.
    pub length: f64,
    /// Start point of the section.
    pub start: Point2<f64>,
    /// Tangent heading at the start (rad).
    pub heading: f64,
    /// Arc length from the chain's start (the first point's foot) to this section's start.
    pub start_arc_length: f64,
    /// Standard deviation of `start_arc_length`: the breakpoint's uncertainty along the
    /// curve; the given σ for a held breakpoint, `None` for the first section.
    pub start_std: Option<f64>,
    /// The section starts at a held breakpoint ([`FixedBreak`]).
    pub fixed_start: bool,
    /// First 0-based point index assigned to the section.
    pub first: usize,
    /// Last 0-based point index assigned to the section.
    pub last: usize,
}

impl ArcSection {
    /// The section's circle (or line), anchored at its start.
    pub fn circle(&self) -> Circle {
        Circle {
            anchor: self.start,
            heading: self.heading,
            curvature: self.curvature,
        }
    }
}

/// A fitted arc chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcsFit {
    /// The sections from the first point to the last.
    pub sections: Vec<ArcSection>,
    /// Number of points.
    pub points: usize,
    /// Signed orthogonal residual of every point to its section, in input order.
    pub residuals: Vec<f64>,
    /// RMS orthogonal residual.
    pub rms_residual: f64,
    /// Largest absolute orthogonal residual.
    pub max_residual: f64,
    /// Number of free parameters (2K + 1 less the held breakpoints).
    pub parameters: usize,
    /// Bayesian information criterion for independent points, `N ln(RSS/N) + m ln N`.
    pub bic: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// Covariance of (θ₀, s₀, κ₁, b₁, κ₂, …, b_{K−1}, κ_K) in the conditioned unit: lengths
    /// divided by [`ArcsFit::scale`], curvatures multiplied by it (so that it stays in range
    /// at any scale of the points; rows and columns of held breakpoints are zero); `None`
    /// when not determined.
    pub covariance: Option<DMatrix<f64>>,
    /// The points' RMS distance from their centroid (the caller's unit): the length unit
    /// of `covariance`.
    pub scale: f64,
}

impl ArcsFit {
    /// Total length from the first point's foot to the last point's foot.
    pub fn length(&self) -> f64 {
        self.sections.iter().map(|s| s.length).sum()
    }

    /// The point at arc length `s` from the start (clamped to the chain's sections; the
    /// ends extend).
    pub fn point_at(&self, s: f64) -> Point2<f64> {
        let mut start = 0.0;
        for (j, section) in self.sections.iter().enumerate() {
            if s <= start + section.length || j + 1 == self.sections.len() {
                return section.circle().point_at(s - start);
            }
            start += section.length;
        }
        Point2::origin()
    }

    /// Standard deviation of `κ_j − κ_{j+1}`, with their covariance.
    pub fn curvature_difference_std(&self, j: usize) -> Option<f64> {
        let c = self.covariance.as_ref()?;
        let (a, b) = (kappa_index(j), kappa_index(j + 1));
        if b >= c.nrows() {
            return None;
        }
        let v = c[(a, a)] + c[(b, b)] - 2.0 * c[(a, b)];
        (v.is_finite() && v >= 0.0).then(|| v.sqrt() / self.scale)
    }

    /// Multiplies every standard deviation of the fit by `factor` (and the covariance by
    /// its square), e.g. the correlation inflation √τ of serially correlated points.
    /// Held breakpoints keep their given σ.
    pub fn inflate_uncertainty(&mut self, factor: f64) {
        for s in &mut self.sections {
            s.curvature_std = s.curvature_std.map(|v| v * factor);
            if !s.fixed_start {
                s.start_std = s.start_std.map(|v| v * factor);
            }
        }
        if let Some(c) = &mut self.covariance {
            *c *= factor * factor;
        }
    }
}

/// A breakpoint held at a given arc length from the first point's foot (e.g. a junction
/// between two tubes seen in the image).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedBreak {
    /// Arc length from the first point's foot (the caller's unit).
    pub arc_length: f64,
    /// Its standard deviation, reported as the section start's σ.
    pub std: f64,
}

/// What [`fit_arcs_with`] fits.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcsOptions {
    /// Number of sections K (1–20).
    pub sections: usize,
    /// Breakpoints held at given arc lengths, increasing (at most K − 1); the others are
    /// fitted.
    pub fixed_breaks: Vec<FixedBreak>,
    /// The fewest points a section may hold (at least 3).
    pub min_points: usize,
}

impl ArcsOptions {
    /// `sections` sections, every breakpoint fitted, at least three points per section.
    pub fn new(sections: usize) -> Self {
        Self {
            sections,
            fixed_breaks: Vec::new(),
            min_points: MIN_SECTION_POINTS,
        }
    }
}

/// Fits a chain of `sections` constant-curvature arcs to `points` ordered along it.
///
/// ```
/// use geometry_fit::fit_arcs;
/// use nalgebra::Point2;
/// // 10 units straight along x, then a quarter turn of radius 5.
/// let mut points: Vec<_> = (0..=10).map(|i| Point2::new(i as f64, 0.0)).collect();
/// points.extend((1..=10).map(|i| {
///     let a = std::f64::consts::FRAC_PI_2 * i as f64 / 10.0;
///     Point2::new(10.0 + 5.0 * a.sin(), 5.0 - 5.0 * a.cos())
/// }));
/// let fit = fit_arcs(&points, 2).unwrap();
/// assert!(fit.sections[0].curvature.abs() < 1e-6);
/// assert!((fit.sections[1].curvature - 0.2).abs() < 1e-6);
/// assert!((fit.sections[0].length - 10.0).abs() < 1e-6);
/// assert!((fit.sections[1].start_arc_length - 10.0).abs() < 1e-6);
/// ```
pub fn fit_arcs(points: &[Point2<f64>], sections: usize) -> Result<ArcsFit, FitError> {
    fit_arcs_with(points, &ArcsOptions::new(sections))
}

/// Fits a chain with the given options: `options.sections` sections, some breakpoints
/// possibly held.
///
/// ```
/// use geometry_fit::{fit_arcs_with, ArcsOptions, FixedBreak};
/// use nalgebra::Point2;
/// // the same tube as `fit_arcs`' example, the break held at 10 ± 0.5
/// let mut points: Vec<_> = (0..=10).map(|i| Point2::new(i as f64, 0.0)).collect();
/// points.extend((1..=10).map(|i| {
///     let a = std::f64::consts::FRAC_PI_2 * i as f64 / 10.0;
///     Point2::new(10.0 + 5.0 * a.sin(), 5.0 - 5.0 * a.cos())
/// }));
/// let options = ArcsOptions {
///     fixed_breaks: vec![FixedBreak { arc_length: 10.0, std: 0.5 }],
///     ..ArcsOptions::new(2)
/// };
/// let fit = fit_arcs_with(&points, &options).unwrap();
/// assert!((fit.sections[1].curvature - 0.2).abs() < 1e-6);
/// assert_eq!(fit.sections[1].start_std, Some(0.5));
/// assert_eq!(fit.parameters, 4);
/// ```
pub fn fit_arcs_with(points: &[Point2<f64>], options: &ArcsOptions) -> Result<ArcsFit, FitError> {
    let k = options.sections;
    if k == 0 || 2 * k + 1 > MAX_PARAMETERS {
        return Err(FitError::InvalidOption {
            name: "sections",
            value: k as f64,
            expected: "1 to 20 sections",
        });
    }
    if options.fixed_breaks.len() >= k {
        return Err(FitError::InvalidOption {
            name: "held breakpoints",
            value: options.fixed_breaks.len() as f64,
            expected: "fewer than the number of sections",
        });
    }
    let min_points = options.min_points.max(MIN_SECTION_POINTS);
    let needed = (min_points * k).max(2 * k + 2);
    let frame = Frame::of(points, needed)?;
    let local: Vec<Point2<f64>> = points.iter().map(|p| frame.local(p)).collect();
    let chain = Chain { local: &local, k };
    let fixed = held_breaks(&local, &frame, &options.fixed_breaks)?;
    let prefix = Prefix::of(&local);
    let forced: Vec<usize> = fixed.iter().map(|f| f.1).collect();
    let held: Vec<usize> = fixed.iter().map(|f| break_index(f.2)).collect();
    let free: Vec<usize> = (0..chain.parameters())
        .filter(|i| !held.contains(i))
        .collect();
    // Two starts: the best split, and the best with every range at least n/(4K) points
    // long. The split's ranges are independent circles, so a short end range that one
    // circle fits closely can win the split and leave the tangent-continuous chain in a
    // poor local minimum; the longer ranges guard against it. The better fit is kept.
    let n = local.len();
    let floor = (n / (4 * k)).max(min_points);
    let first = best_cuts(&prefix, n, k, &forced, min_points);
    // (when every range of the best split is that long already, it is the best of those)
    let short = first.as_ref().is_some_and(|cuts| {
        let mut bounds = vec![0];
        bounds.extend_from_slice(cuts);
        bounds.push(n);
        bounds.windows(2).any(|w| w[1] - w[0] < floor)
    });
    let mut starts = vec![first];
    if short {
        starts.push(best_cuts(&prefix, n, k, &forced, floor));
    }
    let mut solution: Option<solve::Solution> = None;
    for cuts in starts.into_iter().flatten() {
        let p = initial(&local, &cuts, &fixed)?;
        // the optimiser only keeps sections from collapsing (three points); the caller's
        // minimum shapes the start and is checked on the result
        let candidate = solve::levenberg_marquardt(&chain, p, &free, MIN_SECTION_POINTS);
        if solution.as_ref().is_none_or(|s| candidate.rss < s.rss) {
            solution = Some(candidate);
        }
    }
    let solution = solution.ok_or(FitError::Degenerate {
        reason: "no split of the points into sections has a circle fit",
    })?;
    let fit = summarise(
        &chain,
        &frame,
        &solution,
        &free,
        &options.fixed_breaks,
        &fixed,
    );
    if let Err(unordered) = order::check_order(&fit, points) {
        // the points, or this chain? a chain that doubles back over points one section
        // keeps in order is a poor local minimum, not unordered input
        let one = (k > 1)
            .then(|| fit_arcs_with(points, &ArcsOptions::new(1)))
            .and_then(Result::ok);
        return Err(match one {
            Some(one) if order::check_order(&one, points).is_ok() => FitError::NotConverged {
                what: "arc chain (it doubles back over points in order: a poor local \
                       minimum; try fewer sections)",
                iterations: fit.iterations,
                rms: fit.rms_residual,
            },
            _ => unordered,
        });
    }
    if fit.covariance.is_none() {
        return Err(FitError::Degenerate {
            reason: "the points do not determine every section to first order \
                     (the chain's Jacobian is rank-deficient)",
        });
    }
    Ok(fit)
}
