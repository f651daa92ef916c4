//! The external loads of the loaded model and their check against a robot.

use nalgebra::Vector3;

use crate::MechanicsError;

/// External loads, all in the base frame (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    /// Force on the distal end (N).
    pub tip_force: Vector3<f64>,
    /// Moment on the distal end (N·m).
    pub tip_moment: Vector3<f64>,
    /// Gravitational acceleration (m/s²); needs every tube's `density`.
    pub gravity: Vector3<f64>,
    /// A uniform force per length along the whole exposed backbone (N/m).
    pub distributed_force: Vector3<f64>,
}

impl Load {
    /// Checks that every component is finite.
    pub fn validate(&self) -> Result<(), MechanicsError> {
        for (field, v) in [
            ("tip_force", &self.tip_force),
            ("tip_moment", &self.tip_moment),
            ("gravity", &self.gravity),
            ("distributed_force", &self.distributed_force),
        ] {
            if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
                return Err(MechanicsError::InvalidLoad { field, value });
            }
        }
        Ok(())
    }

    /// Whether every component is zero.
    pub fn is_zero(&self) -> bool {
        [
            self.tip_force,
            self.tip_moment,
            self.gravity,
            self.distributed_force,
        ]
        .iter()
        .all(|v| v.iter().all(|x| *x == 0.0))
    }
}
