//! A uniqueness certificate for the torsion model's equilibrium (MODELS.md §3): when it
//! holds, the equilibrium at an actuation is unique (over every winding of every tube),
//! stable, and one Newton solve finds it; no multi-start search is needed.
//!
//! **Energy.** With ψ_i(s) tube i's angle in the Bishop frame on [β_i, ℓ_i], k_i = E_iI_i,
//! g_i = G_iJ_i, m_i(s) = k_i κ_i(s) (κ_i = 0 where tube i is straight) and K(s) = Σ k_j
//! over the tubes present, the bending energy minimised over the common curvature is
//! ½(Σ k_iκ_i² − |Σ m_j e^{iψ_j}|²/K), so up to a constant the elastic energy is
//!
//! ```text
//! E[ψ] = Σ_i ½ g_i ∫_{β_i}^{ℓ_i} ψ_i'² ds − ∫ Σ_{i<j} c_ij(s) cos(ψ_i − ψ_j) ds,
//! c_ij = m_i m_j / K,            ψ_i(β_i) = α_i,
//! ```
//!
//! *derived*: its Euler–Lagrange equations are g_i ψ_i'' = Σ_j c_ij sin(ψ_i − ψ_j), i.e.
//! u_iz' = (m_i/(g_iK)) Σ_j m_j sin(ψ_i − ψ_j) of §3; the natural boundary condition is
//! the torque-free tip u_iz(ℓ_i) = 0; on the straight transmission [β_i, 0] (c = 0) ψ_i is
//! linear, so ψ_i(0) = α_i − β_i u_iz(0). The equilibria are exactly its stationary points.
//!
//! **Second variation.** Along ψ + εδ (δ_i(β_i) = 0, free at the tips):
//!
//! ```text
//! d²E/dε² = Σ_i g_i ∫ δ_i'² + ∫ Σ_{i<j} c_ij cos(ψ_i − ψ_j) (δ_i − δ_j)².
//! ```
//!
//! *Convexity argument.* If a bound cos(ψ_i − ψ_j) ≥ γ_ij(s) holds on a convex set 𝒦 of
//! angle fields that contains every equilibrium, and the quadratic form
//! Q_γ[δ] = Σ g_i ∫ δ_i'² + ∫ Σ c_ij γ_ij (δ_i − δ_j)² is positive definite, then two
//! equilibria ψ_a ≠ ψ_b would give f(t) = E[ψ_a + t(ψ_b − ψ_a)] with f'(0) = f'(1) = 0 and
//! f'' ≥ Q_γ[ψ_b − ψ_a] > 0 on [0, 1]: impossible. So there is at most one equilibrium, and
//! (E bounded below and coercive in H¹) exactly one, a strict minimum: stable.
//! - **Every rotation**: γ = −1 and 𝒦 everything. The form does not depend on α, so one
//!   verdict covers every rotation at these translations. For two tubes the bound is
//!   attained (anti-aligned tubes are an equilibrium at α₁ − α₀ = π) and the test is
//!   exact: it holds iff λ < λ* (below).
//! - **These rotations**: an a-priori enclosure of every equilibrium. With bounds
//!   σ_ij ≥ |sin(ψ_i − ψ_j)| (first σ = 1), |u_iz'| ≤ a_i = (m_i/(g_iK)) Σ_j m_j σ_ij, so
//!   |u_iz(s)| ≤ U_i(s) = ∫_s^{ℓ_i} a_i (torque-free tip) and
//!   |ψ_i(s) − α_i| ≤ T_i(s) = L_ti U_i(0) + ∫_0^s U_i (L_ti = −β_i). Every equilibrium
//!   lies in the box 𝒦 = {|ψ_i − α_i| ≤ T_i} (convex), where ψ_i − ψ_j stays within
//!   W_ij = T_i + T_j of α_i − α_j: γ_ij = min cos and σ_ij = max |sin| over that window.
//!   The new σ gives new (valid) bounds; the iteration is repeated to a fixed point. Per
//!   section the window at the section's end (T grows with s) is used, so γ is
//!   piecewise constant. γ ≥ −1 always, so this test certifies whatever the first one does.
//!
//! **The exact positive-definiteness test.** With w_i = √g_i δ_i the form is
//! Q[w] = Σ_i w_i(0)²/L_ti + ∫_0^L (|w'|² + wᵀN w) ds, N = G^{-1/2} Lap(c∘γ) G^{-1/2}
//! constant on each section (Lap the weighted graph Laplacian; a tube with β_i = 0 has
//! w_i(0) = 0; a tube's variable beyond its tip is free and costs nothing). Sections are
//! cut into steps of length h with ‖N‖∞h² ≤ 1; on a step the Jacobi equation w'' = Nw has
//! no Dirichlet conjugate point (ω²h² ≤ 1 < π²), so the form is the sum of the exact step
//! energies of the broken Jacobi fields through the node values (Morse's broken-extremal
//! reduction) plus a positive form of what vanishes at the nodes. Each step contributes
//! [[S⁻¹C, −S⁻¹], [−S⁻¹, S⁻¹C]] in (w(a), w(b)), C = cosh(√N h), S = sinh(√N h)/√N
//! (power series in Nh², truncated beyond (Nh²)⁹/19!, below rounding). Q is positive
//! definite iff this block-tridiagonal matrix is; eliminating the nodes from the tips
//! (P = 0 there) is the discrete Riccati sweep: pivot H = S⁻¹C + P must be positive
//! definite, then P ← (NS + CP)(C + SP)⁻¹ (cancellation-free), and finally
//! P(0) + diag(1/L_ti).
//!
//! **Margin.** μ = sup{μ : Q_γ − μR ≻ 0} with R the twist energy alone (the form without
//! coupling): the share of the twist stiffness the coupling leaves. Q_γ − μR ≻ 0 iff
//! R + t·(coupling) ≻ 0 with t = 1/(1 − μ), an interval of t found by bisection; μ ≤ 1
//! (μ = 1 without destabilising coupling). *Derived* for two tubes with effective
//! transmission L_t (every uncoupled length before the curved overlap L counts, straight
//! parts in front of the plate included) and λ = L√c (§3): μ = 1 − (λ/λ*)², λ*·tan λ* =
//! L/L_t. The difference mode θ = δ₁ − δ₀ obeys θ'' = −cθ with θ'(L) = 0 and
//! θ'(0) = θ(0)/L_t; the sum g₀δ₀ + g₁δ₁ is free. A certificate needs μ >
//! [`CERTIFICATE_MARGIN_FLOOR`].
//!
//! Assumptions: the model of §3 (free space, piecewise constant precurvature, straight
//! transmissions that twist freely); a certificate is a statement about that model.
//! Sources: Gilbert, Hendrick & Webster, TRO 2016 (the energy and λ*); Ha, Park & Dupont,
//! "Elastic stability of concentric tube robots subject to external loads", TBME 2016
//! (the Jacobi / conjugate-point view); Gelfand & Fomin, *Calculus of Variations* §26–29
//! (the Jacobi condition for systems, the Riccati equation).
//!
//! ```
//! use ctr_mechanics::{Actuation, Robot, Tube, UniquenessTest};
//! let tube = |od: f64, id: f64, curvature| Tube { outer_diameter: od, inner_diameter: id,
//!     youngs_modulus: 60e9, poisson_ratio: 0.3, straight_length: 0.05,
//!     curved_length: 0.05, curvature, density: None };
//! let robot = Robot::new(vec![tube(2.0e-3, 1.6e-3, 5.0), tube(1.5e-3, 1.1e-3, 5.0)]).unwrap();
//! let actuation = Actuation { rotations: vec![0.0, 3.0], translations: vec![-0.02, -0.02] };
//! let test = UniquenessTest::new(&robot, &actuation);
//! assert!(test.every_rotation()); // λ ≈ 0.28 < λ* ≈ 1.13: snap-free
//! assert!(test.certificate(&actuation.rotations).margin > 0.9);
//! ```

use nalgebra::{Cholesky, SMatrix};

use crate::coefficients::section_coefficients;
use crate::{Actuation, MAX_SECTIONS, MAX_TUBES, Robot, Sections, TubeSet};

/// A margin μ at or below this does not certify (a guard against rounding at the boundary).
pub const CERTIFICATE_MARGIN_FLOOR: f64 = 1e-8;

/// Steps per section beyond which the form counts as not positive definite (a bound on
/// the work; only couplings far beyond any certifiable one reach it).
const MAX_STEPS: f64 = 4096.0;

/// Iterations of the enclosure (each one valid; they stop earlier at a fixed point).
const ENCLOSURE_ITERATIONS: usize = 30;

/// Per-section, per-pair lower bounds γ_ij on cos(ψ_i − ψ_j).
type Weights = [[[f64; MAX_TUBES]; MAX_TUBES]; MAX_SECTIONS];

/// The verdict of the uniqueness certificate at one actuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Certificate {
    /// Whether the equilibrium at this actuation is certified unique (and stable).
    pub unique: bool,
    /// The margin μ of the test at these rotations (module docs; > 0 certifies, ≤ 1).
    pub margin: f64,
    /// The margin of the test for every rotation at these translations (≤ `margin`).
    pub every_rotation_margin: f64,
}

impl Certificate {
    /// Whether the equilibrium is unique for every rotation at these translations.
    pub fn unique_for_every_rotation(&self) -> bool {
        self.every_rotation_margin > CERTIFICATE_MARGIN_FLOOR
    }
}

/// The certificate's data at one set of translations: per section the couplings
/// c_ij = k_iκ_i k_jκ_j / K and the enclosure's rates, per tube the transmission.
#[derive(Debug, Clone)]
pub struct UniquenessTest {
    n: usize,
    count: usize,
    length: [f64; MAX_SECTIONS],
    present: [TubeSet; MAX_SECTIONS],
    /// c_ij (N·m²·/m² = N), symmetric, 0 on the diagonal and for uncoupled pairs.
    coupling: [[[f64; MAX_TUBES]; MAX_TUBES]; MAX_SECTIONS],
    /// k_iκ_i (N·m) where tube i is present and curved.
    moment: [[f64; MAX_TUBES]; MAX_SECTIONS],
    /// k_iκ_i / (G_iJ_i K) (1/(N·m²)… per unit moment: rad/m² per N·m).
    rate: [[f64; MAX_TUBES]; MAX_SECTIONS],
    /// 1/√(G_iJ_i).
    inverse_root_torsional: [f64; MAX_TUBES],
    /// L_ti = −β_i (m).
    transmission: [f64; MAX_TUBES],
}

impl UniquenessTest {
    /// The test of `robot` at the translations of `actuation` (its rotations are given
    /// later). The actuation must have passed [`Robot::check`]. No allocation.
    pub fn new(robot: &Robot, actuation: &Actuation) -> Self {
        let n = robot.len().min(MAX_TUBES);
        let sections = Sections::new(robot, actuation);
        let coefficients = section_coefficients(robot, &sections, n);
        let mut test = Self {
            n,
            count: sections.len(),
            length: [0.0; MAX_SECTIONS],
            present: [TubeSet::EMPTY; MAX_SECTIONS],
            coupling: [[[0.0; MAX_TUBES]; MAX_TUBES]; MAX_SECTIONS],
            moment: [[0.0; MAX_TUBES]; MAX_SECTIONS],
            rate: [[0.0; MAX_TUBES]; MAX_SECTIONS],
            inverse_root_torsional: [0.0; MAX_TUBES],
            transmission: [0.0; MAX_TUBES],
        };
        for (i, tube) in robot.tubes().iter().enumerate().take(n) {
            test.inverse_root_torsional[i] = 1.0 / tube.torsional_stiffness().sqrt();
            test.transmission[i] = -actuation.translations.get(i).copied().unwrap_or(0.0);
        }
        for (j, (section, c)) in sections.as_slice().iter().zip(&coefficients).enumerate() {
            test.length[j] = section.length();
            test.present[j] = section.tubes;
            test.moment[j] = c.m;
            test.rate[j] = c.a;
            for i in 0..n {
                for k in 0..n {
                    if i != k {
                        test.coupling[j][i][k] = c.m[i] * c.m[k] * c.inverse_stiffness;
                    }
                }
            }
        }
        test
    }

    /// The cheap form for every rotation: whether the equilibrium is unique at every
    /// rotation at these translations (γ = −1; one Riccati sweep).
    pub fn every_rotation(&self) -> bool {
        self.certifies(&anti_aligned())
    }

    /// The cheap form at `rotations` (one per tube, rad): whether the equilibrium there
    /// is certified unique (the enclosure, then one Riccati sweep).
    pub fn at(&self, rotations: &[f64]) -> bool {
        self.certifies(&self.enclosure(rotations))
    }

    /// The full certificate at `rotations`, with both margins (about 40 sweeps each).
    pub fn certificate(&self, rotations: &[f64]) -> Certificate {
        let every_rotation_margin = self.margin(&anti_aligned());
        let margin = self
            .margin(&self.enclosure(rotations))
            .max(every_rotation_margin);
        Certificate {
            unique: margin > CERTIFICATE_MARGIN_FLOOR,
            margin,
            every_rotation_margin,
        }
    }

    /// Whether Q_γ exceeds the floor: R + t·coupling ≻ 0 at t = 1/(1 − floor).
    fn certifies(&self, weights: &Weights) -> bool {
        self.positive_definite(weights, 1.0 / (1.0 - CERTIFICATE_MARGIN_FLOOR))
    }

    /// μ = 1 − 1/t*, t* = sup{t : R + t·coupling ≻ 0}, by bracketing and geometric
    /// bisection (relative precision of t* about 1e-12).
    fn margin(&self, weights: &Weights) -> f64 {
        if self.stabilising(weights) {
            return 1.0;
        }
        let (mut lo, mut hi) = (1.0, 1.0);
        if self.positive_definite(weights, 1.0) {
            while self.positive_definite(weights, hi) {
                lo = hi;
                hi *= 2.0;
                if hi > 1e6 {
                    return 1.0 - 1.0 / lo;
                }
            }
        } else {
            while !self.positive_definite(weights, lo) {
                hi = lo;
                lo *= 0.5;
                if lo < 1e-12 {
                    return 1.0 - 1.0 / lo;
                }
            }
        }
        for _ in 0..40 {
            let mid = (lo * hi).sqrt();
            if self.positive_definite(weights, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        1.0 - 1.0 / (lo * hi).sqrt()
    }

    /// Whether every coupled pair has γ ≥ 0 (the coupling is then positive semidefinite
    /// and Q_γ ⪰ R for every scale).
    fn stabilising(&self, weights: &Weights) -> bool {
        (0..self.count).all(|j| {
            (0..self.n).all(|i| {
                (i + 1..self.n).all(|k| self.coupling[j][i][k] == 0.0 || weights[j][i][k] >= 0.0)
            })
        })
    }

    /// Whether R + t·Σ c_ij γ_ij (δ_i − δ_j)² is positive definite (module docs).
    fn positive_definite(&self, weights: &Weights, scale: f64) -> bool {
        match self.n {
            0 | 1 => true,
            2 => self.sweep::<2>(weights, scale),
            3 => self.sweep::<3>(weights, scale),
            4 => self.sweep::<4>(weights, scale),
            5 => self.sweep::<5>(weights, scale),
            _ => self.sweep::<MAX_TUBES>(weights, scale),
        }
    }

    /// The discrete Riccati sweep from the tips to the plate on D = n tubes.
    fn sweep<const D: usize>(&self, weights: &Weights, scale: f64) -> bool {
        let identity = SMatrix::<f64, D, D>::identity();
        let mut p = SMatrix::<f64, D, D>::zeros();
        for j in (0..self.count).rev() {
            let n = self.potential::<D>(j, &weights[j], scale);
            let norm = n
                .row_iter()
                .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
                .fold(0.0, f64::max);
            let steps = (self.length[j] * norm.sqrt()).ceil().max(1.0);
            if !(steps <= MAX_STEPS) {
                return false;
            }
            let h = self.length[j] / steps;
            let (c, s) = if norm == 0.0 {
                (identity, identity * h)
            } else {
                hyperbolic(&n, h)
            };
            let Some(s_inverse) = Cholesky::new(s).map(|f| f.inverse()) else {
                return false;
            };
            let pivot_base = symmetric(s_inverse * c);
            let ns = n * s;
            for _ in 0..steps as usize {
                let Some(pivot) = Cholesky::new(symmetric(pivot_base + p)) else {
                    return false;
                };
                // P ← (NS + CP) H⁻¹ S⁻¹ = (C + SP)⁻¹-form of the module docs.
                let y = pivot.solve(&(ns + p * c));
                p = symmetric(y.transpose() * s_inverse);
            }
        }
        // The plate: springs 1/L_ti of the transmissions; β_i = 0 fixes w_i(0) = 0.
        let first = self.present.first().copied().unwrap_or(TubeSet::EMPTY);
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

    /// N = t·G^{-1/2} Lap(c∘γ) G^{-1/2} of section `j`.
    fn potential<const D: usize>(
        &self,
        j: usize,
        weights: &[[f64; MAX_TUBES]; MAX_TUBES],
        scale: f64,
    ) -> SMatrix<f64, D, D> {
        let r = &self.inverse_root_torsional;
        let mut n = SMatrix::<f64, D, D>::zeros();
        for i in 0..D {
            for k in 0..D {
                let c = self.coupling[j][i][k];
                if i != k && c != 0.0 {
                    let w = scale * c * weights[i][k];
                    n[(i, k)] = -w * r[i] * r[k];
                    n[(i, i)] += w * r[i] * r[i];
                }
            }
        }
        n
    }

    /// The enclosure's weights γ at `rotations` (module docs): σ and γ from the windows
    /// α_i − α_j ± (T_i + T_j), iterated to a fixed point. No allocation.
    fn enclosure(&self, rotations: &[f64]) -> Weights {
        let n = self.n;
        let alpha = |i: usize| rotations.get(i).copied().unwrap_or(0.0);
        let mut sine = [[[1.0; MAX_TUBES]; MAX_TUBES]; MAX_SECTIONS];
        let mut weights = anti_aligned();
        for _ in 0..ENCLOSURE_ITERATIONS {
            // U_i at the start and the end of each section, from the tips back.
            let mut start = [[0.0; MAX_TUBES]; MAX_SECTIONS];
            let mut end = [[0.0; MAX_TUBES]; MAX_SECTIONS];
            let mut next = [0.0; MAX_TUBES];
            for j in (0..self.count).rev() {
                for i in self.present[j].iter().filter(|&i| i < n) {
                    let torque: f64 = (0..n)
                        .filter(|&k| k != i)
                        .map(|k| self.moment[j][k] * sine[j][i][k])
                        .sum();
                    end[j][i] = next[i];
                    start[j][i] = next[i] + self.length[j] * self.rate[j][i] * torque;
                    next[i] = start[j][i];
                }
            }
            // T_i at each section's end, from the plate out; then the windows.
            let mut twist = [0.0; MAX_TUBES];
            for (i, t) in twist.iter_mut().enumerate().take(n) {
                *t = self.transmission[i] * start[0][i];
            }
            let mut change: f64 = 0.0;
            for j in 0..self.count {
                for i in self.present[j].iter().filter(|&i| i < n) {
                    twist[i] += 0.5 * self.length[j] * (start[j][i] + end[j][i]);
                }
                for i in 0..n {
                    for k in i + 1..n {
                        if self.coupling[j][i][k] == 0.0 {
                            continue;
                        }
                        let (centre, half) = (alpha(i) - alpha(k), twist[i] + twist[k]);
                        let s = largest_abs_sine(centre, half).min(sine[j][i][k]);
                        change = change.max(sine[j][i][k] - s);
                        sine[j][i][k] = s;
                        sine[j][k][i] = s;
                        let g = smallest_cosine(centre, half).max(weights[j][i][k]);
                        weights[j][i][k] = g;
                        weights[j][k][i] = g;
                    }
                }
            }
            if change < 1e-12 {
                break;
            }
        }
        weights
    }
}

/// The certificate at `actuation` (which must have passed [`Robot::check`]).
pub fn uniqueness_certificate(robot: &Robot, actuation: &Actuation) -> Certificate {
    UniquenessTest::new(robot, actuation).certificate(&actuation.rotations)
}

/// γ = −1 everywhere: the bound for every rotation.
fn anti_aligned() -> Weights {
    [[[-1.0; MAX_TUBES]; MAX_TUBES]; MAX_SECTIONS]
}

/// C = cosh(√N h) = Σ (Nh²)^k/(2k)! and S = sinh(√N h)/√N = h Σ (Nh²)^k/(2k+1)!, by
/// Horner to k = 9 (‖Nh²‖∞ ≤ 1: the tails are below 1/20! and 1/21!).
fn hyperbolic<const D: usize>(
    n: &SMatrix<f64, D, D>,
    h: f64,
) -> (SMatrix<f64, D, D>, SMatrix<f64, D, D>) {
    let identity = SMatrix::<f64, D, D>::identity();
    let x = n * (h * h);
    let (mut c, mut s) = (identity, identity);
    for k in (1..=9).rev() {
        let k = f64::from(k);
        c = identity + x * c / ((2.0 * k - 1.0) * (2.0 * k));
        s = identity + x * s / ((2.0 * k) * (2.0 * k + 1.0));
    }
    (symmetric(c), symmetric(s * h))
}

fn symmetric<const D: usize>(m: SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
    (m + m.transpose()) * 0.5
}

/// max |sin θ| over θ ∈ [centre − half, centre + half] (1 when not finite).
fn largest_abs_sine(centre: f64, half: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    if !(centre.is_finite() && half.is_finite() && half < FRAC_PI_2) {
        return 1.0;
    }
    let x = centre - FRAC_PI_2;
    if (x - PI * (x / PI).round()).abs() <= half {
        return 1.0;
    }
    (centre - half).sin().abs().max((centre + half).sin().abs())
}

/// min cos θ over θ ∈ [centre − half, centre + half] (−1 when not finite).
fn smallest_cosine(centre: f64, half: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if !(centre.is_finite() && half.is_finite() && half < PI) {
        return -1.0;
    }
    let x = centre - PI;
    if (x - TAU * (x / TAU).round()).abs() <= half {
        return -1.0;
    }
    (centre - half).cos().min((centre + half).cos())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_bound_sine_and_cosine_on_a_fine_grid() {
        for centre in [-7.0, -3.2, -1.0, 0.0, 0.4, 1.5, 2.9, 3.3, 6.0, 12.0] {
            for half in [0.0, 0.05, 0.3, 0.9, 1.4, 1.6, 2.5, 3.0, 3.5] {
                let (mut sine, mut cosine) = (0.0_f64, 1.0_f64);
                for k in 0..=2000 {
                    let t = centre - half + 2.0 * half * f64::from(k) / 2000.0;
                    sine = sine.max(t.sin().abs());
                    cosine = cosine.min(t.cos());
                }
                assert!(largest_abs_sine(centre, half) >= sine - 1e-12);
                assert!(largest_abs_sine(centre, half) <= sine + 1e-5);
                assert!(smallest_cosine(centre, half) <= cosine + 1e-12);
                assert!(smallest_cosine(centre, half) >= cosine - 1e-5);
            }
        }
    }

    #[test]
    fn the_series_matches_cos_and_sin_for_one_mode() {
        let n = SMatrix::<f64, 1, 1>::new(-0.81);
        let (c, s) = hyperbolic(&n, 1.1);
        assert!((c[(0, 0)] - (0.9 * 1.1_f64).cos()).abs() < 1e-15);
        assert!((s[(0, 0)] - (0.9 * 1.1_f64).sin() / 0.9).abs() < 1e-15);
    }
}
