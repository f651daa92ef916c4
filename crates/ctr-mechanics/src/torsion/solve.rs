//! Solving the torsion model: Newton on α(ψ_L) = α from a guess, a nearby equilibrium or
//! zero twist (the shared shooting-Newton, [`crate::shooting`]), and the multi-start
//! equilibrium search.

use nalgebra::SVector;

use super::{
    Equilibrium, TipAngleEvaluation, TorsionModel, TorsionSolution, TubeMatrix, TubeVector,
};
use crate::shooting::{self, Detail, FINISH_STEP, Settings, Shooting};
use crate::{Equilibria, MAX_TUBES, MechanicsError};

/// Newton iterations allowed per start of the multi-start search.
const SEARCH_ITERATIONS: usize = 15;

/// α(ψ_L) = α as a shooting problem; an evaluation is the IVP's and whether it
/// integrated the tip frame and energy.
struct TipAngles<'a> {
    model: &'a TorsionModel,
    target: &'a TubeVector,
}

impl Shooting<MAX_TUBES> for TipAngles<'_> {
    type Point = TubeVector;
    type Eval = (TipAngleEvaluation, bool);

    fn evaluate(&self, psi: &TubeVector, detail: Detail) -> Result<Self::Eval, MechanicsError> {
        Ok((self.model.evaluate_with(psi, detail.extras)?, detail.extras))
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
        self.newton(
            &self.padded(rotations),
            *guess,
            self.options.newton_tolerance,
            true,
            self.options.max_iterations,
        )
    }

    /// Newton's method warm-started from a nearby equilibrium `previous` (for example the
    /// previous row of a trajectory), with the first-order predictor
    /// ψ_L = ψ_L,prev + (∂α/∂ψ_L)⁻¹ (α − α_prev).
    pub fn solve_near(
        &self,
        rotations: &[f64],
        previous: &Equilibrium,
    ) -> Result<Equilibrium, MechanicsError> {
        let target = self.padded(rotations);
        let change = target - previous.rotations;
        let step = previous.jacobian.lu().solve(&change).unwrap_or(change);
        self.newton(
            &target,
            previous.tip_angles + step,
            self.options.newton_tolerance,
            true,
            self.options.max_iterations,
        )
    }

    /// Newton's method started from zero twist (ψ_L = α): the classic single solve.
    pub fn solve_zero_twist(&self, rotations: &[f64]) -> Result<Equilibrium, MechanicsError> {
        let target = self.padded(rotations);
        self.newton(
            &target,
            target,
            self.options.newton_tolerance,
            true,
            self.options.max_iterations,
        )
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

    /// Newton on α(ψ_L) = `target` from `start` to `tolerance`; `with_frames`: the tip
    /// frame and energy are wanted (the search's first pass goes without).
    fn newton(
        &self,
        target: &TubeVector,
        start: TubeVector,
        tolerance: f64,
        with_frames: bool,
        max_iterations: usize,
    ) -> Result<Equilibrium, MechanicsError> {
        let settings = Settings {
            tolerance,
            stall_tolerance: self.options.tolerance,
            max_iterations,
            extras: with_frames,
        };
        let problem = TipAngles {
            model: self,
            target,
        };
        let solved = shooting::solve(&problem, start, &settings)?;
        Ok(self.equilibrium(solved.point, target, &solved.eval.0, solved.iterations))
    }

    /// The multi-start equilibrium search: Newton from a grid of tip angles ψ_L = α + δ
    /// (δ_0 = 0, δ_i for the other tubes on an even grid over [−π, π), zero twist
    /// included), to a loose tolerance, then each distinct root polished. Returns the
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
            let root = match self.newton(&target, start, 1e-7, false, SEARCH_ITERATIONS) {
                Ok(eq) => eq.tip_angles,
                Err(err) => {
                    last_error = Some(err);
                    continue;
                }
            };
            if roots.iter().any(|r| (r - root).amax() < 1e-5) {
                continue;
            }
            roots.insert(root, |_| false, |_| 0.0);
            match self.newton(
                &target,
                root,
                self.options.newton_tolerance,
                true,
                self.options.max_iterations,
            ) {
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
