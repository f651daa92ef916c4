//! The tip-pose Jacobian of any model at one actuation, at a chosen accuracy, with the
//! singular values of its unit-consistent scaling.
//!
//! Rows: tip position (m) then the orientation as a base-frame rotation rate ω (rad);
//! columns: rotations α_0…α_{n−1} (per rad) then translations β_0…β_{n−1} (per m), plus the
//! precurvature block (per 1/m) where computed ([`TipJacobian`]).
//!
//! - [`Accuracy::Fast`]: at the solver's own tolerances, what inverse kinematics uses at
//!   every iterate — bending analytic ([`crate::bending_jacobian`]); torsion by variational
//!   equations at `options.torsion.tolerance` ([`crate::torsion_jacobian`]); loaded by
//!   central differences of warm-started solves in the actuation only (2n solves, no
//!   precurvature block, no error estimate).
//! - [`Accuracy::Accurate`]: what `ctr jacobian` reports — the torsion equilibrium
//!   polished to an integration tolerance of [`ACCURATE_TORSION_TOLERANCE`] (Newton to
//!   1e-11 rad) and its variational Jacobian at that tolerance; the loaded model solved and
//!   differenced at [`ACCURATE_LOADED_TOLERANCE`] with steps h and 2h, whose difference is
//!   the error estimate ‖J_h − J_2h‖/(3‖J_h‖) ([`crate::loaded_jacobian`]).
//!
//! Singular values mix units unless the Jacobian is made unit-consistent: with L the
//! exposed backbone length (`scale_length`), the rotation rows and the translation columns
//! are multiplied by L, diag(1,1,1,L,L,L)·J·diag(1…1, L…L), so that every entry is a length
//! (m); the condition number is the ratio of the largest to the smallest.
//!
//! ```
//! use ctr_mechanics::{Accuracy, Configuration, ModelKind, Options, tip_jacobian};
//! // fixtures/ctr-three-tube.ron, as in the README's `ctr jacobian … --model bending`.
//! let text = include_str!("../../../../fixtures/ctr-three-tube.ron");
//! let config: Configuration = ron::Options::default()
//!     .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
//!     .from_str(text).unwrap();
//! let (robot, actuation) = config.validate().unwrap();
//! let j = tip_jacobian(&robot, &actuation, &ModelKind::Bending, &Options::default(),
//!     Accuracy::Accurate).unwrap();
//! assert!((j.scale_length - 0.1700).abs() < 5e-5);
//! assert!((j.singular_values[0] - 0.5807).abs() < 5e-5);
//! assert!((j.condition_number - 71.02).abs() < 5e-3);
//! ```

use nalgebra::DMatrix;

use super::loaded::loaded_actuation_jacobian;
use crate::model::{self, State};
use crate::numerics::spectrum::singular_values;
use crate::{
    Actuation, LoadedModel, LoadedOptions, MechanicsError, ModelKind, Options, Robot, Sections,
    TipJacobian, TorsionModel, TorsionOptions, bending_jacobian, loaded_jacobian, torsion_jacobian,
};

/// Integration tolerance of [`Accuracy::Accurate`] for the torsion model.
pub const ACCURATE_TORSION_TOLERANCE: f64 = 1e-10;

/// Integration tolerance of [`Accuracy::Accurate`] for the loaded model's differences
/// (their noise, ~tolerance/h, stays below the O(h²) truncation error).
pub const ACCURATE_LOADED_TOLERANCE: f64 = 1e-12;

/// Newton tolerance (rad) of [`Accuracy::Accurate`].
const ACCURATE_NEWTON_TOLERANCE: f64 = 1e-11;

/// How accurately [`tip_jacobian`] computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Accuracy {
    /// At the solvers' own tolerances (module docs).
    Fast,
    /// Polished and tightly integrated, with an error estimate where differenced.
    Accurate,
}

/// A Jacobian of one model at one actuation.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelJacobian {
    /// The Jacobian (tip at the model's returned equilibrium).
    pub jacobian: TipJacobian,
    /// S of the equilibrium (torsion and loaded models).
    pub stability: Option<f64>,
    /// Estimated relative error of a differenced Jacobian (loaded model, accurate).
    pub error_estimate: Option<f64>,
    /// The characteristic length L of the scaling (m): the exposed backbone length.
    pub scale_length: f64,
    /// Singular values of the scaled actuation Jacobian, largest first (m).
    pub singular_values: Vec<f64>,
    /// Largest over smallest singular value (∞ when the smallest is 0).
    pub condition_number: f64,
}

/// The tip-pose Jacobian of `model` at `actuation` (which must have passed
/// [`Robot::check`]), at the model's returned equilibrium (module docs).
pub fn tip_jacobian(
    robot: &Robot,
    actuation: &Actuation,
    model: &ModelKind,
    options: &Options,
    accuracy: Accuracy,
) -> Result<ModelJacobian, MechanicsError> {
    model.check(robot)?;
    let (jacobian, stability, error_estimate) = match (accuracy, model) {
        (_, ModelKind::Bending) => (bending_jacobian(robot, actuation), None, None),
        (Accuracy::Fast, _) => {
            let solved = model::solve(robot, actuation, model, options)?;
            let jacobian = state_jacobian(robot, actuation, model, options, &solved.state)?;
            (jacobian, solved.state.stability(), None)
        }
        (Accuracy::Accurate, ModelKind::Torsion) => {
            let rotations = actuation.rotations();
            let solution = TorsionModel::new(robot, actuation, options.torsion).solve(rotations)?;
            let tight = TorsionOptions {
                tolerance: ACCURATE_TORSION_TOLERANCE,
                newton_tolerance: ACCURATE_NEWTON_TOLERANCE,
                ..options.torsion
            };
            // Polished where Newton gets there at the tighter tolerance; otherwise the
            // search's equilibrium (good to its own Newton tolerance) is used as it is.
            let polished = TorsionModel::new(robot, actuation, tight)
                .solve_from(rotations, &solution.equilibrium.tip_angles)
                .unwrap_or(solution.equilibrium);
            let jacobian = torsion_jacobian(
                robot,
                actuation,
                &polished.tip_angles,
                ACCURATE_TORSION_TOLERANCE,
            )?;
            (jacobian, Some(polished.stability), None)
        }
        (Accuracy::Accurate, ModelKind::Loaded(load)) => {
            let tight = Options {
                torsion: TorsionOptions {
                    tolerance: ACCURATE_LOADED_TOLERANCE,
                    newton_tolerance: ACCURATE_NEWTON_TOLERANCE,
                    ..options.torsion
                },
                loaded: LoadedOptions {
                    tolerance: ACCURATE_LOADED_TOLERANCE,
                    newton_tolerance: ACCURATE_NEWTON_TOLERANCE,
                    ..options.loaded
                },
                ..*options
            };
            let eq = LoadedModel::new(robot, actuation, load, &tight)?
                .solve(actuation.rotations())?
                .equilibrium;
            let result = loaded_jacobian(robot, actuation, load, &eq, &tight)?;
            (
                result.jacobian,
                Some(eq.stability),
                Some(result.error_estimate),
            )
        }
    };
    let scale_length = Sections::new(robot, actuation).total_length().max(1e-6);
    let (singular_values, condition_number) = scaled_singular_values(&jacobian, scale_length)?;
    Ok(ModelJacobian {
        jacobian,
        stability,
        error_estimate,
        scale_length,
        singular_values,
        condition_number,
    })
}

/// The Jacobian of the equilibrium `state` of `model` at the solver's tolerance
/// ([`Accuracy::Fast`]).
pub(crate) fn state_jacobian(
    robot: &Robot,
    actuation: &Actuation,
    model: &ModelKind,
    options: &Options,
    state: &State,
) -> Result<TipJacobian, MechanicsError> {
    match (model, state) {
        (ModelKind::Torsion, State::Torsion(eq)) => {
            torsion_jacobian(robot, actuation, &eq.tip_angles, options.torsion.tolerance)
        }
        (ModelKind::Loaded(load), State::Loaded(eq)) => {
            loaded_actuation_jacobian(robot, actuation, load, eq, options)
        }
        _ => Ok(bending_jacobian(robot, actuation)),
    }
}

/// The singular values (largest first) and condition number of the actuation Jacobian
/// with its rotation rows and translation columns multiplied by `length`.
fn scaled_singular_values(
    jacobian: &TipJacobian,
    length: f64,
) -> Result<(Vec<f64>, f64), MechanicsError> {
    let n = jacobian.len();
    let rows = jacobian.actuation_rows();
    let scaled = DMatrix::from_fn(6, 2 * n, |r, c| {
        let row = if r >= 3 { length } else { 1.0 };
        let col = if c >= n { length } else { 1.0 };
        rows[r][c] * row * col
    });
    let mut values = singular_values(scaled, "tip Jacobian")?;
    values.sort_by(|a, b| b.total_cmp(a));
    let condition = match (values.first(), values.last()) {
        (Some(&hi), Some(&lo)) if lo > 0.0 => hi / lo,
        _ => f64::INFINITY,
    };
    Ok((values, condition))
}
