//! Kinematic calibration of hexapods from measured poses and leg readings: per-leg
//! identification of `(L_i, A_i, B_i)` by Levenberg–Marquardt on faer, with the strut twist
//! through the screw (lead and joint axes, docs/models.md §6b) where it predicts better by
//! cross-validation; a closed-form linear start, gross-error detection, identifiability and
//! uncertainty, pose-set design and validation. See docs/models.md §6 (Zhuang & Roth 1993;
//! Wampler, Hollerbach & Arai 1995; Daney 2003). The leg equation is `hexapod-model`'s
//! [`hexapod_model::Leg`], the one the models use.
//!
//! Frames and units: a [`Measurement`] holds the platform pose `x = R·x_p + t` in the
//! frame the sensor measures in and the six leg readings; base joints `A_i` are identified
//! in that frame, platform joints `B_i` in the platform frame; `ρ_i = q_i + L_i`. One
//! length unit throughout (the examples use millimetres).
//!
//! ```
//! use hexapod_calib::{CalibrationOptions, Measurement, calibrate};
//! use hexapod_model::{Pose, SymmetricLayout};
//! // 30 poses rotated about every axis, read on the geometry itself: the fit is exact
//! let truth = SymmetricLayout::bora_like().build()?;
//! let measurements: Vec<Measurement> = (0..30)
//!     .map(|k| {
//!         let a = f64::from(k);
//!         let pose = Pose::new(
//!             3.0 * (0.7 * a).sin(), 3.0 * (1.1 * a).cos(), 144.0 + 2.0 * (0.5 * a).sin(),
//!             4.0 * (0.9 * a).cos(), 4.0 * (1.3 * a).sin(), 5.0 * (0.6 * a).cos(),
//!         )
//!         .to_isometry();
//!         Measurement::new(pose, truth.readings(&pose))
//!     })
//!     .collect();
//! let calibration = calibrate(&measurements, &truth, &CalibrationOptions::default())?;
//! assert!(calibration.rms_after < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod advice;
mod calibrate;
mod calibration;
mod candidates;
mod crossval;
mod design;
mod error;
mod fit;
mod linear_start;
mod measurement;
mod models;
mod options;
mod residual;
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
pub use crate::measurement::{LEG_UNKNOWNS, LEGS, Measurement, PARAMETER_NAMES};
pub use crate::options::{CalibrationOptions, LegModel};
pub use crate::residual::ResidualKind;
pub use crate::robust::{MIN_KEPT, RESOLUTION_STEPS, reading_resolution};
pub use crate::validate::{LegResiduals, Validation, validate};
pub use microkin_lstsq::{Identifiability, ObservabilityIndices};

/// Ratio `σ_min/σ_max` of a leg's scaled Jacobian below which a direction counts as
/// unidentifiable.
pub const UNIDENTIFIABLE_RCOND: f64 = 1e-8;
