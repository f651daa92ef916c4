//! Per-leg calibration: which model, which start, which readings, how well known.
//!
//! With the full platform pose measured, the six legs decouple (Zhuang & Roth 1993): each
//! leg's parameters are identified from that leg's readings alone. Per leg:
//!
//! 1. Each model asked for ([`LegModel`]) is fitted from all its starts (`fit.rs`): the
//!    classical leg `(L, A, B)` from the nominal parameters and the closed-form linear
//!    start; the twist model (MODELS.md §6b) adds the screw lead and, where the data
//!    determine them, the in-plane angles of the joint axes.
//! 2. With `robust`, gross errors are flagged and the leg refitted without them, in each
//!    model (`robust.rs`): the twist term is not mistaken for outliers.
//! 3. k-fold cross-validation (`crossval.rs`, folds warm-started from step 1) of every
//!    model tried, on the same readings
//!    (those the most general model kept). [`LegModel::Auto`] keeps the twist model only
//!    where it predicts held-out poses better and its lead is significant (|p| ≥ 3σ).
//!    A lead the poses cannot identify falls back to the classical leg, with the reason.
//! 4. The identification Jacobian at the solution gives the condition number, the
//!    observability indices and the parameter standard deviations (lead and axis angles
//!    included); a pose set that leaves a direction unobservable is an error naming it,
//!    and a fit that fails where the nominal geometry is observable is reported as a
//!    likely gross error, not as a pose-set problem.

use hexapod_model::{Geometry, Leg, ModelError, ScrewTwist};

use crate::advice::pose_advice;
use crate::crossval::cross_validated_rms;
use crate::error::CalibError;
use crate::fit::{Fitted, Kind, LegProblem};
use crate::identifiability::{Identifiability, describe_direction};
use crate::lm::{LmSettings, ResidualKind};
use crate::measurement::{LEG_UNKNOWNS, LEGS, Measurement, observations};
use crate::models::TwistFixed;
use crate::robust::robust_fit;

/// Settings of [`calibrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct CalibrationOptions {
    /// Residual minimised by Levenberg–Marquardt (reported residuals are always explicit).
    pub residual: ResidualKind,
    /// Detect and exclude gross errors.
    pub robust: bool,
    /// Tukey biweight cut `c` in robust standard deviations (default 4.685).
    pub outlier_cut: f64,
    /// Largest fraction of a leg's readings that may be rejected (default 0.2).
    pub max_outlier_fraction: f64,
    /// Iteration limit of each Levenberg–Marquardt run (default 200).
    pub max_iterations: usize,
    /// Which leg model(s) to fit (default [`LegModel::Auto`]).
    pub model: LegModel,
    /// Folds of the cross-validation (default 5).
    pub folds: usize,
    /// Identify the joint axes' in-plane angles in the twist model where the data
    /// determine them (default true); otherwise only the lead, with the starting axes.
    pub identify_axes: bool,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            residual: ResidualKind::Explicit,
            robust: false,
            outlier_cut: 4.685,
            max_outlier_fraction: 0.2,
            max_iterations: 200,
            model: LegModel::Auto,
            folds: 5,
            identify_axes: true,
        }
    }
}

/// Which leg model the calibration fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum LegModel {
    /// `q = ρ − L`: offset and joint centres (7 unknowns).
    Classical,
    /// `q = ρ − L + p·θ/2π` (MODELS.md §6b): also the screw lead and, where the data
    /// determine them, the joint axes' in-plane angles (8 or 10 unknowns).
    Twist,
    /// Both; keeps the twist model on a leg only where it predicts better.
    #[default]
    Auto,
}

impl LegModel {
    /// `classical`, `twist` or `auto`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Classical => "classical",
            Self::Twist => "twist",
            Self::Auto => "auto",
        }
    }
}

impl CalibrationOptions {
    /// Options with gross-error detection switched on or off.
    pub fn robust(mut self, robust: bool) -> Self {
        self.robust = robust;
        self
    }

    /// Options with an iteration limit for each Levenberg–Marquardt run (0 keeps the
    /// better start unrefined).
    pub fn max_iterations(mut self, iterations: usize) -> Self {
        self.max_iterations = iterations;
        self
    }

    /// Options minimising the given residual.
    pub fn residual(mut self, residual: ResidualKind) -> Self {
        self.residual = residual;
        self
    }

    /// Options fitting the given leg model(s).
    pub fn model(mut self, model: LegModel) -> Self {
        self.model = model;
        self
    }
}

/// Which start produced the retained solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Start {
    /// The nominal parameters.
    Nominal,
    /// The closed-form linear solution.
    Linear,
    /// An earlier fit of the same leg (robust refits).
    Previous,
}

/// The twist model's estimates on one leg, whether or not the leg keeps it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistEstimate {
    /// The identified leg (joints, offset, lead and axes).
    pub leg: Leg,
    /// Standard deviation of the lead.
    pub lead_std: f64,
    /// Whether the joint axes were identified (otherwise the starting axes were kept).
    pub axes_identified: bool,
    /// Standard deviations of the base and platform axis angles (radians), when identified.
    pub axis_angle_std: Option<[f64; 2]>,
}

/// k-fold cross-validated RMS of each model tried (length units).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrossValidation {
    /// The classical leg's.
    pub classical: Option<f64>,
    /// The twist model's.
    pub twist: Option<f64>,
}

/// One leg's calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct LegCalibration {
    /// The identified leg in the model kept (with its twist term for the twist model).
    pub leg: Leg,
    /// The model kept: [`LegModel::Classical`] or [`LegModel::Twist`].
    pub model: LegModel,
    /// The twist model's estimates, when it was fitted.
    pub twist: Option<TwistEstimate>,
    /// Cross-validated RMS of each model tried.
    pub cv_rms: CrossValidation,
    /// Why the twist model was not kept, when it was tried and not kept.
    pub note: Option<String>,
    /// Explicit residual of every pose with the nominal leg.
    pub residuals_before: Vec<f64>,
    /// Explicit residual of every pose (outliers included) with the identified leg.
    pub residuals: Vec<f64>,
    /// RMS of `residuals_before`.
    pub rms_before: f64,
    /// RMS of `residuals` over the readings kept.
    pub rms_after: f64,
    /// Largest `|residual|` over the readings kept.
    pub max_after: f64,
    /// 0-based indices of the rejected readings (empty unless robust), in pose order.
    pub outliers: Vec<usize>,
    /// Conditioning, observability and parameter standard deviations.
    pub identifiability: Identifiability,
    /// The start the retained solution came from.
    pub start: Start,
    /// Levenberg–Marquardt iterations of the final fit.
    pub iterations: usize,
    /// `‖M − A·Bᵀ‖/‖M‖` of the linear start, when it was computed.
    pub linear_consistency: Option<f64>,
}

impl LegCalibration {
    /// The rejected readings as 1-based pose numbers.
    pub fn outlier_poses(&self) -> Vec<usize> {
        self.outliers.iter().map(|k| k + 1).collect()
    }

    /// Standard deviations of offset, base joint x y z, platform joint x y z.
    pub fn parameter_std(&self) -> [f64; LEG_UNKNOWNS] {
        std::array::from_fn(|i| {
            self.identifiability
                .parameter_std
                .get(i)
                .copied()
                .unwrap_or(f64::INFINITY)
        })
    }

    /// The lead and its standard deviation, for a leg that keeps the twist model.
    pub fn lead(&self) -> Option<(f64, f64)> {
        let twist = self.twist.filter(|_| self.model == LegModel::Twist)?;
        Some((twist.leg.twist?.lead, twist.lead_std))
    }
}

/// A whole hexapod's calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Number of poses.
    pub poses: usize,
    /// RMS of all explicit residuals with the nominal parameters.
    pub rms_before: f64,
    /// RMS of all kept explicit residuals with the identified parameters.
    pub rms_after: f64,
    /// Per-leg results, leg 1 first.
    pub legs: Vec<LegCalibration>,
}

impl Calibration {
    /// 1-based numbers of the poses flagged on at least `min_legs` legs: a gross error in
    /// the measured pose (rather than in one reading) shows on several legs at once.
    pub fn suspect_poses(&self, min_legs: usize) -> Vec<usize> {
        (0..self.poses)
            .filter(|k| self.legs.iter().filter(|l| l.outliers.contains(k)).count() >= min_legs)
            .map(|k| k + 1)
            .collect()
    }

    /// The identified legs.
    pub fn legs(&self) -> [Leg; LEGS] {
        std::array::from_fn(|i| self.legs[i].leg)
    }

    /// The calibrated geometry: `nominal` with the identified legs (limits and home kept).
    /// When any leg keeps the twist model, the others get a zero lead on their starting
    /// axes, so that the file's `screw_leads`, `base_axes`, `platform_axes` are complete.
    pub fn geometry(&self, nominal: &Geometry) -> Result<Geometry, ModelError> {
        let mut legs = self.legs();
        if legs.iter().any(|l| l.twist.is_some()) {
            for (i, leg) in legs.iter_mut().enumerate() {
                if leg.twist.is_none() {
                    let start = start_axes(&nominal.leg(i));
                    leg.twist = Some(ScrewTwist {
                        lead: 0.0,
                        base_axis: start.base_axis,
                        platform_axis: start.platform_axis,
                    });
                }
            }
        }
        nominal.with_leg_models(&legs)
    }
}

/// The twist model's starting axes of a leg: its own axes when the nominal geometry has
/// them, else tangential ([`ScrewTwist::tangential`]).
fn start_axes(nominal: &Leg) -> TwistFixed {
    let t = nominal.twist.unwrap_or_else(|| {
        ScrewTwist::tangential(0.0, &nominal.base_joint, &nominal.platform_joint)
    });
    TwistFixed {
        base_axis: t.base_axis,
        platform_axis: t.platform_axis,
    }
}

/// Checks that every pose and reading is finite and within [`hexapod_model::MAX_MAGNITUDE`]
/// (beyond it, squares overflow and residuals become infinite).
pub(crate) fn check_finite(measurements: &[Measurement]) -> Result<(), CalibError> {
    let ok = |v: f64| v.is_finite() && v.abs() <= hexapod_model::MAX_MAGNITUDE;
    for (k, m) in measurements.iter().enumerate() {
        let t = m.pose.translation.vector;
        let q = m.pose.rotation.coords;
        if let Some((i, v)) = t.iter().enumerate().find(|(_, v)| !ok(**v)) {
            return Err(CalibError::NonFinite {
                pose: k + 1,
                field: format!("{} = {v:e}", ["tx", "ty", "tz"][i]),
            });
        }
        if !q.iter().all(|v| v.is_finite()) {
            return Err(CalibError::NonFinite {
                pose: k + 1,
                field: "pose rotation".to_string(),
            });
        }
        if let Some((i, v)) = m.readings.iter().enumerate().find(|(_, v)| !ok(**v)) {
            return Err(CalibError::NonFinite {
                pose: k + 1,
                field: format!("q{} = {v:e}", i + 1),
            });
        }
    }
    Ok(())
}

/// Calibrates all six legs from `measurements`, starting from `nominal`.
///
/// ```
/// use hexapod_calib::{CalibrationOptions, LegModel, Measurement, calibrate};
/// use hexapod_model::{Pose, SymmetricLayout};
///
/// let nominal = SymmetricLayout::bora_nominal().build()?;
/// let mut truth = nominal.clone();
/// let mut legs = truth.legs();
/// for leg in &mut legs { leg.base_joint.x += 0.5; leg.offset -= 0.3; }
/// truth = truth.with_leg_models(&legs)?;
/// let measurements: Vec<Measurement> = (0..30).map(|k| {
///     let s = k as f64;
///     let pose = Pose::new(5.0 * (0.7 * s).sin(), 5.0 * (1.3 * s).cos(), 144.0 + (2.1 * s).sin(),
///                          6.0 * (0.9 * s).sin(), 6.0 * (1.7 * s).cos(), 11.0 * (0.4 * s).sin())
///         .to_isometry();
///     Measurement::new(pose, truth.readings(&pose))
/// }).collect();
/// let options = CalibrationOptions::default().model(LegModel::Classical);
/// let cal = calibrate(&measurements, &nominal, &options)?;
/// assert!(cal.rms_after < 1e-9);
/// assert!((cal.legs[0].leg.base_joint - legs[0].base_joint).norm() < 1e-8);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn calibrate(
    measurements: &[Measurement],
    nominal: &Geometry,
    options: &CalibrationOptions,
) -> Result<Calibration, CalibError> {
    check_finite(measurements)?;
    if measurements.len() < LEG_UNKNOWNS {
        return Err(CalibError::TooFewPoses {
            leg: 0,
            poses: measurements.len(),
            required: LEG_UNKNOWNS,
        });
    }
    let mut legs = Vec::with_capacity(LEGS);
    for leg in 0..LEGS {
        legs.push(calibrate_leg(
            measurements,
            leg,
            &nominal.leg(leg),
            options,
        )?);
    }
    let total = |f: &dyn Fn(&LegCalibration) -> (f64, usize)| {
        let (ss, n) = legs
            .iter()
            .map(f)
            .fold((0.0, 0), |(a, b), (c, d)| (a + c, b + d));
        if n > 0 { (ss / n as f64).sqrt() } else { 0.0 }
    };
    let rms_before = total(&|l| {
        (
            l.residuals_before.iter().map(|r| r * r).sum(),
            l.residuals_before.len(),
        )
    });
    let rms_after = total(&|l| {
        let kept = l.residuals.len() - l.outliers.len();
        (l.rms_after * l.rms_after * kept as f64, kept)
    });
    Ok(Calibration {
        poses: measurements.len(),
        rms_before,
        rms_after,
        legs,
    })
}

/// Significance (in standard deviations) a lead needs for `auto` to keep the twist model.
const LEAD_SIGNIFICANCE: f64 = 3.0;

/// Smallest spread (radians) of the strut spin over the kept poses, on the nominal joints
/// and starting axes, for the lead to be identifiable: below it a lead of 1 length unit
/// changes the readings by less than 1.6e-7 of a unit over the whole pose set, and its
/// column is a constant (the offset's).
const MIN_SPIN_SPREAD: f64 = 1e-6;

/// max − min over the kept observations of the strut spin of the `nominal` leg on the
/// starting joint axes: whether the poses turn the strut about its own axis at all.
fn spin_spread(problem: &LegProblem<'_>, nominal: &Leg, kept: &[bool]) -> f64 {
    let leg = nominal.with_twist(Some(ScrewTwist {
        lead: 1.0,
        base_axis: problem.axes.base_axis,
        platform_axis: problem.axes.platform_axis,
    }));
    let spins = problem
        .observations
        .iter()
        .zip(kept)
        .filter(|(_, k)| **k)
        .map(|(o, _)| leg.state(&o.rotation, &o.translation).spin);
    let (lo, hi) = spins.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
        (lo.min(s), hi.max(s))
    });
    hi - lo
}

/// One model's result on a leg.
struct Tried {
    fitted: Fitted,
    kept: Vec<bool>,
    identifiability: Identifiability,
}

/// Calibrates leg `leg` (0-based) from `measurements`, starting from `nominal`.
pub fn calibrate_leg(
    measurements: &[Measurement],
    leg: usize,
    nominal: &Leg,
    options: &CalibrationOptions,
) -> Result<LegCalibration, CalibError> {
    assert!(leg < LEGS, "leg index {leg} out of range");
    check_finite(measurements)?;
    let n = measurements.len();
    if n < LEG_UNKNOWNS {
        return Err(CalibError::TooFewPoses {
            leg: leg + 1,
            poses: n,
            required: LEG_UNKNOWNS,
        });
    }
    let obs = observations(measurements, leg);
    let problem = LegProblem {
        observations: &obs,
        nominal: [
            nominal.offset,
            nominal.base_joint.x,
            nominal.base_joint.y,
            nominal.base_joint.z,
            nominal.platform_joint.x,
            nominal.platform_joint.y,
            nominal.platform_joint.z,
        ],
        axes: start_axes(nominal),
        lead: nominal.twist.map_or(0.0, |t| t.lead),
        identify_axes: options.identify_axes,
        settings: LmSettings {
            max_iterations: options.max_iterations,
            ..LmSettings::default()
        },
        residual: options.residual,
    };
    let all = vec![true; n];
    let attempt = |kind: Kind| {
        let fitted = problem.fit(kind, &all, None);
        let (fitted, kept) = if options.robust {
            robust_fit(
                &problem,
                kind,
                &fitted,
                options.outlier_cut,
                options.max_outlier_fraction,
            )
        } else {
            (fitted, all.clone())
        };
        let identifiability = problem.identifiability(&fitted.params, &kept);
        Tried {
            fitted,
            kept,
            identifiability,
        }
    };
    let mut note = None;
    let twist = match options.model {
        LegModel::Classical => None,
        _ => {
            let t = attempt(Kind::Twist);
            let spread = spin_spread(&problem, nominal, &t.kept);
            if t.identifiability.involves(7) || spread.is_nan() || spread < MIN_SPIN_SPREAD {
                note = Some(format!(
                    "the poses cannot identify the screw lead (they hardly turn the strut about \
                     its own axis: its spin varies by {spread:.1e} rad over the poses): \
                     classical model kept"
                ));
                None
            } else {
                Some(t)
            }
        }
    };
    let classical = match (options.model, &twist) {
        (LegModel::Twist, Some(_)) => None,
        _ => Some(attempt(Kind::Classical)),
    };
    // Cross-validation on the readings the most general model kept.
    let mask = twist
        .as_ref()
        .or(classical.as_ref())
        .map_or(all.clone(), |t| t.kept.clone());
    let cv_rms = CrossValidation {
        classical: classical
            .as_ref()
            .and_then(|c| cross_validated_rms(&problem, &c.fitted.params, &mask, options.folds)),
        twist: twist
            .as_ref()
            .and_then(|t| cross_validated_rms(&problem, &t.fitted.params, &mask, options.folds)),
    };
    let twist_estimate = twist.as_ref().map(|t| estimate(&problem, t));
    let keep_twist = match (&twist, &classical) {
        (Some(_), None) => true,
        (None, _) => false,
        (Some(t), Some(_)) => {
            let lead = t.fitted.params[7];
            let std = t.identifiability.parameter_std[7];
            let significant = lead.abs() >= LEAD_SIGNIFICANCE * std;
            let better = match (cv_rms.twist, cv_rms.classical) {
                (Some(a), Some(b)) => a < b,
                _ => false,
            };
            if !significant {
                note = Some(format!(
                    "the lead {lead:.3e} ± {std:.1e} is not significant: classical model kept"
                ));
            } else if !better {
                note = Some(
                    "the twist model does not predict held-out poses better: classical model kept"
                        .to_string(),
                );
            }
            significant && better
        }
    };
    let (chosen, model) = match (keep_twist, twist, classical) {
        (true, Some(t), _) | (_, Some(t), None) => (t, LegModel::Twist),
        (_, _, Some(c)) => (c, LegModel::Classical),
        (_, None, None) => (attempt(Kind::Classical), LegModel::Classical),
    };
    finish(
        &problem,
        leg,
        nominal,
        chosen,
        model,
        twist_estimate,
        cv_rms,
        note,
    )
}

/// The twist model's estimate for the report.
fn estimate(problem: &LegProblem<'_>, t: &Tried) -> TwistEstimate {
    let p = &t.fitted.params;
    let std = &t.identifiability.parameter_std;
    TwistEstimate {
        leg: problem.leg(p),
        lead_std: std.get(7).copied().unwrap_or(f64::INFINITY),
        axes_identified: p.len() == 10,
        axis_angle_std: (p.len() == 10).then(|| [std[8], std[9]]),
    }
}

#[allow(clippy::too_many_arguments)]
fn finish(
    problem: &LegProblem<'_>,
    leg: usize,
    nominal: &Leg,
    chosen: Tried,
    model: LegModel,
    twist: Option<TwistEstimate>,
    cv_rms: CrossValidation,
    note: Option<String>,
) -> Result<LegCalibration, CalibError> {
    let Tried {
        fitted,
        kept,
        identifiability,
    } = chosen;
    let n = kept.len();
    let residuals = problem.residuals(&fitted.params);
    let kept_residuals = || {
        residuals
            .iter()
            .zip(&kept)
            .filter(|(_, k)| **k)
            .map(|(r, _)| *r)
    };
    let kept_count = kept.iter().filter(|k| **k).count();
    let rms_after = rms(kept_residuals(), kept_count);
    if !(fitted.params.iter().all(|v| v.is_finite()) && rms_after.is_finite()) {
        return Err(CalibError::NotConverged {
            leg: leg + 1,
            iterations: fitted.iterations,
        });
    }
    if !identifiability.is_identifiable() {
        // A pose set that identifies the nominal leg: the fit, not the poses, went wrong.
        let at_nominal = problem.identifiability(&problem.nominal, &kept);
        if at_nominal.is_identifiable() {
            let (worst, r) = residuals.iter().enumerate().filter(|(k, _)| kept[*k]).fold(
                (0, 0.0_f64),
                |a, (k, r)| if r.abs() > a.1.abs() { (k, *r) } else { a },
            );
            return Err(CalibError::Implausible {
                leg: leg + 1,
                pose: worst + 1,
                residual: r,
            });
        }
        let s = &identifiability.singular_values;
        return Err(CalibError::Unidentifiable {
            leg: leg + 1,
            directions: identifiability
                .null_directions
                .iter()
                .map(|d| describe_direction(d))
                .collect(),
            rcond: if s[0] > 0.0 {
                s[s.len() - 1] / s[0]
            } else {
                0.0
            },
            advice: pose_advice(problem.observations, &kept),
        });
    }
    let residuals_before: Vec<f64> = problem
        .observations
        .iter()
        .map(|o| nominal.state(&o.rotation, &o.translation).reading - o.reading)
        .collect();
    let leg_model = match model {
        LegModel::Twist => problem.leg(&fitted.params),
        _ => problem.leg(&fitted.params[..LEG_UNKNOWNS]),
    };
    Ok(LegCalibration {
        leg: leg_model,
        model,
        twist,
        cv_rms,
        note: if model == LegModel::Twist { None } else { note },
        rms_before: rms(residuals_before.iter().copied(), n),
        rms_after,
        max_after: kept_residuals().fold(0.0, |a, r| a.max(r.abs())),
        outliers: (0..n).filter(|&k| !kept[k]).collect(),
        identifiability,
        start: fitted.start,
        iterations: fitted.iterations,
        linear_consistency: fitted.linear_consistency,
        residuals_before,
        residuals,
    })
}

fn rms(values: impl Iterator<Item = f64>, count: usize) -> f64 {
    if count == 0 {
        return 0.0;
    }
    (values.map(|r| r * r).sum::<f64>() / count as f64).sqrt()
}
