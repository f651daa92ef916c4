//! Platform poses `(tx, ty, tz, rx, ry, rz)`: the platform frame in the base frame, angles
//! in degrees, R = Rz(rz)·Ry(ry)·Rx(rx) (fixed axes x, then y, then z), so that a platform
//! point B maps to R·B + t (docs/formats.md).
//!
//! Angle extraction from a rotation matrix is defined everywhere, including at and near
//! ry = ±90° (gimbal lock): ry = atan2(−r₂₀, √(r₀₀² + r₁₀²)) ∈ [−90°, 90°] is always well
//! conditioned; rz = atan2(r₁₀, r₀₀) (taken as 0 when cos ry vanishes); rx is then read
//! from the remaining rotation Rx = Ry(ry)ᵀ·Rz(rz)ᵀ·R, so the three angles always
//! reproduce R to rounding even where rz and rx are individually ill-determined. Angles
//! come out in (−180°, 180°].

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// A platform pose: translation in length units, rotation angles in degrees.
///
/// ```
/// use hexapod_model::Pose;
/// let pose = Pose::new(1.0, 2.0, 144.0, 5.0, -3.0, 10.0);
/// let back = Pose::from_isometry(&pose.to_isometry());
/// assert!((back.rz - 10.0).abs() < 1e-12 && (back.tz - 144.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// Translation along the base x axis.
    pub tx: f64,
    /// Translation along the base y axis.
    pub ty: f64,
    /// Translation along the base z axis.
    pub tz: f64,
    /// Rotation about the fixed x axis, degrees (applied first).
    pub rx: f64,
    /// Rotation about the fixed y axis, degrees (applied second).
    pub ry: f64,
    /// Rotation about the fixed z axis, degrees (applied last).
    pub rz: f64,
}

impl Pose {
    /// A pose from its six coordinates.
    pub fn new(tx: f64, ty: f64, tz: f64, rx: f64, ry: f64, rz: f64) -> Self {
        Self {
            tx,
            ty,
            tz,
            rx,
            ry,
            rz,
        }
    }

    /// A pose from `[tx, ty, tz, rx, ry, rz]`.
    pub fn from_array(v: [f64; 6]) -> Self {
        Self::new(v[0], v[1], v[2], v[3], v[4], v[5])
    }

    /// `[tx, ty, tz, rx, ry, rz]`.
    pub fn to_array(&self) -> [f64; 6] {
        [self.tx, self.ty, self.tz, self.rx, self.ry, self.rz]
    }

    /// The translation vector.
    pub fn translation(&self) -> Vector3<f64> {
        Vector3::new(self.tx, self.ty, self.tz)
    }

    /// The rotation matrix Rz(rz)·Ry(ry)·Rx(rx).
    pub fn rotation(&self) -> Rotation3<f64> {
        Rotation3::from_euler_angles(
            self.rx.to_radians(),
            self.ry.to_radians(),
            self.rz.to_radians(),
        )
    }

    /// The pose as a rigid transform (platform frame → base frame).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.translation()),
            UnitQuaternion::from_rotation_matrix(&self.rotation()),
        )
    }

    /// The pose of a rigid transform, angles in (−180°, 180°] with ry in [−90°, 90°].
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        let [rx, ry, rz] = angles_of(iso.rotation.to_rotation_matrix().matrix());
        Self::new(t.x, t.y, t.z, rx, ry, rz)
    }

    /// The pose if every coordinate is finite and within [`crate::MAX_MAGNITUDE`] (beyond
    /// it leg lengths overflow), else the error naming the coordinate.
    pub fn checked(self) -> Result<Self, crate::ModelError> {
        for (name, v) in ["tx", "ty", "tz", "rx", "ry", "rz"]
            .iter()
            .zip(self.to_array())
        {
            crate::finite::finite(name, v)?;
        }
        Ok(self)
    }

    /// Whether all six coordinates are finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

/// `[rx, ry, rz]` in degrees of R = Rz·Ry·Rx (see the module docs).
pub(crate) fn angles_of(r: &Matrix3<f64>) -> [f64; 3] {
    let cos_ry = r[(0, 0)].hypot(r[(1, 0)]);
    let ry = (-r[(2, 0)]).atan2(cos_ry);
    let rz = if cos_ry > 1e-300 {
        r[(1, 0)].atan2(r[(0, 0)])
    } else {
        0.0
    };
    // Rx(rx) = Ry(ry)ᵀ · Rz(rz)ᵀ · R; its (2,1) and (1,1) entries are sin rx and cos rx.
    let (sy, cy) = ry.sin_cos();
    let (sz, cz) = rz.sin_cos();
    // Rows 1 and 2 of Ry(ry)ᵀ·Rz(rz)ᵀ.
    let m1 = [-sz, cz, 0.0];
    let m2 = [sy * cz, sy * sz, cy];
    let col = |k: usize| [r[(0, k)], r[(1, k)], r[(2, k)]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let rx = dot(m2, col(1)).atan2(dot(m1, col(1)));
    [rx, ry, rz].map(|a| wrap_degrees(a.to_degrees()))
}

/// `a` in degrees mapped to (−180, 180].
pub(crate) fn wrap_degrees(a: f64) -> f64 {
    // The common case (already in range) skips the remainder, a libm call.
    if a > -180.0 && a <= 180.0 {
        return a;
    }
    let mut w = a % 360.0;
    if w <= -180.0 {
        w += 360.0;
    } else if w > 180.0 {
        w -= 360.0;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
        let dr = (a.rotation.to_rotation_matrix().matrix()
            - b.rotation.to_rotation_matrix().matrix())
        .abs()
        .max();
        let dt = (a.translation.vector - b.translation.vector).abs().max();
        dr.max(dt)
    }

    proptest! {
        #[test]
        fn isometry_round_trip(tx in -50.0..50.0, ty in -50.0..50.0, tz in 0.0..200.0,
                               rx in -180.0..180.0, ry in -90.0..90.0, rz in -180.0..180.0) {
            let pose = Pose::new(tx, ty, tz, rx, ry, rz);
            let back = Pose::from_isometry(&pose.to_isometry());
            prop_assert!(close(&pose.to_isometry(), &back.to_isometry()) < 1e-12);
            // Away from gimbal lock the angles themselves come back.
            if ry.abs() < 89.0 {
                for (a, b) in [(rx, back.rx), (ry, back.ry), (rz, back.rz)] {
                    prop_assert!(wrap_degrees(a - b).abs() < 1e-9, "{a} vs {b}");
                }
            }
        }

        #[test]
        fn near_gimbal_lock_reproduces_rotation(rx in -180.0..180.0, dy in -1e-6..1e-6f64,
                                                rz in -180.0..180.0, sign in prop::bool::ANY) {
            let ry = if sign { 90.0 - dy.abs() } else { -90.0 + dy.abs() };
            let pose = Pose::new(0.0, 0.0, 0.0, rx, ry, rz);
            let back = Pose::from_isometry(&pose.to_isometry());
            prop_assert!(back.is_finite());
            prop_assert!((-90.0..=90.0).contains(&back.ry));
            for a in [back.rx, back.rz] {
                prop_assert!(a > -180.0 && a <= 180.0);
            }
            prop_assert!(close(&pose.to_isometry(), &back.to_isometry()) < 1e-12);
        }
    }

    #[test]
    fn exact_gimbal_lock_and_wrapping() {
        for ry in [90.0, -90.0] {
            let pose = Pose::new(0.0, 0.0, 0.0, 30.0, ry, 20.0);
            let back = Pose::from_isometry(&pose.to_isometry());
            assert!(back.is_finite());
            assert!(close(&pose.to_isometry(), &back.to_isometry()) < 1e-12);
        }
        assert!((wrap_degrees(-180.0) - 180.0).abs() < 1e-12);
        assert!((wrap_degrees(540.0) - 180.0).abs() < 1e-12);
        assert!((wrap_degrees(-190.0) - 170.0).abs() < 1e-12);
    }

    #[test]
    fn convention_is_rz_ry_rx() {
        let pose = Pose::new(0.0, 0.0, 0.0, 90.0, 0.0, 90.0);
        // Rx(90) takes y to z; then Rz(90) leaves z alone: y ↦ z. x ↦ (Rz) y.
        let r = pose.rotation();
        assert!((r * Vector3::y() - Vector3::z()).norm() < 1e-12);
        assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-12);
    }
}
