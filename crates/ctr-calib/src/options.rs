//! How a calibration runs: which model (and the torsion model's gravity), robust or not, the
//! optional unknowns, the folds of the cross-validation and the identifiability threshold.

use nalgebra::Vector3;

use crate::model::Model;
use crate::parameters::FreeParameter;

/// Which model to keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ModelChoice {
    /// The bending-only model.
    Bending,
    /// The torsion model.
    Torsion,
    /// Both fitted; the torsion model kept only where its cross-validated RMS is lower than
    /// the bending model's by [`AUTO_MARGIN`].
    #[default]
    Auto,
}

impl ModelChoice {
    /// The models tried.
    pub fn models(&self) -> &'static [Model] {
        match self {
            Self::Bending => &[Model::Bending],
            Self::Torsion => &[Model::Torsion],
            Self::Auto => &[Model::Bending, Model::Torsion],
        }
    }
}

/// Relative margin of cross-validated RMS the torsion model must win by for `auto` to keep
/// it (where both models describe the data equally, e.g. one tube, the simpler one stays).
pub const AUTO_MARGIN: f64 = 0.01;

/// Default ratio σ/σ₁ of the column-scaled Jacobian at or below which a direction counts as
/// unidentifiable: above the differencing noise of the columns (~1e-6 of the largest) and
/// below the weakest directions a measurement set of the tube robot identifies.
pub const DEFAULT_RCOND: f64 = 1e-4;

/// Options of [`crate::calibrate`].
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationOptions {
    /// The model (default `auto`).
    pub model: ModelChoice,
    /// Flag and leave out rows whose tip error is a gross outlier.
    pub robust: bool,
    /// Optional unknowns identified too.
    pub free: Vec<FreeParameter>,
    /// Folds of the cross-validation (at least 2).
    pub folds: usize,
    /// σ of a tip coordinate (m): weighs tip rows against curvature rows (each curvature
    /// row weighs by its own σ). Irrelevant with one kind of row.
    pub tip_std: f64,
    /// Identifiability threshold ([`DEFAULT_RCOND`]).
    pub rcond: f64,
    /// Most Levenberg–Marquardt iterations per fit.
    pub max_iterations: usize,
    /// Gravitational acceleration (base frame, m/s²): the torsion model becomes the loaded
    /// model under the tubes' weight (every tube needs a `density`); the bending model has
    /// no load. `None`: free space.
    pub gravity: Option<Vector3<f64>>,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            model: ModelChoice::Auto,
            robust: false,
            free: Vec::new(),
            folds: 5,
            tip_std: 1e-4,
            rcond: DEFAULT_RCOND,
            max_iterations: 100,
            gravity: None,
        }
    }
}
