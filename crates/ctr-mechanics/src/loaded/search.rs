//! The loaded model's equilibrium search: every equilibrium of the torsion model's
//! multi-start search continued to the full load.

use super::{LoadedEquilibrium, LoadedModel, LoadedSolution};
use crate::{Equilibrium, MechanicsError};

impl LoadedModel {
    /// the full load; returns the least-energy stable one and all that were reached.
    pub fn solve(&self, rotations: &[f64]) -> Result<LoadedSolution, MechanicsError> {
        let unloaded = self.torsion.solve(rotations)?;
        let mut equilibria: Vec<(LoadedEquilibrium, Equilibrium)> = Vec::new();
        let mut first_error = None;
        // The returned unloaded equilibrium first: its continuation's failure is reported.
        let mut starts = vec![unloaded.equilibrium];
        starts.extend(
            unloaded
                .equilibria
                .iter()
                .filter(|e| **e != unloaded.equilibrium)
                .copied(),
        );
        for start in starts {
            match self.solve_from(rotations, &start) {
                Ok(eq) => {
                    if !equilibria
                        .iter()
                        .any(|(e, _)| (e.tip_angles - eq.tip_angles).amax() < 1e-7)
                    {
                        equilibria.push((eq, start));
                    }
                }
                Err(err) => {
                    if first_error.is_none() {
                        first_error = Some(err);
                    }
                }
            }
        }
        equilibria.sort_by(|a, b| a.0.energy.total_cmp(&b.0.energy));
        match equilibria.iter().find(|(e, _)| e.is_stable()) {
            Some((best, start)) => Ok(LoadedSolution {
                equilibrium: *best,
                unloaded: *start,
                equilibria: equilibria.iter().map(|(e, _)| *e).collect(),
            }),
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
