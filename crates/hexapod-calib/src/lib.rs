//! Kinematic calibration of hexapods from measured poses and leg readings: per-leg
//! identification of `(L_i, A_i, B_i)` by Levenberg–Marquardt on faer, with the strut twist
//! through the screw (lead and joint axes, MODELS.md §6b) where it predicts better by
//! cross-validation; a closed-form linear start, gross-error detection, identifiability and
//! uncertainty, pose-set design and validation. See MODELS.md §6 (Zhuang & Roth 1993;
//! Wampler, Hollerbach & Arai 1995; Daney 2003). The leg equation is `hexapod-model`'s
//! [`hexapod_model::Leg`], the one the models use.
//!
//! Frames and units: a [`Measurement`] holds the platform pose `x = R·x_p + t` in the
//! frame the sensor measures in and the six leg readings; base joints `A_i` are identified
//! in that frame, platform joints `B_i` in the platform frame; `ρ_i = q_i + L_i`. One
//! length unit throughout (the examples use millimetres).

mod advice;
mod calibrate;
mod calibration;
mod candidates;
mod crossval;
mod design;
mod error;
mod fit;
mod identifiability;
mod linear_start;
mod lm;
mod lstsq;
mod measurement;
mod models;
mod options;
mod robust;
mod validate;

pub use crate::calibrate::{calibrate, calibrate_leg};
pub use crate::calibration::{
    Calibration, CrossValidation, LegCalibration, SUSPECT_POSE_LEGS, Start, TwistEstimate,
};
pub use crate::candidates::{
    ATTEMPTS_PER_CANDIDATE, CandidateBox, Candidates, MAX_CANDIDATES, candidate_poses,
};
pub use crate::design::{BASELINE_TRIALS, PoseDesign, design_indices, design_poses};
pub use crate::error::CalibError;
pub use crate::identifiability::{Identifiability, ObservabilityIndices, UNIDENTIFIABLE_RCOND};
pub use crate::lm::ResidualKind;
pub use crate::measurement::{LEG_UNKNOWNS, LEGS, Measurement, PARAMETER_NAMES};
pub use crate::options::{CalibrationOptions, LegModel};
pub use crate::robust::{MIN_KEPT, RESOLUTION_STEPS, reading_resolution};
pub use crate::validate::{LegResiduals, Validation, validate};
