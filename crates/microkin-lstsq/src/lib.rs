//! Nonlinear least squares for the calibrations: Levenberg–Marquardt with column scaling
//! and Nielsen's damping rule on faer's QR ([`minimise`] on a [`Problem`]), identifiability
//! and uncertainty from the SVD of the column-scaled Jacobian ([`analyse`]), observability
//! indices of a measurement set ([`ObservabilityIndices`]) and k-fold cross-validation
//! ([`cross_validated_rms`]). Units are the problem's; nothing here knows what the
//! parameters mean.
//!
//! ```
//! use faer::Mat;
//! use microkin_lstsq::analyse;
//! // Two parameters whose columns always move together: only their sum is determined.
//! let together = Mat::from_fn(6, 2, |i, _| 1.0 + i as f64);
//! assert!(!analyse(&together, 6, 1e-6, 1e-8).is_identifiable());
//! // Columns that differ determine both.
//! let apart = Mat::from_fn(6, 2, |i, k| if k == 0 { 1.0 } else { i as f64 });
//! assert!(analyse(&apart, 6, 1e-6, 1e-8).is_identifiable());
//! ```

#![warn(missing_docs)]

mod crossval;
mod identifiability;
mod lm;
mod lstsq;

pub use crate::crossval::cross_validated_rms;
pub use crate::identifiability::{
    Identifiability, ObservabilityIndices, analyse, describe_direction,
};
pub use crate::lm::{LmOutcome, LmSettings, LmWorkspace, Problem, minimise};
