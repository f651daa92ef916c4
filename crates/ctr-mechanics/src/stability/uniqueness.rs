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
//! - **These rotations**: an a-priori enclosure of every equilibrium by intervals. Given
//!   s⁻ ≤ sin(ψ_i − ψ_j) ≤ s⁺ on a section (first [−1, 1]),
//!   u_iz' = (m_i/(g_iK)) Σ_j m_j sin(ψ_i − ψ_j) lies in an interval; integrating from the
//!   torque-free tips bounds u_iz(s) by linear functions on each section, and from the
//!   plate (ψ_i(0) − α_i = L_ti u_iz(0)) bounds ψ_i(s) − α_i by quadratics, whose hull over
//!   the section is exact. The torque balance Σ g_i u_iz = 0
//!   (no external torque), and so of the integrals, tightens each tube by the others.
//!   Every equilibrium lies in the box 𝒦 of these intervals (convex); on it ψ_i − ψ_j
//!   stays in a window: γ_ij = min cos over it, and new sine bounds, iterated to a fixed
//!   point (every iterate is valid).
//! - *Maximum principle* (*derived*). Take the rotations' representatives α_i + 2πk_i
//!   on the shortest arc (the equilibria of the two differ by the same 2πk_i). If every
//!   coupled window lies inside (−π, π) (hypothesis H), then every equilibrium has
//!   min α ≤ ψ_i(s) ≤ max α. Proof: test the weak equilibrium equation
//!   Σ_i ∫ g_i ψ_i' η_i' + ∫ Σ_{i<j} c_ij sin(ψ_i − ψ_j)(η_i − η_j) = 0 with
//!   η_i = (ψ_i − max α)⁺ (admissible: η_i(β_i) = 0). η is nondecreasing in ψ, so
//!   η_i − η_j has the sign of ψ_i − ψ_j, and under H so does the sine: both integrals
//!   are ≥ 0, so both vanish, η_i' = 0 and η_i ≡ 0. Likewise from below. The box then
//!   joins the enclosure. γ ≥ −1 always, so this test certifies whatever the first does.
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
//! transmissions that twist freely); a certificate is a statement about that model. The
//! bounds are computed in floating point without directed rounding: the enclosure's
//! rounding (≈ 1e-15 rad) is far inside its slack, and the margin floor guards the sweep.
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
//! let actuation = Actuation::new(&[0.0, 3.0], &[-0.02, -0.02]).unwrap();
//! let test = UniquenessTest::new(&robot, &actuation);
//! // λ ≈ 0.29 < λ* ≈ 0.86 (transmission 0.02 m + 0.03 m straight in front): snap-free
//! assert!(test.every_rotation());
//! assert!(test.certificate(actuation.rotations()).margin > 0.8);
//! ```

mod enclosure;
mod sweep;

use self::enclosure::Enclosure;
use crate::robot::coefficients::section_coefficients;
use crate::{Actuation, MAX_SECTIONS, MAX_TUBES, Robot, Sections, TubeSet};

/// A margin μ at or below this does not certify (a guard against rounding at the boundary).
pub const CERTIFICATE_MARGIN_FLOOR: f64 = 1e-8;

/// The most pairs of tubes.
const MAX_PAIRS: usize = MAX_TUBES * (MAX_TUBES - 1) / 2;

/// Steps per section beyond which the form counts as not positive definite (a bound on
/// the work; only couplings far beyond any certifiable one reach it).
const MAX_STEPS: f64 = 4096.0;

/// Enclosure iterations after which the cheap form tries the sweep before the bounds
/// have settled (every iterate is valid, and the weights only grow).
const CHECKPOINTS: [usize; 3] = [2, 4, 8];

/// Per section and pair i < j (see [`pair`]), a bound: γ_ij ≤ cos(ψ_i − ψ_j), or a sine
/// bound.
type Weights = [[f64; MAX_PAIRS]; MAX_SECTIONS];

/// The index of the pair i < j.
const fn pair(i: usize, j: usize) -> usize {
    i * (2 * MAX_TUBES - i - 1) / 2 + (j - i - 1)
}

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
/// c_ij = k_iκ_i k_jκ_j / K and the enclosure's rates, per tube the torsional stiffness
/// and the transmission.
#[derive(Debug, Clone)]
pub struct UniquenessTest {
    n: usize,
    /// Number of sections.
    count: usize,
    /// Each section's length (m) and the tubes present on it.
    length: [f64; MAX_SECTIONS],
    present: [TubeSet; MAX_SECTIONS],
    /// c_ij (N), 0 for uncoupled pairs.
    coupling: [[f64; MAX_PAIRS]; MAX_SECTIONS],
    /// k_iκ_i (N·m), 0 where tube i is straight or absent.
    moment: [[f64; MAX_TUBES]; MAX_SECTIONS],
    /// k_iκ_i / (G_iJ_i K) (1/(N·m²)): u_iz' = rate·Σ_j k_jκ_j sin(ψ_i − ψ_j).
    rate: [[f64; MAX_TUBES]; MAX_SECTIONS],
    /// G_iJ_i (N·m²) and 1/√(G_iJ_i).
    torsional: [f64; MAX_TUBES],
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
            coupling: [[0.0; MAX_PAIRS]; MAX_SECTIONS],
            moment: [[0.0; MAX_TUBES]; MAX_SECTIONS],
            rate: [[0.0; MAX_TUBES]; MAX_SECTIONS],
            torsional: [0.0; MAX_TUBES],
            inverse_root_torsional: [0.0; MAX_TUBES],
            transmission: [0.0; MAX_TUBES],
        };
        for (i, tube) in robot.tubes().iter().enumerate().take(n) {
            test.torsional[i] = tube.torsional_stiffness();
            test.inverse_root_torsional[i] = 1.0 / test.torsional[i].sqrt();
            test.transmission[i] = -actuation.translations().get(i).copied().unwrap_or(0.0);
        }
        for (j, (section, c)) in sections.as_slice().iter().zip(&coefficients).enumerate() {
            test.length[j] = section.length();
            test.present[j] = section.tubes;
            test.moment[j] = c.m;
            test.rate[j] = c.a;
            for i in 0..n {
                for l in i + 1..n {
                    test.coupling[j][pair(i, l)] = c.m[i] * c.m[l] * c.inverse_stiffness;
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

    /// The margin μ of the test for every rotation alone (a bisection of about 35 sweeps;
    /// [`Certificate::every_rotation_margin`] without the enclosure at given rotations).
    pub fn every_rotation_margin(&self) -> f64 {
        self.margin(&anti_aligned())
    }

    /// The cheap form at `rotations` (one per tube, rad): whether the equilibrium there
    /// is certified unique. The test for every rotation first; failing that, the
    /// enclosure, with a sweep at a few checkpoints and when its bounds have settled.
    /// The same verdict as [`Self::certificate`]'s `unique`.
    pub fn at(&self, rotations: &[f64]) -> bool {
        if self.every_rotation() {
            return true;
        }
        let mut enclosure = Enclosure::new(self, rotations);
        loop {
            let settled = enclosure.refine(self);
            let checkpoint = CHECKPOINTS.contains(&enclosure.iterations());
            if (settled || checkpoint) && self.certifies(enclosure.weights()) {
                return true;
            }
            if settled {
                return false;
            }
        }
    }

    /// The full certificate at `rotations`, with both margins (a bisection of about 35
    /// sweeps for each; the enclosure run until its bounds settle).
    pub fn certificate(&self, rotations: &[f64]) -> Certificate {
        let every_rotation_margin = self.margin(&anti_aligned());
        let mut enclosure = Enclosure::new(self, rotations);
        while !enclosure.refine(self) {}
        let margin = self.margin(enclosure.weights()).max(every_rotation_margin);
        Certificate {
            unique: margin > CERTIFICATE_MARGIN_FLOOR,
            margin,
            every_rotation_margin,
        }
    }

    /// Whether Q_γ clears the floor: R + t·coupling ≻ 0 at t = 1/(1 − floor).
    fn certifies(&self, weights: &Weights) -> bool {
        self.stabilising(weights)
            || self.positive_definite(weights, 1.0 / (1.0 - CERTIFICATE_MARGIN_FLOOR))
    }

    /// μ = 1 − 1/t*, t* = sup{t : R + t·coupling ≻ 0}, by bracketing and geometric
    /// bisection (relative precision of t* about 1e-10).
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
        for _ in 0..32 {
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
        (0..self.count)
            .all(|j| (0..MAX_PAIRS).all(|q| self.coupling[j][q] == 0.0 || weights[j][q] >= 0.0))
    }
}

/// The certificate at `actuation` (which must have passed [`Robot::check`]).
pub fn uniqueness_certificate(robot: &Robot, actuation: &Actuation) -> Certificate {
    UniquenessTest::new(robot, actuation).certificate(actuation.rotations())
}

/// γ = −1 everywhere: the bound for every rotation.
fn anti_aligned() -> Weights {
    [[-1.0; MAX_PAIRS]; MAX_SECTIONS]
}
