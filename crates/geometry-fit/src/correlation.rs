//! Variance inflation for serially correlated residuals.
//!
//! Neighbouring centreline points share pixels (the ridge filter smooths over ≈ 2σ), so
//! their errors are correlated and a least-squares σ that assumes independence is too small.
//! For a stationary series with autocorrelation ρ_k the variance of a mean is inflated by
//! τ = 1 + 2 Σ_{k≥1} ρ_k (the integrated autocorrelation time; the effective sample size is
//! n/τ). ρ_k is estimated from the residuals in order and the sum truncated by Geyer's
//! (1992) initial positive sequence rule: pairs ρ_{2m−1} + ρ_{2m} are added while positive.
//! The same factor applied to a fitted parameter's σ is the usual approximation (Box &
//! Jenkins); it is exact for a mean and conservative-to-fair for slowly varying regressors.
//! The sum is also truncated at lag `2√n + 10`, so that the cost stays O(n^{3/2}) when a
//! misfit model leaves residuals positively correlated over the whole series (Geyer's rule
//! alone would then sum n/2 lags, O(n²)).

/// √τ ≥ 1 for residuals in path order (1 when fewer than 8).
///
/// ```
/// use geometry_fit::correlation_inflation;
/// let alternating: Vec<f64> = (0..100).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
/// assert_eq!(correlation_inflation(&alternating), 1.0);
/// let smooth: Vec<f64> = (0..100).map(|i| (i as f64 / 8.0).sin()).collect();
/// assert!(correlation_inflation(&smooth) > 3.0);
/// ```
pub fn correlation_inflation(residuals: &[f64]) -> f64 {
    let n = residuals.len();
    if n < 8 {
        return 1.0;
    }
    let mean = residuals.iter().sum::<f64>() / n as f64;
    let c0 = residuals.iter().map(|e| (e - mean).powi(2)).sum::<f64>();
    if c0 <= 0.0 {
        return 1.0;
    }
    let rho = |k: usize| {
        residuals
            .windows(k + 1)
            .map(|w| (w[0] - mean) * (w[k] - mean))
            .sum::<f64>()
            / c0
    };
    let mut tau = 1.0;
    let mut k = 1;
    let max_lag = (n / 2).min(2 * (n as f64).sqrt() as usize + 10);
    while k + 1 < max_lag {
        let pair = rho(k) + rho(k + 1);
        if pair <= 0.0 {
            break;
        }
        tau += 2.0 * pair;
        k += 2;
    }
    tau.max(1.0).sqrt()
}
