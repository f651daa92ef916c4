//! The exact positive-definiteness test of the bound's quadratic form: the discrete
//! Riccati sweep over the broken Jacobi fields (module docs of [`super`]).

use nalgebra::{Cholesky, SMatrix};

use super::{MAX_PAIRS, MAX_STEPS, UniquenessTest, Weights, pair};
use crate::{MAX_TUBES, TubeSet};

impl UniquenessTest {
    /// Whether R + t·Σ c_ij γ_ij (δ_i − δ_j)² is positive definite.
    pub(super) fn positive_definite(&self, weights: &Weights, scale: f64) -> bool {
        match self.n {
            0 | 1 => true,
            2 => self.sweep::<2>(weights, scale),
            3 => self.sweep::<3>(weights, scale),
            4 => self.sweep::<4>(weights, scale),
            5 => self.sweep::<5>(weights, scale),
            _ => self.sweep::<MAX_TUBES>(weights, scale),
        }
    }

    /// The sweep from the tips to the plate on D = n tubes, in w = √(G J)·δ.
    fn sweep<const D: usize>(&self, weights: &Weights, scale: f64) -> bool {
        let mut p = SMatrix::<f64, D, D>::zeros();
        for j in (0..self.count).rev() {
            let Some(step) = self.step::<D>(j, &weights[j], scale) else {
                return false;
            };
            for _ in 0..step.count {
                let Some(pivot) = Cholesky::new(symmetric(step.pivot + p)) else {
                    return false;
                };
                // P ← (NS + CP)(C + SP)⁻¹ = (NS + CP) H⁻¹ S⁻¹, H = S⁻¹C + P.
                let y = pivot.solve(&(step.ns + p * step.c));
                p = symmetric(y.transpose() * step.s_inverse);
            }
        }
        // The plate: springs 1/L_ti of the transmissions; β_i = 0 fixes w_i(0) = 0.
        let first = if self.count > 0 {
            self.present[0]
        } else {
            TubeSet::EMPTY
        };
        for i in 0..D {
            let spring = 1.0 / self.transmission[i];
            if first.contains(i) && spring.is_finite() {
                p[(i, i)] += spring;
            } else {
                p.row_mut(i).fill(0.0);
                p.column_mut(i).fill(0.0);
                p[(i, i)] = 1.0;
            }
        }
        p.iter().all(|x| x.is_finite()) && Cholesky::new(symmetric(p)).is_some()
    }

    /// The step matrices of section `j`: N = t·G^{-1/2} Lap(c∘γ) G^{-1/2}, cut into steps
    /// with ‖N‖∞h² ≤ 1; `None` past [`MAX_STEPS`] (far beyond any certifiable coupling).
    fn step<const D: usize>(
        &self,
        j: usize,
        weights: &[f64; MAX_PAIRS],
        scale: f64,
    ) -> Option<Step<D>> {
        let r = &self.inverse_root_torsional;
        let coupling = &self.coupling[j];
        let mut n = SMatrix::<f64, D, D>::zeros();
        for i in 0..D {
            for l in i + 1..D {
                let c = coupling[pair(i, l)];
                if c != 0.0 {
                    let w = scale * c * weights[pair(i, l)];
                    n[(i, l)] = -w * r[i] * r[l];
                    n[(l, i)] = n[(i, l)];
                    n[(i, i)] += w * r[i] * r[i];
                    n[(l, l)] += w * r[l] * r[l];
                }
            }
        }
        let norm = n
            .row_iter()
            .map(|row| row.iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let count = (self.length[j] * norm.sqrt()).ceil().max(1.0);
        if !count.is_finite() || count > MAX_STEPS {
            return None;
        }
        let h = self.length[j] / count;
        let identity = SMatrix::<f64, D, D>::identity();
        let (c, s) = if norm == 0.0 {
            (identity, identity * h)
        } else {
            hyperbolic(&n, h)
        };
        let s_inverse = Cholesky::new(s)?.inverse();
        Some(Step {
            count: count as usize,
            pivot: symmetric(s_inverse * c),
            ns: n * s,
            c,
            s_inverse,
        })
    }
}

/// One step's matrices: C, S⁻¹, NS and S⁻¹C, and how many steps the section takes.
#[derive(Clone, Copy)]
struct Step<const D: usize> {
    count: usize,
    c: SMatrix<f64, D, D>,
    s_inverse: SMatrix<f64, D, D>,
    ns: SMatrix<f64, D, D>,
    pivot: SMatrix<f64, D, D>,
}

/// C = cosh(√N h) = Σ (Nh²)^k/(2k)! and S = sinh(√N h)/√N = h Σ (Nh²)^k/(2k+1)!, by
/// Horner. With x = ‖Nh²‖∞ ≤ 1 the series stop at the first K whose next term
/// x^{K+1}/(2K+2)! is below 1e-17 (K ≤ 9; S's tail is smaller still).
fn hyperbolic<const D: usize>(
    n: &SMatrix<f64, D, D>,
    h: f64,
) -> (SMatrix<f64, D, D>, SMatrix<f64, D, D>) {
    let identity = SMatrix::<f64, D, D>::identity();
    let x = n * (h * h);
    let size = x
        .row_iter()
        .map(|row| row.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let (mut terms, mut next) = (0_u32, 0.5 * size);
    while next > 1e-17 && terms < 9 {
        terms += 1;
        let k = f64::from(terms);
        next *= size / ((2.0 * k + 1.0) * (2.0 * k + 2.0));
    }
    let (mut c, mut s) = (identity, identity);
    for k in (1..=terms).rev() {
        let k = f64::from(k);
        c = identity + x * c / ((2.0 * k - 1.0) * (2.0 * k));
        s = identity + x * s / ((2.0 * k) * (2.0 * k + 1.0));
    }
    (symmetric(c), symmetric(s * h))
}

fn symmetric<const D: usize>(m: SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
    (m + m.transpose()) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_matches_cos_and_sin_for_one_mode() {
        let n = SMatrix::<f64, 1, 1>::new(-0.81);
        let (c, s) = hyperbolic(&n, 1.1);
        assert!((c[(0, 0)] - (0.9 * 1.1_f64).cos()).abs() < 1e-15);
        assert!((s[(0, 0)] - (0.9 * 1.1_f64).sin() / 0.9).abs() < 1e-15);
        let n = SMatrix::<f64, 1, 1>::new(0.64);
        let (c, s) = hyperbolic(&n, 1.25);
        assert!((c[(0, 0)] - 1.0_f64.cosh()).abs() < 1e-15);
        assert!((s[(0, 0)] - 1.0_f64.sinh() / 0.8).abs() < 1e-15);
    }
}
