//! Calibration of a concentric-tube robot's tube set from tracked tip positions and
//! measured section curvatures, as the hexapod calibration does for the hexapod.
//!
//! Unknowns per tube i: precurvature κ_i (1/m), Young's modulus E_i (Pa), actuator zero
//! offsets δα_i (rad) and δβ_i (m) — the true actuation is the commanded one plus the
//! offsets — and optionally Poisson's ratio ν_i and the curved length (m); plus the
//! registration (R, t) of the robot base in the tracker frame (6 unknowns). A tip row gives
//! the residual r_k = R·tip(θ; α_k + δα, β_k + δβ) + t − p_k (m, tracker frame); a curvature
//! row the difference of the bending-only section curvature at arc length s and the
//! measured one, in units of its σ. Least squares by Levenberg–Marquardt
//! (`microkin-lstsq`), the model's own tip Jacobian for the offsets and precurvatures and
//! central differences for the rest (Webster, Romano & Cowan 2008; Rucker, Jones & Webster
//! 2010).
//!
//! What the data cannot determine is found on the SVD of the column-scaled Jacobian, not
//! assumed: in free space the shape depends on the moduli only through their ratios (one
//! common scale is free), a common rotation offset trades against the registration's
//! rotation about the insertion axis, and an offset no row exercises is free. Such
//! directions are held at their nominal values and reported in parameter names; every
//! other parameter gets σ from s²(JᵀJ)⁻¹. Each model tried (bending-only, torsion) is
//! scored by k-fold cross-validated RMS; `auto` keeps the torsion model only where it
//! predicts better. [`plan_measurements`] chooses actuations that make the identification
//! well conditioned.
//!
//! Frames and units: SI; tips in the tracker frame, the model in the robot's base frame
//! (s = 0 at the front plate, z along insertion).
//!
//! A two-tube robot whose inner tube is 5 % more curved than its drawing, tracked in an
//! unknown frame: the calibration finds the precurvature and says that the common scale of
//! the moduli is not seen.
//!
//! ```
//! use ctr_calib::{CalibrationOptions, MeasurementRow, ModelChoice, RobotState, calibrate};
//! use ctr_mechanics::{MAX_TUBES, Robot, TranslationBox, Tube, bending_tip};
//! use nalgebra::{Isometry3, Point3, Vector3};
//!
//! let tube = |od: f64, id: f64, straight: f64, curved: f64, kappa: f64| Tube {
//!     outer_diameter: od, inner_diameter: id, youngs_modulus: 60e9, poisson_ratio: 0.33,
//!     straight_length: straight, curved_length: curved, curvature: kappa, density: None };
//! let drawn = vec![tube(1.7e-3, 1.4e-3, 0.15, 0.05, 12.0), tube(1.2e-3, 0.9e-3, 0.20, 0.06, 16.0)];
//! let mut made = drawn.clone();
//! made[1].curvature *= 1.05;
//! let (nominal, truth) = (Robot::new(drawn).unwrap(), Robot::new(made).unwrap());
//! let tracker = Isometry3::new(Vector3::new(0.01, -0.02, 0.3), Vector3::new(0.2, 0.0, 0.1));
//! let box_ = TranslationBox::new(&nominal).unwrap();
//! let rows: Vec<MeasurementRow> = (0..30)
//!     .map(|k| {
//!         let f = (k as f64 * 0.618_034).fract();
//!         let mut fractions = [0.0; MAX_TUBES];
//!         fractions[..2].copy_from_slice(&[0.2 + 0.6 * f, 0.8 - 0.6 * f]);
//!         let translations = box_.translations(&box_.at_fractions(&fractions))[..2].to_vec();
//!         let rotations = [0.4 * k as f64 % 6.0 - 3.0, -(0.7 * k as f64 % 6.0) + 3.0];
//!         let actuation = truth.actuation(&rotations, &translations).unwrap();
//!         let tip = tracker * Point3::from(bending_tip(&truth, &actuation).translation.vector);
//!         MeasurementRow::tip(&rotations, &translations, tip.coords)
//!     })
//!     .collect();
//! let start = RobotState {
//!     robot: nominal,
//!     rotation_offsets: vec![0.0; 2],
//!     translation_offsets: vec![0.0; 2],
//!     registration: Isometry3::identity(),
//! };
//! let options = CalibrationOptions { model: ModelChoice::Bending, ..CalibrationOptions::default() };
//! let cal = calibrate(&start, &rows, &options).unwrap();
//! let kappa = cal.parameter("tubes[1].curvature").unwrap();
//! assert!((kappa.value - 16.8).abs() < 1e-6, "{}", kappa.value);
//! assert!(cal.rms.unwrap() < 1e-9);
//! assert!(cal.unidentifiable.iter().any(|d| d.contains("youngs_modulus")));
//! ```

mod calibrate;
mod calibration;
mod design;
mod error;
mod fit;
mod measurement;
mod model;
mod options;
mod parameters;
mod problem;
mod progress;
mod validate;

pub use crate::calibrate::{OUTLIER_FACTOR, calibrate, calibrate_observed};
pub use crate::calibration::{CtrCalibration, ModelScore, ParameterEstimate};
pub use crate::design::{BASELINE_TRIALS, MeasurementPlan, plan_measurements};
pub use crate::error::CalibError;
pub use crate::measurement::{CurvatureReading, MeasurementRow};
pub use crate::model::{CALIBRATION_TORSION_TOLERANCE, Model};
pub use crate::options::{AUTO_MARGIN, CalibrationOptions, DEFAULT_RCOND, ModelChoice};
pub use crate::parameters::{FreeParameter, RobotState};
pub use crate::progress::Progress;
pub use crate::validate::{Validation, validate};
