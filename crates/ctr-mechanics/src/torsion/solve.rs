//! Solving the torsion model: Newton on α(ψ_L) = α from a guess, a nearby equilibrium or
//! zero twist (the shared shooting-Newton, [`crate::numerics::shooting`]), and the multi-start
//! equilibrium search (roots located at the looser [`TorsionOptions::search_tolerance`],
//! each distinct one polished at the model's tolerance).
//!
//! [`TorsionOptions::search_tolerance`]: super::TorsionOptions::search_tolerance

use nalgebra::SVector;

use super::{
    Equilibrium, TipAngleEvaluation, TorsionModel, TorsionSolution, TubeMatrix, TubeVector,
};
use crate::numerics::shooting::{self, Detail, FINISH_STEP, Settings, Shooting};
use crate::{Equilibria, MAX_TUBES, MechanicsError};

/// Newton iterations allowed per start of the multi-start search.
const SEARCH_ITERATIONS: usize = 15;

/// The search's first pass stops at max|α(ψ_L) − α| below this (rad), or at the noise of
/// its integration tolerance.
const ROOT_TOLERANCE: f64 = 1e-7;

/// A start of the search whose iterate comes this close (rad, every tip angle) to a root
/// found before stops there: Newton converges quadratically from there to that root.
const SETTLE_RADIUS: f64 = 3e-3;

/// α(ψ_L) = α as a shooting problem, integrated at `tolerance`; an evaluation is the
/// IVP's and whether it integrated the tip frame and energy.
struct TipAngles<'a> {
    model: &'a TorsionModel,
    target: &'a TubeVector,
    tolerance: f64,
    /// Roots found before (a search's first pass): an iterate within [`SETTLE_RADIUS`]
    /// of one stops there.
    known: &'a [TubeVector],
}

impl Shooting<MAX_TUBES> for TipAngles<'_> {
    type Point = TubeVector;
    type Eval = (TipAngleEvaluation, bool);

    fn evaluate(&self, psi: &TubeVector, detail: Detail) -> Result<Self::Eval, MechanicsError> {
        Ok((
            self.model
                .evaluate_with(psi, detail.extras, self.tolerance)?,
            detail.extras,
        ))
    }

    fn residual(&self, eval: &Self::Eval) -> SVector<f64, MAX_TUBES> {
        eval.0.rotations - self.target
    }

    fn jacobian(&self, eval: &Self::Eval) -> Option<TubeMatrix> {
        Some(eval.0.jacobian)
    }

    fn has_extras(&self, eval: &Self::Eval) -> bool {
        eval.1
    }

    fn extras_error(&self, (eval, _): &Self::Eval) -> Option<MechanicsError> {
        (!(eval.energy.is_finite() && eval.tip.translation.vector.norm().is_finite())).then_some(
            MechanicsError::NonFinite {
                quantity: "tip position or energy",
            },
        )
    }

    fn non_finite(&self) -> MechanicsError {
        MechanicsError::NonFinite {
            quantity: "base rotation or Jacobian",
        }
    }

    fn advance(&self, psi: &TubeVector, step: &TubeVector) -> TubeVector {
        psi + step
    }

    fn settled(&self, psi: &TubeVector) -> bool {
        self.known.iter().any(|r| (r - psi).amax() < SETTLE_RADIUS)
    }

    fn trial_detail(&self, size: f64, _chord: bool, settings: &Settings) -> Detail {
        // Frames and energy only where convergence is near (they do not move the iterates).
        Detail {
            jacobian: true,
            extras: settings.extras && size < FINISH_STEP,
        }
    }
}

impl TorsionModel {
    /// Newton's method on α(ψ_L) = `rotations` from the tip angles `guess`.
    pub fn solve_from(
        &self,
        rotations: &[f64],
        guess: &TubeVector,
    ) -> Result<Equilibrium, MechanicsError> {
        self.newton(&self.padded(rotations), *guess)
    }

    /// Newton's method warm-started from a nearby equilibrium `previous` (for example the
    /// previous row of a trajectory), with the first-order predictor
    /// ψ_L = ψ_L,prev + (∂α/∂ψ_L)⁻¹ (α − α_prev).
    pub fn solve_near(
        &self,
        rotations: &[f64],
        previous: &Equilibrium,
    ) -> Result<Equilibrium, MechanicsError> {
        self.solve_near_within(rotations, previous, usize::MAX)
    }

    /// [`Self::solve_near`] within `max_evaluations` IVP evaluations (the first
    /// included): a change of rotations too large for the predictor's Newton to converge
    /// in that many is an error, as a failed solve (inverse kinematics' trial steps, which
    /// take a shorter step instead). Where it converges, the result is that of
    /// [`Self::solve_near`].
    pub(crate) fn solve_near_within(
        &self,
        rotations: &[f64],
        previous: &Equilibrium,
        max_evaluations: usize,
    ) -> Result<Equilibrium, MechanicsError> {
        let target = self.padded(rotations);
        let change = target - previous.rotations;
        let step = previous.jacobian.lu().solve(&change).unwrap_or(change);
        self.newton_within(&target, previous.tip_angles + step, max_evaluations)
    }

    /// Newton's method started from zero twist (ψ_L = α): the classic single solve.
    pub fn solve_zero_twist(&self, rotations: &[f64]) -> Result<Equilibrium, MechanicsError> {
        let target = self.padded(rotations);
        self.newton(&target, target)
    }

    /// The equilibrium at tip angles `psi` whose evaluation `eval` meets `target`.
    fn equilibrium(
        &self,
        psi: TubeVector,
        target: &TubeVector,
        eval: &TipAngleEvaluation,
        iterations: usize,
    ) -> Equilibrium {
        Equilibrium {
            tubes: self.n,
            tip_angles: psi,
            rotations: *target,
            base_twist_rates: eval.base_twist_rates,
            stability: eval.jacobian.determinant(),
            jacobian: eval.jacobian,
            energy: eval.energy,
            tip: eval.tip,
            residual: (eval.rotations - target).amax(),
            iterations,
        }
    }

    /// Newton on α(ψ_L) = `target` from `start`, polished: the model's Newton and
    /// integration tolerances, with the tip frame and energy.
    fn newton(
        &self,
        target: &TubeVector,
        start: TubeVector,
    ) -> Result<Equilibrium, MechanicsError> {
        self.newton_within(target, start, usize::MAX)
    }

    /// [`Self::newton`] within `max_evaluations` IVP evaluations.
    fn newton_within(
        &self,
        target: &TubeVector,
        start: TubeVector,
        max_evaluations: usize,
    ) -> Result<Equilibrium, MechanicsError> {
        self.newton_with(
            target,
            start,
            &Settings {
                tolerance: self.options.newton_tolerance,
                stall_tolerance: self.options.tolerance,
                max_iterations: self.options.max_iterations,
                max_evaluations,
                extras: true,
            },
            self.options.tolerance,
            &[],
        )
    }

    /// Newton on α(ψ_L) = `target` from `start` with `settings`, integrated at
    /// `integration` (the search's first pass goes without frames, at its own tolerance,
    /// and stops near the roots `known`).
    fn newton_with(
        &self,
        target: &TubeVector,
        start: TubeVector,
        settings: &Settings,
        integration: f64,
        known: &[TubeVector],
    ) -> Result<Equilibrium, MechanicsError> {
        let problem = TipAngles {
            model: self,
            target,
            tolerance: integration,
            known,
        };
        let solved = shooting::solve(&problem, start, settings)?;
        Ok(self.equilibrium(solved.point, target, &solved.eval.0, solved.iterations))
    }

    /// The integration tolerance of the search's first pass.
    fn search_tolerance(&self) -> f64 {
        self.options.search_tolerance.max(self.options.tolerance)
    }

    /// The multi-start equilibrium search: Newton from a grid of tip angles ψ_L = α + δ
    /// (δ_0 = 0, δ_i for the other tubes on an even grid over [−π, π), zero twist
    /// included), to a loose tolerance at the search's integration tolerance, then each
    /// distinct root polished at the model's. Returns the
    /// least-energy stable equilibrium and every equilibrium found.
    pub fn solve(&self, rotations: &[f64]) -> Result<TorsionSolution, MechanicsError> {
        let target = self.padded(rotations);
        let per_tube = match (self.options.starts_per_tube, self.n) {
            (0, 0 | 1) => 1,
            (0, 2) => 16,
            (0, 3) => 8,
            (0, 4) => 6,
            (0, _) => 4,
            (m, _) => m,
        };
        let free = self.n.saturating_sub(1);
        let total = per_tube.pow(free as u32);
        // Roots of the loose first pass (each polished when first found) and the distinct
        // polished equilibria.
        let mut roots: Equilibria<TubeVector> = Equilibria::default();
        let mut equilibria: Equilibria<Equilibrium> = Equilibria::default();
        let mut last_error = None;
        let first_pass = Settings {
            tolerance: ROOT_TOLERANCE,
            stall_tolerance: self.search_tolerance(),
            max_iterations: SEARCH_ITERATIONS,
            max_evaluations: match self.options.search_evaluations {
                0 => usize::MAX,
                m => m,
            },
            extras: false,
        };
        for index in 0..total {
            let mut start = target;
            let mut rest = index;
            for i in 1..self.n {
                let k = rest % per_tube;
                rest /= per_tube;
                // Grid point 0 is δ = 0 (zero twist), then alternately ±.
                let offset = std::f64::consts::TAU * k as f64 / per_tube as f64;
                start[i] += if offset >= std::f64::consts::PI {
                    offset - std::f64::consts::TAU
                } else {
                    offset
                };
            }
            // Starts that have not converged after a few damped steps are abandoned: the
            // roots they would reach are reached from nearer starts.
            let tolerance = self.search_tolerance();
            let (root, converged) =
                match self.newton_with(&target, start, &first_pass, tolerance, &roots) {
                    Ok(eq) => (eq.tip_angles, eq.residual <= ROOT_TOLERANCE),
                    Err(err) => {
                        last_error = Some(err);
                        continue;
                    }
                };
            // A converged root is new unless within 1e-5 of one found; a start that settled
            // near one (or stalled there) is that one.
            let radius = if converged { 1e-5 } else { SETTLE_RADIUS };
            if roots.iter().any(|r| (r - root).amax() < radius) {
                continue;
            }
            roots.insert(root, |_| false, |_| 0.0);
            match self.newton(&target, root) {
                Ok(eq) => equilibria.insert(
                    eq,
                    |e| (e.tip_angles - eq.tip_angles).amax() < 1e-7,
                    |e| e.energy,
                ),
                Err(err) => last_error = Some(err),
            }
        }
        equilibria.sort_by_energy(|e| e.energy);
        match equilibria.iter().find(|e| e.is_stable()) {
            Some(best) => Ok(TorsionSolution {
                equilibrium: *best,
                equilibria,
            }),
            None if !equilibria.is_empty() => Err(MechanicsError::NoStableEquilibrium {
                found: equilibria.len(),
            }),
            None => Err(last_error.unwrap_or(MechanicsError::NotConverged {
                residual: f64::NAN,
                iterations: 0,
            })),
        }
    }
}
