//! Gross-error detection for one leg: iteratively reweighted least squares.
//!
//! Each IRLS pass refits the leg by Levenberg–Marquardt with weights `w(r/s)` of the
//! current explicit residuals, `s = 1.4826·MAD` the median absolute deviation scaled to a
//! Gaussian σ (Huber 1981; Hampel et al. 1986). A few Huber passes
//! (`w = min(1, c_H/|u|)`, `c_H = 1.345`) bring the fit near the bulk of the data, then
//! Tukey's biweight (`w = (1 − (u/c)²)²` for `|u| < c`, else 0, `c = 4.685` by default)
//! redescends: readings with `|r| ≥ c·s` get weight zero and are flagged. The flagged set
//! is capped (a fraction of the poses, at least [`MIN_KEPT`] kept, the remaining set still
//! identifiable; the smallest residuals are un-flagged first) and the leg is refitted
//! without them.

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
