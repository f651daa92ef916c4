//! User and object frames, as vendor controllers have them (PI's KSW/KST, SYMETRIE's user
//! and object frames).
//!
//! # Convention
//!
//! Three rigid transforms, each given as a [`Pose`] (docs/formats.md's convention):
//!
//! - P, the platform frame in the base frame (the pose of every other command);
//! - U = `user_frame`, the user's fixed frame in the base frame (identity when absent);
//! - O = `object_frame`, the object's frame in the platform frame (identity when absent);
//!   its origin is the **pivot**: rotations of moves and reaches turn about it, and
//!   statics and stiffness are expressed at it.
//!
//! A pose in [`Frame::User`] is the object frame in the user frame, X; a pose in
//! [`Frame::Base`] is P itself (today's meaning). They are related by
//!
//! ```text
//! X = U⁻¹ · P · O,        P = U · X · O⁻¹.
//! ```
//!
//! A point with coordinates y in the object frame is at P·O·y in the base frame and at
//! X·y in the user frame.
//!
//! ```
//! use hexapod_model::{Frame, Pose, SymmetricLayout};
//! let g = SymmetricLayout::bora_like().build()?
//!     .with_frames(Some(Pose::new(0.0, 0.0, 144.0, 0.0, 0.0, 90.0)),
//!                  Some(Pose::new(0.0, 0.0, 30.0, 0.0, 0.0, 0.0)))?;
//! // The object 30 above the platform origin, at the user origin: the platform is 30 lower.
//! let p = g.platform_pose(Frame::User, &Pose::default().to_isometry());
//! assert!((p.translation.vector.z - 114.0).abs() < 1e-12);
//! let back = g.frame_pose(Frame::User, &p);
//! assert!(back.translation.vector.norm() < 1e-12);
//! # Ok::<(), hexapod_model::ModelError>(())
//! ```

use nalgebra::{Isometry3, Matrix6, Vector3};

use crate::error::ModelError;
use crate::finite::finite;
use crate::geometry::Geometry;
use crate::pose::Pose;

/// The frame a pose is given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Frame {
    /// The platform frame in the base frame (P).
    #[default]
    Base,
    /// The object frame in the user frame (X = U⁻¹·P·O).
    User,
}

impl Frame {
    /// `base` or `user`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Base => "base",
            Self::User => "user",
        }
    }
}

impl Geometry {
    /// The same geometry with a user frame (in the base frame) and an object frame (in
    /// the platform frame); `None` is the identity.
    pub fn with_frames(
        mut self,
        user_frame: Option<Pose>,
        object_frame: Option<Pose>,
    ) -> Result<Self, ModelError> {
        for (field, frame) in [("user_frame", user_frame), ("object_frame", object_frame)] {
            if let Some(p) = frame {
                for (name, v) in ["tx", "ty", "tz", "rx", "ry", "rz"]
                    .iter()
                    .zip(p.to_array())
                {
                    finite(&format!("{field}.{name}"), v)?;
                }
            }
        }
        self.user_frame = user_frame;
        self.object_frame = object_frame;
        Ok(self)
    }

    /// U, the user frame in the base frame (identity when the geometry has none).
    pub fn user_frame(&self) -> Isometry3<f64> {
        self.user_frame
            .map_or_else(Isometry3::identity, |p| p.to_isometry())
    }

    /// O, the object frame in the platform frame; its origin is the pivot.
    pub fn object_frame(&self) -> Isometry3<f64> {
        self.object_frame
            .map_or_else(Isometry3::identity, |p| p.to_isometry())
    }

    /// The pivot in the platform frame (the object frame's origin).
    pub fn pivot(&self) -> Vector3<f64> {
        self.object_frame
            .map_or_else(Vector3::zeros, |p| p.translation())
    }

    /// The platform pose P of a pose given in `frame` (P = U·X·O⁻¹ for [`Frame::User`]).
    pub fn platform_pose(&self, frame: Frame, pose: &Isometry3<f64>) -> Isometry3<f64> {
        match frame {
            Frame::Base => *pose,
            Frame::User => self.user_frame() * pose * self.object_frame().inverse(),
        }
    }

    /// The pose in `frame` of the platform pose P (X = U⁻¹·P·O for [`Frame::User`]).
    pub fn frame_pose(&self, frame: Frame, platform: &Isometry3<f64>) -> Isometry3<f64> {
        match frame {
            Frame::Base => *platform,
            Frame::User => self.user_frame().inverse() * platform * self.object_frame(),
        }
    }

    /// The object frame in the base frame, P·O, at platform pose `platform`.
    pub fn object_pose(&self, platform: &Isometry3<f64>) -> Isometry3<f64> {
        platform * self.object_frame()
    }

    /// The rotation of the axes of `frame` into base axes: identity for [`Frame::Base`],
    /// U's rotation for [`Frame::User`].
    pub fn frame_axes(&self, frame: Frame) -> nalgebra::Rotation3<f64> {
        match frame {
            Frame::Base => nalgebra::Rotation3::identity(),
            Frame::User => self.user_frame().rotation.to_rotation_matrix(),
        }
    }

    /// The Jacobian of the readings with respect to the twist of the pivot, q̇ = J_F·[v; ω]
    /// with v the pivot's velocity and ω the angular velocity, both in the axes of `frame`:
    /// J_F = J·T·B with J the platform-origin Jacobian ([`Geometry::jacobian`]),
    /// T = [[I, [p − o]×], [0, I]] (v_o = v_p + ω × (o − p), o the platform origin, p the
    /// pivot, base frame) and B = diag(R_F, R_F), R_F = [`Geometry::frame_axes`].
    pub fn pivot_jacobian(&self, frame: Frame, platform: &Isometry3<f64>) -> Matrix6<f64> {
        let j = self.jacobian(platform);
        let arm = platform.rotation * self.pivot(); // p − o, base frame
        let mut t = Matrix6::identity();
        t.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&arm.cross_matrix());
        let r = self.frame_axes(frame).into_inner();
        let mut b = Matrix6::zeros();
        b.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        b.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
        j * t * b
    }
}
