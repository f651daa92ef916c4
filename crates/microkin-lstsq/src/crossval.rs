//! k-fold cross-validation: the rows kept are split by row number (row k in fold
//! k mod K); each fold is predicted by the model refitted on the other folds. The
//! cross-validated RMS is that of every held-out prediction error: what a calibration will
//! do on measurements it has not seen, where the fit RMS only says how well it describes
//! its own data.

/// Cross-validated RMS over the rows with `mask` in `folds` folds (at least 2).
/// `predict(train)` fits on the rows of the mask `train` and returns the prediction error
/// of every row (a length, or its norm for a vector residual), or `None` when the fit
/// fails. `None` when a training set would have fewer than `min_train` rows, or a fit
/// failed.
pub fn cross_validated_rms(
    mask: &[bool],
    folds: usize,
    min_train: usize,
    mut predict: impl FnMut(&[bool]) -> Option<Vec<f64>>,
) -> Option<f64> {
    let folds = folds.max(2);
    let n = mask.len();
    let (mut ss, mut count) = (0.0, 0usize);
    for f in 0..folds {
        let train: Vec<bool> = (0..n).map(|k| mask[k] && k % folds != f).collect();
        if train.iter().filter(|t| **t).count() < min_train {
            return None;
        }
        let errors = predict(&train)?;
        for k in (0..n).filter(|&k| mask[k] && k % folds == f) {
            ss += errors[k] * errors[k];
            count += 1;
        }
    }
    (count > 0).then(|| (ss / count as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mean_predicts_held_out_rows_worse_than_it_fits_them() {
        // Model: a constant, fitted as the training mean. Held-out error of row k is
        // y_k − mean(train); compare with the closed form for 2 folds of 4 rows.
        let y = [1.0, 2.0, 4.0, 8.0];
        let mask = [true; 4];
        let cv = cross_validated_rms(&mask, 2, 1, |train| {
            let (s, c) = y
                .iter()
                .zip(train)
                .filter(|(_, t)| **t)
                .fold((0.0, 0.0), |(s, c), (v, _)| (s + v, c + 1.0));
            Some(y.iter().map(|v| v - s / c).collect())
        })
        .unwrap_or(f64::NAN);
        // Fold 0 holds rows 0, 2 (train mean 5): errors −4, −1; fold 1 holds rows 1, 3
        // (train mean 2.5): errors −0.5, 5.5.
        let expected = ((16.0 + 1.0 + 0.25 + 30.25) / 4.0_f64).sqrt();
        assert!((cv - expected).abs() < 1e-12, "{cv} vs {expected}");
        assert!(cross_validated_rms(&mask, 2, 3, |_| Some(vec![0.0; 4])).is_none());
    }
}
