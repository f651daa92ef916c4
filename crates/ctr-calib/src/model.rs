//! The two models a calibration fits, evaluated row by row: the tip (base frame, m) at the
//! true actuation (commanded + offsets) and its derivatives with respect to the rotations,
//! translations and precurvatures — the model's own tip Jacobian (bending-only: analytic;
//! torsion: variational equations) — and the curvature of the section that holds an arc
//! length (the bending-only model's section curvature, the quantity a camera reading of
//! f_specific gives, whatever model fits the tips).
//!
//! The torsion model's equilibrium of each row is cached and warm-starts the next
//! evaluation of the row (Newton from it); without one, or where the warm solve fails or is
//! unstable, the full search decides.

use ctr_mechanics::{
    Actuation, Equilibrium, MechanicsError, Robot, Sections, TipJacobian, TorsionModel,
    TorsionOptions, bending_jacobian, bending_tip, torsion_jacobian,
};
use nalgebra::Vector3;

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

/// The torsion solver's settings in a calibration.
pub(crate) fn torsion_options() -> TorsionOptions {
    TorsionOptions {
        tolerance: CALIBRATION_TORSION_TOLERANCE,
        newton_tolerance: 1e-11,
        ..TorsionOptions::default()
    }
}

/// The true actuation of commanded `rotations`, `translations` plus the offsets, checked
/// against `robot`.
pub(crate) fn true_actuation(
    robot: &Robot,
    rotations: &[f64],
    translations: &[f64],
    rotation_offsets: &[f64],
    translation_offsets: &[f64],
) -> Result<Actuation, MechanicsError> {
    let add = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + y).collect() };
    robot.actuation(
        &add(rotations, rotation_offsets),
        &add(translations, translation_offsets),
    )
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

/// Per-row tip evaluations of one model, with the torsion model's warm starts.
#[derive(Debug, Clone)]
pub(crate) struct Evaluator {
    model: Model,
    options: TorsionOptions,
    equilibria: Vec<Option<Equilibrium>>,
}

impl Evaluator {
    pub(crate) fn new(model: Model, rows: usize) -> Self {
        Self {
            model,
            options: torsion_options(),
            equilibria: vec![None; rows],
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
        let model = TorsionModel::new(robot, actuation, self.options);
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

    /// The tip of row `k` (base frame) and its Jacobian at the cached-or-solved
    /// equilibrium; the equilibrium is cached.
    pub(crate) fn tip_jacobian(
        &mut self,
        k: usize,
        robot: &Robot,
        actuation: &Actuation,
    ) -> Result<(Vector3<f64>, TipJacobian), MechanicsError> {
        match self.model {
            Model::Bending => {
                let j = bending_jacobian(robot, actuation);
                Ok((j.tip.translation.vector, j))
            }
            Model::Torsion => {
                let eq = self.equilibrium(k, robot, actuation)?;
                let j = torsion_jacobian(robot, actuation, &eq.tip_angles, self.options.tolerance)?;
                self.equilibria[k] = Some(eq);
                Ok((eq.tip.translation.vector, j))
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
        match self.model {
            Model::Bending => Ok(bending_tip(robot, actuation).translation.vector),
            Model::Torsion => Ok(self
                .equilibrium(k, robot, actuation)?
                .tip
                .translation
                .vector),
        }
    }
}
