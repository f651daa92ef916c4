//! Load continuation: from an unloaded torsion equilibrium to the full load, in steps where
//! the direct solve fails or jumps to another branch.

use std::cell::Cell;

use nalgebra::Rotation3;

use super::state::rotation_vector;
use super::{LoadedEquilibrium, LoadedModel};
use crate::{Equilibrium, MechanicsError, TubeVector};

/// The most a load step's solution may differ from its prediction (rad, in any tip angle or
/// tip rotation component) before the step is taken as a jump to another branch.
const MAX_JUMP: f64 = 0.25;

/// The integration steps a solve may still spend ([`crate::LoadedOptions::max_integration_steps`]).
#[derive(Debug)]
pub(super) struct Budget {
    total: usize,
    left: Cell<usize>,
}

impl Budget {
    pub(super) fn new(total: usize) -> Self {
        Self {
            total,
            left: Cell::new(total),
        }
    }

    /// No budget (evaluations outside continuation).
    pub(super) fn unlimited() -> Self {
        Self::new(usize::MAX)
    }

    pub(super) fn left(&self) -> usize {
        self.left.get()
    }

    pub(super) fn spend(&self, steps: usize) {
        self.left.set(self.left.get().saturating_sub(steps));
    }

    /// How many steps were spent.
    pub(super) fn spent(&self) -> usize {
        self.total - self.left.get()
    }
}

impl LoadedModel {
    /// Newton at the full load from an unloaded torsion equilibrium, splitting the load
    /// into steps (halved on failure, doubled on success, secant predictor) when the direct
    /// solve fails or lands more than 0.25 rad from its prediction (a jump to another branch
    /// of equilibria: the continuation follows the branch it starts on). Errors with
    /// [`MechanicsError::LoadNotReached`], saying the fraction reached, when a step would
    /// fall below [`crate::LoadedOptions::min_load_step`], after
    /// [`crate::LoadedOptions::max_load_steps`] attempted steps, or once
    /// [`crate::LoadedOptions::max_integration_steps`] integration steps are spent (budgets:
    /// a load far beyond what the robot carries used to be continued for minutes).
    pub fn solve_from(
        &self,
        rotations: &[f64],
        unloaded: &Equilibrium,
    ) -> Result<LoadedEquilibrium, MechanicsError> {
        let budget = Budget::new(self.options.max_integration_steps);
        self.continue_from(rotations, unloaded, &budget)
    }

    /// [`Self::solve_from`] within `budget`.
    pub(super) fn continue_from(
        &self,
        rotations: &[f64],
        unloaded: &Equilibrium,
        budget: &Budget,
    ) -> Result<LoadedEquilibrium, MechanicsError> {
        let target = self.padded(rotations);
        let iterations = self.options.max_iterations;
        let mut current = (unloaded.tip_angles, Self::tip_rotation(&unloaded.tip));
        let mut previous: Option<(f64, TubeVector, Rotation3<f64>)> = None;
        let mut t = 0.0;
        let mut step: f64 = 1.0;
        let mut steps = 0;
        for _ in 0..self.options.max_load_steps {
            let next = (t + step).min(1.0);
            // Secant predictor from the last two converged load levels.
            let (mut psi, mut rot) = current;
            if let Some((t_prev, psi_prev, rot_prev)) = previous {
                let ratio = (next - t) / (t - t_prev);
                psi += (current.0 - psi_prev) * ratio;
                rot = Rotation3::new(rotation_vector(&(current.1 * rot_prev.inverse())) * ratio)
                    * current.1;
            }
            let converged = self
                .newton(&target, psi, rot, next, iterations, budget)
                .ok()
                .filter(|eq| {
                    // A converged step that lands far from the prediction has jumped to
                    // another branch of equilibria: follow the path with smaller steps.
                    let moved = (eq.tip_angles - psi).amax().max(
                        rotation_vector(&(Self::tip_rotation(&eq.tip) * rot.inverse())).amax(),
                    );
                    moved <= MAX_JUMP
                });
            match converged {
                Some(mut eq) => {
                    steps += 1;
                    previous = Some((t, current.0, current.1));
                    current = (eq.tip_angles, Self::tip_rotation(&eq.tip));
                    t = next;
                    if t >= 1.0 {
                        eq.load_steps = steps;
                        eq.integration_steps = budget.spent();
                        return Ok(eq);
                    }
                    step *= 2.0;
                }
                None if budget.left() == 0 => {
                    return Err(MechanicsError::LoadNotReached {
                        fraction: t,
                        step,
                        budget: Some(budget.total),
                    });
                }
                None => {
                    step *= 0.5;
                    if step < self.options.min_load_step {
                        let budget = None;
                        return Err(MechanicsError::LoadNotReached {
                            fraction: t,
                            step,
                            budget,
                        });
                    }
                }
            }
        }
        let budget = None;
        Err(MechanicsError::LoadNotReached {
            fraction: t,
            step,
            budget,
        })
    }
}
