//! The inverse geometric model (MODELS.md §5): ρ_i = ‖t + R·B_i − A_i‖, q_i = ρ_i − L_i
//! (plus the strut-twist correction p_i·θ_i/2π of MODELS.md §6b when the geometry has it,
//! see [`crate::Leg`]), and the feasibility limits of a pose: stroke q_min ≤ q_i ≤ q_max, base joint angle
//! acos(u_i·e_z) ≤ θ_A, platform joint angle acos(−u_i·R·n_B) ≤ θ_B with n_B = −e_z the
//! platform −z axis (the leg leaves the platform joint along −u_i), i.e. acos(u_i·R·e_z);
//! u_i is the unit leg vector from A_i to the platform joint, in the base frame.

use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::geometry::Geometry;

/// Which limit a leg violates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum LimitKind {
    /// q_i below the stroke minimum.
    StrokeMin,
    /// q_i above the stroke maximum.
    StrokeMax,
    /// Base joint angle above `base_joint_max_angle`.
    BaseJointAngle,
    /// Platform joint angle above `platform_joint_max_angle`.
    PlatformJointAngle,
}

impl LimitKind {
    /// A short name: `stroke_min`, `stroke_max`, `base_joint_angle`, `platform_joint_angle`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::StrokeMin => "stroke_min",
            Self::StrokeMax => "stroke_max",
            Self::BaseJointAngle => "base_joint_angle",
            Self::PlatformJointAngle => "platform_joint_angle",
        }
    }
}

/// One violated limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// Leg number, 1-based.
    pub leg: usize,
    /// Which limit.
    pub limit: LimitKind,
    /// The value (reading in length units or angle in degrees).
    pub value: f64,
    /// The bound it crosses.
    pub bound: f64,
}

/// The inverse model at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct LegSolution {
    /// Actuator readings q_i.
    pub legs: [f64; 6],
    /// Leg lengths ρ_i.
    pub lengths: [f64; 6],
    /// Base joint angles from the base +z axis, degrees.
    pub base_joint_angles: [f64; 6],
    /// Platform joint angles from the platform −z axis, degrees.
    pub platform_joint_angles: [f64; 6],
    /// Every violated limit (empty when the pose is within limits).
    pub violations: Vec<Violation>,
}

impl LegSolution {
    /// Whether every limit holds.
    pub fn within_limits(&self) -> bool {
        self.violations.is_empty()
    }
}

impl Geometry {
    /// Leg vectors t + R·B_i − A_i in the base frame.
    #[inline]
    pub fn leg_vectors(&self, pose: &Isometry3<f64>) -> [Vector3<f64>; 6] {
        let r: Matrix3<f64> = pose.rotation.to_rotation_matrix().into_inner();
        let t = pose.translation.vector;
        std::array::from_fn(|i| r * self.platform[i] + t - self.base[i])
    }

    /// Leg lengths ρ_i at `pose`.
    ///
    /// ```
    /// # use hexapod_model::{Geometry, Pose, SymmetricLayout};
    /// let g = SymmetricLayout::bora_like().build()?;
    /// let rho = g.leg_lengths(&g.home().to_isometry());
    /// assert!((rho[0] - g.leg_offsets()[0] - 115.35).abs() < 1e-9);
    /// # Ok::<(), hexapod_model::ModelError>(())
    /// ```
    #[inline]
    pub fn leg_lengths(&self, pose: &Isometry3<f64>) -> [f64; 6] {
        self.leg_vectors(pose).map(|v| v.norm())
    }

    /// Actuator readings q_i = ρ_i − L_i (+ p_i·θ_i/2π with a twist term) at `pose`.
    #[inline]
    pub fn readings(&self, pose: &Isometry3<f64>) -> [f64; 6] {
        let r: Matrix3<f64> = pose.rotation.to_rotation_matrix().into_inner();
        let t = pose.translation.vector;
        std::array::from_fn(|i| self.leg(i).state(&r, &t).reading)
    }

    /// The inverse model with joint angles and every violated limit.
    pub fn inverse(&self, pose: &Isometry3<f64>) -> LegSolution {
        let legs_v = self.leg_vectors(pose);
        let n_b = pose.rotation * Vector3::z();
        let lengths = legs_v.map(|v| v.norm());
        let legs = self.readings(pose);
        let unit = |i: usize| legs_v[i] / lengths[i].max(1e-300);
        let base_joint_angles =
            std::array::from_fn(|i| unit(i).z.clamp(-1.0, 1.0).acos().to_degrees());
        let platform_joint_angles =
            std::array::from_fn(|i| unit(i).dot(&n_b).clamp(-1.0, 1.0).acos().to_degrees());
        let mut violations = Vec::new();
        for i in 0..6 {
            let q: f64 = legs[i];
            if let Some(s) = self.stroke {
                if q < s.min {
                    violations.push(Violation {
                        leg: i + 1,
                        limit: LimitKind::StrokeMin,
                        value: q,
                        bound: s.min,
                    });
                } else if q > s.max {
                    violations.push(Violation {
                        leg: i + 1,
                        limit: LimitKind::StrokeMax,
                        value: q,
                        bound: s.max,
                    });
                }
            }
            let a: f64 = base_joint_angles[i];
            if let Some(max) = self.base_max_angle.filter(|&m| a > m) {
                violations.push(Violation {
                    leg: i + 1,
                    limit: LimitKind::BaseJointAngle,
                    value: a,
                    bound: max,
                });
            }
            let b: f64 = platform_joint_angles[i];
            if let Some(max) = self.platform_max_angle.filter(|&m| b > m) {
                violations.push(Violation {
                    leg: i + 1,
                    limit: LimitKind::PlatformJointAngle,
                    value: b,
                    bound: max,
                });
            }
        }
        LegSolution {
            legs,
            lengths,
            base_joint_angles,
            platform_joint_angles,
            violations,
        }
    }

    /// Whether `pose` satisfies the stroke and joint-angle limits (no allocation).
    pub fn within_limits(&self, pose: &Isometry3<f64>) -> bool {
        let r: Matrix3<f64> = pose.rotation.to_rotation_matrix().into_inner();
        let t = pose.translation.vector;
        let n_b = pose.rotation * Vector3::z();
        let cos_a = self.base_max_angle.map(|m| m.to_radians().cos());
        let cos_b = self.platform_max_angle.map(|m| m.to_radians().cos());
        (0..6).all(|i| {
            let state = self.leg(i).state(&r, &t);
            let (rho, q, d) = (state.length, state.reading, state.leg_vector);
            self.stroke.is_none_or(|s| s.contains(q))
                && cos_a.is_none_or(|c| d.z >= c * rho)
                && cos_b.is_none_or(|c| d.dot(&n_b) >= c * rho)
        })
    }
}
