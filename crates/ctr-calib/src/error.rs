//! What can go wrong in a calibration: bad input (a row that does not fit the robot, a
//! non-finite value, too few rows) or a numerical failure (no convergence).

use ctr_mechanics::MechanicsError;

/// A calibration error.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum CalibError {
    /// Row `row` (0-based) does not have one value per tube.
    TubeCount {
        /// 0-based row.
        row: usize,
        /// The field (`rotations` or `translations`).
        field: &'static str,
        /// Tubes of the robot.
        expected: usize,
        /// Values in the row.
        found: usize,
    },
    /// A non-finite (or, for a standard deviation, non-positive) value.
    InvalidValue {
        /// 0-based row.
        row: usize,
        /// The field.
        field: &'static str,
        /// The value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// The actuation of a row is not one the robot can take.
    Actuation {
        /// 0-based row.
        row: usize,
        /// Why.
        error: MechanicsError,
    },
    /// Fewer scalar measurements than the parameters the data could determine.
    TooFewRows {
        /// Scalar measurements used (3 per tip, 1 per curvature).
        measurements: usize,
        /// Parameters to identify.
        parameters: usize,
    },
    /// Levenberg–Marquardt did not converge.
    NotConverged {
        /// The model.
        model: &'static str,
        /// Iterations run.
        iterations: usize,
    },
    /// The torsion model's gravity load does not fit the robot (a tube without `density`).
    Load {
        /// Why.
        error: MechanicsError,
    },
    /// The model could not be evaluated at the nominal robot.
    Model {
        /// Why.
        error: MechanicsError,
    },
}

impl CalibError {
    /// Whether the error is bad input (exit 2) rather than a numerical failure (exit 1).
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, Self::NotConverged { .. } | Self::Model { .. })
    }

    /// The 0-based row the error is about, if any.
    pub fn row(&self) -> Option<usize> {
        match self {
            Self::TubeCount { row, .. }
            | Self::InvalidValue { row, .. }
            | Self::Actuation { row, .. } => Some(*row),
            _ => None,
        }
    }
}

impl std::fmt::Display for CalibError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::TubeCount {
                field,
                expected,
                found,
                ..
            } => write!(
                f,
                "{field}: expected {expected} values (one per tube of the robot), found {found}"
            ),
            Self::InvalidValue {
                field,
                value,
                expected,
                ..
            } => write!(f, "{field}: expected {expected}, got {value}"),
            Self::Actuation { error, .. } => write!(f, "actuation: {error}"),
            Self::TooFewRows {
                measurements,
                parameters,
            } => write!(
                f,
                "{measurements} scalar measurements (3 per tip, 1 per curvature) cannot identify \
                 {parameters} parameters: measure more rows"
            ),
            Self::NotConverged { model, iterations } => write!(
                f,
                "the {model} calibration did not converge in {iterations} iterations: check the \
                 measurements against the robot file (units, tube order), or try --robust"
            ),
            Self::Load { error } => write!(f, "gravity: {error}"),
            Self::Model { error } => write!(f, "the model failed at the nominal robot: {error}"),
        }
    }
}

impl std::error::Error for CalibError {}
