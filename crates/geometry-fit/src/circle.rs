//! A circle or straight line in the plane, parameterised smoothly through zero curvature.
//!
//! The curve passes through the *anchor* point `p` with unit tangent `t = (cos θ, sin θ)`
//! at heading θ and signed curvature κ (κ > 0 turns counter-clockwise; κ = 0 is the
//! straight line). With the left normal `n = (−sin θ, cos θ)`, `w = x − p` and
//! `F = κ|w|²/2 − n·w`, the signed orthogonal distance of a point `x` is
//!
//! ```text
//! δ(x) = 2F / (1 + √(1 + 2κF))        (negative on the left, the centre's side)
//! ```
//!
//! which equals `|x − c| − R` for κ > 0 (centre `c = p + n/κ`, `R = 1/|κ|`) and `−n·w` for
//! κ = 0, with no division by κ (Karimäki, NIM A 305, 1991; Chernov 2010, §8).

use nalgebra::{Point2, Vector2};

/// A circle or line through `anchor` with tangent heading `heading` (rad) and signed
/// `curvature` (1/length unit, positive counter-clockwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// A point on the curve.
    pub anchor: Point2<f64>,
    /// Direction of the tangent at the anchor (rad).
    pub heading: f64,
    /// Signed curvature: positive when the curve turns counter-clockwise.
    pub curvature: f64,
}

impl Circle {
    /// The circle with `center` and `radius` (> 0), traversed counter-clockwise, anchored
    /// at the point of angle `at` (rad) about the centre.
    pub fn from_center_radius(center: Point2<f64>, radius: f64, at: f64) -> Self {
        let radial = Vector2::new(at.cos(), at.sin());
        Self {
            anchor: center + radius * radial,
            heading: at + std::f64::consts::FRAC_PI_2,
            curvature: 1.0 / radius,
        }
    }

    /// The unit tangent at the anchor.
    pub fn tangent(&self) -> Vector2<f64> {
        Vector2::new(self.heading.cos(), self.heading.sin())
    }

    /// The unit left normal at the anchor (toward the centre when κ > 0).
    pub fn normal(&self) -> Vector2<f64> {
        Vector2::new(-self.heading.sin(), self.heading.cos())
    }

    /// The centre, or `None` for a straight line.
    pub fn center(&self) -> Option<Point2<f64>> {
        (self.curvature != 0.0).then(|| self.anchor + self.normal() / self.curvature)
    }

    /// The radius, or `None` for a straight line.
    pub fn radius(&self) -> Option<f64> {
        (self.curvature != 0.0).then(|| 1.0 / self.curvature.abs())
    }

    /// Signed orthogonal distance of `x` from the curve (negative on the left side).
    pub fn signed_distance(&self, x: &Point2<f64>) -> f64 {
        signed_distance(self.curvature, &(x - self.anchor), &self.normal())
    }

    /// The point at arc length `s` from the anchor along the tangent direction.
    pub fn point_at(&self, s: f64) -> Point2<f64> {
        let (along, across) = chord(self.curvature, s);
        self.anchor + along * self.tangent() + across * self.normal()
    }

    /// Arc-length coordinate of the foot of `x` on the curve, measured from the anchor
    /// within half a turn.
    pub fn arc_coordinate(&self, x: &Point2<f64>) -> f64 {
        let w = x - self.anchor;
        let k = self.curvature;
        let (a, b) = (w.dot(&self.tangent()), w.dot(&self.normal()));
        if k == 0.0 {
            a
        } else {
            (k * a).atan2(1.0 - k * b) / k
        }
    }

    /// The algebraic coefficients `(A, B, C, D)` of `A(x² + y²) + Bx + Cy + D = 0`,
    /// normalised so that `B² + C² − 4AD = 1`.
    pub fn algebraic(&self) -> [f64; 4] {
        let (k, p, n) = (self.curvature, self.anchor.coords, self.normal());
        let g = -(k * p + n);
        [0.5 * k, g.x, g.y, 0.5 * k * p.norm_squared() + n.dot(&p)]
    }

    /// The curve of the algebraic equation `A(x² + y²) + Bx + Cy + D = 0`, anchored at the
    /// foot of `reference`. `None` when the coefficients describe no real curve or the
    /// reference is the centre.
    pub fn from_algebraic(coefficients: [f64; 4], reference: &Point2<f64>) -> Option<Self> {
        let [a, b, c, d] = coefficients;
        let r = reference.coords;
        // Shift the origin to the reference point.
        let (b, c, d) = (
            b + 2.0 * a * r.x,
            c + 2.0 * a * r.y,
            a * r.norm_squared() + b * r.x + c * r.y + d,
        );
        let q2 = b * b + c * c - 4.0 * a * d;
        if q2.is_nan() || q2 <= 0.0 || !q2.is_finite() {
            return None;
        }
        let q = q2.sqrt();
        let (a, b, c, d) = (a / q, b / q, c / q, d / q);
        let p = b.hypot(c);
        if p.is_nan() || p <= 0.0 {
            return None;
        }
        let n = Vector2::new(-b / p, -c / p);
        let s = 2.0 * d / (1.0 + p);
        Some(Self {
            anchor: reference + s * n,
            heading: (-n.x).atan2(n.y),
            curvature: 2.0 * a,
        })
    }
}

/// `δ = 2F/(1 + √(1 + 2κF))`, `F = κ|w|²/2 − n·w`.
pub(crate) fn signed_distance(k: f64, w: &Vector2<f64>, n: &Vector2<f64>) -> f64 {
    let f = 0.5 * k * w.norm_squared() - n.dot(w);
    2.0 * f / (1.0 + (1.0 + 2.0 * k * f).max(0.0).sqrt())
}

/// Displacement along the start tangent and the start normal after arc length `s` at
/// curvature `k`: `(sin κs / κ, (1 − cos κs)/κ)`, exact at κ = 0.
pub(crate) fn chord(k: f64, s: f64) -> (f64, f64) {
    let phi = k * s;
    if phi.abs() < 1e-4 {
        let p2 = phi * phi;
        (
            s * (1.0 - p2 / 6.0 * (1.0 - p2 / 20.0)),
            s * phi * 0.5 * (1.0 - p2 / 12.0),
        )
    } else {
        (phi.sin() / k, 2.0 * (0.5 * phi).sin().powi(2) / k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_matches_centre_radius_form() {
        let c = Circle::from_center_radius(Point2::new(1.0, -2.0), 3.0, 0.7);
        for x in [
            Point2::new(5.0, 1.0),
            Point2::new(1.5, -2.2),
            Point2::new(-9.0, 4.0),
        ] {
            let expected = (x - Point2::new(1.0, -2.0)).norm() - 3.0;
            assert!((c.signed_distance(&x) - expected).abs() < 1e-12);
        }
    }

    #[test]
    fn algebraic_round_trip_and_sign_flip() {
        let c = Circle::from_center_radius(Point2::new(1.0, -2.0), 3.0, 0.7);
        let alg = c.algebraic();
        let r = Point2::new(4.0, 4.0);
        for coefficients in [alg, alg.map(|v| -2.5 * v)] {
            let back = Circle::from_algebraic(coefficients, &r).unwrap();
            let centre = back.center().unwrap();
            assert!((centre - Point2::new(1.0, -2.0)).norm() < 1e-12);
            assert!((back.radius().unwrap() - 3.0).abs() < 1e-12);
            assert!(back.signed_distance(&back.anchor).abs() < 1e-12);
        }
    }

    #[test]
    fn point_at_stays_on_curve() {
        for k in [0.0, 1e-7, 0.3, -2.0] {
            let c = Circle {
                anchor: Point2::new(0.5, 1.0),
                heading: 0.4,
                curvature: k,
            };
            for s in [-1.0, 0.3, 1.2] {
                let p = c.point_at(s);
                assert!(c.signed_distance(&p).abs() < 1e-12, "k {k} s {s}");
                assert!((c.arc_coordinate(&p) - s).abs() < 1e-9, "k {k} s {s}");
            }
        }
    }
}
