//! The front door's choice of mechanics model ([`ModelKind`]) and of its accuracy
//! ([`Options`]), and what the capabilities built on them share: the equilibrium a model
//! returns at one actuation, warm starts from a nearby one, and the backbone it samples.
//!
//! - [`ModelKind::Bending`]: torsionally rigid tubes (docs/models.md §2), each section a circular
//!   arc ([`crate::BendingShape`]); one equilibrium, no stability measure.
//! - [`ModelKind::Torsion`]: torsionally compliant tubes in free space (§3), the stable
//!   equilibrium of least elastic energy found by the multi-start search
//!   ([`TorsionModel::solve`]).
//! - [`ModelKind::Loaded`]: the same under a tip wrench and gravity (§3b,
//!   [`LoadedModel::solve`]), the stable equilibrium of least potential energy.
//!
//! ```
//! use ctr_mechanics::{Load, ModelKind, Robot, Tube};
//! let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
//!     poisson_ratio: 0.3, straight_length: 0.1, curved_length: 0.05, curvature: 10.0,
//!     density: None };
//! let robot = Robot::new(vec![tube]).unwrap();
//! let sagging = ModelKind::Loaded(Load { gravity: [0.0, -9.81, 0.0].into(), ..Load::default() });
//! // Gravity needs every tube's density: the load is refused before anything is solved.
//! assert!(sagging.check(&robot).unwrap_err().is_bad_input());
//! assert_eq!(ModelKind::Torsion.name(), "torsion");
//! ```

mod batch;
mod rule;
mod shape;

pub use batch::{BatchResult, BatchSolver, MAX_RUN, RUNS};
pub use rule::{Rule, RuleCounts};
pub use shape::{EquilibriumSummary, LoadedShape, Shape, ShapeSection, solve_shape};

use nalgebra::Isometry3;

use crate::{
    Actuation, BackbonePoint, BendingShape, Equilibrium, Load, LoadedEquilibrium, LoadedModel,
    MechanicsError, Options, Robot, TorsionModel, UniquenessTest, bending_tip, pair_stability,
};

/// Which mechanics model answers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ModelKind {
    /// Torsionally rigid tubes: each section a circular arc (`f_specific`).
    Bending,
    /// Torsionally compliant tubes in free space, every equilibrium searched.
    #[default]
    Torsion,
    /// Torsionally compliant tubes under one load (tip force and moment, gravity).
    Loaded(Load),
}

impl ModelKind {
    /// The model's name: `bending`, `torsion` or `loaded`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Bending => "bending",
            Self::Torsion => "torsion",
            Self::Loaded(_) => "loaded",
        }
    }

    /// The model as people call it: `bending-only`, `torsion` or `loaded`.
    pub fn description(&self) -> &'static str {
        match self {
            Self::Bending => "bending-only",
            Self::Torsion => "torsion",
            Self::Loaded(_) => "loaded",
        }
    }

    /// The load of the loaded model.
    pub fn load(&self) -> Option<&Load> {
        match self {
            Self::Loaded(load) => Some(load),
            _ => None,
        }
    }

    /// Checks the model against `robot` before anything is solved: the loaded model's
    /// load ([`Load::check`]).
    pub fn check(&self, robot: &Robot) -> Result<(), MechanicsError> {
        match self {
            Self::Loaded(load) => load.check(robot),
            _ => Ok(()),
        }
    }
}

/// The equilibrium a model returns at one actuation.
#[allow(clippy::large_enum_variant)] // held inline so that iterations do not allocate
#[derive(Debug, Clone, Copy)]
pub(crate) enum State {
    Bending,
    Torsion(Equilibrium),
    Loaded(LoadedEquilibrium),
}

impl State {
    /// S of the equilibrium (None for the bending model).
    pub(crate) fn stability(&self) -> Option<f64> {
        match self {
            Self::Bending => None,
            Self::Torsion(eq) => Some(eq.stability),
            Self::Loaded(eq) => Some(eq.stability),
        }
    }

    /// Whether the equilibrium is stable (always for the bending model).
    pub(crate) fn is_stable(&self) -> bool {
        match self {
            Self::Bending => true,
            Self::Torsion(eq) => eq.is_stable(),
            Self::Loaded(eq) => eq.is_stable(),
        }
    }

    /// Follows a wrap of tube `i`'s rotation by `shift` (a multiple of 2π).
    pub(crate) fn shift_rotation(&mut self, i: usize, shift: f64) {
        let (tip_angles, rotations) = match self {
            Self::Bending => return,
            Self::Torsion(eq) => (&mut eq.tip_angles, &mut eq.rotations),
            Self::Loaded(eq) => (&mut eq.tip_angles, &mut eq.rotations),
        };
        tip_angles[i] += shift;
        rotations[i] += shift;
    }
}

/// An actuation solved by a model: its equilibrium, tip, how many equilibria the search
/// found (1 for the bending model, warm starts and certified solves) and which rule
/// decided it (None for the bending model).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Solved {
    pub(crate) state: State,
    pub(crate) tip: Isometry3<f64>,
    pub(crate) equilibria: usize,
    pub(crate) rule: Option<Rule>,
}

/// The equilibrium `kind` returns at `actuation` (which must have passed
/// [`Robot::check`]): for the twisting models the least-energy stable one of the full
/// search. No allocation.
pub(crate) fn solve(
    robot: &Robot,
    actuation: &Actuation,
    kind: &ModelKind,
    options: &Options,
) -> Result<Solved, MechanicsError> {
    match kind {
        ModelKind::Bending => Ok(Solved {
            state: State::Bending,
            tip: bending_tip(robot, actuation),
            equilibria: 1,
            rule: None,
        }),
        ModelKind::Torsion => {
            let model = TorsionModel::new(robot, actuation, options.torsion);
            let solution = model.solve(actuation.rotations())?;
            Ok(Solved {
                state: State::Torsion(solution.equilibrium),
                tip: solution.equilibrium.tip,
                equilibria: solution.equilibria.len(),
                rule: Some(Rule::Searched),
            })
        }
        ModelKind::Loaded(load) => {
            let model = LoadedModel::new(robot, actuation, load, options)?;
            let solution = model.solve(actuation.rotations())?;
            Ok(Solved {
                state: State::Loaded(solution.equilibrium),
                tip: solution.equilibrium.tip,
                equilibria: solution.equilibria.len(),
                rule: Some(Rule::Searched),
            })
        }
    }
}

/// Newton from the nearby equilibrium `previous` (of the same model) with a first-order
/// predictor; the full search ([`solve`]) where there is none to start from.
pub(crate) fn solve_near(
    robot: &Robot,
    actuation: &Actuation,
    kind: &ModelKind,
    options: &Options,
    previous: &State,
) -> Result<Solved, MechanicsError> {
    let state = match (kind, previous) {
        (ModelKind::Torsion, State::Torsion(prev)) => State::Torsion(
            TorsionModel::new(robot, actuation, options.torsion)
                .solve_near(actuation.rotations(), prev)?,
        ),
        (ModelKind::Loaded(load), State::Loaded(prev)) => State::Loaded(
            LoadedModel::new(robot, actuation, load, options)?
                .solve_near(actuation.rotations(), prev)?,
        ),
        _ => return solve(robot, actuation, kind, options),
    };
    let tip = match &state {
        State::Torsion(eq) => eq.tip,
        State::Loaded(eq) => eq.tip,
        State::Bending => bending_tip(robot, actuation),
    };
    Ok(Solved {
        state,
        tip,
        equilibria: 1,
        rule: Some(Rule::Continued),
    })
}

/// The equilibrium `kind` returns at `actuation` (which must have passed
/// [`Robot::check`]), decided by the cheapest rule that gives the full search's answer
/// ([`crate::model::rule`]): certified (one Newton solve, from `neighbour`'s predictor when
/// given), continued (loaded model only: `neighbour` warm-started where the design test
/// passes) or searched. No allocation.
pub(crate) fn solve_decided(
    robot: &Robot,
    actuation: &Actuation,
    kind: &ModelKind,
    options: &Options,
    neighbour: Option<&State>,
) -> Result<Solved, MechanicsError> {
    match (kind, neighbour) {
        (ModelKind::Torsion, _) => {
            if UniquenessTest::new(robot, actuation).at(actuation.rotations()) {
                let model = TorsionModel::new(robot, actuation, options.torsion);
                let rotations = actuation.rotations();
                let warm = match neighbour {
                    Some(State::Torsion(previous)) => model.solve_near(rotations, previous).ok(),
                    _ => None,
                };
                let solved = warm
                    .filter(Equilibrium::is_stable)
                    .or_else(|| model.solve_zero_twist(rotations).ok())
                    .filter(Equilibrium::is_stable);
                if let Some(eq) = solved {
                    return Ok(Solved {
                        state: State::Torsion(eq),
                        tip: eq.tip,
                        equilibria: 1,
                        rule: Some(Rule::Certified),
                    });
                }
            }
            solve(robot, actuation, kind, options)
        }
        (ModelKind::Loaded(_), Some(previous))
            if pair_stability(robot, actuation)
                .iter()
                .all(|p| p.snap_free()) =>
        {
            match solve_near(robot, actuation, kind, options, previous) {
                Ok(solved) if solved.state.is_stable() => Ok(solved),
                _ => solve(robot, actuation, kind, options),
            }
        }
        _ => solve(robot, actuation, kind, options),
    }
}

/// The backbone of `state` at `actuation`: the base point, then `per_section` points per
/// section (each section's end included), as (arc length, Bishop frame).
pub(crate) fn backbone(
    robot: &Robot,
    actuation: &Actuation,
    kind: &ModelKind,
    options: &Options,
    state: &State,
    per_section: usize,
) -> Result<Vec<BackbonePoint>, MechanicsError> {
    let point = |s: f64, frame: Isometry3<f64>| BackbonePoint { s, frame };
    Ok(match (kind, state) {
        (ModelKind::Torsion, State::Torsion(eq)) => {
            TorsionModel::new(robot, actuation, options.torsion)
                .profile(&eq.tip_angles, per_section)?
                .iter()
                .map(|p| point(p.s, p.frame))
                .collect()
        }
        (ModelKind::Loaded(load), State::Loaded(eq)) => {
            LoadedModel::new(robot, actuation, load, options)?
                .profile(eq, per_section)?
                .iter()
                .map(|p| point(p.s, p.frame))
                .collect()
        }
        _ => BendingShape::new(robot, actuation)?.backbone(per_section),
    })
}
