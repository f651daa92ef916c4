//! What can go wrong in a calibration: bad input (a row that does not fit the robot, a
//! non-finite value, too few rows) or a numerical failure (no convergence).

use ctr_mechanics::MechanicsError;

/// A calibration error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibError {
    /// Row `row` (0-based) does not have one value per tube.
    #[error("{field}: expected {expected} values (one per tube of the robot), found {found}")]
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
    #[error("{field}: expected {expected}, got {value}")]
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
    #[error("actuation: {error}")]
    Actuation {
        /// 0-based row.
        row: usize,
        /// Why.
        error: MechanicsError,
    },
    /// Fewer scalar measurements than the parameters the data could determine.
    #[error(
        "{measurements} scalar measurements (3 per tip, 1 per curvature) cannot identify \
         {parameters} parameters: measure more rows"
    )]
    TooFewRows {
        /// Scalar measurements used (3 per tip, 1 per curvature).
        measurements: usize,
        /// Parameters to identify.
        parameters: usize,
    },
    /// Levenberg–Marquardt did not converge.
    #[error(
        "the {model} calibration did not converge in {iterations} iterations: check the \
         measurements against the robot file (units, tube order), or try --robust"
    )]
    NotConverged {
        /// The model.
        model: &'static str,
        /// Iterations run.
        iterations: usize,
    },
    /// The torsion model's gravity load does not fit the robot (a tube without `density`).
    #[error("gravity: {error}")]
    Load {
        /// Why.
        error: MechanicsError,
    },
    /// The model could not be evaluated at the nominal robot.
    #[error("the model failed at the nominal robot: {error}")]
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

    /// The measurement the error is about, as a path with 0-based indices into the
    /// measurement rows (`measurements[4].rotations`, `measurements[4]`), or `None` when it is about no one
    /// row.
    pub fn field_path(&self) -> Option<String> {
        match self {
            Self::TubeCount { row, field, .. } | Self::InvalidValue { row, field, .. } => {
                Some(format!("measurements[{row}].{field}"))
            }
            Self::Actuation { row, .. } => Some(format!("measurements[{row}]")),
            _ => None,
        }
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
