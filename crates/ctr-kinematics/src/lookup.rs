//! Arc length ↔ point. From arc length to point and frame: [`ArcChain::point_at`],
//! [`ArcChain::tangent_at`], [`ArcChain::bishop_frame_at`], [`ArcChain::frame_at`].
//! From a point to the nearest arc length: [`ArcChain::project`].
//!
//! Projection onto one arc: with the arc's start p_j and in-plane basis e₁ (toward the
//! centre for κ > 0), e₃ (start tangent), write the point as u = (q − p_j)·e₁,
//! w = (q − p_j)·e₃. The foot of the perpendicular on the arc's full circle satisfies
//! (q − p(σ))·t(σ) = 0, i.e. tan κσ = κw / (1 − κu), so
//!
//! ```text
//! σ = atan2(κw, 1 − κu) / κ = (w / (1 − κu)) · atan(r)/r,   r = κw / (1 − κu)
//! ```
//!
//! The second form (used while 1 − κu > 0) has the finite limit σ = w at κ = 0, so the
//! projection is exact for straight and nearly straight arcs. The squared distance to the
//! circle is unimodal in the angle, so if σ (taken modulo the circle's period 2π/|κ|)
//! falls outside [0, ℓ] the nearest point of the arc is one of its ends.

use nalgebra::{Point3, Vector3};

use crate::ArcChain;

/// The point of a chain nearest to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Arc length of the nearest backbone point (m).
    pub s: f64,
    /// The nearest backbone point (base frame, m).
    pub point: Point3<f64>,
    /// Distance from the query point to it (m).
    pub distance: f64,
}

/// atan(r)/r, continuous at r = 0.
fn atan_ratio(r: f64) -> f64 {
    if r.abs() < 1e-4 {
        let r2 = r * r;
        1.0 - r2 / 3.0 + r2 * r2 / 5.0
    } else {
        r.atan() / r
    }
}

impl ArcChain {
    /// The arc length whose backbone point is nearest to `point`; on ties, the smallest
    /// such arc length. `None` for an empty chain or a non-finite point.
    ///
    /// ```
    /// use ctr_kinematics::{Arc, ArcChain, Directions};
    /// use nalgebra::Point3;
    /// let chain = ArcChain::new(&[Arc::new(0.0, 0.0, 0.1)], Directions::Relative).unwrap();
    /// let near = chain.project(&Point3::new(0.01, 0.0, 0.04)).unwrap();
    /// assert!((near.s - 0.04).abs() < 1e-15 && (near.distance - 0.01).abs() < 1e-15);
    /// ```
    pub fn project(&self, point: &Point3<f64>) -> Option<Projection> {
        if self.is_empty() || !point.coords.iter().all(|c| c.is_finite()) {
            return None;
        }
        let mut best: Option<Projection> = None;
        for j in 0..self.len() {
            let s = self.arc_start(j) + self.project_on_arc(j, point);
            let on_curve = self.point_at(s);
            let candidate = Projection {
                s,
                point: on_curve,
                distance: (point - on_curve).norm(),
            };
            if best.is_none_or(|b| candidate.distance < b.distance) {
                best = Some(candidate);
            }
        }
        best
    }

    /// Arc length into arc `j` of the point of that arc nearest to `point`.
    fn project_on_arc(&self, j: usize, point: &Point3<f64>) -> f64 {
        let arc = self.arcs()[j];
        let (kappa, length) = (arc.curvature, arc.length);
        let start = self.bishop_start_frame(j);
        let (sin_phi, cos_phi) = self.absolute_direction(j).sin_cos();
        let d = point.coords - start.translation.vector;
        let u = d.dot(&(start.rotation * Vector3::new(cos_phi, sin_phi, 0.0)));
        let w = d.dot(&(start.rotation * Vector3::z()));
        let (y, x) = (kappa * w, 1.0 - kappa * u);
        let sigma = if x > 0.0 {
            w / x * atan_ratio(y / x)
        } else {
            // Here |κu| ≥ 1, so κ ≠ 0.
            y.atan2(x) / kappa
        };
        // σ ∈ [−π/|κ|, π/|κ|]; bring it into one period [0, 2π/|κ|).
        let sigma = if sigma < 0.0 {
            sigma + std::f64::consts::TAU / kappa.abs()
        } else {
            sigma
        };
        if sigma <= length {
            return sigma;
        }
        let to_start = (point - self.point_at(self.arc_start(j))).norm();
        let to_end = (point - self.point_at(self.arc_start(j + 1))).norm();
        if to_end < to_start { length } else { 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Arc, Directions};

    /// Points on the normal plane at a known arc length, closer than the radius of
    /// curvature, project back to that arc length on a single arc of less than half a turn.
    #[test]
    fn normal_offsets_project_back() {
        for kappa in [0.0, 1e-12, -3e-9, 1e-4, 5.0, -30.0] {
            let chain = ArcChain::new(&[Arc::new(kappa, 0.4, 0.1)], Directions::Relative).unwrap();
            for k in 0..=20 {
                let s = 0.1 * k as f64 / 20.0;
                let frame = chain.bishop_frame_at(s);
                for angle in [0.0, 1.0, 2.5, 4.0] {
                    let normal =
                        frame.rotation * Vector3::new(f64::cos(angle), f64::sin(angle), 0.0);
                    let q = chain.point_at(s) + 0.01 * normal;
                    let found = chain.project(&q).unwrap();
                    assert!(
                        (found.s - s).abs() < 1e-12,
                        "κ {kappa}: {} for {s}",
                        found.s
                    );
                    assert!((found.distance - 0.01).abs() < 1e-12);
                }
            }
        }
    }

    /// Beyond either end, the nearest point is that end.
    #[test]
    fn points_beyond_the_ends_project_to_the_ends() {
        let chain = ArcChain::new(&[Arc::new(10.0, 0.0, 0.1)], Directions::Relative).unwrap();
        let before = chain.project(&Point3::new(0.0, 0.0, -0.05)).unwrap();
        assert!(before.s.abs() < 1e-15);
        let tip = chain.bishop_tip();
        let after = chain.project(&(tip * Point3::new(0.0, 0.0, 0.05))).unwrap();
        assert!((after.s - 0.1).abs() < 1e-15);
    }

    /// Against brute force on a chain that curls: never farther than the best of a fine
    /// sampling, and within its resolution of it.
    #[test]
    fn no_worse_than_dense_sampling() {
        let arcs = [
            Arc::new(0.0, 0.0, 0.03),
            Arc::new(40.0, 0.5, 0.15),
            Arc::new(1e-9, 1.0, 0.02),
            Arc::new(-25.0, 2.0, 0.1),
        ];
        let chain = ArcChain::new(&arcs, Directions::Relative).unwrap();
        let dense = chain.sample(20_000);
        let mut rng = microkin_rng::SplitMix64::new(1);
        let mut next = || rng.next_f64() - 0.5;
        for _ in 0..200 {
            let q = Point3::new(0.2 * next(), 0.2 * next(), 0.1 + 0.2 * next());
            let found = chain.project(&q).unwrap();
            let brute = dense
                .iter()
                .map(|p| (q - p.position).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                found.distance <= brute + 1e-12,
                "{} > {brute}",
                found.distance
            );
            assert!(brute - found.distance < 1e-7);
            assert!((chain.point_at(found.s) - found.point).norm() < 1e-15);
        }
    }

    #[test]
    fn empty_chain_and_non_finite_points() {
        let empty = ArcChain::new(&[], Directions::Relative).unwrap();
        assert!(empty.project(&Point3::origin()).is_none());
        let chain = ArcChain::new(&[Arc::new(1.0, 0.0, 1.0)], Directions::Relative).unwrap();
        assert!(chain.project(&Point3::new(f64::NAN, 0.0, 0.0)).is_none());
    }
}
