//! Fitting one model on a subset of the rows: the unidentifiable directions held, then
//! Levenberg–Marquardt on the rest, and the uncertainty of what was fitted.
//!
//! Identifiability is read from the SVD of the column-scaled Jacobian
//! (`microkin_lstsq::analyse`): while a singular value is at or below `rcond·σ₁`, one
//! unknown of its direction is held at its nominal value — the first robot unknown (in
//! report order) whose component is at least half the largest, else the largest — and the
//! analysis repeats on the remaining columns. The direction is reported in parameter names
//! (e.g. the common scale of the moduli, or a common rotation offset against the
//! registration's rotation about the insertion axis). σ of each fitted unknown comes from
//! s²(JᵀJ)⁻¹ at the solution, s² = RSS/(m − n) on the whitened residuals.

use faer::Mat;
use microkin_lstsq::{LmSettings, LmWorkspace, analyse, describe_direction, minimise};
use nalgebra::{DVector, Dyn};

use crate::error::CalibError;
use crate::problem::{CalibrationProblem, residual_count};

/// One model fitted on the rows of a mask.
#[derive(Debug, Clone)]
pub(crate) struct Fitted {
    /// Every unknown's internal value.
    pub(crate) values: Vec<f64>,
    /// Indices of the unknowns fitted.
    pub(crate) fitted: Vec<usize>,
    /// Unknowns held, with the direction (in parameter names) that made them.
    pub(crate) held: Vec<(usize, String)>,
    /// σ of each unknown (internal units; `None` where held).
    pub(crate) std: Vec<Option<f64>>,
    pub(crate) iterations: usize,
}

/// The Jacobian and residual sum of squares of `problem` at its base values.
pub(crate) fn jacobian_at(problem: &mut CalibrationProblem<'_>) -> (Mat<f64>, f64) {
    let m = residual_count(problem.rows);
    let n = problem.fitted.len();
    let p = DVector::from_iterator(n, problem.fitted.iter().map(|&j| problem.base[j]));
    let mut r = vec![0.0; m];
    let mut jac = Mat::zeros(m, n);
    microkin_lstsq::Problem::evaluate(problem, &p, &mut r, &mut jac);
    (jac, r.iter().map(|v| v * v).sum())
}

/// Scalar residuals the rows with nonzero weight give.
pub(crate) fn used_residuals(problem: &CalibrationProblem<'_>) -> usize {
    problem
        .rows
        .iter()
        .zip(problem.weights)
        .filter(|(_, w)| **w > 0.0)
        .map(|(r, _)| r.residuals())
        .sum()
}

/// Holds unknowns until the Jacobian at the base values has no direction at or below
/// `rcond`; returns what was held. `nominal` gives the value a held unknown takes.
pub(crate) fn hold_unidentifiable(
    problem: &mut CalibrationProblem<'_>,
    nominal: &[f64],
    rcond: f64,
) -> Result<Vec<(usize, String)>, CalibError> {
    let mut held = Vec::new();
    let used = used_residuals(problem);
    while !problem.fitted.is_empty() {
        let (jac, rss) = jacobian_at(problem);
        if !rss.is_finite() {
            return Err(CalibError::NotConverged {
                model: problem.evaluator.model().name(),
                iterations: 0,
            });
        }
        let analysis = analyse(&jac, used, rss, rcond);
        let Some(direction) = analysis.null_directions.first() else {
            break;
        };
        let unknowns = &problem.layout.unknowns;
        let names: Vec<String> = problem.fitted.iter().map(|&j| unknowns[j].name()).collect();
        let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let largest = direction.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let col = (0..direction.len())
            .find(|&c| {
                !unknowns[problem.fitted[c]].is_registration()
                    && direction[c].abs() >= 0.5 * largest
            })
            .or_else(|| (0..direction.len()).find(|&c| direction[c].abs() >= largest))
            .unwrap_or(0);
        let j = problem.fitted.remove(col);
        problem.base[j] = nominal[j];
        held.push((j, describe_direction(direction, &name_refs)));
    }
    Ok(held)
}

/// Fits the problem (its `fitted` unknowns from its base values) with the rows of nonzero
/// weight, holding what the data cannot determine.
pub(crate) fn fit(
    problem: &mut CalibrationProblem<'_>,
    nominal: &[f64],
    rcond: f64,
    settings: &LmSettings,
) -> Result<Fitted, CalibError> {
    let mut held = hold_unidentifiable(problem, nominal, rcond)?;
    let used = used_residuals(problem);
    let m = residual_count(problem.rows);
    let mut iterations = 0;
    for _ in 0..3 {
        let n = problem.fitted.len();
        if used <= n {
            return Err(CalibError::TooFewRows {
                measurements: used,
                parameters: n,
            });
        }
        let start = DVector::from_iterator(n, problem.fitted.iter().map(|&j| problem.base[j]));
        let mut ws = LmWorkspace::new(m.max(n), Dyn(n));
        let out = minimise(&mut ws, problem, &start, settings);
        iterations += out.iterations;
        if !out.converged || !out.cost.is_finite() {
            return Err(CalibError::NotConverged {
                model: problem.evaluator.model().name(),
                iterations,
            });
        }
        problem.base = problem.values(out.params.as_slice());
        // A direction the solution shows but the start did not: hold it and refit.
        let more = hold_unidentifiable(problem, nominal, rcond)?;
        if more.is_empty() {
            break;
        }
        held.extend(more);
    }
    let (jac, rss) = jacobian_at(problem);
    let analysis = analyse(&jac, used, rss, rcond);
    let mut std = vec![None; problem.base.len()];
    for (c, &j) in problem.fitted.iter().enumerate() {
        std[j] = Some(analysis.parameter_std[c]);
    }
    Ok(Fitted {
        values: problem.base.clone(),
        fitted: problem.fitted.clone(),
        held,
        std,
        iterations,
    })
}
