//! k-fold cross-validation of one leg's model: the readings kept are split by pose number
//! (pose k in fold k mod K); each fold is predicted by the model fitted, from all its
//! starts, on the other folds. The cross-validated RMS is that of every held-out
//! prediction error, in length units: what the calibration will do on poses it has not
//! seen, where the fit RMS only says how well it describes its own data.

use crate::fit::{Kind, LegProblem};

/// Cross-validated RMS of `kind` on the readings with `mask`, `folds` folds; `None` when a
/// training set would have fewer readings than twice the classical unknowns.
pub(crate) fn cross_validated_rms(
    problem: &LegProblem<'_>,
    kind: Kind,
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
        let fitted = problem.fit(kind, &train, None);
        let residuals = problem.residuals(&fitted.params);
        for k in (0..n).filter(|&k| mask[k] && k % folds == f) {
            ss += residuals[k] * residuals[k];
            count += 1;
        }
    }
    (count > 0).then(|| (ss / count as f64).sqrt())
}
