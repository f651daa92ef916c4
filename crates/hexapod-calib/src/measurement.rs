//! Measurements and per-leg parameters.
//!
//! A measurement is one pose of the platform, `x = R·x_p + t` (platform frame → the
//! frame the sensor measures in), together with the six leg readings `q_i`. Leg `i`
//! joins the base joint `A_i` (in the measurement frame) to the platform joint `B_i`
//! (in the platform frame); its length is `ρ_i = ‖R·B_i + t − A_i‖` and the reading is
//! `q_i = ρ_i − L_i` with `L_i` the leg offset. All lengths in one unit (the examples use
//! millimetres). SPEC.md defines the explicit residual `‖R·B + t − A‖ − (q + L)`.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

/// Number of legs of a Gough–Stewart hexapod.
pub const LEGS: usize = 6;

/// Number of unknowns per leg: offset, base joint (3), platform joint (3).
pub const LEG_UNKNOWNS: usize = 7;

/// Names of the seven per-leg unknowns, in the order of [`LegParameters::to_array`].
pub const PARAMETER_NAMES: [&str; LEG_UNKNOWNS] = [
    "offset",
    "base_joint.x",
    "base_joint.y",
    "base_joint.z",
    "platform_joint.x",
    "platform_joint.y",
    "platform_joint.z",
];

/// One measured pose and the six leg readings taken there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Platform pose in the measurement frame (platform coordinates → measurement frame).
    pub pose: Isometry3<f64>,
    /// Leg readings `q_1 … q_6` (length units).
    pub readings: [f64; LEGS],
}

impl Measurement {
    /// A measurement from a pose and six readings.
    pub fn new(pose: Isometry3<f64>, readings: [f64; LEGS]) -> Self {
        Self { pose, readings }
    }
}

/// The seven kinematic parameters of one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegParameters {
    /// Offset `L`: leg length `ρ = q + L` for reading `q`.
    pub offset: f64,
    /// Base joint centre `A` in the measurement (base) frame.
    pub base_joint: Point3<f64>,
    /// Platform joint centre `B` in the platform frame.
    pub platform_joint: Point3<f64>,
}

impl LegParameters {
    /// Parameters from an offset and the two joint centres.
    pub fn new(offset: f64, base_joint: Point3<f64>, platform_joint: Point3<f64>) -> Self {
        Self {
            offset,
            base_joint,
            platform_joint,
        }
    }

    /// Leg length `ρ = ‖R·B + t − A‖` at `pose`.
    ///
    /// ```
    /// use hexapod_calib::LegParameters;
    /// use nalgebra::{Isometry3, Point3, Vector3};
    /// let leg = LegParameters::new(0.0, Point3::new(3.0, 0.0, 0.0), Point3::origin());
    /// let pose = Isometry3::translation(0.0, 0.0, 4.0);
    /// assert!((leg.length(&pose) - 5.0).abs() < 1e-12);
    /// ```
    pub fn length(&self, pose: &Isometry3<f64>) -> f64 {
        (pose * self.platform_joint - self.base_joint).norm()
    }

    /// Explicit residual `‖R·B + t − A‖ − (q + L)` for reading `q` at `pose`.
    pub fn residual(&self, pose: &Isometry3<f64>, reading: f64) -> f64 {
        self.length(pose) - (reading + self.offset)
    }

    /// The parameters as `[L, A_x, A_y, A_z, B_x, B_y, B_z]`.
    pub fn to_array(&self) -> [f64; LEG_UNKNOWNS] {
        let a = self.base_joint;
        let b = self.platform_joint;
        [self.offset, a.x, a.y, a.z, b.x, b.y, b.z]
    }

    /// Parameters from `[L, A_x, A_y, A_z, B_x, B_y, B_z]`.
    pub fn from_array(p: &[f64; LEG_UNKNOWNS]) -> Self {
        Self::new(
            p[0],
            Point3::new(p[1], p[2], p[3]),
            Point3::new(p[4], p[5], p[6]),
        )
    }

    /// Whether every parameter is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

/// One leg's view of one measurement, laid out for the solvers.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Observation {
    pub(crate) rotation: Matrix3<f64>,
    pub(crate) translation: Vector3<f64>,
    pub(crate) reading: f64,
}

impl Observation {
    pub(crate) fn new(pose: &Isometry3<f64>, reading: f64) -> Self {
        Self {
            rotation: pose.rotation.to_rotation_matrix().into_inner(),
            translation: pose.translation.vector,
            reading,
        }
    }

    /// Leg vector `d = R·B + t − A` for parameters `p`.
    pub(crate) fn leg_vector(&self, p: &[f64; LEG_UNKNOWNS]) -> Vector3<f64> {
        let a = Vector3::new(p[1], p[2], p[3]);
        let b = Vector3::new(p[4], p[5], p[6]);
        self.rotation * b + self.translation - a
    }

    /// Explicit residual `‖d‖ − (q + L)` and its gradient with respect to `p`:
    /// `∂r/∂L = −1`, `∂r/∂A = −uᵀ`, `∂r/∂B = uᵀR` with `u = d/‖d‖`.
    pub(crate) fn explicit(&self, p: &[f64; LEG_UNKNOWNS]) -> (f64, [f64; LEG_UNKNOWNS]) {
        let d = self.leg_vector(p);
        let rho = d.norm();
        let u = if rho > 0.0 { d / rho } else { Vector3::zeros() };
        let ub = self.rotation.transpose() * u;
        let r = rho - (self.reading + p[0]);
        (r, [-1.0, -u.x, -u.y, -u.z, ub.x, ub.y, ub.z])
    }

    /// Implicit residual `(q + L)² − ‖d‖²` and its gradient:
    /// `∂f/∂L = 2(q + L)`, `∂f/∂A = 2dᵀ`, `∂f/∂B = −2dᵀR`.
    pub(crate) fn implicit(&self, p: &[f64; LEG_UNKNOWNS]) -> (f64, [f64; LEG_UNKNOWNS]) {
        let d = self.leg_vector(p);
        let s = self.reading + p[0];
        let db = self.rotation.transpose() * d;
        let f = s * s - d.norm_squared();
        (
            f,
            [
                2.0 * s,
                2.0 * d.x,
                2.0 * d.y,
                2.0 * d.z,
                -2.0 * db.x,
                -2.0 * db.y,
                -2.0 * db.z,
            ],
        )
    }
}

/// Leg `leg`'s observations over all measurements.
pub(crate) fn observations(measurements: &[Measurement], leg: usize) -> Vec<Observation> {
    measurements
        .iter()
        .map(|m| Observation::new(&m.pose, m.readings[leg]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn sample() -> (Observation, [f64; LEG_UNKNOWNS]) {
        let pose = Isometry3::from_parts(
            Vector3::new(1.0, -2.0, 140.0).into(),
            UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3),
        );
        let p = [0.3, 80.0, 5.0, -1.0, 50.0, -10.0, 2.0];
        (Observation::new(&pose, 120.0), p)
    }

    fn check_gradient(f: impl Fn(&[f64; LEG_UNKNOWNS]) -> (f64, [f64; LEG_UNKNOWNS])) {
        let (_, p) = sample();
        let (_, g) = f(&p);
        for j in 0..LEG_UNKNOWNS {
            let h = 1e-6;
            let mut pp = p;
            let mut pm = p;
            pp[j] += h;
            pm[j] -= h;
            let fd = (f(&pp).0 - f(&pm).0) / (2.0 * h);
            assert!(
                (fd - g[j]).abs() <= 1e-6 * (1.0 + g[j].abs()),
                "parameter {j}: analytic {} vs finite difference {fd}",
                g[j]
            );
        }
    }

    #[test]
    fn explicit_gradient_matches_finite_differences() {
        let (o, _) = sample();
        check_gradient(|p| o.explicit(p));
    }

    #[test]
    fn implicit_gradient_matches_finite_differences() {
        let (o, _) = sample();
        check_gradient(|p| o.implicit(p));
    }

    #[test]
    fn implicit_is_about_minus_two_rho_times_explicit() {
        let (o, p) = sample();
        let (r, _) = o.explicit(&p);
        let (f, _) = o.implicit(&p);
        let rho = o.leg_vector(&p).norm();
        // f = s² − ρ² = (s − ρ)(s + ρ) = −r(s + ρ)
        let s = o.reading + p[0];
        assert!((f + r * (s + rho)).abs() < 1e-9 * f.abs().max(1.0));
    }

    #[test]
    fn residual_agrees_with_observation() {
        let (o, p) = sample();
        let leg = LegParameters::from_array(&p);
        let pose = Isometry3::from_parts(
            o.translation.into(),
            UnitQuaternion::from_matrix(&o.rotation),
        );
        assert!((leg.residual(&pose, o.reading) - o.explicit(&p).0).abs() < 1e-9);
        assert!(LegParameters::from_array(&leg.to_array()) == leg);
    }
}
