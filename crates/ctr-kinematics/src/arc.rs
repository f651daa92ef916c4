//! One circular arc and its homogeneous transform (Webster & Jones 2010, eq. 3).
//!
//! Units: curvature κ in 1/m, bending direction φ in rad, length ℓ in m. The arc starts
//! at the origin of its start frame, tangent to +z, and bends in the plane spanned by
//! z and Rz(φ)·x.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::KinematicsError;
use crate::trig::sin_cos;

/// Bending angles |κℓ| below this use the Taylor series for the in-plane offset.
/// The first neglected term is (κℓ)⁶/5040 relative, below 1e-21 here.
pub(crate) const SERIES_ANGLE: f64 = 1e-3;

/// A circular arc of constant curvature.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arc {
    /// Curvature κ (1/m); 0 is a straight segment. A negative curvature bends toward −x
    /// of the bending plane, the same as |κ| at φ + π.
    pub curvature: f64,
    /// Bending direction φ (rad) in the x–y plane of the arc's start frame
    /// (relative chains) or of the twist-free frame (absolute chains).
    pub bending_direction: f64,
    /// Arc length ℓ (m), ≥ 0.
    pub length: f64,
}

impl Arc {
    /// An arc of curvature κ, bending direction φ and length ℓ.
    pub const fn new(curvature: f64, bending_direction: f64, length: f64) -> Self {
        Self {
            curvature,
            bending_direction,
            length,
        }
    }

    /// Checks that every field is finite, the length is non-negative and the bending
    /// angle κℓ does not overflow; `index` names the arc in the error.
    pub fn validate(&self, index: usize) -> Result<(), KinematicsError> {
        let check = |field, value: f64, ok: bool, expected| {
            if ok {
                Ok(())
            } else {
                Err(KinematicsError::InvalidArc {
                    index,
                    field,
                    value,
                    expected,
                })
            }
        };
        check(
            "curvature",
            self.curvature,
            self.curvature.is_finite(),
            "a finite number (1/m)",
        )?;
        check(
            "bending_direction",
            self.bending_direction,
            self.bending_direction.is_finite(),
            "a finite angle (rad)",
        )?;
        check(
            "length",
            self.length,
            self.length.is_finite() && self.length >= 0.0,
            "a finite length ≥ 0 (m)",
        )?;
        check(
            "curvature",
            self.curvature,
            self.angle().is_finite(),
            "a curvature whose bending angle curvature × length is finite",
        )
    }

    /// The bending angle κℓ (rad).
    pub fn angle(&self) -> f64 {
        self.curvature * self.length
    }

    /// The end frame in the start frame, with a *relative* bending direction:
    /// `[Rz(φ)·Ry(κℓ), Rz(φ)·p]`.
    pub fn transform(&self) -> Isometry3<f64> {
        relative_transform(self.curvature, self.bending_direction, self.length)
    }

    /// The end frame in the start frame in twist-free (Bishop) form:
    /// `[Rz(φ)·Ry(κℓ)·Rz(−φ), Rz(φ)·p]`.
    pub fn bishop_transform(&self) -> Isometry3<f64> {
        bishop_transform(self.curvature, self.bending_direction, self.length)
    }

    /// The twist-free frame at arc length `s` (0 ≤ s ≤ ℓ, not clamped) in the start frame.
    pub fn bishop_transform_at(&self, s: f64) -> Isometry3<f64> {
        bishop_transform(self.curvature, self.bending_direction, s)
    }
}

/// The point reached after arc length `s` on an arc of curvature `kappa` in its bending
/// plane: `(x, z) = ((1 − cos κs)/κ, sin κs / κ)`, by series when |κs| is small
/// (exactly `(0, s)` at κ = 0).
pub fn planar_offset(kappa: f64, s: f64) -> (f64, f64) {
    let (half_sin, half_cos) = sin_cos(0.5 * kappa * s);
    planar_offset_from_half_angle(kappa, s, half_sin, half_cos)
}

/// [`planar_offset`] given sin and cos of κs/2, so callers that need the rotation too
/// evaluate the trigonometry once.
#[inline]
fn planar_offset_from_half_angle(kappa: f64, s: f64, half_sin: f64, half_cos: f64) -> (f64, f64) {
    let theta = kappa * s;
    if theta.abs() < SERIES_ANGLE {
        series_offset(theta, s)
    } else {
        // 1 − cos θ = 2 sin²(θ/2) and sin θ = 2 sin(θ/2) cos(θ/2): no cancellation.
        (
            2.0 * half_sin * half_sin / kappa,
            2.0 * half_sin * half_cos / kappa,
        )
    }
}

/// The in-plane offset `((1 − cos θ)/κ, sin θ / κ)` for a small bending angle θ = κs,
/// by its Taylor series in θ (exact at θ = 0; relative error below θ⁶/5040).
#[inline]
pub(crate) fn series_offset(theta: f64, s: f64) -> (f64, f64) {
    let t2 = theta * theta;
    let x = 0.5 * theta * s * (1.0 - t2 / 12.0 * (1.0 - t2 / 30.0));
    let z = s * (1.0 - t2 / 6.0 * (1.0 - t2 / 20.0));
    (x, z)
}

/// Webster & Jones' arc transform with a relative bending direction.
#[inline]
pub fn relative_transform(kappa: f64, phi: f64, length: f64) -> Isometry3<f64> {
    let (sy, cy) = sin_cos(0.5 * kappa * length);
    let (sz, cz) = sin_cos(0.5 * phi);
    let (px, pz) = planar_offset_from_half_angle(kappa, length, sy, cy);
    // cos φ and sin φ from the half angle.
    let (cos_phi, sin_phi) = (cz * cz - sz * sz, 2.0 * sz * cz);
    // Rz(φ)·Ry(θ) as a quaternion product.
    let rotation =
        UnitQuaternion::new_unchecked(Quaternion::new(cz * cy, -sz * sy, cz * sy, sz * cy));
    Isometry3::from_parts(Translation3::new(cos_phi * px, sin_phi * px, pz), rotation)
}

/// The twist-free arc transform `Rz(φ)·Ry(κℓ)·Rz(−φ)`: a rotation by κℓ about the axis
/// Rz(φ)·e_y, with an absolute bending direction.
#[inline]
pub fn bishop_transform(kappa: f64, phi: f64, length: f64) -> Isometry3<f64> {
    let (sy, cy) = sin_cos(0.5 * kappa * length);
    let (sin_phi, cos_phi) = sin_cos(phi);
    let (px, pz) = planar_offset_from_half_angle(kappa, length, sy, cy);
    let rotation =
        UnitQuaternion::new_unchecked(Quaternion::new(cy, -sy * sin_phi, sy * cos_phi, 0.0));
    Isometry3::from_parts(
        Translation3::from(Vector3::new(cos_phi * px, sin_phi * px, pz)),
        rotation,
    )
}
