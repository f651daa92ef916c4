//! Gross-error detection for one leg: iteratively reweighted least squares.
//!
//! Each IRLS pass refits the leg by Levenberg–Marquardt with weights `w(r/s)` of the
//! current explicit residuals, `s = 1.4826·MAD` the median absolute deviation scaled to a
//! Gaussian σ (Huber 1981; Hampel et al. 1986). A few Huber passes
//! (`w = min(1, c_H/|u|)`, `c_H = 1.345`) bring the fit near the bulk of the data, then
//! Tukey's biweight (`w = (1 − (u/c)²)²` for `|u| < c`, else 0, `c = 4.685` by default)
//! redescends: readings with `|r| ≥ c·s` get weight zero and are flagged. On a large set
//! the passes weigh an even sample of at most [`IRLS_READINGS`] readings (every k-th), so
//! that their cost does not grow with the set; flagging and refitting use every reading. The flagged set
//! is capped (a fraction of the poses, at least [`MIN_KEPT`] kept, the remaining set still
//! identifiable; the smallest residuals are un-flagged first) and the leg is refitted
//! without them, from every start of its model again (a fit dragged far off by a gross
//! error is no start for the refit). The refit is checked: its residuals are flagged
//! again, and the refit repeated, until the flagged set no longer changes (at most four
//! rounds). Detection runs in whichever model is being fitted, so a missing model term
//! (the strut twist) is not mistaken for gross errors.
//!
//! Readings written with a fixed number of decimals (the real BORA set: 0.1 µm) have a
//! resolution; once a model fits to a fraction of it, the MAD measures rounding rather
//! than the sensor, and model error of two or three resolution steps would sit in its
//! "tails". A gross error is a reading wrong by far more than its resolution, so no
//! reading within [`RESOLUTION_STEPS`] steps of its fit is flagged (the resolution is the
//! largest power of ten of which every reading is a multiple, see [`reading_resolution`]).

use crate::fit::{Fitted, Kind, LegProblem};
use crate::measurement::Observation;
use microkin_lstsq::LmSettings;

/// Fewest readings a leg keeps after rejection: twice the number of unknowns.
pub const MIN_KEPT: usize = 14;

/// Huber's tuning constant (95 % Gaussian efficiency).
const HUBER: f64 = 1.345;

/// Robust scale `1.4826·median(|r_k − median(r)|)` over the readings with `active[k]`.
pub(crate) fn mad_scale(residuals: &[f64], active: &[bool], scratch: &mut Vec<f64>) -> f64 {
    scratch.clear();
    scratch.extend(
        residuals
            .iter()
            .zip(active)
            .filter(|(_, a)| **a)
            .map(|(r, _)| *r),
    );
    let centre = median(scratch);
    for v in scratch.iter_mut() {
        *v = (*v - centre).abs();
    }
    1.482_602_218_505_602 * median(scratch)
}

fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// The weight functions of the two IRLS phases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Weight {
    Huber,
    Tukey(f64),
}

impl Weight {
    /// Weight of a standardised residual `u = r/s`.
    pub(crate) fn of(self, u: f64) -> f64 {
        match self {
            Self::Huber => {
                if u.abs() <= HUBER {
                    1.0
                } else {
                    HUBER / u.abs()
                }
            }
            Self::Tukey(c) => {
                if u.abs() < c {
                    let x = u / c;
                    (1.0 - x * x).powi(2)
                } else {
                    0.0
                }
            }
        }
    }
}

/// Most readings the IRLS passes weigh (a larger set is sampled evenly).
const IRLS_READINGS: usize = 5000;

/// Rounds of "flag, refit from every start" after IRLS.
const ROUNDS: usize = 4;

/// Residuals within this many resolution steps of the fit are never gross errors.
pub const RESOLUTION_STEPS: f64 = 5.0;

/// The readings' resolution: the largest power of ten 10⁻ᵏ (k = 0…9) of which every
/// reading is a multiple to 1e-6 of the step; 0 when there is none (full-precision data).
///
/// ```
/// assert_eq!(hexapod_calib::reading_resolution(&[115.3537, 112.1702, 110.0]), 1e-4);
/// assert_eq!(hexapod_calib::reading_resolution(&[1.0 / 3.0]), 0.0);
/// ```
pub fn reading_resolution(readings: &[f64]) -> f64 {
    (0..=9)
        .map(|k| 10f64.powi(-k))
        .find(|step| {
            readings.iter().all(|q| {
                let x = q / step;
                (x - x.round()).abs() <= 1e-6
            })
        })
        .unwrap_or(0.0)
}

/// The smallest robust scale of a leg's residuals: never less than 1e-9 of the leg
/// length, nor than [`RESOLUTION_STEPS`] steps of the readings' resolution over `cut`.
fn scale_floor(problem: &LegProblem<'_>, params: &[f64], cut: f64) -> f64 {
    let obs = problem.observations;
    let readings: Vec<f64> = obs.iter().map(|o| o.reading).collect();
    let offset = params.first().copied().unwrap_or(0.0);
    (1e-9
        * obs
            .iter()
            .map(|o| (o.reading + offset).abs())
            .fold(1.0_f64, f64::max))
    .max(RESOLUTION_STEPS * reading_resolution(&readings) / cut.max(1e-300))
}

/// Residuals of an ordinary fit beyond this many robust scales are gross errors: a
/// Gaussian sample of 10⁶ readings stays within 5 σ, and a model term left out (the strut
/// twist in the classical model) moves the whole residual curve, not one reading.
pub(crate) const GROSS_ERROR_SCALES: f64 = 10.0;

/// ... and beyond this fraction of the leg length: a reading wrong by that much (a typed
/// digit, a reading of another leg) moves the fitted joints by a sizeable part of the
/// hexapod. Lab sets with millimetre slips (2.8 mm on 155 mm legs in a real BORA set) are
/// left to the ordinary fit, whose residuals show them, and to `robust`.
pub(crate) const GROSS_ERROR_LENGTH: f64 = 0.1;

/// The gross error an ordinary fit `params` of the leg leaves, if any: the 0-based
/// observation of the largest residual, the residual and the robust scale, when that
/// residual is beyond [`GROSS_ERROR_SCALES`] robust scales (1.4826·MAD, floored as in
/// [`robust_fit`] with the cut `cut`) and [`GROSS_ERROR_LENGTH`] of the median leg length.
pub(crate) fn gross_error(
    problem: &LegProblem<'_>,
    params: &[f64],
    cut: f64,
) -> Option<(usize, f64, f64)> {
    let residuals = problem.residuals(params);
    let all = vec![true; residuals.len()];
    let mut scratch = Vec::with_capacity(residuals.len());
    let scale = mad_scale(&residuals, &all, &mut scratch).max(scale_floor(problem, params, cut));
    let length = median_length(problem, params);
    let (worst, r) = residuals
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
    (r.abs() > GROSS_ERROR_SCALES * scale && r.abs() > GROSS_ERROR_LENGTH * length)
        .then_some((worst, r, scale))
}

/// The median leg length |q + L| over the observations, with the offset of `params`.
pub(crate) fn median_length(problem: &LegProblem<'_>, params: &[f64]) -> f64 {
    let offset = params.first().copied().unwrap_or(0.0);
    let mut lengths: Vec<f64> = problem
        .observations
        .iter()
        .map(|o| (o.reading + offset).abs())
        .collect();
    median(&mut lengths)
}

/// Robust fit of one leg in `kind`, starting from the ordinary fit `start`: the final fit
/// without the flagged readings and the kept mask.
pub(crate) fn robust_fit(
    problem: &LegProblem<'_>,
    kind: Kind,
    start: &Fitted,
    cut: f64,
    max_fraction: f64,
) -> (Fitted, Vec<bool>) {
    let n = problem.observations.len();
    let all = vec![true; n];
    let mut p = start.params.clone();
    // IRLS on at most IRLS_READINGS readings (every k-th): the weights' passes cost
    // O(passes · n) otherwise; the flagging rounds below use every reading.
    let stride = n.div_ceil(IRLS_READINGS).max(1);
    let sample: Vec<Observation> = problem
        .observations
        .iter()
        .step_by(stride)
        .copied()
        .collect();
    let irls = LegProblem {
        observations: &sample,
        nominal: problem.nominal,
        axes: problem.axes,
        lead: problem.lead,
        identify_axes: problem.identify_axes,
        settings: problem.settings,
        residual: problem.residual,
    };
    let m = sample.len();
    let sampled = vec![true; m];
    let mut sqrt_w = vec![1.0; m];
    let mut scratch = Vec::with_capacity(n);
    // Scale floor: readings are never standardised by less than 1e-9 of the leg length,
    // nor flagged within RESOLUTION_STEPS steps of their resolution.
    let floor = scale_floor(problem, &p, cut);
    let pass = LmSettings {
        max_iterations: problem.settings.max_iterations.min(5),
        ..problem.settings
    };
    for (weight, passes) in [(Weight::Huber, 10), (Weight::Tukey(cut), 30)] {
        for _ in 0..passes {
            let residuals = irls.residuals(&p);
            let scale = mad_scale(&residuals, &sampled, &mut scratch).max(floor);
            let mut change = 0.0_f64;
            for (w, r) in sqrt_w.iter_mut().zip(&residuals) {
                let new = weight.of(r / scale).sqrt();
                change = change.max((new - *w).abs());
                *w = new;
            }
            // One pass needs only a few iterations: the weights change anyway.
            let (q, cost, _) = irls.refine(&p, &sqrt_w, &pass);
            if cost.is_finite() && q.iter().all(|v| v.is_finite()) {
                p = q;
            }
            if change < 1e-4 {
                break;
            }
        }
    }
    let mut kept = all.clone();
    let mut fitted = start.clone();
    for round in 0..ROUNDS {
        let residuals = problem.residuals(&p);
        let scale = mad_scale(&residuals, &all, &mut scratch).max(floor);
        let flags = flag(problem, &p, &residuals, cut * scale, max_fraction);
        if round > 0 && flags == kept {
            break;
        }
        kept = flags;
        fitted = problem.fit(kind, &kept, Some(&p));
        p = fitted.params.clone();
    }
    (fitted, kept)
}

/// The kept mask: readings with `|r| ≥ threshold` flagged, largest first, within the cap
/// (a fraction of the readings, at least [`MIN_KEPT`] kept) and un-flagging the smallest
/// until the rest identifies `params`.
fn flag(
    problem: &LegProblem<'_>,
    params: &[f64],
    residuals: &[f64],
    threshold: f64,
    max_fraction: f64,
) -> Vec<bool> {
    let n = residuals.len();
    let mut flagged: Vec<usize> = (0..n)
        .filter(|&k| residuals[k].is_nan() || residuals[k].abs() >= threshold)
        .collect();
    flagged.sort_by(|&a, &b| residuals[b].abs().total_cmp(&residuals[a].abs()));
    let fraction_cap = (max_fraction.clamp(0.0, 1.0) * n as f64).floor() as usize;
    flagged.truncate(fraction_cap.min(n.saturating_sub(MIN_KEPT)));
    loop {
        let mut kept = vec![true; n];
        for &k in &flagged {
            kept[k] = false;
        }
        if flagged.is_empty() || problem.identifiability(params, &kept).is_identifiable() {
            return kept;
        }
        flagged.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mad_of_a_known_sample() {
        // residuals 1..=9 with one wild value: median 5, |r−5| = 4,3,2,1,0,1,2,3,995 → MAD 2
        let r = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 1000.0];
        let s = mad_scale(&r, &[true; 9], &mut Vec::new());
        assert!((s - 2.0 * 1.482_602_218_505_602).abs() < 1e-12);
        // inactive readings are ignored
        let mut active = [true; 9];
        active[8] = false;
        let s = mad_scale(&r, &active, &mut Vec::new());
        assert!((s - 2.0 * 1.482_602_218_505_602).abs() < 1e-12);
    }

    #[test]
    fn weights_redescend() {
        let t = Weight::Tukey(4.685);
        assert!((t.of(0.0) - 1.0).abs() < 1e-15);
        assert!(t.of(4.0) > 0.0 && t.of(4.0) < t.of(2.0));
        assert!(t.of(4.7) == 0.0 && t.of(-100.0) == 0.0);
        assert!((Weight::Huber.of(2.69) - 0.5).abs() < 1e-12);
    }
}
