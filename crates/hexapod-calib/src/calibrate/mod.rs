//! Per-leg calibration: which model, which start, which readings, how well known.
//!
//! With the full platform pose measured, the six legs decouple (Zhuang & Roth 1993): each
//! leg's parameters are identified from that leg's readings alone. Per leg:
//!
//! 1. Each model asked for ([`LegModel`]) is fitted from all its starts (`fit.rs`): the
//!    classical leg `(L, A, B)` from the nominal parameters and the closed-form linear
//!    start; the twist model (docs/models.md §6b) adds the screw lead and, where the data
//!    determine them, the in-plane angles of the joint axes.
//! 2. With `robust`, gross errors are flagged and the leg refitted without them, in each
//!    model (`robust.rs`): the twist term is not mistaken for outliers.
//! 3. k-fold cross-validation (`crossval.rs`, folds warm-started from step 1) of every
//!    model tried, on the same readings
//!    (those the most general model kept). [`LegModel::Auto`] keeps the twist model only
//!    where it predicts held-out poses better and its lead is significant (|p| ≥ 3σ).
//!    A lead the poses cannot identify falls back to the classical leg, with the reason.
//! 4. Without `robust`, a reading whose residual is far beyond the others' (a gross
//!    error the ordinary fit spreads over the leg's geometry) is an error naming it.
//! 5. The identification Jacobian at the solution gives the condition number, the
//!    observability indices and the parameter standard deviations (lead and axis angles
//!    included); a pose set that leaves a direction unobservable is an error naming it,
//!    and a fit that fails where the nominal geometry is observable is reported as a
//!    likely gross error, not as a pose-set problem.

mod plausibility;

use self::plausibility::implausible_change;
use hexapod_model::{Geometry, Leg, ScrewTwist};

use crate::advice::pose_advice;
use crate::calibration::{Calibration, CrossValidation, LegCalibration, TwistEstimate, start_axes};
use crate::crossval::cross_validated_rms;
use crate::error::CalibError;
use crate::fit::{Fitted, Kind, LegProblem};
use crate::measurement::PARAMETER_NAMES;
use crate::measurement::{LEG_UNKNOWNS, LEGS, Measurement, observations};
use crate::options::{CalibrationOptions, LegModel};
use crate::robust::{gross_error, robust_fit};
use microkin_lstsq::{Identifiability, LmSettings, describe_direction};

/// Checks that every pose and reading is finite and within [`hexapod_model::MAX_MAGNITUDE`]
/// (beyond it, squares overflow and residuals become infinite).
pub(crate) fn check_finite(measurements: &[Measurement]) -> Result<(), CalibError> {
    let ok = |v: f64| v.is_finite() && v.abs() <= hexapod_model::MAX_MAGNITUDE;
    for (k, m) in measurements.iter().enumerate() {
        let t = m.pose.translation.vector;
        let q = m.pose.rotation.coords;
        if let Some((i, v)) = t.iter().enumerate().find(|(_, v)| !ok(**v)) {
            return Err(CalibError::NonFinite {
                pose: k,
                field: format!("{} = {v:e}", ["tx", "ty", "tz"][i]),
            });
        }
        if !q.iter().all(|v| v.is_finite()) {
            return Err(CalibError::NonFinite {
                pose: k,
                field: "pose rotation".to_string(),
            });
        }
        if let Some((i, v)) = m.readings.iter().enumerate().find(|(_, v)| !ok(**v)) {
            return Err(CalibError::NonFinite {
                pose: k,
                field: format!("q{} = {v:e}", i + 1),
            });
        }
    }
    Ok(())
}

/// Checks that every reading gives a leg length q + L ≥ 0 with the offsets `offsets` of
/// the legs `legs` (0-based).
pub(crate) fn check_lengths(
    measurements: &[Measurement],
    legs: impl Iterator<Item = (usize, f64)> + Clone,
) -> Result<(), CalibError> {
    for (k, m) in measurements.iter().enumerate() {
        for (leg, offset) in legs.clone() {
            let reading = m.readings[leg];
            if reading + offset < 0.0 {
                return Err(CalibError::NegativeLength {
                    pose: k,
                    leg,
                    reading,
                    offset,
                });
            }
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
    check_lengths(measurements, (0..LEGS).map(|i| (i, nominal.leg(i).offset)))?;
    if measurements.len() < LEG_UNKNOWNS {
        return Err(CalibError::TooFewPoses {
            leg: None,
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
    check_lengths(measurements, std::iter::once((leg, nominal.offset)))?;
    let n = measurements.len();
    if n < LEG_UNKNOWNS {
        return Err(CalibError::TooFewPoses {
            leg: Some(leg),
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
    if !options.robust
        && let Some((pose, residual, scale)) =
            gross_error(&problem, &chosen.fitted.params, options.outlier_cut)
    {
        return Err(CalibError::GrossError {
            leg,
            pose,
            residual,
            scale,
        });
    }
    if !options.robust {
        // A robust fit reports the readings it set aside instead (its outliers).
        implausible_change(&problem, leg, &chosen, false)?;
    }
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
            leg,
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
                leg,
                pose: worst,
                residual: r,
                reason: "the fit went astray although the poses identify the nominal leg"
                    .to_owned(),
                robust: false,
            });
        }
        let s = &identifiability.singular_values;
        return Err(CalibError::Unidentifiable {
            leg,
            directions: identifiability
                .null_directions
                .iter()
                .map(|d| describe_direction(d, &PARAMETER_NAMES))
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
