//! What a calibration reports.

use nalgebra::Vector3;

use crate::model::Model;
use crate::parameters::RobotState;

/// One parameter: its identified (or held) value, σ and nominal value, in the robot file's
/// units (Pa, 1/m, m, rad).
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterEstimate {
    /// Field path, e.g. `tubes[1].curvature`, `rotation_offsets[2]`.
    pub name: String,
    /// The value after calibration (the nominal one where held).
    pub value: f64,
    /// Its standard deviation; `None` where the data cannot determine it (held).
    pub std: Option<f64>,
    /// The value the calibration started from (registration: 0 about the start).
    pub nominal: f64,
}

impl ParameterEstimate {
    /// Whether the parameter was held at its nominal value (unidentifiable).
    pub fn is_held(&self) -> bool {
        self.std.is_none()
    }
}

/// Cross-validated RMS of a model (m for tip rows; 1/m for curvature-only data).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelScore {
    /// The model.
    pub model: Model,
    /// Its k-fold cross-validated RMS; `None` when the folds were too small or a fold's fit
    /// failed.
    pub cv_rms: Option<f64>,
    /// Its fit RMS (same unit).
    pub rms: f64,
}

/// A tube-set calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct CtrCalibration {
    /// The model kept.
    pub model: Model,
    /// Rows read.
    pub rows: usize,
    /// 3-D tip RMS of the nominal robot with the registration fitted (m); `None` without
    /// tip rows.
    pub rms_before: Option<f64>,
    /// 3-D tip RMS after calibration over the rows kept (m); `None` without tip rows.
    pub rms: Option<f64>,
    /// RMS of the curvature errors over the rows kept (1/m); `None` without curvature rows.
    pub curvature_rms: Option<f64>,
    /// Each model tried, in the order bending, torsion.
    pub scores: Vec<ModelScore>,
    /// Every unknown, in report order.
    pub parameters: Vec<ParameterEstimate>,
    /// The directions the data cannot determine, in parameter names.
    pub unidentifiable: Vec<String>,
    /// The calibrated robot, offsets and registration.
    pub calibrated: RobotState,
    /// Rows flagged as gross outliers (0-based), left out of the fit.
    pub outliers: Vec<usize>,
    /// 3-D tip error of each row after calibration (m; `None` for a row without a tip).
    pub residuals: Vec<Option<f64>>,
    /// The same for the nominal robot, registration fitted.
    pub residuals_before: Vec<Option<f64>>,
    /// Curvature error of each row after calibration (1/m; `None` without a curvature).
    pub curvature_residuals: Vec<Option<f64>>,
    /// Levenberg–Marquardt iterations of the kept model's final fit.
    pub iterations: usize,
    /// The gravity (base frame, m/s²) the kept torsion model was loaded with, if any.
    pub gravity: Option<Vector3<f64>>,
}

impl CtrCalibration {
    /// The cross-validated RMS of `model`, if it was tried and scored.
    pub fn cv_rms(&self, model: Model) -> Option<f64> {
        self.scores
            .iter()
            .find(|s| s.model == model)
            .and_then(|s| s.cv_rms)
    }

    /// The estimate called `name`.
    pub fn parameter(&self, name: &str) -> Option<&ParameterEstimate> {
        self.parameters.iter().find(|p| p.name == name)
    }
}
