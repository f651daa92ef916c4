//! k-fold cross-validation of one leg's model (`microkin-lstsq`'s folds: pose k in fold
//! k mod K, each fold predicted by the model refitted on the other folds), in length units.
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
    microkin_lstsq::cross_validated_rms(mask, folds, 14, |train| {
        let (mut params, cost, _) = problem.refine(fitted, &weights(train), &problem.settings);
        if !cost.is_finite() || params.iter().any(|v| !v.is_finite()) {
            let kind = if fitted.len() == 7 {
                Kind::Classical
            } else {
                Kind::Twist
            };
            params = problem.fit(kind, train, Some(fitted)).params;
        }
        Some(problem.residuals(&params))
    })
}
