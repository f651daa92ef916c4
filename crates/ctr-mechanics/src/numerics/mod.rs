//! The numerical machinery the models share: the Dormand–Prince integrator ([`ode`]),
//! the shooting-Newton on a boundary-value residual ([`shooting`]), the set of equilibria a
//! multi-start search returns ([`Equilibria`]) and the low-discrepancy sequences that
//! spread starts and workspace samples ([`PointSequence`]); eigenvalues and singular values
//! with a capped iteration ([`spectrum`]).

mod equilibria;
mod low_discrepancy;
pub(crate) mod ode;
pub(crate) mod shooting;
pub(crate) mod spectrum;

pub use equilibria::{Equilibria, MAX_EQUILIBRIA};
pub use low_discrepancy::{MAX_DIMENSION, PointSequence, Sequence};
pub(crate) use ode::{DormandPrince, System};
