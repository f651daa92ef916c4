//! Piecewise constant-curvature curves: a tangent-continuous chain of K planar arcs fitted
//! to points ordered along it (a tube traced in an image: straight then curved, or two
//! curvatures).
//!
//! **Parameterisation** (2K + 1 numbers): the start heading θ₀, the offset `s₀` of the
//! start point `P₀ = q₀ + s₀·n(θ₀)` along the normal from the first data point `q₀` (so
//! `P₀` is the foot of `q₀`), the curvatures κ₁…κ_K and the lengths ℓ₁…ℓ_{K−1} of every
//! section but the last. Section j starts where section j − 1 ends,
//!
//! ```text
//! P_{j+1} = P_j + (sin κℓ / κ) t_j + ((1 − cos κℓ)/κ) n_j,    θ_{j+1} = θ_j + κ_j ℓ_j,
//! ```
//!
//! (exact through κ = 0); the first section extends backward and the last forward without
//! end, and the last one's reported length runs to the foot of the last point.
//!
//! **Fit**: every point is assigned to the section whose arc holds its foot (the nearest
//! one otherwise) and its residual is its signed orthogonal distance from that section's
//! circle ([`crate::Circle`]); Levenberg–Marquardt minimises the sum of squares over the
//! parameters, re-assigning the points at every step, on the conditioned local frame. The
//! Jacobian is by forward differences with the assignment held. Breakpoints start from a
//! dynamic-programming search over contiguous point ranges, each costed by the residual
//! sum of squares of its own Hyper circle fit.
//!
//! **Uncertainty**: `σ²(JᵀJ)⁻¹`, `σ² = RSS/(N − 2K − 1)`. **Number of sections**:
//! [`fit_arcs_auto`] minimises the Bayesian information criterion
//! `BIC = N ln(RSS/N) + (2K + 1) ln N`.

use nalgebra::{DMatrix, DVector, Point2, Vector2};

use crate::algebraic::{Constraint, Moments, constrained};
use crate::circle::chord;
use crate::frame::Frame;
use crate::{Circle, FitError};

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
    /// RMS orthogonal residual.
    pub rms_residual: f64,
    /// Largest absolute orthogonal residual.
    pub max_residual: f64,
    /// Bayesian information criterion of the fit.
    pub bic: f64,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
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
}

/// The chain geometry of a parameter vector: start, heading and curvature per section.
#[derive(Debug, Clone, Copy)]
struct Start {
    point: Point2<f64>,
    heading: f64,
    curvature: f64,
}

struct Problem<'a> {
    points: &'a [Point2<f64>],
    frame: Frame,
    q0: Point2<f64>,
    k: usize,
}

impl Problem<'_> {
    fn starts(&self, p: &DVector<f64>, out: &mut Vec<Start>) {
        out.clear();
        let theta = p[0];
        let n = Vector2::new(-theta.sin(), theta.cos());
        let mut start = Start {
            point: self.q0 + p[1] * n,
            heading: theta,
            curvature: p[2],
        };
        out.push(start);
        for j in 1..self.k {
            let (kappa, length) = (p[2 * j], p[2 * j + 1]);
            let (a, b) = chord(kappa, length);
            let t = Vector2::new(start.heading.cos(), start.heading.sin());
            let n = Vector2::new(-t.y, t.x);
            start = Start {
                point: start.point + a * t + b * n,
                heading: start.heading + kappa * length,
                curvature: p[2 * j + 2],
            };
            out.push(start);
        }
    }

    fn lengths_positive(&self, p: &DVector<f64>) -> bool {
        (1..self.k).all(|j| p[2 * j + 1] > 0.0)
    }

    /// Whether every section holds at least [`MIN_SECTION_POINTS`] assigned points: a
    /// section with fewer does not determine its curvature, and letting the fit shrink a
    /// section onto one point is a degenerate optimum, not an answer.
    fn sections_supported(&self, assignment: &[usize], counts: &mut [usize]) -> bool {
        counts.fill(0);
        for &j in assignment {
            counts[j] += 1;
        }
        counts.iter().all(|&c| c >= MIN_SECTION_POINTS)
    }

    /// Assigns every local point to a section.
    fn assign(&self, p: &DVector<f64>, starts: &[Start], assignment: &mut [usize]) {
        for (slot, x) in assignment.iter_mut().zip(self.points) {
            let x = self.frame.local(x);
            let mut best = (0, f64::INFINITY);
            for (j, s) in starts.iter().enumerate() {
                let c = circle(s);
                let u = c.arc_coordinate(&x);
                let length = if j + 1 < self.k {
                    p[2 * j + 3]
                } else {
                    f64::INFINITY
                };
                let below = if j == 0 { f64::NEG_INFINITY } else { 0.0 };
                let d = if u < below {
                    (x - c.point_at(0.0)).norm()
                } else if u > length {
                    (x - c.point_at(length)).norm()
                } else {
                    c.signed_distance(&x).abs()
                };
                if d < best.1 {
                    best = (j, d);
                }
            }
            *slot = best.0;
        }
    }

    fn residuals(&self, starts: &[Start], assignment: &[usize], out: &mut [f64]) -> f64 {
        let mut rss = 0.0;
        for ((r, x), &j) in out.iter_mut().zip(self.points).zip(assignment) {
            *r = circle(&starts[j]).signed_distance(&self.frame.local(x));
            rss += *r * *r;
        }
        rss
    }
}

fn circle(s: &Start) -> Circle {
    Circle {
        anchor: s.point,
        heading: s.heading,
        curvature: s.curvature,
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
/// ```
pub fn fit_arcs(points: &[Point2<f64>], sections: usize) -> Result<ArcsFit, FitError> {
    if sections == 0 {
        return Err(FitError::Degenerate {
            reason: "an arc chain needs at least one section",
        });
    }
    let needed = 3 * sections;
    let frame = Frame::of(points, needed.max(2 * sections + 2))?;
    let local: Vec<Point2<f64>> = points.iter().map(|p| frame.local(p)).collect();
    let problem = Problem {
        points,
        frame,
        q0: local[0],
        k: sections,
    };
    let mut p = initial(&problem, &local)?;
    let n = points.len();
    let m = 2 * sections + 1;
    let mut starts = Vec::with_capacity(sections);
    let mut trial_starts = Vec::with_capacity(sections);
    let mut assignment = vec![0; n];
    let mut trial_assignment = vec![0; n];
    let mut r = vec![0.0; n];
    let mut r_trial = vec![0.0; n];
    let mut jacobian = DMatrix::zeros(n, m);
    let mut counts = vec![0; sections];
    problem.starts(&p, &mut starts);
    problem.assign(&p, &starts, &mut assignment);
    let mut rss = problem.residuals(&starts, &assignment, &mut r);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    for iteration in 1..=300 {
        iterations = iteration;
        fd_jacobian(
            &problem,
            &p,
            &assignment,
            &r,
            &mut jacobian,
            &mut trial_starts,
            &mut r_trial,
        );
        let jtj = jacobian.transpose() * &jacobian;
        let jtr = jacobian.transpose() * DVector::from_column_slice(&r);
        if jtr.amax() <= 1e-14 * (1.0 + rss.sqrt()) {
            break;
        }
        let mut improved = false;
        while lambda < 1e12 {
            let mut a = jtj.clone();
            for i in 0..m {
                a[(i, i)] += lambda * jtj[(i, i)].max(1e-12);
            }
            let Some(cholesky) = a.cholesky() else {
                lambda *= 10.0;
                continue;
            };
            let step = cholesky.solve(&(-&jtr));
            // Negligible predicted reduction (1e-12 of the RSS): converged.
            if -jtr.dot(&step) <= 1e-12 * rss {
                lambda = f64::INFINITY;
                improved = true;
                break;
            }
            let candidate = &p + &step;
            if !problem.lengths_positive(&candidate) {
                lambda *= 10.0;
                continue;
            }
            problem.starts(&candidate, &mut trial_starts);
            problem.assign(&candidate, &trial_starts, &mut trial_assignment);
            if !problem.sections_supported(&trial_assignment, &mut counts) {
                lambda *= 10.0;
                continue;
            }
            let rss_new = problem.residuals(&trial_starts, &trial_assignment, &mut r_trial);
            if rss_new.is_finite() && rss_new < rss {
                let small =
                    rss - rss_new <= 1e-12 * rss || step.amax() <= 1e-12 * (1.0 + candidate.amax());
                p = candidate;
                std::mem::swap(&mut assignment, &mut trial_assignment);
                std::mem::swap(&mut starts, &mut trial_starts);
                std::mem::swap(&mut r, &mut r_trial);
                rss = rss_new;
                lambda = (lambda * 0.1).max(1e-12);
                improved = true;
                if small {
                    lambda = f64::INFINITY;
                }
                break;
            }
            lambda *= 10.0;
        }
        if !improved || lambda.is_infinite() {
            break;
        }
    }
    // Final Jacobian for the covariance.
    fd_jacobian(
        &problem,
        &p,
        &assignment,
        &r,
        &mut jacobian,
        &mut trial_starts,
        &mut r_trial,
    );
    let dof = n.saturating_sub(m);
    let cov = (dof > 0)
        .then(|| (jacobian.transpose() * &jacobian).try_inverse())
        .flatten()
        .map(|inv| inv * (rss / dof as f64));
    Ok(summarise(
        &problem,
        &p,
        &starts,
        &assignment,
        &r,
        cov.as_ref(),
        iterations,
    ))
}

/// Fits 1 to `max_sections` sections and keeps the fit of least BIC.
pub fn fit_arcs_auto(points: &[Point2<f64>], max_sections: usize) -> Result<ArcsFit, FitError> {
    let mut best: Option<ArcsFit> = None;
    let mut first_error = None;
    for k in 1..=max_sections.max(1) {
        if points.len() < (3 * k).max(2 * k + 2) {
            break;
        }
        match fit_arcs(points, k) {
            Ok(fit) => {
                if best.as_ref().is_none_or(|b| fit.bic < b.bic) {
                    best = Some(fit);
                }
            }
            Err(err) => {
                first_error.get_or_insert(err);
            }
        }
    }
    best.ok_or_else(|| {
        first_error.unwrap_or(FitError::TooFewPoints {
            found: points.len(),
            needed: 3,
        })
    })
}

fn fd_jacobian(
    problem: &Problem<'_>,
    p: &DVector<f64>,
    assignment: &[usize],
    r: &[f64],
    jacobian: &mut DMatrix<f64>,
    starts: &mut Vec<Start>,
    r_step: &mut [f64],
) {
    let mut q = p.clone();
    for k in 0..p.len() {
        let h = 1e-7 * (1.0 + p[k].abs());
        q[k] = p[k] + h;
        problem.starts(&q, starts);
        problem.residuals(starts, assignment, r_step);
        for i in 0..r.len() {
            jacobian[(i, k)] = (r_step[i] - r[i]) / h;
        }
        q[k] = p[k];
    }
}

/// Starting parameters from the best split of the points into contiguous ranges.
fn initial(problem: &Problem<'_>, local: &[Point2<f64>]) -> Result<DVector<f64>, FitError> {
    let k = problem.k;
    let n = local.len();
    let ranges = best_split(local, k).ok_or(FitError::Degenerate {
        reason: "no split of the points into sections has a circle fit",
    })?;
    // Oriented circles of each range, anchored at the range's first point.
    let mut circles = Vec::with_capacity(k);
    for &(a, b) in &ranges {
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
    let mut p = DVector::zeros(2 * k + 1);
    let first = &circles[0];
    p[0] = first.heading;
    p[1] = (first.anchor - local[0]).dot(&first.normal());
    p[2] = first.curvature;
    let mut start = first.anchor;
    for j in 1..k {
        let (_, b) = ranges[j - 1];
        let joint = Point2::from(0.5 * (local[b - 1].coords + local[b.min(n - 1)].coords));
        let own = &circles[j - 1];
        let c = Circle {
            anchor: start,
            heading: own.heading + own.curvature * own.arc_coordinate(&start),
            curvature: own.curvature,
        };
        let length = c.arc_coordinate(&joint).max(1e-3);
        p[2 * j + 1] = length;
        p[2 * j + 2] = circles[j].curvature;
        start = c.point_at(length);
    }
    Ok(p)
}

/// The Hyper circle of `points`, anchored at the foot of `reference`.
fn range_circle(points: &[Point2<f64>], reference: &Point2<f64>) -> Option<Circle> {
    let frame = Frame::of(points, 3).ok()?;
    let coefficients = constrained(&Moments::of(points, &frame), Constraint::Hyper)?;
    let local = Circle::from_algebraic(coefficients, &frame.local(reference))?;
    Some(Circle {
        anchor: frame.global(&local.anchor),
        heading: local.heading,
        curvature: local.curvature / frame.scale,
    })
}

fn range_cost(points: &[Point2<f64>]) -> f64 {
    range_circle(points, &points[0]).map_or(f64::INFINITY, |c| {
        points.iter().map(|p| c.signed_distance(p).powi(2)).sum()
    })
}

/// The split of `points` into `k` contiguous ranges that minimises the sum of their
/// circle-fit residuals (dynamic programming, O(k N²) range fits). Each range holds at
/// least N/(4k) points (and never fewer than 3): three points fit a circle exactly, so
/// without that floor the search would split off a zero-cost sliver at one end instead of
/// finding the real breakpoint; the fit then moves the breakpoints freely.
fn best_split(points: &[Point2<f64>], k: usize) -> Option<Vec<(usize, usize)>> {
    let n = points.len();
    if n < MIN_SECTION_POINTS * k {
        return None;
    }
    let min = (n / (4 * k)).max(MIN_SECTION_POINTS);
    let min = if n < min * k { MIN_SECTION_POINTS } else { min };
    if k == 1 {
        return Some(vec![(0, n)]);
    }
    let mut cost = vec![f64::INFINITY; n * (n + 1)];
    for a in 0..n {
        for b in a + min..=n {
            cost[a * (n + 1) + b] = range_cost(&points[a..b]);
        }
    }
    // best[j][b]: least cost of j ranges covering points[..b]; from[j][b]: the last start.
    let mut best = vec![vec![f64::INFINITY; n + 1]; k + 1];
    let mut from = vec![vec![0usize; n + 1]; k + 1];
    best[0][0] = 0.0;
    for j in 1..=k {
        for b in min * j..=n {
            for a in min * (j - 1)..=b - min {
                let c = best[j - 1][a] + cost[a * (n + 1) + b];
                if c < best[j][b] {
                    best[j][b] = c;
                    from[j][b] = a;
                }
            }
        }
    }
    if !best[k][n].is_finite() {
        return None;
    }
    let mut ranges = vec![(0, 0); k];
    let mut b = n;
    for j in (1..=k).rev() {
        let a = from[j][b];
        ranges[j - 1] = (a, b);
        b = a;
    }
    Some(ranges)
}

fn summarise(
    problem: &Problem<'_>,
    p: &DVector<f64>,
    starts: &[Start],
    assignment: &[usize],
    r: &[f64],
    cov: Option<&DMatrix<f64>>,
    iterations: usize,
) -> ArcsFit {
    let (frame, k, n) = (&problem.frame, problem.k, problem.points.len());
    let scale = frame.scale;
    let last_local = frame.local(&problem.points[n - 1]);
    let sections = (0..k)
        .map(|j| {
            let s = &starts[j];
            let length = if j + 1 < k {
                p[2 * j + 3]
            } else {
                circle(s).arc_coordinate(&last_local).max(0.0)
            };
            let rows: Vec<usize> = (0..n).filter(|&i| assignment[i] == j).collect();
            let std = cov
                .map(|c| c[(2 * j + 2, 2 * j + 2)])
                .filter(|v| v.is_finite() && *v >= 0.0)
                .map(|v| v.sqrt() / scale);
            ArcSection {
                curvature: s.curvature / scale,
                curvature_std: std,
                length: length * scale,
                start: frame.global(&s.point),
                heading: s.heading,
                first: rows.first().copied().unwrap_or(0),
                last: rows.last().copied().unwrap_or(0),
            }
        })
        .collect();
    let rss_local: f64 = r.iter().map(|v| v * v).sum();
    let rss = rss_local * scale * scale;
    let max = r.iter().fold(0.0_f64, |m, v| m.max(v.abs())) * scale;
    let nf = n as f64;
    // On the local residuals: the same constant shift N ln(scale²) for every K.
    let bic = nf * (rss_local / nf).max(1e-300).ln() + (2 * k + 1) as f64 * nf.ln();
    ArcsFit {
        sections,
        points: n,
        rms_residual: (rss / nf).sqrt(),
        max_residual: max,
        bic,
        iterations,
    }
}
