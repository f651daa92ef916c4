//! The loaded model's options and what it returns: equilibria, solutions, backbone samples.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::state::UnknownMatrix;
use crate::{Equilibria, Equilibrium, TubeVector};

/// The default of [`LoadedOptions::max_integration_steps`]: integration steps (accepted and
/// rejected, over every IVP of every Newton iteration of every load step) one solve may
/// spend on load continuation. The fixtures' loaded solves spend at most a few thousand;
/// a load far beyond what the robot carries (gravity 10¹² m/s²) used to be continued for
/// about ten minutes, and now fails within about a second.
pub const MAX_INTEGRATION_STEPS: usize = 200_000;

/// Accuracy and effort of the loaded solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedOptions {
    /// Integration tolerance per step (as [`crate::TorsionOptions::tolerance`]).
    pub tolerance: f64,
    /// Newton stops when every residual (rad) is below this.
    pub newton_tolerance: f64,
    /// Most Newton iterations per load step.
    pub max_iterations: usize,
    /// Continuation gives up below this fraction of the load per step.
    pub min_load_step: f64,
    /// Continuation gives up after this many attempted load steps (converged or not).
    pub max_load_steps: usize,
    /// Continuation gives up after this many integration steps in all (every start of
    /// [`crate::LoadedModel::solve`] together); see [`MAX_INTEGRATION_STEPS`].
    pub max_integration_steps: usize,
}

impl Default for LoadedOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            newton_tolerance: 1e-10,
            max_iterations: 25,
            min_load_step: 1.0 / 1024.0,
            max_load_steps: 48,
            max_integration_steps: MAX_INTEGRATION_STEPS,
        }
    }
}

/// An equilibrium of the loaded model.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadedEquilibrium {
    pub(crate) tubes: usize,
    /// Tip angles ψ_i(ℓ_i) in the Bishop frame (rad).
    pub tip_angles: TubeVector,
    /// The commanded base rotations α_i (rad).
    pub rotations: TubeVector,
    /// Twist rates u_iz(0) at the plate (rad/m).
    pub base_twist_rates: TubeVector,
    /// Tip frame (Bishop frame at the distal end) in the base frame.
    pub tip: Isometry3<f64>,
    /// Internal force n(0) at the front plate (N): what the plate holds.
    pub base_force: Vector3<f64>,
    /// Internal moment m(0) at the front plate (N·m).
    pub base_moment: Vector3<f64>,
    /// S = det J of the shooting Jacobian; at zero load the torsion model's S.
    pub stability: f64,
    /// Whether every real eigenvalue of J is positive (then S > 0 too).
    pub stable: bool,
    /// ∂(α, rotation residual)/∂(ψ_L, θ_L) at the solution (identity beyond the unknowns).
    pub jacobian: UnknownMatrix,
    /// Potential energy (J): elastic minus the work of the loads (see the module docs).
    pub energy: f64,
    /// Elastic energy alone (J).
    pub elastic_energy: f64,
    /// Largest residual left (rad).
    pub residual: f64,
    /// Newton iterations used in the last load step.
    pub iterations: usize,
    /// Load steps the continuation took (1: the full load directly).
    pub load_steps: usize,
    /// Integration steps the solve spent on continuation, up to this equilibrium (of
    /// [`LoadedOptions::max_integration_steps`]; 0 for a warm start).
    pub integration_steps: usize,
}

impl LoadedEquilibrium {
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

    /// Whether the equilibrium is judged stable: every real eigenvalue of J positive.
    pub fn is_stable(&self) -> bool {
        self.stable
    }

    /// The tool frame: the tip frame turned about its tangent by the innermost tube's tip
    /// angle, i.e. the material frame of the innermost tube's tip, where a tip load acts.
    pub fn tool_frame(&self) -> Isometry3<f64> {
        let angle = self.tip_angles[self.tubes.saturating_sub(1)];
        self.tip * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle)
    }
}

/// All loaded equilibria found for one actuation and the one the model returns.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedSolution {
    /// The least-energy stable equilibrium.
    pub equilibrium: LoadedEquilibrium,
    /// Every distinct equilibrium reached (stable or not), by increasing energy.
    pub equilibria: Equilibria<LoadedEquilibrium>,
    /// The unloaded equilibrium the returned one was continued from.
    pub unloaded: Equilibrium,
}

/// One backbone sample of the loaded model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedSample {
    /// Arc length (m).
    pub s: f64,
    /// Bishop frame in the base frame.
    pub frame: Isometry3<f64>,
    /// ψ_i(s) (rad).
    pub angles: TubeVector,
    /// u_iz(s) (rad/m).
    pub twist_rates: TubeVector,
    /// Internal force n(s) (N, base frame).
    pub force: Vector3<f64>,
    /// Internal moment m(s) (N·m, base frame).
    pub moment: Vector3<f64>,
}
