//! The loaded model's equilibrium search: every equilibrium of the torsion model's
//! multi-start search continued to the full load.

use super::continuation::Budget;
use super::{LoadedEquilibrium, LoadedModel, LoadedSolution};
use crate::{Equilibria, Equilibrium, MechanicsError};

impl LoadedModel {
    /// Every equilibrium of the unloaded torsion model's multi-start search continued to
    /// the full load; returns the least-energy stable one and all that were reached. The
    /// continuations share one budget of [`crate::LoadedOptions::max_integration_steps`].
    pub fn solve(&self, rotations: &[f64]) -> Result<LoadedSolution, MechanicsError> {
        let unloaded = self.torsion.solve(rotations)?;
        let budget = Budget::new(self.options.max_integration_steps);
        let mut equilibria: Equilibria<(LoadedEquilibrium, Equilibrium)> = Equilibria::default();
        let mut first_error = None;
        // The returned unloaded equilibrium first: its continuation's failure is reported.
        let others = unloaded
            .equilibria
            .iter()
            .filter(|e| **e != unloaded.equilibrium);
        for start in std::iter::once(&unloaded.equilibrium).chain(others) {
            match self.continue_from(rotations, start, &budget) {
                Ok(eq) => equilibria.insert(
                    (eq, *start),
                    |(e, _)| (e.tip_angles - eq.tip_angles).amax() < 1e-7,
                    |(e, _)| e.energy,
                ),
                Err(err) => {
                    if first_error.is_none() {
                        first_error = Some(err);
                    }
                }
            }
        }
        equilibria.sort_by_energy(|(e, _)| e.energy);
        match equilibria.iter().find(|(e, _)| e.is_stable()) {
            Some((best, start)) => {
                let mut all = Equilibria::default();
                for (e, _) in equilibria.iter() {
                    all.insert(*e, |_| false, |_| 0.0);
                }
                Ok(LoadedSolution {
                    equilibrium: *best,
                    unloaded: *start,
                    equilibria: all,
                })
            }
            None if !equilibria.is_empty() && first_error.is_none() => {
                Err(MechanicsError::NoStableLoadedEquilibrium {
                    found: equilibria.len(),
                })
            }
            None => Err(
                first_error.unwrap_or(MechanicsError::NoStableLoadedEquilibrium {
                    found: equilibria.len(),
                }),
            ),
        }
    }
}
