//! Levenberg–Marquardt on the chain: the points are re-assigned to sections at every
//! trial step, the Jacobian is by forward differences with the assignment held, and every
//! buffer is sized once before the iterations (none allocates).

use super::chain::{Chain, Normal, Start};

/// The converged chain: parameters, assignment, residuals and the normal matrix there.
pub(super) struct Solution {
    pub(super) p: Vec<f64>,
    pub(super) starts: Vec<Start>,
    pub(super) assignment: Vec<usize>,
    pub(super) residuals: Vec<f64>,
    pub(super) rss: f64,
    pub(super) iterations: usize,
    /// `JᵀJ` over the free parameters at the solution (row-major).
    pub(super) jtj: Vec<f64>,
}

const MAX_ITERATIONS: usize = 300;

/// Minimises the sum of squared residuals over the `free` parameters from `p`.
pub(super) fn levenberg_marquardt(
    chain: &Chain<'_>,
    mut p: Vec<f64>,
    free: &[usize],
    min_points: usize,
) -> Solution {
    let (n, k, m) = (chain.local.len(), chain.k, free.len());
    let mut starts = vec![Start::default(); k];
    let mut trial_starts = vec![Start::default(); k];
    let mut assignment = vec![0; n];
    let mut trial_assignment = vec![0; n];
    let mut r = vec![0.0; n];
    let mut r_trial = vec![0.0; n];
    let mut counts = vec![0; k];
    let mut current = vec![0; k];
    let mut normal = Normal::new(m, k);
    let mut a = vec![0.0; m * m];
    let mut step = vec![0.0; m];
    let mut candidate = p.clone();
    chain.starts(&p, &mut starts);
    chain.assign(&starts, &mut assignment);
    let mut rss = chain.residuals(&starts, &assignment, &mut r);
    for &j in &assignment {
        current[j] += 1;
    }
    let mut lambda = 1e-3;
    let mut iterations = 0;
    for iteration in 1..=MAX_ITERATIONS {
        iterations = iteration;
        chain.normal_equations(&mut p, free, &starts, (&assignment, &r), &mut normal);
        let (jtj, jtr) = (&normal.jtj, &normal.jtr);
        let gradient = jtr.iter().fold(0.0_f64, |g, v| g.max(v.abs()));
        if gradient <= 1e-14 * (1.0 + rss.sqrt()) {
            break;
        }
        let variance = rss / n.saturating_sub(m).max(1) as f64;
        let mut improved = false;
        while lambda < 1e12 {
            a.copy_from_slice(jtj);
            for i in 0..m {
                a[i * m + i] += lambda * jtj[i * m + i].max(1e-12);
            }
            for (s, g) in step.iter_mut().zip(jtr) {
                *s = -g;
            }
            if !cholesky_solve(&mut a, m, &mut step) {
                lambda *= 10.0;
                continue;
            }
            let predicted: f64 = -jtr.iter().zip(&step).map(|(g, s)| g * s).sum::<f64>();
            // Converged when the predicted reduction is negligible: 1e-12 of the RSS, or
            // 1e-4 of σ² = RSS/(n − m), a step of ≈ 0.01 σ in the parameters.
            if predicted <= 1e-12 * rss || predicted <= 1e-4 * variance {
                lambda = f64::INFINITY;
                improved = true;
                break;
            }
            candidate.copy_from_slice(&p);
            for (&index, s) in free.iter().zip(&step) {
                candidate[index] += s;
            }
            if !chain.lengths_positive(&candidate) {
                lambda *= 10.0;
                continue;
            }
            chain.starts(&candidate, &mut trial_starts);
            chain.assign(&trial_starts, &mut trial_assignment);
            if !chain.supported(&trial_assignment, min_points, &current, &mut counts) {
                lambda *= 10.0;
                continue;
            }
            let rss_new = chain.residuals(&trial_starts, &trial_assignment, &mut r_trial);
            if rss_new.is_finite() && rss_new < rss {
                let largest_step = step.iter().fold(0.0_f64, |g, v| g.max(v.abs()));
                let largest_p = candidate.iter().fold(0.0_f64, |g, v| g.max(v.abs()));
                let gain = rss - rss_new;
                // an RSS gain of 1 % of σ² moves the parameters by ≈ 0.1 of their σ:
                // converged for the statistics (flat directions, such as a breakpoint
                // between equal curvatures, would otherwise creep for many iterations)
                let small = gain <= 1e-12 * rss
                    || gain <= 1e-2 * variance
                    || largest_step <= 1e-12 * (1.0 + largest_p);
                std::mem::swap(&mut p, &mut candidate);
                std::mem::swap(&mut assignment, &mut trial_assignment);
                std::mem::swap(&mut starts, &mut trial_starts);
                std::mem::swap(&mut r, &mut r_trial);
                std::mem::swap(&mut current, &mut counts);
                rss = rss_new;
                lambda = (lambda * 0.1).max(1e-12);
                improved = true;
                if small {
                    lambda = f64::INFINITY;
                }
                break;
            }
            lambda *= 10.0;
        }
        if !improved || lambda.is_infinite() {
            break;
        }
    }
    // the normal matrix at the solution, for the covariance
    chain.normal_equations(&mut p, free, &starts, (&assignment, &r), &mut normal);
    Solution {
        p,
        starts,
        assignment,
        residuals: r,
        rss,
        iterations,
        jtj: normal.jtj,
    }
}

/// Solves `A x = b` in place for a symmetric positive definite `A` (row-major `m × m`,
/// overwritten by its Cholesky factor); `false` when `A` is not positive definite.
pub(super) fn cholesky_solve(a: &mut [f64], m: usize, b: &mut [f64]) -> bool {
    for j in 0..m {
        let mut d = a[j * m + j];
        for k in 0..j {
            d -= a[j * m + k] * a[j * m + k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j * m + j] = d;
        for i in j + 1..m {
            let mut v = a[i * m + j];
            for k in 0..j {
                v -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = v / d;
        }
    }
    // L y = b, then Lᵀ x = y
    for i in 0..m {
        let mut v = b[i];
        for k in 0..i {
            v -= a[i * m + k] * b[k];
        }
        b[i] = v / a[i * m + i];
    }
    for i in (0..m).rev() {
        let mut v = b[i];
        for k in i + 1..m {
            v -= a[k * m + i] * b[k];
        }
        b[i] = v / a[i * m + i];
    }
    true
}

/// `(JᵀJ)⁻¹` of a row-major normal matrix, `None` when it is singular.
pub(super) fn inverse(jtj: &[f64], m: usize) -> Option<Vec<f64>> {
    let mut out = vec![0.0; m * m];
    let mut factor = vec![0.0; m * m];
    let mut column = vec![0.0; m];
    for c in 0..m {
        factor.copy_from_slice(jtj);
        column.fill(0.0);
        column[c] = 1.0;
        if !cholesky_solve(&mut factor, m, &mut column) {
            return None;
        }
        for r in 0..m {
            out[r * m + c] = column[r];
        }
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}
