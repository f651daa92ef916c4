//! The geometric (orthogonal distance) fit: minimise `Σ δ_k²` over the curve parameters
//! by Levenberg–Marquardt (Chernov 2010, ch. 4), started from an algebraic fit.
//!
//! Parameters are `(κ, θ, s)`: signed curvature, tangent heading, and the offset of the
//! anchor `p = r + s·n(θ)` along the normal from a fixed reference point `r` on the
//! starting curve (see [`crate::Circle`] for `δ`). With `w = x − p`, `Q = √(1 + 2κF)`:
//!
//! ```text
//! ∂δ/∂κ = (|w|² − δ²) / 2Q,   ∂δ/∂θ = (w·t)(1 + sκ) / Q,   ∂δ/∂s = (1 − κ w·n) / Q
//! ```
//!
//! smooth through κ = 0, so near-straight points converge to a line rather than to a
//! huge unstable radius. Each iteration accumulates the 3×3 normal equations directly:
//! nothing is allocated. The covariance of `(κ, θ, s)` is `σ²(JᵀJ)⁻¹`, `σ² = RSS/(N − 3)`.

use nalgebra::{Matrix3, Point2, Vector2, Vector3};

use crate::circle::signed_distance;
use crate::frame::Frame;
use crate::{Circle, FitError};

const MAX_ITERATIONS: usize = 200;

/// `JᵀJ` accumulated row by row through its six distinct entries (the full 3×3 outer
/// product per point costs half the fit).
#[derive(Default)]
struct Gram {
    xx: f64,
    xy: f64,
    xz: f64,
    yy: f64,
    yz: f64,
    zz: f64,
}

impl Gram {
    #[inline]
    fn add(&mut self, r: &Vector3<f64>) {
        self.xx += r.x * r.x;
        self.xy += r.x * r.y;
        self.xz += r.x * r.z;
        self.yy += r.y * r.y;
        self.yz += r.y * r.z;
        self.zz += r.z * r.z;
    }

    fn matrix(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.xx, self.xy, self.xz, //
            self.xy, self.yy, self.yz, //
            self.xz, self.yz, self.zz,
        )
    }
}

/// Normal equations `JᵀJ`, `Jᵀδ` and `Σδ²` of the points (local frame) at `(κ, θ, s)`.
fn normal_equations(
    points: &[Point2<f64>],
    frame: &Frame,
    reference: &Point2<f64>,
    p: &Vector3<f64>,
) -> (Matrix3<f64>, Vector3<f64>, f64) {
    let (k, theta, s) = (p.x, p.y, p.z);
    let t = Vector2::new(theta.cos(), theta.sin());
    let n = Vector2::new(-t.y, t.x);
    let anchor = reference + s * n;
    let mut jtj = Gram::default();
    let mut jtr = Vector3::zeros();
    let mut rss = 0.0;
    for x in points {
        let w = frame.local(x) - anchor;
        let (row, delta) = jacobian_row(k, s, &w, &t, &n);
        jtj.add(&row);
        jtr += row * delta;
        rss += delta * delta;
    }
    (jtj.matrix(), jtr, rss)
}

/// `(∂δ/∂(κ, θ, s), δ)` for one point.
fn jacobian_row(
    k: f64,
    s: f64,
    w: &Vector2<f64>,
    t: &Vector2<f64>,
    n: &Vector2<f64>,
) -> (Vector3<f64>, f64) {
    // δ = 2F/(1 + q) with q = √(1 + 2κF) (as `signed_distance`), sharing the root.
    let w2 = w.norm_squared();
    let wn = n.dot(w);
    let f = 0.5 * k * w2 - wn;
    let root = (1.0 + 2.0 * k * f).max(0.0).sqrt();
    let q = root.max(1e-12);
    // One division for both 1/(1 + root) and 1/q.
    let inv = 1.0 / ((1.0 + root) * q);
    let delta = 2.0 * f * q * inv;
    let inv_q = (1.0 + root) * inv;
    let row = Vector3::new(
        0.5 * (w2 - delta * delta) * inv_q,
        w.dot(t) * (1.0 + s * k) * inv_q,
        (1.0 - k * wn) * inv_q,
    );
    (row, delta)
}

fn sum_squares(
    points: &[Point2<f64>],
    frame: &Frame,
    reference: &Point2<f64>,
    p: &Vector3<f64>,
) -> f64 {
    let t = Vector2::new(p.y.cos(), p.y.sin());
    let n = Vector2::new(-t.y, t.x);
    let anchor = reference + p.z * n;
    points
        .iter()
        .map(|x| signed_distance(p.x, &(frame.local(x) - anchor), &n).powi(2))
        .sum()
}

/// Refines `start` (local frame, anchored on the curve) by Levenberg–Marquardt.
/// Returns the refined local curve and the iterations used.
pub(crate) fn refine(
    points: &[Point2<f64>],
    frame: &Frame,
    start: &Circle,
) -> Result<(Circle, usize), FitError> {
    let reference = start.anchor;
    let mut p = Vector3::new(start.curvature, start.heading, 0.0);
    let mut lambda = 1e-3;
    let (mut jtj, mut jtr, mut rss) = normal_equations(points, frame, &reference, &p);
    let floor = 1e-30 * points.len() as f64;
    for iteration in 1..=MAX_ITERATIONS {
        if rss <= floor || jtr.amax() <= 1e-15 * (1.0 + rss.sqrt()) {
            return Ok((circle(&reference, &p), iteration - 1));
        }
        let mut improved = false;
        while lambda < 1e16 {
            let mut a = jtj;
            for i in 0..3 {
                a[(i, i)] += lambda * jtj[(i, i)].max(1e-12);
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&(-jtr))) else {
                lambda *= 10.0;
                continue;
            };
            // Converged when even the predicted reduction is negligible: an RSS change of
            // 1e-12 relative moves the parameters by ~1e-5 of their σ.
            if -jtr.dot(&step) <= 1e-12 * rss {
                return Ok((circle(&reference, &p), iteration));
            }
            let candidate = p + step;
            let rss_new = sum_squares(points, frame, &reference, &candidate);
            if rss_new.is_finite() && rss_new <= rss {
                let small =
                    step.amax() <= 1e-13 * (1.0 + candidate.amax()) || rss - rss_new <= 1e-12 * rss;
                p = candidate;
                lambda = (lambda * 0.1).max(1e-12);
                (jtj, jtr, rss) = normal_equations(points, frame, &reference, &p);
                improved = true;
                if small {
                    return Ok((circle(&reference, &p), iteration));
                }
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            // No step reduces the sum of squares: a (numerical) minimum.
            return Ok((circle(&reference, &p), iteration));
        }
    }
    Err(FitError::NotConverged {
        what: "geometric circle fit",
        iterations: MAX_ITERATIONS,
        rms: frame.scale * (rss / points.len() as f64).sqrt(),
    })
}

fn circle(reference: &Point2<f64>, p: &Vector3<f64>) -> Circle {
    let n = Vector2::new(-p.y.sin(), p.y.cos());
    Circle {
        anchor: reference + p.z * n,
        heading: p.y,
        curvature: p.x,
    }
}

/// Residual statistics of a local curve and the covariance of `(κ, θ, s)`, all in local
/// units (the caller's are out of range at extreme scales: σ_κ² at 1e-200 overflows), `s`
/// the normal offset at the curve's anchor.
pub(crate) struct Statistics {
    pub(crate) rms: f64,
    pub(crate) max: f64,
    /// `None` with fewer than 4 points or a singular `JᵀJ`.
    pub(crate) covariance: Option<Matrix3<f64>>,
}

/// One pass over the points: residuals and `σ²(JᵀJ)⁻¹`.
pub(crate) fn statistics(points: &[Point2<f64>], frame: &Frame, local: &Circle) -> Statistics {
    let (k, theta) = (local.curvature, local.heading);
    let t = Vector2::new(theta.cos(), theta.sin());
    let n = Vector2::new(-t.y, t.x);
    let mut gram = Gram::default();
    let (mut rss, mut max) = (0.0_f64, 0.0_f64);
    for x in points {
        let w = frame.local(x) - local.anchor;
        let (row, delta) = jacobian_row(k, 0.0, &w, &t, &n);
        gram.add(&row);
        rss += delta * delta;
        max = max.max(delta.abs());
    }
    let jtj = gram.matrix();
    let covariance = (points.len() > 3)
        .then(|| jtj.try_inverse())
        .flatten()
        .map(|inverse| inverse * (rss / (points.len() - 3) as f64))
        .filter(|cov| cov.iter().all(|v| v.is_finite()));
    Statistics {
        rms: (rss / points.len() as f64).sqrt(),
        max,
        covariance,
    }
}
