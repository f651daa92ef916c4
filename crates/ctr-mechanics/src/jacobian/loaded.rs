//! The tip-pose Jacobian of the externally loaded model ([`crate::LoadedModel`]), by central
//! differences of warm-started solves.
//!
//! Column k is (T(x + h_k e_k) ⊖ T(x − h_k e_k)) / 2h_k, with the position difference and the
//! rotation vector of R₊R₋ᵀ, each perturbed equilibrium found by Newton from the given one
//! ([`crate::LoadedModel::solve_near`]; a new model for translations and precurvatures).
//! Steps: h = 1e-5 rad for rotations, 1e-6 m for translations and 1e-5·max(κ_i, 1) 1/m for
//! precurvatures, with solves integrated to `options` (use a tolerance near 1e-12 so that
//! the integration noise, ~tolerance/h, stays below the O(h²) truncation error). The same
//! columns with steps 2h give the accuracy estimate ‖J_h − J_2h‖/(3‖J_h‖) (the O(h²) error
//! of J_h by Richardson's argument), returned with the Jacobian. Where breakpoints
//! coincide the pose is not differentiable in β and a central difference averages the two
//! one-sided derivatives.

use nalgebra::{Isometry3, Vector6};

use crate::{
    Actuation, Load, LoadedEquilibrium, LoadedModel, MAX_TUBES, MechanicsError, Options, Robot,
    TipJacobian,
};

/// The loaded Jacobian and its estimated relative error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedJacobian {
    /// The Jacobian (tip at the given equilibrium).
    pub jacobian: TipJacobian,
    /// ‖J_h − J_2h‖ / (3‖J_h‖), over the actuation and precurvature columns.
    pub error_estimate: f64,
}

fn pose_rate(plus: &Isometry3<f64>, minus: &Isometry3<f64>, h: f64) -> Vector6<f64> {
    let dp = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
    let w = (plus.rotation * minus.rotation.inverse()).scaled_axis() / (2.0 * h);
    Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z)
}

/// Which parameter a column perturbs.
#[derive(Debug, Clone, Copy)]
enum Parameter {
    Rotation(usize),
    Translation(usize),
    Curvature(usize),
}

/// The tip at the parameter moved by `delta`, warm-started from `eq`.
fn perturbed_tip(
    robot: &Robot,
    actuation: &Actuation,
    load: &Load,
    options: &Options,
    eq: &LoadedEquilibrium,
    parameter: Parameter,
    delta: f64,
) -> Result<Isometry3<f64>, MechanicsError> {
    let mut a = *actuation;
    let mut tubes = robot.tubes().to_vec();
    match parameter {
        Parameter::Rotation(i) => a.rotations_mut()[i] += delta,
        Parameter::Translation(i) => a.translations_mut()[i] += delta,
        Parameter::Curvature(i) => tubes[i].curvature += delta,
    }
    let robot = Robot::new(tubes)?;
    let model = LoadedModel::new(&robot, &a, load, options)?;
    Ok(model.solve_near(a.rotations(), eq)?.tip)
}

/// Column k of the 3n (rotations, translations, precurvatures) and its step h_k.
fn parameter(robot: &Robot, n: usize, k: usize) -> (Parameter, f64) {
    if k < n {
        (Parameter::Rotation(k), 1e-5)
    } else if k < 2 * n {
        (Parameter::Translation(k - n), 1e-6)
    } else {
        let i = k - 2 * n;
        (
            Parameter::Curvature(i),
            1e-5 * robot.tubes()[i].curvature.max(1.0),
        )
    }
}

/// The central difference of the tip pose along `parameter` with step `h`.
fn central_difference(
    robot: &Robot,
    actuation: &Actuation,
    load: &Load,
    options: &Options,
    eq: &LoadedEquilibrium,
    (parameter, h): (Parameter, f64),
) -> Result<Vector6<f64>, MechanicsError> {
    let plus = perturbed_tip(robot, actuation, load, options, eq, parameter, h)?;
    let minus = perturbed_tip(robot, actuation, load, options, eq, parameter, -h)?;
    Ok(pose_rate(&plus, &minus, h))
}

/// The loaded-model Jacobian at equilibrium `eq` of `robot` at `actuation` under `load`.
/// Allocates (a model per column); 4 solves per column.
pub fn loaded_jacobian(
    robot: &Robot,
    actuation: &Actuation,
    load: &Load,
    eq: &LoadedEquilibrium,
    options: &Options,
) -> Result<LoadedJacobian, MechanicsError> {
    let n = robot.len().min(MAX_TUBES);
    let mut fine = TipJacobian::zero(n, eq.tip);
    let mut coarse = TipJacobian::zero(n, eq.tip);
    for k in 0..3 * n {
        let (parameter, h) = parameter(robot, n, k);
        let mut columns = [Vector6::zeros(); 2];
        for (column, step) in columns.iter_mut().zip([h, 2.0 * h]) {
            *column = central_difference(robot, actuation, load, options, eq, (parameter, step))?;
        }
        for (jac, column) in [(&mut fine, columns[0]), (&mut coarse, columns[1])] {
            if k < 2 * n {
                jac.actuation.set_column(k, &column);
            } else {
                jac.precurvature.set_column(k - 2 * n, &column);
            }
        }
    }
    let difference = (fine.actuation - coarse.actuation).norm_squared()
        + (fine.precurvature - coarse.precurvature).norm_squared();
    let size = fine.actuation.norm_squared() + fine.precurvature.norm_squared();
    Ok(LoadedJacobian {
        jacobian: fine,
        error_estimate: (difference / size).sqrt() / 3.0,
    })
}

/// Only the actuation columns of [`loaded_jacobian`], at step h alone (2 solves per
/// column, no error estimate; the precurvature block is left zero): what inverse
/// kinematics needs at every iterate.
pub(crate) fn loaded_actuation_jacobian(
    robot: &Robot,
    actuation: &Actuation,
    load: &Load,
    eq: &LoadedEquilibrium,
    options: &Options,
) -> Result<TipJacobian, MechanicsError> {
    let n = robot.len().min(MAX_TUBES);
    let mut jacobian = TipJacobian::zero(n, eq.tip);
    for k in 0..2 * n {
        let column =
            central_difference(robot, actuation, load, options, eq, parameter(robot, n, k))?;
        jacobian.actuation.set_column(k, &column);
    }
    Ok(jacobian)
}
