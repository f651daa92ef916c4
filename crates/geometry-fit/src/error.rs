//! Errors of the fitting crate.

use std::fmt;

/// Why a fit could not be computed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum FitError {
    /// Fewer points than the model has parameters.
    TooFewPoints {
        /// Points given.
        found: usize,
        /// Points needed.
        needed: usize,
    },
    /// A coordinate of point `index` (0-based) is NaN or infinite.
    NonFinite {
        /// 0-based index of the point.
        index: usize,
    },
    /// The points do not determine the model (all equal, or too few distinct points).
    Degenerate {
        /// What is degenerate.
        reason: &'static str,
    },
    /// The points are collinear and the method cannot represent a straight line (Kåsa).
    Collinear {
        /// The method that failed.
        method: &'static str,
    },
    /// An iterative fit did not converge.
    NotConverged {
        /// What was being fitted.
        what: &'static str,
        /// Iterations done.
        iterations: usize,
        /// RMS residual reached.
        rms: f64,
    },
}

impl fmt::Display for FitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooFewPoints { found, needed } => {
                write!(f, "{found} points given, at least {needed} needed")
            }
            Self::NonFinite { index } => {
                write!(
                    f,
                    "point {index} has a coordinate that is not a finite number"
                )
            }
            Self::Degenerate { reason } => write!(f, "the points do not determine a fit: {reason}"),
            Self::Collinear { method } => write!(
                f,
                "the points are collinear and the {method} fit cannot represent a straight line; \
                 use the geometric, Pratt, Taubin or Hyper fit"
            ),
            Self::NotConverged {
                what,
                iterations,
                rms,
            } => write!(
                f,
                "the {what} did not converge in {iterations} iterations (RMS residual {rms:e})"
            ),
        }
    }
}

impl std::error::Error for FitError {}
