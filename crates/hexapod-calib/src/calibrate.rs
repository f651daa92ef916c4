//! Per-leg calibration: which start, which solver, which readings, how well known.
//!
//! With the full platform pose measured, the six legs decouple (Zhuang & Roth 1993): each
//! leg's seven parameters `(L, A, B)` are identified from that leg's readings alone. Per leg:
//!
//! 1. Levenberg–Marquardt ([`ResidualKind`]) from the nominal parameters and, when
//!    `N ≥ 17`, from the closed-form linear start; the lower cost wins, so the calibration
//!    converges even when the poses are measured in another frame (a camera) than the
//!    nominal base frame — the identified `A_i` are then in the measurement frame.
//! 2. With `robust`, IRLS with a redescending weight flags gross errors (see `robust.rs`)
//!    and the leg is refitted without them.
//! 3. The identification Jacobian at the solution gives the condition number, the
//!    observability indices and the parameter standard deviations; a pose set that leaves
//!    a direction unobservable is an error naming it.

use crate::advice::pose_advice;
use crate::error::CalibError;
use crate::identifiability::{Identifiability, analyse, describe_direction};
use crate::linear_start::{LINEAR_UNKNOWNS, linear_start};
use crate::lm::{LmSettings, LmWorkspace, ResidualKind, minimise};
use crate::measurement::{
    LEG_UNKNOWNS, LEGS, LegParameters, Measurement, Observation, observations,
};
use crate::robust::{MIN_KEPT, Weight, mad_scale};
use faer::Mat;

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
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            residual: ResidualKind::Explicit,
            robust: false,
            outlier_cut: 4.685,
            max_outlier_fraction: 0.2,
            max_iterations: 200,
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
}

/// Which start produced the retained solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Start {
    /// The nominal parameters.
    Nominal,
    /// The closed-form linear solution.
    Linear,
}

/// One leg's calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct LegCalibration {
    /// Identified parameters.
    pub parameters: LegParameters,
    /// Explicit residual of every pose with the nominal parameters.
    pub residuals_before: Vec<f64>,
    /// Explicit residual of every pose (outliers included) with the identified parameters.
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
        self.identifiability.parameter_std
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

    /// The identified parameters of the six legs.
    pub fn parameters(&self) -> [LegParameters; LEGS] {
        std::array::from_fn(|i| self.legs[i].parameters)
    }
}

/// Checks that every pose and reading is finite.
pub(crate) fn check_finite(measurements: &[Measurement]) -> Result<(), CalibError> {
    for (k, m) in measurements.iter().enumerate() {
        let t = m.pose.translation.vector;
        let q = m.pose.rotation.coords;
        if !(t.iter().chain(q.iter()).all(|v| v.is_finite())) {
            return Err(CalibError::NonFinite {
                pose: k + 1,
                field: "pose".to_string(),
            });
        }
        if let Some(i) = m.readings.iter().position(|v| !v.is_finite()) {
            return Err(CalibError::NonFinite {
                pose: k + 1,
                field: format!("q{}", i + 1),
            });
        }
    }
    Ok(())
}

/// Calibrates all six legs from `measurements`, starting from `nominal`.
///
/// ```
/// use hexapod_calib::{CalibrationOptions, LegParameters, Measurement, calibrate};
/// use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
///
/// let truth: [LegParameters; 6] = std::array::from_fn(|i| {
///     let a = i as f64 * 1.047;
///     LegParameters::new(30.0, Point3::new(80.0 * a.cos(), 80.0 * a.sin(), 0.0),
///                        Point3::new(50.0 * (a + 0.5).cos(), 50.0 * (a + 0.5).sin(), 0.0))
/// });
/// let measurements: Vec<Measurement> = (0..30).map(|k| {
///     let s = k as f64;
///     let pose = Isometry3::from_parts(
///         Vector3::new(5.0 * (0.7 * s).sin(), 5.0 * (1.3 * s).cos(), 144.0 + (2.1 * s).sin()).into(),
///         UnitQuaternion::from_euler_angles(0.1 * (0.9 * s).sin(), 0.1 * (1.7 * s).cos(), 0.2 * (0.4 * s).sin()),
///     );
///     Measurement::new(pose, std::array::from_fn(|i| truth[i].length(&pose) - truth[i].offset))
/// }).collect();
/// let mut nominal = truth;
/// for leg in &mut nominal { leg.base_joint.x += 0.5; leg.offset -= 0.3; }
/// let cal = calibrate(&measurements, &nominal, &CalibrationOptions::default())?;
/// assert!(cal.rms_after < 1e-9);
/// assert!((cal.legs[0].parameters.base_joint - truth[0].base_joint).norm() < 1e-8);
/// # Ok::<(), hexapod_calib::CalibError>(())
/// ```
pub fn calibrate(
    measurements: &[Measurement],
    nominal: &[LegParameters; LEGS],
    options: &CalibrationOptions,
) -> Result<Calibration, CalibError> {
    check_finite(measurements)?;
    let mut legs = Vec::with_capacity(LEGS);
    for (leg, start) in nominal.iter().enumerate() {
        legs.push(calibrate_leg(measurements, leg, start, options)?);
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

/// Calibrates leg `leg` (0-based) from `measurements`, starting from `nominal`.
pub fn calibrate_leg(
    measurements: &[Measurement],
    leg: usize,
    nominal: &LegParameters,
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
    let settings = LmSettings {
        max_iterations: options.max_iterations,
        ..LmSettings::default()
    };
    let kind = options.residual;
    let mut ws = LmWorkspace::new(n);
    let ones = vec![1.0; n];
    let all = vec![true; n];

    let nominal_p = nominal.to_array();
    let mut best = minimise(&mut ws, &obs, &ones, kind, &nominal_p, &settings);
    let mut start = Start::Nominal;
    let mut linear_consistency = None;
    let linear = if n >= LINEAR_UNKNOWNS {
        linear_start(&obs, &all)
    } else {
        None
    };
    if let Some(lin) = linear {
        linear_consistency = Some(lin.consistency);
        let fit = minimise(&mut ws, &obs, &ones, kind, &lin.params, &settings);
        if fit.cost.is_finite() && (!best.cost.is_finite() || fit.cost < best.cost) {
            best = fit;
            start = Start::Linear;
        }
    }
    let mut params = best.params;
    let mut iterations = best.iterations;
    let mut kept = all.clone();
    if options.robust {
        let (p, flags, its) = robust_fit(&mut ws, &obs, kind, &params, &settings, options);
        params = p;
        kept = flags;
        iterations = its;
    }
    if !params.iter().all(|v| v.is_finite()) {
        return Err(CalibError::NotConverged {
            leg: leg + 1,
            iterations,
        });
    }
    let identifiability = analysis(&obs, &kept, &params);
    if !identifiability.is_identifiable() {
        let s = identifiability.singular_values;
        return Err(CalibError::Unidentifiable {
            leg: leg + 1,
            directions: identifiability
                .null_directions
                .iter()
                .map(describe_direction)
                .collect(),
            rcond: if s[0] > 0.0 {
                s[LEG_UNKNOWNS - 1] / s[0]
            } else {
                0.0
            },
            advice: pose_advice(&obs, &kept),
        });
    }
    let residuals_before: Vec<f64> = obs.iter().map(|o| o.explicit(&nominal_p).0).collect();
    let residuals: Vec<f64> = obs.iter().map(|o| o.explicit(&params).0).collect();
    let kept_residuals = || {
        residuals
            .iter()
            .zip(&kept)
            .filter(|(_, k)| **k)
            .map(|(r, _)| *r)
    };
    let kept_count = kept.iter().filter(|k| **k).count();
    Ok(LegCalibration {
        parameters: LegParameters::from_array(&params),
        rms_before: rms(residuals_before.iter().copied(), n),
        rms_after: rms(kept_residuals(), kept_count),
        max_after: kept_residuals().fold(0.0, |a, r| a.max(r.abs())),
        outliers: (0..n).filter(|&k| !kept[k]).collect(),
        identifiability,
        start,
        iterations,
        linear_consistency,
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

/// Identifiability of `params` from the kept readings (explicit-residual Jacobian).
pub(crate) fn analysis(
    obs: &[Observation],
    kept: &[bool],
    params: &[f64; LEG_UNKNOWNS],
) -> Identifiability {
    let mut jac = Mat::<f64>::zeros(obs.len(), LEG_UNKNOWNS);
    let mut rss = 0.0;
    for (k, o) in obs.iter().enumerate() {
        if !kept[k] {
            continue;
        }
        let (r, g) = o.explicit(params);
        rss += r * r;
        for (j, gj) in g.iter().enumerate() {
            jac[(k, j)] = *gj;
        }
    }
    analyse(&jac, kept.iter().filter(|k| **k).count(), rss)
}

/// IRLS (Huber, then Tukey), flagging, capping and the final refit without the flagged
/// readings. Returns the parameters, the kept mask and the final fit's iterations.
fn robust_fit(
    ws: &mut LmWorkspace,
    obs: &[Observation],
    kind: ResidualKind,
    start: &[f64; LEG_UNKNOWNS],
    settings: &LmSettings,
    options: &CalibrationOptions,
) -> ([f64; LEG_UNKNOWNS], Vec<bool>, usize) {
    let n = obs.len();
    let all = vec![true; n];
    let mut p = *start;
    let mut residuals = vec![0.0; n];
    let mut sqrt_w = vec![1.0; n];
    let mut scratch = Vec::with_capacity(n);
    // Scale floor: readings are never standardised by less than 1e-9 of the leg length.
    let floor = 1e-9
        * obs
            .iter()
            .map(|o| (o.reading + p[0]).abs())
            .fold(1.0_f64, f64::max);
    let mut scale = floor;
    let pass_settings = LmSettings {
        max_iterations: settings.max_iterations.min(5),
        ..*settings
    };
    for (weight, passes) in [
        (Weight::Huber, 10),
        (Weight::Tukey(options.outlier_cut), 30),
    ] {
        for _ in 0..passes {
            for (r, o) in residuals.iter_mut().zip(obs) {
                *r = o.explicit(&p).0;
            }
            scale = mad_scale(&residuals, &all, &mut scratch).max(floor);
            let mut change = 0.0_f64;
            for (w, r) in sqrt_w.iter_mut().zip(&residuals) {
                let new = weight.of(r / scale).sqrt();
                change = change.max((new - *w).abs());
                *w = new;
            }
            // One pass needs only a few iterations: the weights change anyway.
            p = minimise(ws, obs, &sqrt_w, kind, &p, &pass_settings).params;
            if change < 1e-4 {
                break;
            }
        }
    }
    for (r, o) in residuals.iter_mut().zip(obs) {
        *r = o.explicit(&p).0;
    }
    // Flag |r| ≥ c·s, largest first, within the cap.
    let mut flagged: Vec<usize> = (0..n)
        .filter(|&k| residuals[k].abs() >= options.outlier_cut * scale)
        .collect();
    flagged.sort_by(|&a, &b| residuals[b].abs().total_cmp(&residuals[a].abs()));
    let fraction_cap = (options.max_outlier_fraction.clamp(0.0, 1.0) * n as f64).floor() as usize;
    flagged.truncate(fraction_cap.min(n.saturating_sub(MIN_KEPT)));
    let mut kept = vec![true; n];
    loop {
        kept.iter_mut().for_each(|k| *k = true);
        for &k in &flagged {
            kept[k] = false;
        }
        if flagged.is_empty() || analysis(obs, &kept, &p).is_identifiable() {
            break;
        }
        flagged.pop();
    }
    for (w, k) in sqrt_w.iter_mut().zip(&kept) {
        *w = if *k { 1.0 } else { 0.0 };
    }
    let fit = minimise(ws, obs, &sqrt_w, kind, &p, settings);
    (fit.params, kept, fit.iterations)
}
