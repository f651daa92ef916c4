//! The torsion model's vectors over the tubes, its options and what it returns.

use nalgebra::{Isometry3, SMatrix, SVector};

use crate::{Equilibria, MAX_TUBES};

/// A square matrix over the tubes; rows and columns beyond the tube count are identity.
pub type TubeMatrix = SMatrix<f64, MAX_TUBES, MAX_TUBES>;

/// A vector over the tubes; entries beyond the tube count are 0.
pub type TubeVector = SVector<f64, MAX_TUBES>;

/// Accuracy and effort of the torsion solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionOptions {
    /// Integration tolerance per step (relative, and absolute in rad, rad/m scaled by the
    /// robot length, and m scaled likewise).
    pub tolerance: f64,
    /// Newton stops when every |α_i(ψ_L) − α_i| is below this (rad).
    pub newton_tolerance: f64,
    /// Most Newton iterations per start.
    pub max_iterations: usize,
    /// Starts per tube of the multi-start equilibrium search (0: by tube count).
    pub starts_per_tube: usize,
    /// Integration tolerance of the search's first pass, which only locates the roots
    /// (each distinct root is then polished at `tolerance`); never tighter than
    /// `tolerance`, so 0 runs the whole search at `tolerance`.
    pub search_tolerance: f64,
    /// IVP evaluations (backtracking trials included) one start of the search's first
    /// pass may spend before it is abandoned (0: no limit but the iterations). A start
    /// that converges takes 4–10; one that wanders between backtracks can take 180. The
    /// default, 14, keeps the reference search's equilibria on the 8 000 actuations of
    /// `tests/scale.rs --ignored` (12 does too; 10 misses one).
    pub search_evaluations: usize,
}

impl Default for TorsionOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            newton_tolerance: 1e-10,
            max_iterations: 40,
            starts_per_tube: 0,
            search_tolerance: 1e-6,
            search_evaluations: 14,
        }
    }
}

/// One evaluation of the tip-angle initial-value problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipAngleEvaluation {
    /// The base rotations α(ψ_L) these tip angles need (rad).
    pub rotations: TubeVector,
    /// ∂α/∂ψ_L.
    pub jacobian: TubeMatrix,
    /// Twist rates u_iz(0) at the front plate (rad/m).
    pub base_twist_rates: TubeVector,
    /// Elastic energy (J).
    pub energy: f64,
    /// The tip frame (Bishop frame at the distal end) in the base frame.
    pub tip: Isometry3<f64>,
    /// Integration steps taken (accepted, rejected).
    pub steps: (usize, usize),
}

/// One backbone sample of the torsion model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionSample {
    /// Arc length (m).
    pub s: f64,
    /// Bishop frame in the base frame.
    pub frame: Isometry3<f64>,
    /// ψ_i(s) (rad); tubes that ended before s keep their tip angle.
    pub angles: TubeVector,
    /// u_iz(s) (rad/m); 0 for tubes that ended before s.
    pub twist_rates: TubeVector,
}

/// An equilibrium of the torsion model at commanded rotations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Equilibrium {
    pub(crate) tubes: usize,
    /// Tip angles ψ_i(ℓ_i) in the Bishop frame (rad).
    pub tip_angles: TubeVector,
    /// The commanded base rotations α_i (rad).
    pub rotations: TubeVector,
    /// Twist rates u_iz(0) at the plate (rad/m).
    pub base_twist_rates: TubeVector,
    /// Gilbert et al.'s S = det(∂α/∂ψ_L): > 0 stable.
    pub stability: f64,
    /// ∂α/∂ψ_L at the solution (identity beyond the tube count).
    pub jacobian: TubeMatrix,
    /// Elastic energy (J).
    pub energy: f64,
    /// Tip frame in the base frame.
    pub tip: Isometry3<f64>,
    /// Largest |α_i(ψ_L) − α_i| left (rad).
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

impl Equilibrium {
    /// Number of tubes.
    pub fn len(&self) -> usize {
        self.tubes
    }

    /// Always false: a robot has tubes.
    pub fn is_empty(&self) -> bool {
        self.tubes == 0
    }

    /// Each tube's total twist from its base to its tip, ψ_i(ℓ_i) − α_i (rad).
    pub fn twist(&self) -> TubeVector {
        self.tip_angles - self.rotations
    }

    /// Whether S > 0.
    pub fn is_stable(&self) -> bool {
        self.stability > 0.0
    }
}

/// All equilibria found for one actuation and the one the model returns.
#[derive(Debug, Clone, PartialEq)]
pub struct TorsionSolution {
    /// The least-energy stable equilibrium.
    pub equilibrium: Equilibrium,
    /// Every distinct equilibrium found (stable or not), by increasing energy.
    pub equilibria: Equilibria<Equilibrium>,
}
