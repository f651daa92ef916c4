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
//!
//! A leg of zero length has no direction (and a strut parallel to a joint axis no twist
//! spin): its row is undefined there, and every computation that needs the Jacobian stops
//! with [`ModelError::Undefined`] naming the leg rather than carry NaN on. Singular values
//! come from an SVD capped at [`SVD_MAX_ITERATIONS`] sweeps.

use nalgebra::{Isometry3, Matrix6, Vector6};

use crate::error::ModelError;
use crate::frames::Frame;
use crate::geometry::Geometry;

/// Iteration cap of every singular value decomposition of the crate (nalgebra's implicit
/// QR sweeps; a finite 6×6 matrix converges in a few dozen).
pub const SVD_MAX_ITERATIONS: usize = 10_000;

/// The singular values of `m`, or the failure saying why there are none (`what` names the
/// matrix): a non-finite entry, or an SVD that did not converge in [`SVD_MAX_ITERATIONS`].
pub fn singular_values(what: &str, m: &Matrix6<f64>) -> Result<Vector6<f64>, ModelError> {
    if !m.iter().all(|v| v.is_finite()) {
        return Err(ModelError::Undefined {
            what: what.to_owned(),
            reason: "it has a non-finite entry".to_owned(),
        });
    }
    m.try_svd(false, false, f64::EPSILON, SVD_MAX_ITERATIONS)
        .map(|svd| svd.singular_values)
        .ok_or_else(|| ModelError::Undefined {
            what: what.to_owned(),
            reason: format!(
                "its singular value decomposition did not converge in {SVD_MAX_ITERATIONS} iterations"
            ),
        })
}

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

    /// [`Geometry::jacobian`], or [`ModelError::Undefined`] naming the first leg whose row
    /// is not finite at `pose` (zero length, or a strut along a joint axis with a twist).
    pub fn checked_jacobian(&self, pose: &Isometry3<f64>) -> Result<Matrix6<f64>, ModelError> {
        let j = self.jacobian(pose);
        match (0..6).find(|&i| !j.row(i).iter().all(|v| v.is_finite())) {
            None => Ok(j),
            Some(i) => {
                let length = self.leg(i).length(pose);
                let why = if length > 0.0 && length.is_finite() {
                    format!(
                        "leg {} (length {length:.6e}) lies along one of its joint axes, where \
                         its strut spin is undefined",
                        i + 1
                    )
                } else {
                    format!(
                        "leg {} has zero length (its joints coincide), so it has no direction",
                        i + 1
                    )
                };
                Err(ModelError::Undefined {
                    what: "the inverse Jacobian".to_owned(),
                    reason: format!("{why}; choose a pose where every leg has a length"),
                })
            }
        }
    }

    /// The Jacobian with its condition number, determinant and singular values; an error
    /// where it is undefined ([`Geometry::checked_jacobian`]).
    pub fn jacobian_report(&self, pose: &Isometry3<f64>) -> Result<JacobianReport, ModelError> {
        let jacobian = self.checked_jacobian(pose)?;
        let r = self.platform_radius().max(1e-300);
        let mut scaled = jacobian;
        for c in 3..6 {
            scaled.column_mut(c).scale_mut(1.0 / r);
        }
        let sv = singular_values("the scaled inverse Jacobian", &scaled)?;
        let max = sv.max();
        let min = sv.min();
        Ok(JacobianReport {
            jacobian,
            condition_number: if min > 0.0 { max / min } else { f64::INFINITY },
            determinant: jacobian.determinant(),
            smallest_singular_value: min,
            largest_singular_value: max,
            characteristic_length: r,
        })
    }

    /// The report of `hexapod jacobian --frame`: in [`Frame::Base`], [`Geometry::jacobian_report`];
    /// in [`Frame::User`], the Jacobian with respect to the pivot's twist in user axes
    /// ([`Geometry::pivot_jacobian`]) and its determinant, with the conditioning of the
    /// platform-origin Jacobian (equal only for a pivot at the platform origin, so the
    /// matrix and determinant are what change).
    pub fn frame_jacobian_report(
        &self,
        frame: Frame,
        platform: &Isometry3<f64>,
    ) -> Result<JacobianReport, ModelError> {
        let mut r = self.jacobian_report(platform)?;
        if frame == Frame::User {
            r.jacobian = self.pivot_jacobian(Frame::User, platform);
            r.determinant = r.jacobian.determinant();
        }
        Ok(r)
    }
}
