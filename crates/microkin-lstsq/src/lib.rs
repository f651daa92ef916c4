//! Nonlinear least squares for the calibrations: Levenberg–Marquardt with column scaling
//! and Nielsen's damping rule on faer's QR ([`minimise`] on a [`Problem`]), identifiability
//! and uncertainty from the SVD of the column-scaled Jacobian ([`analyse`]), observability
//! indices of a measurement set ([`ObservabilityIndices`]) and k-fold cross-validation
//! ([`cross_validated_rms`]). Units are the problem's; nothing here knows what the
//! parameters mean.

mod crossval;
mod identifiability;
mod lm;
mod lstsq;

pub use crate::crossval::cross_validated_rms;
pub use crate::identifiability::{
    Identifiability, ObservabilityIndices, analyse, describe_direction,
};
pub use crate::lm::{LmOutcome, LmSettings, LmWorkspace, Problem, minimise};
