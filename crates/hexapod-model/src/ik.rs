//! The inverse geometric model (docs/models.md §5): ρ_i = ‖t + R·B_i − A_i‖, q_i = ρ_i − L_i
//! (plus the strut-twist correction p_i·θ_i/2π of docs/models.md §6b when the geometry has it,
//! see [`crate::Leg`]), with the joint angles and the limits of the pose (stroke, joint
//! cones, travel, clearance: see [`Geometry::check`]).

use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::geometry::Geometry;
use crate::limits::Violation;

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

    /// The inverse model with joint angles and every violated limit of
    /// [`Geometry::check`].
    pub fn inverse(&self, pose: &Isometry3<f64>) -> LegSolution {
        let state = self.limit_state(pose, self.leg_diameter);
        let mut violations = Vec::new();
        self.violations(&state, self.leg_diameter, |v| violations.push(v));
        LegSolution {
            legs: state.legs.map(|l| l.reading),
            lengths: state.legs.map(|l| l.length),
            base_joint_angles: state.base_cosines.map(|c| c.acos().to_degrees()),
            platform_joint_angles: state.platform_cosines.map(|c| c.acos().to_degrees()),
            violations,
        }
    }
}
