//! k-fold cross-validation of one leg's model: the readings kept are split by pose number
//! (pose k in fold k mod K); each fold is predicted by the model refitted on the other
//! folds. The cross-validated RMS is that of every held-out prediction error, in length
//! units: what the calibration will do on poses it has not seen, where the fit RMS only
//! says how well it describes its own data.
//!
//! Each training fit is Levenberg–Marquardt started from the fit on all readings (the
//! model's structure, e.g. whether the twist axes are identified, is the one that fit
//! chose): the training optimum lies in the same basin, a few iterations away, so the
//! folds cost a fraction of a fit from every start. A fold whose warm fit fails (a
//! non-finite cost) is refitted from every start.

use crate::fit::{Kind, LegProblem, weights};

/// Cross-validated RMS of the model of `fitted` (its parameters on all readings with
/// `mask`: 7 classical, 8 or 10 twist) with `folds` folds; `None` when a training set
/// would have fewer readings than twice the classical unknowns.
pub(crate) fn cross_validated_rms(
    problem: &LegProblem<'_>,
    fitted: &[f64],
    mask: &[bool],
    folds: usize,
) -> Option<f64> {
    let folds = folds.max(2);
    let n = mask.len();
    let (mut ss, mut count) = (0.0, 0usize);
    for f in 0..folds {
        let train: Vec<bool> = (0..n).map(|k| mask[k] && k % folds != f).collect();
        if train.iter().filter(|t| **t).count() < 14 {
            return None;
        }
        let (mut params, cost, _) = problem.refine(fitted, &weights(&train), &problem.settings);
        if !cost.is_finite() || params.iter().any(|v| !v.is_finite()) {
            let kind = if fitted.len() == 7 {
                Kind::Classical
            } else {
                Kind::Twist
            };
            params = problem.fit(kind, &train, Some(fitted)).params;
        }
        let residuals = problem.residuals(&params);
        for k in (0..n).filter(|&k| mask[k] && k % folds == f) {
            ss += residuals[k] * residuals[k];
            count += 1;
        }
    }
    (count > 0).then(|| (ss / count as f64).sqrt())
}
