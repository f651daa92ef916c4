//! The fitted chain in the caller's units: sections with their σ from `σ²(JᵀJ)⁻¹`
//! (`σ² = RSS/(N − m)`, kept in the conditioned unit, rows and columns of held breakpoints
//! zero), point assignment,
//! residuals and the independent-points BIC `N ln(RSS/N) + m ln N`.

use nalgebra::DMatrix;

use super::chain::{Chain, Start, break_index, kappa_index};
use super::{ArcSection, ArcsFit, FixedBreak, solve};
use crate::frame::Frame;

/// The result in the caller's units.
pub(super) fn summarise(
    chain: &Chain<'_>,
    frame: &Frame,
    solution: &solve::Solution,
    free: &[usize],
    breaks: &[FixedBreak],
    fixed: &[(f64, usize, usize)],
) -> ArcsFit {
    let (k, n) = (chain.k, chain.local.len());
    let scale = frame.scale;
    let p = &solution.p;
    let m = free.len();
    let dof = n.saturating_sub(m);
    // σ in the caller's units: θ₀ unitless, s₀ and b_j lengths, κ_j inverse lengths
    let unit = |i: usize| {
        if i == 0 {
            1.0
        } else if i == 1 || i % 2 == 1 {
            scale
        } else {
            1.0 / scale
        }
    };
    let covariance = (dof > 0)
        .then(|| solve::inverse(&solution.jtj, m))
        .flatten()
        .map(|inverse| {
            let sigma2 = solution.rss / dof as f64;
            let size = chain.parameters();
            let mut c = DMatrix::zeros(size, size);
            for (a, &ia) in free.iter().enumerate() {
                for (b, &ib) in free.iter().enumerate() {
                    c[(ia, ib)] = inverse[a * m + b] * sigma2;
                }
            }
            c
        });
    let variance = |i: usize| {
        covariance
            .as_ref()
            .map(|c| c[(i, i)])
            .filter(|v| v.is_finite() && *v >= 0.0)
            .map(|v| v.sqrt() * unit(i))
    };
    let last_local = chain.local[n - 1];
    let mut first_rows = vec![usize::MAX; k];
    let mut last_rows = vec![0; k];
    for (i, &j) in solution.assignment.iter().enumerate() {
        first_rows[j] = first_rows[j].min(i);
        last_rows[j] = last_rows[j].max(i);
    }
    let sections = (0..k)
        .map(|j| {
            let s: &Start = &solution.starts[j];
            let length = if j + 1 < k {
                chain.length(p, j)
            } else {
                s.circle().arc_coordinate(&last_local).max(0.0)
            };
            let held = j > 0 && fixed.iter().any(|f| f.2 == j - 1);
            let start_std = if j == 0 {
                None
            } else if held {
                fixed
                    .iter()
                    .position(|f| f.2 == j - 1)
                    .map(|i| breaks[i].std)
            } else {
                variance(break_index(j - 1))
            };
            ArcSection {
                curvature: s.curvature / scale,
                curvature_std: variance(kappa_index(j)),
                length: length * scale,
                start: frame.global(&s.point),
                heading: s.heading,
                start_arc_length: if j == 0 {
                    0.0
                } else {
                    p[break_index(j - 1)] * scale
                },
                start_std,
                fixed_start: held,
                first: if first_rows[j] == usize::MAX {
                    0
                } else {
                    first_rows[j]
                },
                last: last_rows[j],
            }
        })
        .collect();
    let residuals: Vec<f64> = solution.residuals.iter().map(|r| r * scale).collect();
    let rss_local = solution.rss;
    let max = residuals.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let nf = n as f64;
    // On the local residuals: the same constant shift N ln(scale²) for every K.
    let bic = nf * (rss_local / nf).max(1e-300).ln() + m as f64 * nf.ln();
    ArcsFit {
        sections,
        points: n,
        rms_residual: (rss_local / nf).sqrt() * scale,
        max_residual: max,
        residuals,
        parameters: m,
        bic,
        iterations: solution.iterations,
        covariance,
        scale,
    }
}
