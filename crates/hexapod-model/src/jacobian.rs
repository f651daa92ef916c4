//! The inverse kinematic Jacobian (docs/models.md §5): q̇ = J·[v; ω] with row
//! J_i = [u_iᵀ, ((R·B_i) × u_i)ᵀ], u_i the unit leg vector, v the platform-origin velocity
//! and ω the angular velocity, both in the base frame. With the strut-twist term
//! (docs/models.md §6b) the rows are those of the full reading, [`crate::LegState::pose_row`].
//!
//! Its columns mix units (length/length for v, length/radian for ω). The conditioning
//! measures therefore use the scaled matrix J·diag(1, 1, 1, 1/r, 1/r, 1/r), r the
//! platform radius ([`Geometry::platform_radius`]): a rotation rate is expressed as the
//! tangential speed r·ω it gives at the platform joints. `determinant` is that of the
//! unscaled J.

use nalgebra::{Isometry3, Matrix6};

use crate::frames::Frame;
use crate::geometry::Geometry;

/// The Jacobian at a pose and its conditioning.
#[derive(Debug, Clone, PartialEq)]
pub struct JacobianReport {
    /// The 6×6 inverse Jacobian (unscaled).
    pub jacobian: Matrix6<f64>,
    /// Condition number σ_max/σ_min of the scaled Jacobian (∞ at a singularity).
    pub condition_number: f64,
    /// Determinant of the unscaled Jacobian.
    pub determinant: f64,
    /// Smallest singular value of the scaled Jacobian.
    pub smallest_singular_value: f64,
    /// Largest singular value of the scaled Jacobian.
    pub largest_singular_value: f64,
    /// The characteristic length r used for the scaling.
    pub characteristic_length: f64,
}

impl Geometry {
    /// The inverse Jacobian J = ∂q/∂[v; ω] at `pose` (rows [u_iᵀ, ((R·B_i) × u_i)ᵀ]
    /// without twist).
    #[inline]
    pub fn jacobian(&self, pose: &Isometry3<f64>) -> Matrix6<f64> {
        let r = pose.rotation.to_rotation_matrix().into_inner();
        let t = pose.translation.vector;
        let mut j = Matrix6::zeros();
        for i in 0..6 {
            j.set_row(i, &self.leg(i).state(&r, &t).pose_row());
        }
        j
    }

    /// The Jacobian with its condition number, determinant and singular values.
    pub fn jacobian_report(&self, pose: &Isometry3<f64>) -> JacobianReport {
        let jacobian = self.jacobian(pose);
        let r = self.platform_radius().max(1e-300);
        let mut scaled = jacobian;
        for c in 3..6 {
            scaled.column_mut(c).scale_mut(1.0 / r);
        }
        let sv = scaled.singular_values();
        let max = sv.max();
        let min = sv.min();
        JacobianReport {
            jacobian,
            condition_number: if min > 0.0 { max / min } else { f64::INFINITY },
            determinant: jacobian.determinant(),
            smallest_singular_value: min,
            largest_singular_value: max,
            characteristic_length: r,
        }
    }

    /// The report of `hexapod jacobian --frame`: in [`Frame::Base`], [`Geometry::jacobian_report`];
    /// in [`Frame::User`], the Jacobian with respect to the pivot's twist in user axes
    /// ([`Geometry::pivot_jacobian`]) and its determinant, with the conditioning of the
    /// platform-origin Jacobian (equal only for a pivot at the platform origin, so the
    /// matrix and determinant are what change).
    pub fn frame_jacobian_report(&self, frame: Frame, platform: &Isometry3<f64>) -> JacobianReport {
        let mut r = self.jacobian_report(platform);
        if frame == Frame::User {
            r.jacobian = self.pivot_jacobian(Frame::User, platform);
            r.determinant = r.jacobian.determinant();
        }
        r
    }
}
