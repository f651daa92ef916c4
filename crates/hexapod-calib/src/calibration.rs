//! The result of a calibration: per leg ([`LegCalibration`]) the identified leg in the
//! model kept, its residuals before (nominal leg) and after, the readings rejected as
//! gross errors, the cross-validated RMS of each model tried and the identifiability;
//! for the hexapod ([`Calibration`]) the totals, the poses flagged on several legs and
//! the calibrated geometry. Residuals are explicit (docs/formats.md), in length units.

use hexapod_model::{Geometry, Leg, ModelError, ScrewTwist};

use crate::measurement::{LEG_UNKNOWNS, LEGS};
use crate::models::TwistFixed;
use crate::options::LegModel;
use microkin_lstsq::Identifiability;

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

/// k-fold cross-validated RMS of each model tried (length units); serialized as
/// `{classical, twist}` (docs/formats.md, `hexapod calibrate`: `cv_rms`), `null` for a model not
/// tried.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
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

    /// Whether the twist model identified the joint axes, for a leg that keeps a twist
    /// term (`None` for a classical leg).
    pub fn axes_identified(&self) -> Option<bool> {
        self.leg.twist?;
        self.twist.map(|t| t.axes_identified)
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

/// Legs on which a pose must be flagged for [`Calibration::suspect_poses`] to blame the
/// measured pose itself rather than single readings (four of the six).
pub const SUSPECT_POSE_LEGS: usize = 4;

impl Calibration {
    /// 1-based numbers of the poses flagged on at least `min_legs` legs: a gross error in
    /// the measured pose (rather than in one reading) shows on several legs at once
    /// ([`SUSPECT_POSE_LEGS`] is the rule the reports use).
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
pub(crate) fn start_axes(nominal: &Leg) -> TwistFixed {
    let t = nominal.twist.unwrap_or_else(|| {
        ScrewTwist::tangential(0.0, &nominal.base_joint, &nominal.platform_joint)
    });
    TwistFixed {
        base_axis: t.base_axis,
        platform_axis: t.platform_axis,
    }
}
