//! Measurements and the names of the per-leg unknowns.
//!
//! A measurement is one pose of the platform, `x = R·x_p + t` (platform frame → the
//! frame the sensor measures in), together with the six leg readings `q_i`. Leg `i`
//! joins the base joint `A_i` (in the measurement frame) to the platform joint `B_i`
//! (in the platform frame); its length is `ρ_i = ‖R·B_i + t − A_i‖` and the reading is
//! `q_i = ρ_i − L_i` with `L_i` the leg offset, plus the strut-twist correction of
//! docs/models.md §6b in the twist model: one leg equation, [`hexapod_model::Leg`]. All
//! lengths in one unit (the examples use millimetres). docs/formats.md defines the explicit
//! residual `‖R·B + t − A‖ − (q + L)`; with twist it is the model's reading minus the
//! measured one.

use hexapod_model::Pose;
use nalgebra::{Isometry3, Matrix3, Vector3};

/// Number of legs of a Gough–Stewart hexapod.
pub const LEGS: usize = 6;

/// Number of unknowns per leg of the classical model: offset, base joint (3), platform
/// joint (3).
pub const LEG_UNKNOWNS: usize = 7;

/// Names of the per-leg unknowns, in parameter order: the classical seven, then the
/// twist model's screw lead and the in-plane angles of the two joint axes.
pub const PARAMETER_NAMES: [&str; 10] = [
    "offset",
    "base_joint.x",
    "base_joint.y",
    "base_joint.z",
    "platform_joint.x",
    "platform_joint.y",
    "platform_joint.z",
    "lead",
    "base_axis.angle",
    "platform_axis.angle",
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

    /// A measurement from a pose in docs/formats.md's convention (`tx, ty, tz` in length units,
    /// `rx, ry, rz` in degrees, R = Rz·Ry·Rx; [`hexapod_model::Pose`]) and six readings:
    /// one CSV row `tx,ty,tz,rx,ry,rz,q1,…,q6`.
    pub fn from_row(row: &[f64; 12]) -> Self {
        let pose = Pose::new(row[0], row[1], row[2], row[3], row[4], row[5]).to_isometry();
        Self::new(pose, [row[6], row[7], row[8], row[9], row[10], row[11]])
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
}

/// Leg `leg`'s observations over all measurements.
pub(crate) fn observations(measurements: &[Measurement], leg: usize) -> Vec<Observation> {
    measurements
        .iter()
        .map(|m| Observation::new(&m.pose, m.readings[leg]))
        .collect()
}
