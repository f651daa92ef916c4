//! Validation of a robot file against tracked tips: the 3-D error of each row through the
//! robot's measurement frame, or with the frame fitted first (the registration alone, by
//! the calibration's Levenberg–Marquardt, the robot held). With a gravity load (base
//! frame, m/s²) the torsion model is the loaded model under the tubes' weight, as in the
//! calibration.

use microkin_lstsq::LmSettings;
use nalgebra::{Isometry3, Point3, Vector3};

use crate::error::CalibError;
use crate::fit::fit;
use crate::measurement::MeasurementRow;
use crate::model::{Evaluator, Model, check_gravity};
use crate::parameters::{Layout, RobotState, Unknown, best_fit_transform};
use crate::problem::CalibrationProblem;

/// Tip errors of a robot on measured rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    /// RMS of the 3-D tip errors (m).
    pub rms: f64,
    /// The largest (m).
    pub max: f64,
    /// Each row's 3-D tip error (m; `None` for a row without a tip).
    pub residuals: Vec<Option<f64>>,
    /// The frame used: the robot's, or the fitted one.
    pub registration: Isometry3<f64>,
}

/// The tip errors of `robot` (its offsets and measurement frame) in `model` on the tip
/// rows of `rows`; with `register`, the frame is fitted first; with `gravity`, the torsion
/// model is loaded by the tubes' weight (the bending model has no load: it is ignored
/// there). Errors: rows that do not fit the robot, no tip rows, fewer than 3 tips to
/// register with, gravity without every tube's density (bad input); a registration that
/// does not converge (numerical).
pub fn validate(
    robot: &RobotState,
    rows: &[MeasurementRow],
    model: Model,
    register: bool,
    gravity: Option<Vector3<f64>>,
) -> Result<Validation, CalibError> {
    crate::measurement::check_rows(robot, rows)?;
    let gravity = gravity.filter(|_| model == Model::Torsion);
    if let Some(gravity) = gravity {
        check_gravity(&robot.robot, gravity)?;
    }
    let tips = rows.iter().filter(|r| r.tip.is_some()).count();
    if tips == 0 || (register && 3 * tips <= 6) {
        return Err(CalibError::TooFewRows {
            measurements: 3 * tips,
            parameters: if register { 6 } else { 0 },
        });
    }
    let mut evaluator = Evaluator::new(model, rows.len(), gravity);
    let mut registration = robot.registration;
    if register {
        let mut base = Vec::new();
        let mut measured = Vec::new();
        for (k, row) in rows.iter().enumerate() {
            if let Some(p) = row.tip {
                let a = robot
                    .actuation(&row.rotations, &row.translations)
                    .map_err(|error| CalibError::Actuation { row: k, error })?;
                base.push(
                    evaluator
                        .tip(k, &robot.robot, &a)
                        .map_err(|error| CalibError::Model { error })?,
                );
                measured.push(p);
            }
        }
        let unknowns: Vec<Unknown> = (0..3)
            .map(Unknown::Rotation)
            .chain((0..3).map(Unknown::Translation))
            .collect();
        let layout = Layout::new(
            unknowns,
            robot.clone(),
            best_fit_transform(&base, &measured),
        );
        let nominal = layout.nominal_values();
        let weights: Vec<f64> = rows
            .iter()
            .map(|r| f64::from(u8::from(r.tip.is_some())))
            .collect();
        let tip_only: Vec<MeasurementRow> = rows
            .iter()
            .map(|r| MeasurementRow {
                curvature: None,
                ..r.clone()
            })
            .collect();
        let mut problem = CalibrationProblem {
            layout: &layout,
            rows: &tip_only,
            weights: &weights,
            tip_std: 1e-4,
            base: nominal.clone(),
            fitted: (0..6).collect(),
            evaluator,
            tracker: None,
        };
        let fitted = fit(
            &mut problem,
            &nominal,
            crate::DEFAULT_RCOND,
            &LmSettings::default(),
        )?;
        evaluator = problem.evaluator;
        registration = layout
            .state(&fitted.values)
            .map_err(|error| CalibError::Model { error })?
            .registration;
    }
    let mut residuals = Vec::with_capacity(rows.len());
    for (k, row) in rows.iter().enumerate() {
        residuals.push(match row.tip {
            Some(p) => {
                let a = robot
                    .actuation(&row.rotations, &row.translations)
                    .map_err(|error| CalibError::Actuation { row: k, error })?;
                let tip = evaluator
                    .tip(k, &robot.robot, &a)
                    .map_err(|error| CalibError::Model { error })?;
                Some(((registration * Point3::from(tip)).coords - p).norm())
            }
            None => None,
        });
    }
    let errors: Vec<f64> = residuals.iter().flatten().copied().collect();
    Ok(Validation {
        rms: (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt(),
        max: errors.iter().copied().fold(0.0, f64::max),
        residuals,
        registration,
    })
}
