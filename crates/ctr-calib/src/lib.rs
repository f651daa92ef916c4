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
mod validate;

pub use crate::calibrate::{OUTLIER_FACTOR, calibrate};
pub use crate::calibration::{CtrCalibration, ModelScore, ParameterEstimate};
pub use crate::design::{BASELINE_TRIALS, MeasurementPlan, plan_measurements};
pub use crate::error::CalibError;
pub use crate::measurement::{CurvatureReading, MeasurementRow};
pub use crate::model::{CALIBRATION_TORSION_TOLERANCE, Model};
pub use crate::options::{AUTO_MARGIN, CalibrationOptions, DEFAULT_RCOND, ModelChoice};
pub use crate::parameters::{FreeParameter, RobotState};
pub use crate::validate::{Validation, validate};
