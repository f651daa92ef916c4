//! Tip Jacobians ∂(v, ω)/∂(actuation) of each model: the bending model's in closed form
//! ([`bending_jacobian`]), the torsion model's from its variational equations
//! ([`torsion_jacobian`]), the loaded model's by central differences
//! ([`loaded_jacobian`]), and the Jacobian of whichever model a command chose, with its
//! accuracy and singular values ([`tip_jacobian`]).

mod bending;
mod loaded;
mod model;
mod torsion;

pub use bending::{
    ActuationMatrix, MAX_ACTUATIONS, PrecurvatureMatrix, TipJacobian, bending_jacobian,
};
pub use loaded::{LoadedJacobian, loaded_jacobian};
pub(crate) use model::state_jacobian;
pub use model::{
    ACCURATE_LOADED_TOLERANCE, ACCURATE_TORSION_TOLERANCE, Accuracy, ModelJacobian, tip_jacobian,
};
pub(crate) use torsion::torsion_group_jacobian;
pub use torsion::torsion_jacobian;
