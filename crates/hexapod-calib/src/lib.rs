//! Kinematic calibration of hexapods from measured poses and leg readings: per-leg
//! identification of `(L_i, A_i, B_i)` by Levenberg–Marquardt on faer, a closed-form
//! linear start, gross-error detection, identifiability and uncertainty, pose-set design
//! and validation. See MODELS.md §6 (Zhuang & Roth 1993; Wampler, Hollerbach & Arai 1995;
//! Daney 2003).
//!
//! Frames and units: a [`Measurement`] holds the platform pose `x = R·x_p + t` in the
//! frame the sensor measures in and the six leg readings; base joints `A_i` are identified
//! in that frame, platform joints `B_i` in the platform frame; `ρ_i = q_i + L_i`. One
//! length unit throughout (the examples use millimetres).

mod advice;
mod calibrate;
mod design;
mod error;
mod identifiability;
mod linear_start;
mod lm;
mod lstsq;
mod measurement;
mod robust;
mod validate;

pub use crate::calibrate::{
    Calibration, CalibrationOptions, LegCalibration, Start, calibrate, calibrate_leg,
};
pub use crate::design::{BASELINE_TRIALS, PoseDesign, design_indices, design_poses};
pub use crate::error::CalibError;
pub use crate::identifiability::{Identifiability, ObservabilityIndices, UNIDENTIFIABLE_RCOND};
pub use crate::lm::ResidualKind;
pub use crate::measurement::{LEG_UNKNOWNS, LEGS, LegParameters, Measurement, PARAMETER_NAMES};
pub use crate::robust::MIN_KEPT;
pub use crate::validate::{LegResiduals, Validation, validate};
