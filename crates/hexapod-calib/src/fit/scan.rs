//! Where to start the joint-axis angles of the twist model: a scan of the in-plane angles
//! (φ_a, φ_c) on a grid over [0, π)² (turning an axis by π flips the spin's sign, which the
//! lead absorbs), each cell scored by one Gauss–Newton step from the classical fit.
//!
//! At the classical fit p₇ with residuals r and column-scaled Jacobian Ĵ (m × 7), adding
//! the column t_k = θ_k(φ_a, φ_c)/2π of the lead (θ the strut spin of [`hexapod_model::Leg`])
//! lowers the linearised residual sum of squares by
//!
//! ```text
//! Δ = (tᵀr − bᵀN⁻¹Ĵᵀr)² / (tᵀt − bᵀN⁻¹b),   N = ĴᵀĴ, b = Ĵᵀt,
//! ```
//!
//! with the lead p = −(tᵀr − bᵀN⁻¹Ĵᵀr)/(tᵀt − bᵀN⁻¹b). The cells with the largest Δ start
//! the full fit. The spin depends on the angles smoothly and the residual surface has few
//! minima, so a 15° grid seeds the right basin; the fit then refines the angles.

use hexapod_model::{Leg, ScrewTwist};
use nalgebra::{SMatrix, SVector};

use super::LegProblem;
use crate::models::{Classical, LegModel};

/// Cells per angle (15° steps over 180°).
const GRID: usize = 12;
/// How many of the best cells start a full fit.
const KEEP: usize = 3;

/// The `KEEP` best `(lead, φ_a, φ_c)` starts for the readings with `mask`, best first.
pub(crate) fn best_axis_angles(
    problem: &LegProblem<'_>,
    classical: &[f64],
    mask: &[bool],
) -> Vec<(f64, f64, f64)> {
    let p7: [f64; 7] = std::array::from_fn(|i| classical.get(i).copied().unwrap_or(0.0));
    let obs = problem.observations;
    // Residuals and Jacobian rows of the classical fit, columns scaled to unit RMS.
    let rows: Vec<(f64, SVector<f64, 7>)> = obs
        .iter()
        .zip(mask)
        .filter(|(_, k)| **k)
        .map(|(o, _)| {
            let (r, g) = Classical.explicit(o, &p7);
            (r, SVector::from(g))
        })
        .collect();
    if rows.len() <= 8 {
        return Vec::new();
    }
    let mut scale = SVector::<f64, 7>::zeros();
    for (_, g) in &rows {
        scale += g.component_mul(g);
    }
    let scale = scale.map(|s| {
        let s = (s / rows.len() as f64).sqrt();
        if s > 0.0 && s.is_finite() { s } else { 1.0 }
    });
    let mut normal = SMatrix::<f64, 7, 7>::zeros();
    let mut jr = SVector::<f64, 7>::zeros();
    for (r, g) in &rows {
        let gs = g.component_div(&scale);
        normal += gs * gs.transpose();
        jr += gs * *r;
    }
    let Some(chol) = normal.cholesky() else {
        return Vec::new();
    };
    let y = chol.solve(&jr);
    let leg = Classical.leg(&p7);
    let active: Vec<usize> = (0..obs.len()).filter(|&k| mask[k]).collect();
    let mut cells: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(GRID * GRID);
    for i in 0..GRID {
        for j in 0..GRID {
            let (fa, fc) = (
                std::f64::consts::PI * i as f64 / GRID as f64,
                std::f64::consts::PI * j as f64 / GRID as f64,
            );
            let axes = problem.axes_at(fa, fc);
            let twisted = Leg {
                twist: Some(ScrewTwist {
                    lead: 1.0,
                    base_axis: axes.base_axis,
                    platform_axis: axes.platform_axis,
                }),
                ..leg
            };
            let (mut tt, mut tr) = (0.0, 0.0);
            let mut b = SVector::<f64, 7>::zeros();
            let mut finite = true;
            for (&k, (r, g)) in active.iter().zip(&rows) {
                let o = &obs[k];
                let t = twisted.state(&o.rotation, &o.translation).spin / std::f64::consts::TAU;
                finite &= t.is_finite();
                tt += t * t;
                tr += t * r;
                b += g.component_div(&scale) * t;
            }
            let schur = tt - b.dot(&chol.solve(&b));
            if !finite || schur.is_nan() || schur <= 1e-12 * tt.max(1e-300) {
                continue;
            }
            let num = tr - b.dot(&y);
            cells.push((num * num / schur, -num / schur, fa, fc));
        }
    }
    cells.sort_by(|a, b| b.0.total_cmp(&a.0));
    cells
        .into_iter()
        .take(KEEP)
        .map(|(_, lead, fa, fc)| (lead, fa, fc))
        .collect()
}
