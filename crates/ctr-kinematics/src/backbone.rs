//! Backbone sampling: positions, tangents and twist-free (Bishop) frames at N points per
//! arc, written into a caller-owned buffer.
//!
//! Inside arc j, with twist-free start frame (R_j, p_j) and absolute bending direction
//! Φ_j, the in-plane basis in base coordinates is e₁ = R_j·Rz(Φ_j)·x (toward the centre
//! of curvature for κ > 0), e₂ = R_j·Rz(Φ_j)·y (the rotation axis) and e₃ = R_j·z. At arc
//! length σ into the arc, θ = κσ and
//!
//! ```text
//! p(σ) = p_j + ((1 − cos θ)/κ)·e₁ + (sin θ/κ)·e₃      t(σ) = cos θ·e₃ + sin θ·e₁
//! q(σ) = (cos θ/2 + sin θ/2·e₂) ⊗ q_j                 (Bishop frame as a unit quaternion)
//! ```
//!
//! Samples are equally spaced in σ, so (sin θ/2, cos θ/2) advance by one fixed plane
//! rotation per sample (a recurrence, one `sin_cos` per arc): 1 − cos θ = 2 sin²(θ/2) and
//! sin θ = 2 sin(θ/2) cos(θ/2) then give the position without cancellation. Arcs whose
//! whole bending angle is below 10⁻³ rad use the Taylor series of the offset instead, so
//! nothing is divided by a vanishing κ. The recurrence's rounding error grows like k·ε
//! over k samples (about 10⁻¹⁴ relative at 100 samples per arc).

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};

use crate::ArcChain;
use crate::arc::{SERIES_ANGLE, series_offset};
use crate::trig::sin_cos;

/// One backbone point with its twist-free frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackboneSample {
    /// Arc length from the base (m).
    pub s: f64,
    /// Position in the base frame (m).
    pub position: Point3<f64>,
    /// Unit tangent (the frame's z axis) in the base frame.
    pub tangent: Vector3<f64>,
    /// Twist-free (Bishop) frame orientation: its columns are the frame's x, y, z axes.
    pub rotation: UnitQuaternion<f64>,
}

impl BackboneSample {
    /// The twist-free frame as an isometry (rotation, then translation to the point).
    pub fn frame(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.position.coords), self.rotation)
    }
}

impl ArcChain {
    /// Samples the backbone into `out` (cleared first): the base point once, then
    /// `per_arc` equally spaced points in each arc, the last at the arc's end, so
    /// `out.len() == 1 + per_arc · self.len()`. `per_arc = 0` is treated as 1. `out` is
    /// grown once; nothing is allocated per sample, and a reused buffer is not
    /// reallocated at all.
    ///
    /// ```
    /// use ctr_kinematics::{Arc, ArcChain, Directions};
    /// let chain = ArcChain::new(&[Arc::new(10.0, 0.0, 0.1)], Directions::Relative).unwrap();
    /// let mut samples = Vec::new();
    /// chain.sample_into(4, &mut samples);
    /// assert_eq!(samples.len(), 5);
    /// let tip = samples[4].position;
    /// assert!((tip.x - 0.0459698).abs() < 1e-7 && (tip.z - 0.0841471).abs() < 1e-7);
    /// ```
    pub fn sample_into(&self, per_arc: usize, out: &mut Vec<BackboneSample>) {
        let per_arc = per_arc.max(1);
        out.clear();
        out.reserve(1 + per_arc * self.len());
        let base = self.bishop_start_frame(0);
        out.push(BackboneSample {
            s: 0.0,
            position: Point3::from(base.translation.vector),
            tangent: base.rotation * Vector3::z(),
            rotation: base.rotation,
        });
        for j in 0..self.len() {
            self.sample_arc(j, per_arc, out);
        }
    }

    /// The samples of [`Self::sample_into`] in a new vector.
    pub fn sample(&self, per_arc: usize) -> Vec<BackboneSample> {
        let mut out = Vec::new();
        self.sample_into(per_arc, &mut out);
        out
    }

    /// Appends the `per_arc` samples of arc `j` after its start.
    fn sample_arc(&self, j: usize, per_arc: usize, out: &mut Vec<BackboneSample>) {
        let arc = self.arcs()[j];
        let kappa = arc.curvature;
        let start = self.bishop_start_frame(j);
        let (s0, s1) = (self.arc_start(j), self.arc_start(j + 1));
        let q0 = start.rotation;
        let p0 = start.translation.vector;
        let (sin_phi, cos_phi) = sin_cos(self.absolute_direction(j));
        let e1 = q0 * Vector3::new(cos_phi, sin_phi, 0.0);
        let e2 = q0 * Vector3::new(-sin_phi, cos_phi, 0.0);
        let e3 = q0 * Vector3::z();
        // (0, e₂) ⊗ q_j, so that q(σ) = cos(θ/2)·q_j + sin(θ/2)·axis_q.
        let qj = *q0.quaternion();
        let axis_q = Quaternion::from_imag(e2) * qj;
        let step = arc.length / per_arc as f64;
        let (step_sin, step_cos) = sin_cos(0.5 * kappa * step);
        let series = (kappa * arc.length).abs() < SERIES_ANGLE;
        let inv_kappa = if series { 0.0 } else { 1.0 / kappa };
        let (mut half_sin, mut half_cos) = (0.0_f64, 1.0_f64);
        // `extend` over a range knows its length: no capacity check per sample.
        out.extend((1..=per_arc).map(|k| {
            (half_sin, half_cos) = (
                half_sin * step_cos + half_cos * step_sin,
                half_cos * step_cos - half_sin * step_sin,
            );
            let sigma = step * k as f64;
            let sin_theta = 2.0 * half_sin * half_cos;
            let one_minus_cos = 2.0 * half_sin * half_sin;
            let (px, pz) = if series {
                series_offset(kappa * sigma, sigma)
            } else {
                (one_minus_cos * inv_kappa, sin_theta * inv_kappa)
            };
            BackboneSample {
                s: if k == per_arc { s1 } else { s0 + sigma },
                position: Point3::from(p0 + e1 * px + e3 * pz),
                tangent: e3 * (1.0 - one_minus_cos) + e1 * sin_theta,
                rotation: UnitQuaternion::new_unchecked(qj * half_cos + axis_q * half_sin),
            }
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Arc, Directions};

    fn chain() -> ArcChain {
        let arcs = [
            Arc::new(0.0, 0.3, 0.02),
            Arc::new(25.0, 1.1, 0.05),
            Arc::new(3e-9, -2.0, 0.03),
            Arc::new(-40.0, 0.7, 0.2),
            Arc::new(12.0, 0.2, 0.0),
        ];
        ArcChain::new(&arcs, Directions::Relative).unwrap()
    }

    /// Every sample equals the direct evaluation `bishop_frame_at(s)`, which uses its own
    /// `sin_cos` per point instead of the recurrence.
    #[test]
    fn samples_match_direct_evaluation() {
        let chain = chain();
        let mut out = Vec::new();
        for per_arc in [1, 7, 100, 1000] {
            chain.sample_into(per_arc, &mut out);
            assert_eq!(out.len(), 1 + per_arc * chain.len());
            for sample in &out {
                let direct = chain.bishop_frame_at(sample.s);
                let dp = (sample.position.coords - direct.translation.vector).norm();
                assert!(dp < 1e-14 * per_arc as f64 + 1e-15, "position off by {dp}");
                let dq = sample.rotation.angle_to(&direct.rotation);
                assert!(dq < 1e-13 * per_arc as f64, "rotation off by {dq}");
                let dt = (sample.tangent - direct.rotation * Vector3::z()).norm();
                assert!(dt < 1e-13 * per_arc as f64, "tangent off by {dt}");
                assert!((sample.rotation.quaternion().norm() - 1.0).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn arc_ends_are_the_chain_frames() {
        let chain = chain();
        let samples = chain.sample(3);
        for j in 0..=chain.len() {
            let sample = &samples[3 * j];
            let frame = chain.bishop_start_frame(j);
            assert!((sample.frame().translation.vector - frame.translation.vector).norm() < 1e-15);
            assert!(sample.rotation.angle_to(&frame.rotation) < 1e-14);
            assert!((sample.s - chain.arc_start(j)).abs() < 1e-17);
        }
    }

    #[test]
    fn empty_chain_gives_the_base() {
        let chain = ArcChain::new(&[], Directions::Relative).unwrap();
        let samples = chain.sample(10);
        assert_eq!(samples.len(), 1);
        assert_eq!(samples[0].position, Point3::origin());
    }

    #[test]
    fn reused_buffer_is_not_reallocated() {
        let chain = chain();
        let mut out = Vec::new();
        chain.sample_into(100, &mut out);
        let (ptr, cap) = (out.as_ptr(), out.capacity());
        chain.sample_into(100, &mut out);
        chain.sample_into(50, &mut out);
        assert_eq!((out.as_ptr(), out.capacity()), (ptr, cap));
    }
}
