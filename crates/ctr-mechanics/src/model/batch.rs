//! Many actuations of one robot, in parallel, with one warm-start policy.
//!
//! The rows are split into runs of consecutive rows, [`RUNS`] of them but at most
//! [`MAX_RUN`] rows each, which run in parallel (rayon); the split depends on the row count
//! only, so results do not depend on the machine. Each row is decided by the cheapest
//! rule that returns the full search's equilibrium ([`crate::Rule`]): where the uniqueness
//! certificate holds at the row (torsion model), one Newton solve warm-started from the
//! equilibrium of the row before (a first-order predictor; from zero twist if that fails)
//! is the answer (`certified`); the loaded model warm-starts where the pairwise design test
//! passes (`continued`); every other row gets the model's full equilibrium search
//! (`searched`). Each result says which rule decided it. The bending model has nothing to
//! decide.
//!
//! ```
//! use ctr_mechanics::{Actuation, BatchSolver, ModelKind, Options, Robot, Rule, Tube};
//! let tube = |od: f64, id: f64, ls: f64, kappa: f64| Tube { outer_diameter: od,
//!     inner_diameter: id, youngs_modulus: 60e9, poisson_ratio: 0.33, straight_length: ls,
//!     curved_length: 0.05, curvature: kappa, density: None };
//! let robot = Robot::new(vec![tube(2e-3, 1.6e-3, 0.1, 8.0), tube(1.4e-3, 1e-3, 0.15, 12.0)]).unwrap();
//! let rows: Vec<Actuation> = (0..20)
//!     .map(|k| Actuation::new(&[0.0, 0.05 * f64::from(k)], &[-0.05, -0.08]).unwrap())
//!     .collect();
//! let batch = BatchSolver::new(&robot, &ModelKind::Torsion, &Options::default()).unwrap();
//! let results = batch.solve(&rows, &|| {});
//! assert!(results.iter().all(|r| r.as_ref().is_ok_and(|r| r.stability.unwrap() > 0.0)));
//! // This robot is snap-free at these translations: every row is certified.
//! assert!(results.iter().all(|r| r.as_ref().unwrap().rule == Some(Rule::Certified)));
//! ```

use nalgebra::Isometry3;
use rayon::prelude::*;

use super::{self as model, State};
use crate::{Actuation, MechanicsError, ModelKind, Options, Robot, Rule};

/// Runs of consecutive rows a batch is split into (fewer rows: one run per row).
pub const RUNS: usize = 8;

/// The most rows one run holds.
pub const MAX_RUN: usize = 256;

/// One solved row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchResult {
    /// The tip frame.
    pub tip: Isometry3<f64>,
    /// S of the equilibrium (twisting models).
    pub stability: Option<f64>,
    /// Equilibria found: the search's count, or 1 for a certified or continued row
    /// (twisting models).
    pub equilibria: Option<usize>,
    /// Which rule decided the row (twisting models).
    pub rule: Option<Rule>,
}

/// Solves many actuations of one robot with one model (module docs).
#[derive(Debug, Clone)]
pub struct BatchSolver<'a> {
    robot: &'a Robot,
    model: ModelKind,
    options: Options,
}

impl<'a> BatchSolver<'a> {
    /// A solver of `model` with `options`; the model is checked against the robot first
    /// ([`ModelKind::check`]), so a bad load is one error rather than one per row.
    pub fn new(
        robot: &'a Robot,
        model: &ModelKind,
        options: &Options,
    ) -> Result<Self, MechanicsError> {
        model.check(robot)?;
        Ok(Self {
            robot,
            model: *model,
            options: *options,
        })
    }

    /// Solves every row (each must have passed [`Robot::check`]), in order; `progress` is
    /// called once per row solved (from any thread).
    pub fn solve(
        &self,
        rows: &[Actuation],
        progress: &(dyn Fn() + Sync),
    ) -> Vec<Result<BatchResult, MechanicsError>> {
        let run = rows.len().div_ceil(RUNS).clamp(1, MAX_RUN);
        rows.par_chunks(run)
            .flat_map_iter(|chunk| {
                let mut previous: Option<State> = None;
                chunk.iter().map(move |actuation| {
                    let solved = self.row(actuation, previous.as_ref());
                    progress();
                    solved.map(|(state, result)| {
                        previous = Some(state);
                        result
                    })
                })
            })
            .collect()
    }

    /// One row, from `previous` where a rule allows (module docs).
    fn row(
        &self,
        actuation: &Actuation,
        previous: Option<&State>,
    ) -> Result<(State, BatchResult), MechanicsError> {
        let solved =
            model::solve_decided(self.robot, actuation, &self.model, &self.options, previous)?;
        let twisting = self.model != ModelKind::Bending;
        Ok((
            solved.state,
            BatchResult {
                tip: solved.tip,
                stability: solved.state.stability(),
                equilibria: twisting.then_some(solved.equilibria),
                rule: solved.rule,
            },
        ))
    }
}
