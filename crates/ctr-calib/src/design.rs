//! Measurement design: choose `N` actuations that make the calibration well conditioned.
//!
//! Candidates are drawn (seeded) over the rotations (−π, π] and the feasible translations
//! (the box of `ctr_mechanics::TranslationBox`, kept 5 % inside each coordinate's range),
//! and kept only where no base rotation can make the robot snap. Each candidate's three
//! tip rows of the identification Jacobian at the nominal robot (the unknowns the SVD
//! finds unidentifiable on all candidates held, as a calibration would) are scaled by the
//! column RMS over the candidates; the set is chosen greedily for D-optimality:
//! each step adds the candidate c maximising log det(M + G_cᵀG_c) =
//! log det M + log det(I₃ + G_c·M⁻¹·G_cᵀ), M the information matrix of the set so far
//! (lightly regularised). The set's observability indices (those of the hexapod's pose
//! design, `microkin_lstsq::ObservabilityIndices`) are reported beside the mean of
//! random sets of the same size.

use ctr_mechanics::{MAX_TUBES, TranslationBox, pair_stability};
use faer::Mat;
use microkin_lstsq::ObservabilityIndices;
use microkin_rng::SplitMix64;
use nalgebra::{DMatrix, Matrix3, Point3};

use crate::error::CalibError;
use crate::fit::hold_unidentifiable;
use crate::measurement::MeasurementRow;
use crate::model::{Evaluator, Model};
use crate::options::DEFAULT_RCOND;
use crate::parameters::{Layout, RobotState, unknowns};
use crate::problem::CalibrationProblem;

/// Random sets averaged for [`MeasurementPlan::random_baseline`].
pub const BASELINE_TRIALS: usize = 32;

/// A designed set of actuations.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurementPlan {
    /// Commanded actuations (rotations, translations), one per measurement.
    pub actuations: Vec<(Vec<f64>, Vec<f64>)>,
    /// Observability indices of the chosen set.
    pub indices: ObservabilityIndices,
    /// Mean indices of [`BASELINE_TRIALS`] random sets of the same size.
    pub random_baseline: ObservabilityIndices,
    /// Parameters the design held as unidentifiable on every candidate, as directions.
    pub unidentifiable: Vec<String>,
}

/// Commanded snap-free actuations of `robot` drawn with `rng`, `count` of them (at most
/// 50 draws per candidate).
fn candidates(
    robot: &RobotState,
    count: usize,
    rng: &mut SplitMix64,
) -> Result<Vec<MeasurementRow>, CalibError> {
    let tubes = robot.robot.len();
    let translation_box =
        TranslationBox::new(&robot.robot).map_err(|error| CalibError::Model { error })?;
    let mut out = Vec::with_capacity(count);
    for _ in 0..50 * count {
        if out.len() == count {
            break;
        }
        let mut fractions = [0.0; MAX_TUBES];
        for f in fractions.iter_mut().take(tubes) {
            *f = rng.uniform(0.05, 0.95);
        }
        let beta = translation_box.translations(&translation_box.at_fractions(&fractions));
        let rotations: Vec<f64> = (0..tubes)
            .map(|_| rng.uniform(-std::f64::consts::PI, std::f64::consts::PI))
            .collect();
        let commanded_r: Vec<f64> = rotations
            .iter()
            .zip(&robot.rotation_offsets)
            .map(|(a, d)| a - d)
            .collect();
        let commanded_t: Vec<f64> = beta[..tubes]
            .iter()
            .zip(&robot.translation_offsets)
            .map(|(b, d)| b - d)
            .collect();
        let Ok(actuation) = robot.actuation(&commanded_r, &commanded_t) else {
            continue;
        };
        if pair_stability(&robot.robot, &actuation)
            .iter()
            .all(|p| p.snap_free())
        {
            let tip = robot.registration
                * Point3::from(
                    ctr_mechanics::bending_tip(&robot.robot, &actuation)
                        .translation
                        .vector,
                );
            out.push(MeasurementRow::tip(&commanded_r, &commanded_t, tip.coords));
        }
    }
    Ok(out)
}

/// Indices of the rows of the candidates `set` (3 per candidate) of `g`.
fn indices_of(g: &DMatrix<f64>, set: &[usize]) -> ObservabilityIndices {
    let n = g.ncols();
    let rows = (3 * set.len()).max(n);
    let j = Mat::<f64>::from_fn(rows, n, |r, c| {
        set.get(r / 3).map_or(0.0, |&s| g[(3 * s + r % 3, c)])
    });
    match j.singular_values() {
        Ok(s) => ObservabilityIndices::from_singular_values(&s, set.len()),
        Err(_) => ObservabilityIndices::default(),
    }
}

/// Chooses `count` snap-free actuations of `nominal` for calibrating `model`, from
/// `pool` candidates drawn with `seed` (the design itself is deterministic given them).
pub fn plan_measurements(
    nominal: &RobotState,
    model: Model,
    count: usize,
    pool: usize,
    seed: u64,
) -> Result<MeasurementPlan, CalibError> {
    let mut rng = SplitMix64::new(seed);
    let rows = candidates(nominal, pool.max(count), &mut rng)?;
    let layout = Layout::new(
        unknowns(nominal.robot.len(), &[]),
        nominal.clone(),
        nominal.registration,
    );
    let values = layout.nominal_values();
    if rows.len() < count || 3 * count <= layout.unknowns.len() {
        return Err(CalibError::TooFewRows {
            measurements: 3 * rows.len().min(count),
            parameters: layout.unknowns.len(),
        });
    }
    let weights = vec![1.0; rows.len()];
    let mut problem = CalibrationProblem {
        layout: &layout,
        rows: &rows,
        weights: &weights,
        tip_std: 1.0,
        base: values.clone(),
        fitted: (0..layout.unknowns.len()).collect(),
        evaluator: Evaluator::new(model, rows.len(), None),
        tracker: None,
    };
    let held = hold_unidentifiable(&mut problem, &values, DEFAULT_RCOND)?;
    let (jac, _) = crate::fit::jacobian_at(&mut problem);
    let n = jac.ncols();
    let m = jac.nrows();
    let mut g = DMatrix::from_fn(m, n, |r, c| jac[(r, c)]);
    for c in 0..n {
        let s = (g.column(c).norm_squared() / rows.len() as f64).sqrt();
        if s > 0.0 && s.is_finite() {
            g.column_mut(c).unscale_mut(s);
        }
    }
    // Greedy D-optimal selection.
    let mut info = DMatrix::<f64>::identity(n, n) * 1e-6;
    let mut chosen = vec![false; rows.len()];
    let mut set = Vec::with_capacity(count);
    while set.len() < count {
        let Some(inverse) = info.clone().cholesky().map(|c| c.inverse()) else {
            break;
        };
        let mut best: Option<(usize, f64)> = None;
        for c in (0..rows.len()).filter(|&c| !chosen[c]) {
            let block = g.rows(3 * c, 3);
            let gain = Matrix3::identity() + block * &inverse * block.transpose();
            let gain = Matrix3::from_fn(|r, q| gain[(r, q)]).determinant().ln();
            if best.is_none_or(|(_, b)| gain > b) {
                best = Some((c, gain));
            }
        }
        let Some((c, _)) = best else { break };
        chosen[c] = true;
        set.push(c);
        let block = g.rows(3 * c, 3);
        info += block.transpose() * block;
    }
    set.sort_unstable();
    let indices = indices_of(&g, &set);
    let mut sum = ObservabilityIndices::default();
    let mut order: Vec<usize> = (0..rows.len()).collect();
    for _ in 0..BASELINE_TRIALS {
        for k in 0..count {
            let j = k + rng.below(order.len() - k);
            order.swap(k, j);
        }
        let o = indices_of(&g, &order[..count]);
        sum.o1 += o.o1;
        sum.o2 += o.o2;
        sum.o3 += o.o3;
        sum.o4 += o.o4;
        sum.o5 += o.o5;
    }
    let t = BASELINE_TRIALS as f64;
    Ok(MeasurementPlan {
        actuations: set
            .iter()
            .map(|&c| (rows[c].rotations.clone(), rows[c].translations.clone()))
            .collect(),
        indices,
        random_baseline: ObservabilityIndices {
            o1: sum.o1 / t,
            o2: sum.o2 / t,
            o3: sum.o3 / t,
            o4: sum.o4 / t,
            o5: sum.o5 / t,
        },
        unidentifiable: held.into_iter().map(|(_, d)| d).collect(),
    })
}
