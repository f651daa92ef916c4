//! The torsionally compliant model in free space (Dupont, Lock, Itkowitz & Butler, TRO
//! 2010; Rucker, Jones & Webster, TRO 2010; docs/models.md §3), solved in the tip-angle form of
//! Gilbert, Hendrick & Webster (TRO 2016).
//!
//! ψ_i(s) is tube i's material angle in the Bishop frame and u_iz = ψ_i' its twist rate.
//! With k_i = E_i I_i, G_iJ_i = k_i/(1 + ν_i), K = Σ k_j and κ_j the precurvature of the
//! tubes present in a section (0 where straight):
//!
//! ```text
//! ψ_i' = u_iz,   u_iz' = (k_i κ_i / (G_iJ_i K)) Σ_j k_j κ_j sin(ψ_i − ψ_j)
//! b = (1/K) Σ_j k_j κ_j (cos ψ_j, sin ψ_j),   u = [−b_y, b_x, 0],   p' = R e_z,   R' = R [u]×
//! ```
//!
//! Each tip is torque-free (u_iz(ℓ_i) = 0) and each straight transmission [β_i, 0] twists
//! freely, so α_i = ψ_i(0) + β_i u_iz(0). Instead of shooting from the base, the unknowns
//! are the tip angles ψ_L: one initial-value problem from the distal end to the plate gives
//! α(ψ_L), its Jacobian ∂α/∂ψ_L (variational equations integrated on the same steps, so it
//! is the exact derivative of the discrete map) and the tip frame relative to the base
//! (Q = R(ℓ)ᵀR(s), Q' = Q[u]×, q' = Q e_z, integrated from Q(ℓ) = I). Newton's method on
//! α(ψ_L) = α_commanded then converges quadratically, and S = det(∂α/∂ψ_L) is Gilbert et
//! al.'s stability measure: S > 0 stable, S = 0 a bifurcation.
//!
//! The elastic energy integrated along the way is
//! E = Σ_i ∫ ½ G_iJ_i u_iz² ds + ½ ∫ (Σ k_i κ_i² − K |b|²) ds + Σ_i ½ G_iJ_i (−β_i) u_iz(0)²
//! (twist, bending about the precurved shapes, and twist of the transmissions).
//!
//! The integrator is an embedded Dormand–Prince 5(4) ([`DormandPrince`]) with steps cut at
//! every section breakpoint, on a fixed-size state of [`STATE_CAPACITY`] entries; cos ψ_i
//! and sin ψ_i are integrated alongside ψ_i ((cos ψ)' = −u sin ψ, (sin ψ)' = u cos ψ) so
//! that the right-hand side needs no trigonometric function.

mod ivp;
pub(crate) mod loaded;
mod options;
mod profile;
mod solve;
mod types;

pub use loaded::{
    Load, LoadedEquilibrium, LoadedModel, LoadedOptions, LoadedSample, LoadedSolution,
    MAX_INTEGRATION_STEPS,
};
pub use options::Options;
pub use types::{
    Equilibrium, TipAngleEvaluation, TorsionOptions, TorsionSample, TorsionSolution, TubeMatrix,
    TubeVector,
};

use crate::robot::coefficients::{Coefficients, section_coefficients, torsional_stiffnesses};
use crate::{Actuation, MAX_SECTIONS, MAX_TUBES, Robot, Sections};

/// The torsion model of one robot at one set of translations.
#[derive(Debug, Clone)]
pub struct TorsionModel {
    n: usize,
    sections: Sections,
    coefficients: [Coefficients; MAX_SECTIONS],
    torsional: [f64; MAX_TUBES],
    translations: [f64; MAX_TUBES],
    length: f64,
    options: TorsionOptions,
}

impl TorsionModel {
    /// The model of `robot` at the translations of `actuation` (its rotations are the
    /// commands given later). The actuation must have passed [`Robot::check`].
    pub fn new(robot: &Robot, actuation: &Actuation, options: TorsionOptions) -> Self {
        let n = robot.len().min(MAX_TUBES);
        let sections = Sections::new(robot, actuation);
        let torsional = torsional_stiffnesses(robot, n);
        let mut translations = [0.0; MAX_TUBES];
        for (i, t) in translations.iter_mut().enumerate().take(n) {
            *t = actuation.translations().get(i).copied().unwrap_or(0.0);
        }
        let coefficients = section_coefficients(robot, &sections, n);
        Self {
            n,
            length: sections.total_length().max(1e-3),
            sections,
            coefficients,
            torsional,
            translations,
            options,
        }
    }

    /// The options in use.
    pub fn options(&self) -> &TorsionOptions {
        &self.options
    }

    /// The sections.
    pub fn sections(&self) -> &Sections {
        &self.sections
    }

    /// Number of tubes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: a robot has tubes.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    fn padded(&self, values: &[f64]) -> TubeVector {
        let mut v = TubeVector::zeros();
        for (i, &x) in values.iter().enumerate().take(self.n) {
            v[i] = x;
        }
        v
    }
}
