//! The calibration as a least-squares problem: the whitened residuals of every row kept
//! and their Jacobian with respect to the unknowns being fitted (the others held).
//!
//! A tip row gives r = (R·(tip(θ; α + δα, β + δβ) + u) + t₀ − p)/σ_tip (3 components,
//! R = R₀·exp([ω]×)); a curvature row r = (κ(θ; s) − κ_measured)/σ_κ. Columns: the
//! model's tip Jacobian for the offsets and precurvatures, rotated by R; central differences
//! for the moduli, Poisson's ratios and curved lengths (for every robot unknown with the
//! gravity-loaded model, which has no tip Jacobian of its own here); the registration in
//! closed form (translation: R·e_a) or by central differences of the rotation vector (no
//! model solve). Curvature rows are differenced in every robot unknown. Rows left out have
//! weight 0, but their actuation must stay valid: they are predicted.

use ctr_mechanics::TipJacobian;
use faer::Mat;
use microkin_lstsq::Problem;
use nalgebra::{DVector, Dyn, UnitQuaternion, Vector3};

use crate::measurement::MeasurementRow;
use crate::model::{Evaluator, section_curvature};
use crate::parameters::{Layout, RobotState, Unknown};
use crate::progress::Tracker;

/// The rows, weights and the unknowns fitted.
pub(crate) struct CalibrationProblem<'a> {
    pub(crate) layout: &'a Layout,
    pub(crate) rows: &'a [MeasurementRow],
    /// 1 for a row used, 0 for one left out.
    pub(crate) weights: &'a [f64],
    /// σ of a tip coordinate (m): the tip residuals' unit.
    pub(crate) tip_std: f64,
    /// Values of every unknown; those in `fitted` are replaced by the parameter vector.
    pub(crate) base: Vec<f64>,
    /// Indices (into the layout's unknowns) of the unknowns fitted, in column order.
    pub(crate) fitted: Vec<usize>,
    pub(crate) evaluator: Evaluator,
    /// Told of every evaluation, where a progress display listens.
    pub(crate) tracker: Option<&'a Tracker<'a>>,
}

/// How many scalar residuals `rows` give.
pub(crate) fn residual_count(rows: &[MeasurementRow]) -> usize {
    rows.iter().map(MeasurementRow::residuals).sum()
}

impl CalibrationProblem<'_> {
    /// Every unknown's value at the fitted parameters `p`.
    pub(crate) fn values(&self, p: &[f64]) -> Vec<f64> {
        let mut values = self.base.clone();
        for (&j, &v) in self.fitted.iter().zip(p) {
            values[j] = v;
        }
        values
    }

    /// The state one unknown's value `delta` away from `values`.
    fn perturbed(&self, values: &[f64], j: usize, delta: f64) -> Option<RobotState> {
        let mut v = values.to_vec();
        v[j] += delta;
        self.layout.state(&v).ok()
    }

    /// The tip of row `k` (base frame) at state `s`, warm-started from the row's cached
    /// equilibrium.
    fn tip_at(&self, k: usize, s: &RobotState) -> Option<Vector3<f64>> {
        let row = &self.rows[k];
        let actuation = s.actuation(&row.rotations, &row.translations).ok()?;
        self.evaluator.tip(k, &s.robot, &actuation).ok()
    }

    /// The curvature of row `k`'s section at state `s`.
    fn curvature_at(&self, k: usize, s: &RobotState) -> Option<f64> {
        let row = &self.rows[k];
        let reading = row.curvature?;
        let actuation = s.actuation(&row.rotations, &row.translations).ok()?;
        section_curvature(&s.robot, &actuation, reading.s)
    }

    /// Fills the residuals and Jacobian; a failure leaves NaN.
    fn fill(&mut self, p: &[f64], residuals: &mut [f64], jacobian: &mut Mat<f64>) -> Option<()> {
        let values = self.values(p);
        let state = self.layout.state(&values).ok()?;
        let unknowns = self.layout.unknowns.clone();
        // Perturbed robots of the differenced unknowns, built once per evaluation.
        let mut differenced = Vec::new();
        for (col, &j) in self.fitted.iter().enumerate() {
            let u = unknowns[j];
            if !u.is_registration() {
                let h = u.step();
                let plus = self.perturbed(&values, j, h)?;
                let minus = self.perturbed(&values, j, -h)?;
                differenced.push(Differenced {
                    col,
                    h,
                    plus,
                    minus,
                });
            }
        }
        let rotation = state.registration.rotation;
        let shift = self.registration_shift(&values);
        let omega = self.registration_omega(&values);
        let start = self.layout.start().rotation;
        let mut at = 0;
        for (k, row) in self.rows.iter().enumerate() {
            let w = self.weights[k];
            // Every row's actuation stays valid, the rows left out too (they are predicted).
            let actuation = state.actuation(&row.rotations, &row.translations).ok()?;
            let n = row.residuals();
            for r in at..at + n {
                residuals[r] = 0.0;
                for col in 0..self.fitted.len() {
                    jacobian[(r, col)] = 0.0;
                }
            }
            if w == 0.0 {
                at += n;
                continue;
            }
            if let Some(measured) = row.tip {
                let scale = w / self.tip_std;
                let (tip, jac) = self
                    .evaluator
                    .tip_jacobian(k, &state.robot, &actuation)
                    .ok()?;
                let predicted = state.registration * nalgebra::Point3::from(tip);
                let r = predicted.coords - measured;
                for a in 0..3 {
                    residuals[at + a] = scale * r[a];
                }
                for (col, &j) in self.fitted.iter().enumerate() {
                    let u = unknowns[j];
                    // Tracker-frame columns.
                    let d = match (u, jac.as_ref().and_then(|jac| model_column(jac, u))) {
                        (Unknown::Translation(a), _) => rotation * Vector3::ith(a, 1.0),
                        (Unknown::Rotation(a), _) => {
                            let h = u.step();
                            let turn = |sign: f64| {
                                let mut omega = omega;
                                omega[a] += sign * h;
                                start * UnitQuaternion::from_scaled_axis(omega) * (tip + shift)
                            };
                            (turn(1.0) - turn(-1.0)) / (2.0 * h)
                        }
                        (_, Some(column)) => rotation * column,
                        _ => {
                            let d = differenced.iter().find(|d| d.col == col)?;
                            rotation * (self.tip_at(k, &d.plus)? - self.tip_at(k, &d.minus)?)
                                / (2.0 * d.h)
                        }
                    };
                    for a in 0..3 {
                        jacobian[(at + a, col)] = scale * d[a];
                    }
                }
                at += 3;
            }
            if let Some(reading) = row.curvature {
                let scale = w / reading.std;
                residuals[at] = scale * (self.curvature_at(k, &state)? - reading.curvature);
                for d in &differenced {
                    let rate = (self.curvature_at(k, &d.plus)? - self.curvature_at(k, &d.minus)?)
                        / (2.0 * d.h);
                    jacobian[(at, d.col)] = scale * rate;
                }
                at += 1;
            }
        }
        Some(())
    }

    /// The registration's rotation vector ω at `values`.
    fn registration_omega(&self, values: &[f64]) -> Vector3<f64> {
        let mut omega = Vector3::zeros();
        for (u, v) in self.layout.unknowns.iter().zip(values) {
            if let Unknown::Rotation(a) = *u {
                omega[a] = *v;
            }
        }
        omega
    }

    /// The registration's base-frame shift u at `values`.
    fn registration_shift(&self, values: &[f64]) -> Vector3<f64> {
        let mut shift = Vector3::zeros();
        for (u, v) in self.layout.unknowns.iter().zip(values) {
            if let Unknown::Translation(a) = *u {
                shift[a] = *v;
            }
        }
        shift
    }
}

/// Column of the model's own tip Jacobian for unknown `u` (base frame), where it has one.
fn model_column(jac: &TipJacobian, u: Unknown) -> Option<Vector3<f64>> {
    match u {
        Unknown::Curvature(i) => Some(jac.precurvature.fixed_view::<3, 1>(0, i).into_owned()),
        Unknown::RotationOffset(i) => Some(jac.rotation_column(i).fixed_rows::<3>(0).into_owned()),
        Unknown::TranslationOffset(i) => {
            Some(jac.translation_column(i).fixed_rows::<3>(0).into_owned())
        }
        _ => None,
    }
}

/// The states one differenced unknown's step either side of the evaluation point.
struct Differenced {
    /// Column of the unknown.
    col: usize,
    /// Step (internal units).
    h: f64,
    plus: RobotState,
    minus: RobotState,
}

impl Problem<Dyn> for CalibrationProblem<'_> {
    fn evaluate(&mut self, p: &DVector<f64>, residuals: &mut [f64], jacobian: &mut Mat<f64>) {
        if let Some(tracker) = self.tracker {
            tracker.evaluated();
        }
        if self.fill(p.as_slice(), residuals, jacobian).is_none() {
            residuals.iter_mut().for_each(|r| *r = f64::NAN);
        }
    }
}
