//! Fitting one circle (or line) to 2-D points: the method choice, the result and its
//! statistics (MODELS.md §4).
//!
//! Every method works in the conditioned local frame ([`crate::frame`]) and returns a
//! [`CircleFit`]: the curve, its curvature `κ = 2|A|/√(B² + C² − 4AD)` (computed without
//! passing through the radius, so near-straight points give κ ≈ 0), the RMS and largest
//! orthogonal residual, the angular span of the points, and standard deviations from
//! `σ²(JᵀJ)⁻¹` with the geometric Jacobian at the fitted curve, `σ² = RSS/(N − 3)`.
//! A curve whose curvature is below `1e-10` of the points' inverse spread is reported as
//! a straight line: curvature exactly 0 and no centre or radius.

use nalgebra::{Matrix2x3, Point2, Vector3};

use crate::algebraic::{self, Constraint, Moments};
use crate::frame::Frame;
use crate::geometric;
use crate::{Circle, FitError};

/// The fitting method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Method {
    /// Kåsa's linear least squares (biased toward small radii on short arcs).
    Kasa,
    /// Pratt's algebraic fit.
    Pratt,
    /// Taubin's algebraic fit.
    Taubin,
    /// Al-Sharadqah & Chernov's Hyper fit (no essential bias).
    Hyper,
    /// Orthogonal distance least squares by Levenberg–Marquardt from the Hyper fit.
    #[default]
    Geometric,
}

impl Method {
    /// Every method, in the order of the list above.
    pub const ALL: [Self; 5] = [
        Self::Kasa,
        Self::Pratt,
        Self::Taubin,
        Self::Hyper,
        Self::Geometric,
    ];

    /// The lower-case name (`kasa`, `pratt`, `taubin`, `hyper`, `geometric`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Kasa => "kasa",
            Self::Pratt => "pratt",
            Self::Taubin => "taubin",
            Self::Hyper => "hyper",
            Self::Geometric => "geometric",
        }
    }
}

/// Standard deviations of a fit (first-order, from `σ²(JᵀJ)⁻¹`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Uncertainty {
    /// Of the curvature.
    pub curvature: f64,
    /// Of the centre coordinates; `None` for a straight line.
    pub center: Option<[f64; 2]>,
    /// Of the radius; `None` for a straight line.
    pub radius: Option<f64>,
}

/// A fitted circle or line and its statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct CircleFit {
    /// The method used.
    pub method: Method,
    /// The fitted curve (anchored at the foot of the point nearest to it).
    pub curve: Circle,
    /// Unsigned curvature (0 for a line).
    pub curvature: f64,
    /// The centre; `None` for a straight line.
    pub center: Option<Point2<f64>>,
    /// The radius; `None` for a straight line.
    pub radius: Option<f64>,
    /// Number of points fitted.
    pub points: usize,
    /// RMS orthogonal residual.
    pub rms_residual: f64,
    /// Largest absolute orthogonal residual.
    pub max_residual: f64,
    /// Angle (rad) of the shortest arc of the circle holding every point's foot
    /// (0 for a line).
    pub angular_span: f64,
    /// Standard deviations; `None` with exactly 3 points (no redundancy) or when the
    /// points do not determine the curve to first order.
    pub std: Option<Uncertainty>,
    /// Levenberg–Marquardt iterations (0 for algebraic fits).
    pub iterations: usize,
}

impl CircleFit {
    /// Whether the fit is a straight line.
    pub fn is_line(&self) -> bool {
        self.center.is_none()
    }
}

/// Fits a circle (or line) to `points` by `method`.
///
/// ```
/// use geometry_fit::{fit_circle, Method};
/// use nalgebra::Point2;
/// // Gander, Golub & Strebel (1994), BIT 34: the geometric fit.
/// let points = [(1.0, 7.0), (2.0, 6.0), (5.0, 8.0), (7.0, 7.0), (9.0, 5.0), (3.0, 7.0)]
///     .map(|(x, y)| Point2::new(x, y));
/// let fit = fit_circle(&points, Method::Geometric).unwrap();
/// let c = fit.center.unwrap();
/// assert!((c.x - 4.7398).abs() < 1e-4 && (c.y - 2.9835).abs() < 1e-4);
/// assert!((fit.radius.unwrap() - 4.7142).abs() < 1e-4);
/// ```
pub fn fit_circle(points: &[Point2<f64>], method: Method) -> Result<CircleFit, FitError> {
    let frame = Frame::of(points, 3)?;
    let (local, iterations) = fit_local(points, &frame, method)?;
    let fit = summarise(points, &frame, &local, method, iterations);
    if fit.points > 3 && fit.std.is_none() {
        return Err(FitError::Degenerate {
            reason: "the points do not determine the curve to first order \
                     (the Jacobian is rank-deficient)",
        });
    }
    Ok(fit)
}

/// The fit in the local frame.
fn fit_local(
    points: &[Point2<f64>],
    frame: &Frame,
    method: Method,
) -> Result<(Circle, usize), FitError> {
    let moments = Moments::of(points, frame);
    let coefficients = match method {
        Method::Kasa => {
            Some(algebraic::kasa(&moments).ok_or(FitError::Collinear { method: "Kåsa" })?)
        }
        Method::Pratt => algebraic::constrained(&moments, Constraint::Pratt),
        Method::Taubin => algebraic::constrained(&moments, Constraint::Taubin),
        Method::Hyper | Method::Geometric => algebraic::constrained(&moments, Constraint::Hyper),
    }
    .ok_or(FitError::Degenerate {
        reason: "the algebraic fit has no real solution",
    })?;
    let start = anchored(points, frame, coefficients)?;
    if method == Method::Geometric {
        geometric::refine(points, frame, &start)
    } else {
        Ok((start, 0))
    }
}

/// The curve of algebraic `coefficients` (local frame), anchored at the foot of the first
/// point that is not at its centre.
fn anchored(
    points: &[Point2<f64>],
    frame: &Frame,
    coefficients: [f64; 4],
) -> Result<Circle, FitError> {
    points
        .iter()
        .find_map(|p| Circle::from_algebraic(coefficients, &frame.local(p)))
        .ok_or(FitError::Degenerate {
            reason: "the algebraic fit has no real solution",
        })
}

/// The result, in the caller's units, for the local curve `local`.
pub(crate) fn summarise(
    points: &[Point2<f64>],
    frame: &Frame,
    local: &Circle,
    method: Method,
    iterations: usize,
) -> CircleFit {
    let mut local = *local;
    if local.curvature.abs() < 1e-10 {
        local.curvature = 0.0;
    }
    let curve = Circle {
        anchor: frame.global(&local.anchor),
        heading: local.heading,
        curvature: local.curvature / frame.scale,
    };
    let stats = geometric::statistics(points, frame, &local);
    let center = curve.center();
    // σ in local units, then scaled: lengths × scale, curvature ÷ scale
    let std = stats.covariance.and_then(|cov| {
        let curvature = cov[(0, 0)].max(0.0).sqrt() / frame.scale;
        if curve.curvature == 0.0 {
            return Some(Uncertainty {
                curvature,
                center: None,
                radius: None,
            });
        }
        let k = local.curvature;
        let (t, n) = (local.tangent(), local.normal());
        // ∂(c, R)/∂(κ, θ, s) at s = 0: c = p + n/κ, R = 1/|κ|.
        let dc = Matrix2x3::from_columns(&[-n / (k * k), -t / k, n]);
        let dr = Vector3::new(-k.signum() / (k * k), 0.0, 0.0);
        let cov_c = dc * cov * dc.transpose();
        let var_r = (dr.transpose() * cov * dr).x;
        let length = |var: f64| var.max(0.0).sqrt() * frame.scale;
        let u = Uncertainty {
            curvature,
            center: Some([length(cov_c[(0, 0)]), length(cov_c[(1, 1)])]),
            radius: Some(length(var_r)),
        };
        let finite = u.radius.is_some_and(f64::is_finite)
            && u.center.is_some_and(|c| c.iter().all(|v| v.is_finite()));
        finite.then_some(u)
    });
    CircleFit {
        method,
        curve,
        curvature: curve.curvature.abs(),
        center,
        radius: curve.radius(),
        points: points.len(),
        rms_residual: stats.rms * frame.scale,
        max_residual: stats.max * frame.scale,
        angular_span: if center.is_some() {
            angular_span(points, &curve)
        } else {
            0.0
        },
        std,
        iterations,
    }
}

/// The angle of the shortest arc of `curve` holding every point's foot: the range of the
/// points' angles about the centre seen from the anchor when they lie within a half turn
/// of it, else `2π` minus the largest gap between the sorted angles.
fn angular_span(points: &[Point2<f64>], curve: &Circle) -> f64 {
    let (t, n, k) = (curve.tangent(), curve.normal(), curve.curvature);
    // The angle about the centre from the anchor to the foot of `p`, in (−π, π].
    let angle = |p: &Point2<f64>| {
        let w = p - curve.anchor;
        (k * w.dot(&t)).atan2(1.0 - k * w.dot(&n)) * k.signum()
    };
    // Extremes by a cheap pseudo-angle (monotone in the angle), then two true angles.
    let (mut lo, mut hi) = ((f64::INFINITY, 0), (f64::NEG_INFINITY, 0));
    for (i, p) in points.iter().enumerate() {
        let w = p - curve.anchor;
        let (y, x) = (k * w.dot(&t) * k.signum(), 1.0 - k * w.dot(&n));
        let q = y / (x.abs() + y.abs()).max(f64::MIN_POSITIVE);
        let pseudo = if x >= 0.0 { q } else { 2.0_f64.copysign(y) - q };
        if pseudo < lo.0 {
            lo = (pseudo, i);
        }
        if pseudo > hi.0 {
            hi = (pseudo, i);
        }
    }
    let range = angle(&points[hi.1]) - angle(&points[lo.1]);
    if range < std::f64::consts::PI {
        return range.max(0.0);
    }
    let mut angles: Vec<f64> = points.iter().map(angle).collect();
    angles.sort_by(f64::total_cmp);
    let (Some(&first), Some(&last)) = (angles.first(), angles.last()) else {
        return 0.0;
    };
    let wrap = first + std::f64::consts::TAU - last;
    let gap = angles.windows(2).map(|w| w[1] - w[0]).fold(wrap, f64::max);
    std::f64::consts::TAU - gap
}
