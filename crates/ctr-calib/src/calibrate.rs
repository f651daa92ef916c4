//! The calibration driver: checks the rows, starts the registration from the nominal tips
//! (Kabsch), fits each model tried (robust mode: rows whose 3-D tip error exceeds
//! [`OUTLIER_FACTOR`] robust standard deviations are left out and the fit repeated until
//! the flagged set settles), scores each by k-fold cross-validation and keeps one.

use microkin_lstsq::LmSettings;
use nalgebra::{Point3, Vector3};

use crate::calibration::{CtrCalibration, ModelScore, ParameterEstimate};
use crate::error::CalibError;
use crate::fit::{Fitted, fit};
use crate::measurement::{MeasurementRow, check_rows};
use crate::model::{Evaluator, Model, check_gravity, section_curvature};
use crate::options::{AUTO_MARGIN, CalibrationOptions, ModelChoice};
use crate::parameters::{Layout, RobotState, Unknown, best_fit_transform, unknowns};
use crate::problem::CalibrationProblem;
use crate::progress::{Progress, Tracker};

/// A row's tip is an outlier when its 3-D error exceeds this many robust standard
/// deviations of a coordinate (σ̂ = 1.4826·median |coordinate error|): the χ²(3) tail
/// beyond 4.6² has probability 1e-4.
pub const OUTLIER_FACTOR: f64 = 4.6;

/// Most refits of the robust loop.
const ROBUST_PASSES: usize = 6;

/// The prediction errors of one row.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct RowError {
    /// Tip error vector (tracker frame, m).
    tip: Option<Vector3<f64>>,
    /// Curvature error (1/m).
    curvature: Option<f64>,
}

/// Errors of every row at `values`, with the cached equilibria of `evaluator`.
fn predict(
    layout: &Layout,
    values: &[f64],
    evaluator: &Evaluator,
    rows: &[MeasurementRow],
) -> Option<Vec<RowError>> {
    let state = layout.state(values).ok()?;
    rows.iter()
        .enumerate()
        .map(|(k, row)| {
            let actuation = state.actuation(&row.rotations, &row.translations).ok()?;
            let tip = match row.tip {
                Some(measured) => {
                    let tip = evaluator.tip(k, &state.robot, &actuation).ok()?;
                    Some((state.registration * Point3::from(tip)).coords - measured)
                }
                None => None,
            };
            let curvature = match row.curvature {
                Some(c) => Some(section_curvature(&state.robot, &actuation, c.s)? - c.curvature),
                None => None,
            };
            Some(RowError { tip, curvature })
        })
        .collect()
}

/// RMS of the 3-D tip errors and of the curvature errors over the rows of `mask`.
fn rms(errors: &[RowError], mask: &[bool]) -> (Option<f64>, Option<f64>) {
    let mean = |values: Vec<f64>| {
        (!values.is_empty()).then(|| (values.iter().sum::<f64>() / values.len() as f64).sqrt())
    };
    let kept = || errors.iter().zip(mask).filter(|(_, m)| **m).map(|(e, _)| e);
    (
        mean(
            kept()
                .filter_map(|e| e.tip)
                .map(|t| t.norm_squared())
                .collect(),
        ),
        mean(kept().filter_map(|e| e.curvature).map(|c| c * c).collect()),
    )
}

/// Rows whose tip error is a gross outlier ([`OUTLIER_FACTOR`]).
fn outliers(errors: &[RowError]) -> Vec<bool> {
    let mut components: Vec<f64> = errors
        .iter()
        .filter_map(|e| e.tip)
        .flat_map(|t| [t.x.abs(), t.y.abs(), t.z.abs()])
        .collect();
    components.sort_by(f64::total_cmp);
    let median = components.get(components.len() / 2).copied().unwrap_or(0.0);
    let sigma = 1.4826 * median;
    errors
        .iter()
        .map(|e| e.tip.is_some_and(|t| t.norm() > OUTLIER_FACTOR * sigma))
        .collect()
}

/// What one model's fit gives.
struct ModelFit {
    fitted: Fitted,
    mask: Vec<bool>,
    evaluator: Evaluator,
    errors: Vec<RowError>,
    score: ModelScore,
}

/// The shared inputs of the fits.
struct Context<'a> {
    layout: &'a Layout,
    rows: &'a [MeasurementRow],
    nominal: Vec<f64>,
    options: &'a CalibrationOptions,
    settings: LmSettings,
    has_tips: bool,
    tracker: Tracker<'a>,
}

impl Context<'_> {
    fn problem<'b>(
        &'b self,
        weights: &'b [f64],
        base: Vec<f64>,
        fitted: Vec<usize>,
        evaluator: Evaluator,
    ) -> CalibrationProblem<'b> {
        CalibrationProblem {
            layout: self.layout,
            rows: self.rows,
            weights,
            tip_std: self.options.tip_std,
            base,
            fitted,
            evaluator,
            tracker: Some(&self.tracker),
        }
    }

    /// Fits `model` on every row (robust: without the outliers).
    fn fit_model(&self, model: Model) -> Result<ModelFit, CalibError> {
        let n = self.rows.len();
        let mut mask = vec![true; n];
        let mut evaluator = Evaluator::new(model, n, self.options.gravity);
        let mut base = self.nominal.clone();
        for _ in 0..ROBUST_PASSES {
            let weights: Vec<f64> = mask.iter().map(|&m| f64::from(u8::from(m))).collect();
            let all: Vec<usize> = (0..self.layout.unknowns.len()).collect();
            let mut problem = self.problem(&weights, base.clone(), all, evaluator.clone());
            let fitted = fit(
                &mut problem,
                &self.nominal,
                self.options.rcond,
                &self.settings,
            )?;
            evaluator = problem.evaluator;
            let errors = predict(self.layout, &fitted.values, &evaluator, self.rows).ok_or(
                CalibError::NotConverged {
                    model: model.name(),
                    iterations: fitted.iterations,
                },
            )?;
            let flagged: Vec<bool> = if self.options.robust {
                outliers(&errors).iter().map(|&o| !o).collect()
            } else {
                vec![true; n]
            };
            if flagged == mask || !self.options.robust {
                self.tracker.fit_done();
                let score = self.score(model, &fitted, &mask, &evaluator, &errors);
                return Ok(ModelFit {
                    fitted,
                    mask,
                    evaluator,
                    errors,
                    score,
                });
            }
            mask = flagged;
            base = fitted.values;
        }
        Err(CalibError::NotConverged {
            model: model.name(),
            iterations: ROBUST_PASSES,
        })
    }

    /// Fit and cross-validated RMS of a fitted model: tip errors (m) where there are tips,
    /// curvature errors (1/m) otherwise. Each fold is refitted from the full fit with the
    /// same unknowns held.
    fn score(
        &self,
        model: Model,
        fitted: &Fitted,
        mask: &[bool],
        evaluator: &Evaluator,
        errors: &[RowError],
    ) -> ModelScore {
        let scored = |r: &MeasurementRow| if self.has_tips { r.tip.is_some() } else { true };
        let metric = |e: &RowError| {
            if self.has_tips {
                e.tip.map_or(0.0, |t| t.norm())
            } else {
                e.curvature.map_or(0.0, f64::abs)
            }
        };
        let (tip_rms, curvature_rms) = rms(errors, mask);
        let rms = if self.has_tips {
            tip_rms
        } else {
            curvature_rms
        };
        let cv_mask: Vec<bool> = self
            .rows
            .iter()
            .zip(mask)
            .map(|(r, &m)| m && scored(r))
            .collect();
        let min_train = fitted.fitted.len() / 3 + 2;
        let cv_rms =
            microkin_lstsq::cross_validated_rms(&cv_mask, self.options.folds, min_train, |train| {
                let weights: Vec<f64> = (0..self.rows.len())
                    .map(|k| f64::from(u8::from(train[k] || (mask[k] && !scored(&self.rows[k])))))
                    .collect();
                let mut problem = self.problem(
                    &weights,
                    fitted.values.clone(),
                    fitted.fitted.clone(),
                    evaluator.clone(),
                );
                let n = problem.fitted.len();
                let start = nalgebra::DVector::from_iterator(
                    n,
                    problem.fitted.iter().map(|&j| problem.base[j]),
                );
                let m = crate::problem::residual_count(self.rows);
                let mut ws = microkin_lstsq::LmWorkspace::new(m.max(n), nalgebra::Dyn(n));
                let out = microkin_lstsq::minimise(&mut ws, &mut problem, &start, &self.settings);
                self.tracker.fit_done();
                if !out.cost.is_finite() {
                    return None;
                }
                let values = problem.values(out.params.as_slice());
                let errors = predict(self.layout, &values, &problem.evaluator, self.rows)?;
                Some(errors.iter().map(metric).collect())
            });
        ModelScore {
            model,
            cv_rms,
            rms: rms.unwrap_or(f64::NAN),
        }
    }

    /// Tip errors of the nominal robot with only the registration fitted.
    fn before(&self, model: Model, mask: &[bool]) -> Option<Vec<RowError>> {
        if !self.has_tips {
            return None;
        }
        let weights: Vec<f64> = mask.iter().map(|&m| f64::from(u8::from(m))).collect();
        let registration: Vec<usize> = (0..self.layout.unknowns.len())
            .filter(|&j| self.layout.unknowns[j].is_registration())
            .collect();
        let evaluator = Evaluator::new(model, self.rows.len(), self.options.gravity);
        let mut problem = self.problem(&weights, self.nominal.clone(), registration, evaluator);
        let fitted = fit(
            &mut problem,
            &self.nominal,
            self.options.rcond,
            &self.settings,
        )
        .ok()?;
        predict(self.layout, &fitted.values, &problem.evaluator, self.rows)
    }
}

/// Calibrates the tube set of `nominal` (its robot, offsets and registration are the
/// starting values) from `rows`.
///
/// Errors: rows that do not fit the robot, non-finite values, fewer scalar measurements
/// than unknowns, gravity without every tube's density (bad input); a fit that does not
/// converge (numerical).
pub fn calibrate(
    nominal: &RobotState,
    rows: &[MeasurementRow],
    options: &CalibrationOptions,
) -> Result<CtrCalibration, CalibError> {
    calibrate_observed(nominal, rows, options, &|_| {})
}

/// [`calibrate`], telling `observer` of its progress (fits finished and evaluations of the
/// fit running) as it goes: a progress display's hook.
pub fn calibrate_observed(
    nominal: &RobotState,
    rows: &[MeasurementRow],
    options: &CalibrationOptions,
    observer: &dyn Fn(&Progress),
) -> Result<CtrCalibration, CalibError> {
    check_rows(nominal, rows)?;
    if let Some(gravity) = options.gravity
        && options.model.models().contains(&Model::Torsion)
    {
        check_gravity(&nominal.robot, gravity)?;
    }
    let has_tips = rows.iter().any(|r| r.tip.is_some());
    let mut list = unknowns(nominal.robot.len(), &options.free);
    if !has_tips {
        list.retain(|u| !u.is_registration());
    }
    let measurements: usize = rows.iter().map(MeasurementRow::residuals).sum();
    if measurements <= list.len() {
        return Err(CalibError::TooFewRows {
            measurements,
            parameters: list.len(),
        });
    }
    // Registration start: the nominal bending-only tips matched to the measured ones.
    let evaluator = Evaluator::new(Model::Bending, rows.len(), None);
    let mut nominal_tips = Vec::new();
    let mut measured = Vec::new();
    for (k, row) in rows.iter().enumerate() {
        if let Some(p) = row.tip {
            let actuation = nominal
                .actuation(&row.rotations, &row.translations)
                .map_err(|error| CalibError::Actuation { row: k, error })?;
            let tip = evaluator
                .tip(k, &nominal.robot, &actuation)
                .map_err(|error| CalibError::Model { error })?;
            nominal_tips.push(tip);
            measured.push(p);
        }
    }
    let start = if nominal_tips.len() >= 3 {
        best_fit_transform(&nominal_tips, &measured)
    } else {
        nominal.registration
    };
    let layout = Layout::new(list, nominal.clone(), start);
    let context = Context {
        layout: &layout,
        rows,
        nominal: layout.nominal_values(),
        options,
        settings: LmSettings {
            max_iterations: options.max_iterations,
            xtol: 1e-10,
            gtol: 1e-10,
            ftol: 1e-12,
        },
        has_tips,
        tracker: Tracker::new(observer, options.model.models().len(), options.folds),
    };
    let mut fits = Vec::new();
    for (index, &model) in options.model.models().iter().enumerate() {
        context.tracker.start_model(index, model);
        fits.push(context.fit_model(model)?);
    }
    context.tracker.finish();
    let keep = match (options.model, fits.as_slice()) {
        (ModelChoice::Auto, [bending, torsion]) => {
            match (bending.score.cv_rms, torsion.score.cv_rms) {
                (Some(b), Some(t)) if t < (1.0 - AUTO_MARGIN) * b => 1,
                _ => 0,
            }
        }
        _ => 0,
    };
    let scores: Vec<ModelScore> = fits.iter().map(|f| f.score).collect();
    let kept = fits.swap_remove(keep);
    report(&context, kept, scores)
}

/// The report of the kept fit.
fn report(
    context: &Context<'_>,
    kept: ModelFit,
    scores: Vec<ModelScore>,
) -> Result<CtrCalibration, CalibError> {
    let layout = context.layout;
    let model = kept.evaluator.model();
    let calibrated = layout
        .state(&kept.fitted.values)
        .map_err(|error| CalibError::Model { error })?;
    let parameters = layout
        .unknowns
        .iter()
        .enumerate()
        .map(|(j, &u)| {
            let std = kept.fitted.std[j].map(|s| match u {
                Unknown::Modulus(i) => s * layout.nominal().robot.tubes()[i].youngs_modulus,
                _ => s,
            });
            ParameterEstimate {
                name: u.name(),
                value: layout.reported(u, kept.fitted.values[j]),
                std,
                nominal: layout.reported(u, context.nominal[j]),
            }
        })
        .collect();
    let before = context.before(model, &kept.mask);
    let (rms_before, _) = before.as_ref().map_or((None, None), |b| rms(b, &kept.mask));
    let (rms_after, curvature_rms) = rms(&kept.errors, &kept.mask);
    Ok(CtrCalibration {
        model,
        rows: context.rows.len(),
        rms_before,
        rms: rms_after,
        curvature_rms,
        scores,
        parameters,
        unidentifiable: kept.fitted.held.iter().map(|(_, d)| d.clone()).collect(),
        calibrated,
        outliers: (0..kept.mask.len()).filter(|&k| !kept.mask[k]).collect(),
        residuals: kept
            .errors
            .iter()
            .map(|e| e.tip.map(|t| t.norm()))
            .collect(),
        residuals_before: match before {
            Some(b) => b.iter().map(|e| e.tip.map(|t| t.norm())).collect(),
            None => vec![None; context.rows.len()],
        },
        curvature_residuals: kept
            .errors
            .iter()
            .map(|e| e.curvature.map(f64::abs))
            .collect(),
        iterations: kept.fitted.iterations,
        gravity: context.options.gravity.filter(|_| model == Model::Torsion),
    })
}
