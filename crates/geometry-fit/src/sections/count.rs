//! Step 3 of the section rule (see the parent module): the count. Each K is fitted,
//! scored by the correlated-residual BIC and admitted only when every section is long
//! enough and every free breakpoint separates significantly different curvatures; the
//! held breakpoints' significance for step 4.

use nalgebra::Point2;

use super::{Candidate, Rejection, SectionOptions, arcs_options};
use crate::{ArcsFit, FitError, FixedBreak, correlation_inflation, fit_arcs_with};

/// Step 3: the admissible count of least BIC, the candidates, √τ.
pub(super) fn choose(
    points: &[Point2<f64>],
    breaks: &[FixedBreak],
    max: usize,
    options: &SectionOptions,
    min_points: usize,
) -> Result<(ArcsFit, Vec<Candidate>, f64), FitError> {
    let first = breaks.len() + 1;
    let mut fits: Vec<(usize, Result<ArcsFit, FitError>)> = Vec::new();
    let mut inflation = 1.0;
    let mut closest = f64::INFINITY;
    let mut best: Option<f64> = None;
    let mut misses = 0;
    for k in first..=max {
        let result = fit_arcs_with(points, &arcs_options(k, breaks, min_points));
        if let Ok(fit) = &result {
            // τ of the closest fit so far (normally the most flexible; not a flexible fit
            // stuck in a poor local minimum)
            if fit.rms_residual <= closest {
                closest = fit.rms_residual;
                inflation = correlation_inflation(&fit.residuals);
            }
        }
        let score = result
            .as_ref()
            .ok()
            .filter(|fit| k == first || admissible(fit, inflation, options).is_none())
            .map(|fit| bic(fit, inflation));
        let failed = result.is_err() && k == first;
        fits.push((k, result));
        if failed {
            break;
        }
        match (score, best) {
            (Some(s), Some(b)) if s >= b => misses += 1,
            (None, _) => misses += 1,
            (Some(s), _) => {
                best = Some(s);
                misses = 0;
            }
        }
        if misses >= 2 {
            break;
        }
    }
    // the final τ is that of the closest fit; score every candidate with it
    let candidates: Vec<Candidate> = fits
        .iter()
        .map(|(k, result)| match result {
            Ok(fit) => Candidate {
                sections: *k,
                bic: bic(fit, inflation),
                rejected: if *k == first {
                    None
                } else {
                    admissible(fit, inflation, options)
                },
            },
            Err(_) => Candidate {
                sections: *k,
                bic: f64::NAN,
                rejected: Some(Rejection::Failed),
            },
        })
        .collect();
    let chosen = candidates
        .iter()
        .enumerate()
        .filter(|(_, c)| c.rejected.is_none())
        .min_by(|a, b| a.1.bic.total_cmp(&b.1.bic))
        .map(|(i, _)| i);
    let Some(chosen) = chosen else {
        // the first count failed: report why
        return Err(match fits.swap_remove(0).1 {
            Err(err) => err,
            Ok(_) => FitError::Degenerate {
                reason: "no section count could be fitted",
            },
        });
    };
    match fits.swap_remove(chosen).1 {
        Ok(fit) => Ok((fit, candidates, inflation)),
        Err(err) => Err(err),
    }
}

/// `n_eff ln(RSS/n) + m ln n_eff`, `n_eff = n/τ`.
fn bic(fit: &ArcsFit, inflation: f64) -> f64 {
    let n = fit.points as f64;
    let n_eff = (n / (inflation * inflation)).max(2.0);
    // ln(RSS/n) = 2 ln RMS: the square underflows for points at scales ≲ 1e-154, and a
    // floor on it would make the choice depend on the points' unit
    let log_mean_square = 2.0 * fit.rms_residual.max(f64::MIN_POSITIVE).ln();
    n_eff * log_mean_square + fit.parameters as f64 * n_eff.ln()
}

/// Why `fit` is not admissible (`None` when it is).
fn admissible(fit: &ArcsFit, inflation: f64, options: &SectionOptions) -> Option<Rejection> {
    for (j, s) in fit.sections.iter().enumerate() {
        if s.length < options.min_length {
            return Some(Rejection::Short {
                section: j,
                length: s.length,
            });
        }
    }
    for j in 1..fit.sections.len() {
        if fit.sections[j].fixed_start {
            continue;
        }
        let z = difference_z(fit, j - 1, inflation);
        if !z.is_finite() {
            return Some(Rejection::Undetermined);
        }
        if z < options.significance {
            return Some(Rejection::NotSignificant { section: j, z });
        }
    }
    None
}

/// `|κ_j − κ_{j+1}| / (√τ·σ)`, `NaN` when σ is not determined.
fn difference_z(fit: &ArcsFit, j: usize, inflation: f64) -> f64 {
    let gap = (fit.sections[j].curvature - fit.sections[j + 1].curvature).abs();
    match fit.curvature_difference_std(j) {
        Some(sigma) if sigma > 0.0 => gap / (inflation * sigma),
        _ => f64::NAN,
    }
}

/// The z of every held breakpoint in `fit`, with its arc length.
pub(super) fn held_significance(fit: &ArcsFit, inflation: f64) -> Vec<(f64, f64)> {
    fit.sections
        .iter()
        .enumerate()
        .skip(1)
        .filter(|(_, s)| s.fixed_start)
        .map(|(j, s)| {
            let z = difference_z(fit, j - 1, inflation);
            (s.start_arc_length, if z.is_nan() { 0.0 } else { z })
        })
        .collect()
}
