//! The two models a calibration fits, evaluated row by row: the tip (base frame, m) at the
//! true actuation (commanded + offsets) and its derivatives with respect to the rotations,
//! translations and precurvatures — the model's own tip Jacobian (bending-only: analytic;
//! torsion: variational equations) — and the curvature of the section that holds an arc
//! length (the bending-only model's section curvature, the quantity a camera reading of
//! f_specific gives, whatever model fits the tips). With a gravity load the torsion model
//! is the loaded model under the tubes' weight (distributed force ρ·A·g per tube, Rucker,
//! Jones & Webster 2010); it has no Jacobian of its own here, and every column of its rows
//! is a central difference of warm-started solves.
//!
//! The twisting models' equilibrium of each row is cached and warm-starts the next
//! evaluation of the row (Newton from it); without one, or where the warm solve fails or is
//! unstable, the full search decides.

use ctr_mechanics::{
    Actuation, Equilibrium, Load, LoadedEquilibrium, LoadedModel, LoadedOptions, MechanicsError,
    Options, Robot, Sections, TipJacobian, TorsionModel, TorsionOptions, bending_jacobian,
    bending_tip, torsion_jacobian,
};
use nalgebra::Vector3;

use crate::error::CalibError;

/// The mechanics model of a calibration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// Torsionally rigid tubes (each section a circular arc).
    Bending,
    /// Torsionally compliant tubes in free space.
    Torsion,
}

impl Model {
    /// `bending` or `torsion`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Bending => "bending",
            Self::Torsion => "torsion",
        }
    }
}

/// Integration tolerance of the torsion model in a calibration: tight, so that the
/// differenced columns (steps ~1e-4 relative) carry no integration noise above 1e-6.
pub const CALIBRATION_TORSION_TOLERANCE: f64 = 1e-10;

/// The twisting models' settings in a calibration (the loaded model integrated as tightly
/// as the torsion model: every one of its columns is differenced).
pub(crate) fn calibration_options() -> Options {
    Options {
        torsion: TorsionOptions {
            tolerance: CALIBRATION_TORSION_TOLERANCE,
            newton_tolerance: 1e-11,
            ..TorsionOptions::default()
        },
        loaded: LoadedOptions {
            tolerance: CALIBRATION_TORSION_TOLERANCE,
            newton_tolerance: 1e-11,
            ..LoadedOptions::default()
        },
        ..Options::default()
    }
}

/// The curvature (1/m) of the bending-only section of `robot` at `actuation` that holds
/// arc length `s`; `None` outside the exposed backbone.
pub(crate) fn section_curvature(robot: &Robot, actuation: &Actuation, s: f64) -> Option<f64> {
    let sections = Sections::new(robot, actuation);
    let list = sections.as_slice();
    list.iter()
        .find(|sec| s >= sec.start && s < sec.end)
        .or_else(|| list.last().filter(|sec| s >= sec.start && s <= sec.end))
        .map(|sec| sec.curvature)
}

/// Per-row tip evaluations of one model, with the twisting models' warm starts.
#[derive(Debug, Clone)]
pub(crate) struct Evaluator {
    model: Model,
    options: Options,
    /// The torsion model's load (gravity), where the calibration has one.
    load: Option<Load>,
    equilibria: Vec<Option<Equilibrium>>,
    loaded: Vec<Option<LoadedEquilibrium>>,
}

/// Refuses a gravity load (base frame, m/s²) the robot cannot take: a tube without
/// `density` (bad input).
pub(crate) fn check_gravity(robot: &Robot, gravity: Vector3<f64>) -> Result<(), CalibError> {
    let load = Load {
        gravity,
        ..Load::default()
    };
    load.check(robot)
        .map_err(|error| CalibError::Load { error })
}

impl Evaluator {
    /// The evaluator of `model` for `rows` rows; with `gravity` (base frame, m/s²) the
    /// torsion model is the loaded model under the tubes' weight.
    pub(crate) fn new(model: Model, rows: usize, gravity: Option<Vector3<f64>>) -> Self {
        Self {
            model,
            options: calibration_options(),
            load: gravity.map(|gravity| Load {
                gravity,
                ..Load::default()
            }),
            equilibria: vec![None; rows],
            loaded: vec![None; rows],
        }
    }

    pub(crate) fn model(&self) -> Model {
        self.model
    }

    /// The torsion equilibrium of row `k`, warm from the cache where it can be.
    fn equilibrium(
        &self,
        k: usize,
        robot: &Robot,
        actuation: &Actuation,
    ) -> Result<Equilibrium, MechanicsError> {
        let model = TorsionModel::new(robot, actuation, self.options.torsion);
        let rotations = actuation.rotations();
        let warm = self.equilibria[k]
            .as_ref()
            .and_then(|previous| model.solve_near(rotations, previous).ok())
            .filter(Equilibrium::is_stable);
        match warm {
            Some(eq) => Ok(eq),
            None => Ok(model.solve(rotations)?.equilibrium),
        }
    }

    /// The loaded equilibrium of row `k` under `load`, warm from the cache where it can be.
    fn loaded_equilibrium(
        &self,
        k: usize,
        robot: &Robot,
        actuation: &Actuation,
        load: &Load,
    ) -> Result<LoadedEquilibrium, MechanicsError> {
        let model = LoadedModel::new(robot, actuation, load, &self.options)?;
        let rotations = actuation.rotations();
        let warm = self.loaded[k]
            .as_ref()
            .and_then(|previous| model.solve_near(rotations, previous).ok())
            .filter(LoadedEquilibrium::is_stable);
        match warm {
            Some(eq) => Ok(eq),
            None => Ok(model.solve(rotations)?.equilibrium),
        }
    }

    /// The tip of row `k` (base frame) and the model's own tip Jacobian (none for the
    /// loaded model: its columns are differenced) at the cached-or-solved equilibrium;
    /// the equilibrium is cached.
    pub(crate) fn tip_jacobian(
        &mut self,
        k: usize,
        robot: &Robot,
        actuation: &Actuation,
    ) -> Result<(Vector3<f64>, Option<TipJacobian>), MechanicsError> {
        match (self.model, self.load) {
            (Model::Bending, _) => {
                let j = bending_jacobian(robot, actuation);
                Ok((j.tip.translation.vector, Some(j)))
            }
            (Model::Torsion, None) => {
                let eq = self.equilibrium(k, robot, actuation)?;
                let tolerance = self.options.torsion.tolerance;
                let j = torsion_jacobian(robot, actuation, &eq.tip_angles, tolerance)?;
                self.equilibria[k] = Some(eq);
                Ok((eq.tip.translation.vector, Some(j)))
            }
            (Model::Torsion, Some(load)) => {
                let eq = self.loaded_equilibrium(k, robot, actuation, &load)?;
                self.loaded[k] = Some(eq);
                Ok((eq.tip.translation.vector, None))
            }
        }
    }

    /// The tip of row `k` (base frame), warm-started from the cached equilibrium (which is
    /// left as it is): the differenced columns and predictions.
    pub(crate) fn tip(
        &self,
        k: usize,
        robot: &Robot,
        actuation: &Actuation,
    ) -> Result<Vector3<f64>, MechanicsError> {
        match (self.model, self.load) {
            (Model::Bending, _) => Ok(bending_tip(robot, actuation).translation.vector),
            (Model::Torsion, None) => Ok(self
                .equilibrium(k, robot, actuation)?
                .tip
                .translation
                .vector),
            (Model::Torsion, Some(load)) => Ok(self
                .loaded_equilibrium(k, robot, actuation, &load)?
                .tip
                .translation
                .vector),
        }
    }
}
