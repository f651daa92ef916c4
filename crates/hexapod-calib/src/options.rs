//! The settings of a calibration ([`CalibrationOptions`]) and the leg models it may fit
//! ([`LegModel`]: the classical leg `q = ρ − L`, the strut twist through the screw
//! `q = ρ − L + p·θ/2π` of docs/models.md §6b, or both with the better one kept by
//! cross-validation).

use crate::residual::ResidualKind;

/// Settings of [`calibrate`](crate::calibrate()).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct CalibrationOptions {
    /// Residual minimised by Levenberg–Marquardt (reported residuals are always explicit).
    pub residual: ResidualKind,
    /// Detect and exclude gross errors.
    pub robust: bool,
    /// Tukey biweight cut `c` in robust standard deviations (default 4.685).
    pub outlier_cut: f64,
    /// Largest fraction of a leg's readings that may be rejected (default 0.2).
    pub max_outlier_fraction: f64,
    /// Iteration limit of each Levenberg–Marquardt run (default 200).
    pub max_iterations: usize,
    /// Which leg model(s) to fit (default [`LegModel::Auto`]).
    pub model: LegModel,
    /// Folds of the cross-validation (default 5).
    pub folds: usize,
    /// Identify the joint axes' in-plane angles in the twist model where the data
    /// determine them (default true); otherwise only the lead, with the starting axes.
    pub identify_axes: bool,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            residual: ResidualKind::Explicit,
            robust: false,
            outlier_cut: 4.685,
            max_outlier_fraction: 0.2,
            max_iterations: 200,
            model: LegModel::Auto,
            folds: 5,
            identify_axes: true,
        }
    }
}

/// Which leg model the calibration fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum LegModel {
    /// `q = ρ − L`: offset and joint centres (7 unknowns).
    Classical,
    /// `q = ρ − L + p·θ/2π` (docs/models.md §6b): also the screw lead and, where the data
    /// determine them, the joint axes' in-plane angles (8 or 10 unknowns).
    Twist,
    /// Both; keeps the twist model on a leg only where it predicts better.
    #[default]
    Auto,
}

impl LegModel {
    /// `classical`, `twist` or `auto`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Classical => "classical",
            Self::Twist => "twist",
            Self::Auto => "auto",
        }
    }
}

impl std::str::FromStr for LegModel {
    type Err = String;

    /// The model of [`LegModel::name`]; the error says what was expected.
    fn from_str(name: &str) -> Result<Self, String> {
        match name {
            "classical" => Ok(Self::Classical),
            "twist" => Ok(Self::Twist),
            "auto" => Ok(Self::Auto),
            other => Err(format!(
                "expected \"classical\", \"twist\" or \"auto\", got {other:?}"
            )),
        }
    }
}

impl CalibrationOptions {
    /// Options with gross-error detection switched on or off.
    pub fn robust(mut self, robust: bool) -> Self {
        self.robust = robust;
        self
    }

    /// Options with an iteration limit for each Levenberg–Marquardt run (0 keeps the
    /// better start unrefined).
    pub fn max_iterations(mut self, iterations: usize) -> Self {
        self.max_iterations = iterations;
        self
    }

    /// Options minimising the given residual.
    pub fn residual(mut self, residual: ResidualKind) -> Self {
        self.residual = residual;
        self
    }

    /// Options fitting the given leg model(s).
    pub fn model(mut self, model: LegModel) -> Self {
        self.model = model;
        self
    }
}
