//! The external loads of the loaded model and their check against a robot.

use nalgebra::Vector3;

use crate::{MAX_TUBES, MechanicsError, Robot};

/// External loads, all in the base frame (SI). JSON echoes the tip force, the tip moment
/// and gravity.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Load {
    /// Force on the distal end (N).
    pub tip_force: Vector3<f64>,
    /// Moment on the distal end (N·m).
    pub tip_moment: Vector3<f64>,
    /// Gravitational acceleration (m/s²); needs every tube's `density`.
    pub gravity: Vector3<f64>,
    /// A uniform force per length along the whole exposed backbone (N/m).
    #[serde(skip)]
    pub distributed_force: Vector3<f64>,
}

impl Load {
    /// Checks the load against `robot`: every component finite, and a density for every
    /// tube when there is gravity. Errors are bad input ([`MechanicsError::InvalidLoad`]
    /// naming the field, [`MechanicsError::MissingDensity`] naming the tube).
    ///
    /// ```
    /// use ctr_mechanics::{Load, MechanicsError, Robot, Tube};
    /// let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
    ///     poisson_ratio: 0.3, straight_length: 0.1, curved_length: 0.05, curvature: 10.0,
    ///     density: None };
    /// let robot = Robot::new(vec![tube]).unwrap();
    /// let push = Load { tip_force: [0.0, 0.01, 0.0].into(), ..Load::default() };
    /// assert!(push.check(&robot).is_ok());
    /// let sag = Load { gravity: [0.0, -9.81, 0.0].into(), ..Load::default() };
    /// assert_eq!(sag.check(&robot), Err(MechanicsError::MissingDensity { index: 0 }));
    /// ```
    pub fn check(&self, robot: &Robot) -> Result<(), MechanicsError> {
        self.masses_per_length(robot).map(|_| ())
    }

    /// Each tube's mass per length ρ_i A_i (kg/m, 0 without a density), after
    /// [`Load::check`]'s tests.
    pub(crate) fn masses_per_length(
        &self,
        robot: &Robot,
    ) -> Result<[f64; MAX_TUBES], MechanicsError> {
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
        let gravity = self.gravity.iter().any(|g| *g != 0.0);
        let mut mass = [0.0; MAX_TUBES];
        for (i, tube) in robot.tubes().iter().enumerate().take(MAX_TUBES) {
            match tube.density {
                Some(rho) => {
                    let area = std::f64::consts::PI
                        * (tube.outer_diameter.powi(2) - tube.inner_diameter.powi(2))
                        / 4.0;
                    mass[i] = rho * area;
                }
                None if gravity => return Err(MechanicsError::MissingDensity { index: i }),
                None => {}
            }
        }
        Ok(mass)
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
