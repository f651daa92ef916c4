//! The limits of a pose, in one check for every command (`ik`, `check`, `move`, `reach`,
//! the workspace), as SYMETRIE's `VALID_PTP` explains a refusal:
//!
//! - **stroke**: q_min ≤ q_i ≤ q_max on the actuator readings (with the strut-twist
//!   correction when the geometry has it, [`crate::Leg`]);
//! - **joint cones**: the base joint angle acos(u_i·e_z) ≤ `base_joint_max_angle` and the
//!   platform joint angle acos(u_i·R·e_z) ≤ `platform_joint_max_angle` (u_i the unit leg
//!   vector from A_i to the platform joint, base frame; the leg leaves the platform joint
//!   along −u_i, i.e. at that angle from the platform −z axis);
//! - **travel**: each coordinate of the platform pose P (base frame, docs/formats.md's
//!   `tx, ty, tz, rx, ry, rz`) minus the same coordinate of home, angles wrapped to
//!   (−180°, 180°], within `[min, max]`, as datasheets give it (BORA: ±20/±20/±10 mm,
//!   ±10/±10/±15°): the machine's limits, whatever the user and object frames;
//! - **leg–leg clearance**: with a leg diameter d, the distance between the axes of any
//!   two legs (joint-to-joint segments, by parry3d) is at least d, so that the legs, as
//!   cylinders of diameter d, do not touch.
//!
//! Each violation names the leg, the axis or the pair of legs, the value and the limit.

use nalgebra::{Isometry3, Matrix3, Point3};
use parry3d::query;
use parry3d::shape::Segment;
use serde::Serialize;

use crate::Travel;
use crate::error::ModelError;
use crate::finite::finite;
use crate::geometry::Geometry;
use crate::leg::LegState;
use crate::pose::{Pose, angles_of, wrap_degrees};

/// The names of the six pose coordinates, in order.
pub const AXES: [&str; 6] = ["tx", "ty", "tz", "rx", "ry", "rz"];

/// Rounding allowed at a travel limit (length units or degrees): a pose commanded exactly
/// at a limit comes back from its rotation matrix up to ~1e-13 beyond it (15° reads as
/// 15.000000000000002), far inside any stage's resolution.
pub(crate) const TRAVEL_ROUNDING: f64 = 1e-9;

/// Which limit is violated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum LimitKind {
    /// q_i below the stroke minimum.
    StrokeMin,
    /// q_i above the stroke maximum.
    StrokeMax,
    /// Base joint angle above `base_joint_max_angle`.
    BaseJointAngle,
    /// Platform joint angle above `platform_joint_max_angle`.
    PlatformJointAngle,
    /// A pose coordinate below its travel from home.
    TravelMin,
    /// A pose coordinate above its travel from home.
    TravelMax,
    /// Two legs closer than the leg diameter.
    LegClearance,
}

impl LimitKind {
    /// A short name: `stroke_min`, `stroke_max`, `base_joint_angle`,
    /// `platform_joint_angle`, `travel_min`, `travel_max`, `leg_clearance`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::StrokeMin => "stroke_min",
            Self::StrokeMax => "stroke_max",
            Self::BaseJointAngle => "base_joint_angle",
            Self::PlatformJointAngle => "platform_joint_angle",
            Self::TravelMin => "travel_min",
            Self::TravelMax => "travel_max",
            Self::LegClearance => "leg_clearance",
        }
    }

    /// Whether the value must stay above the limit (a minimum) rather than below it.
    pub fn is_minimum(&self) -> bool {
        matches!(self, Self::StrokeMin | Self::TravelMin | Self::LegClearance)
    }
}

/// What a limit applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subject {
    /// Leg number, 1-based.
    Leg(usize),
    /// Pose coordinate, 0-based in tx, ty, tz, rx, ry, rz ([`AXES`]).
    Axis(usize),
    /// Two legs, 1-based, the first the smaller.
    Legs(usize, usize),
}

/// One violated limit. Its serde form is docs/formats.md's `{kind, leg | axis | legs, value,
/// limit}` (`leg` 1-based, `axis` one of [`AXES`], `legs` a 1-based pair).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(into = "ViolationJson")]
pub struct Violation {
    /// Which limit.
    pub kind: LimitKind,
    /// The leg, axis or pair of legs.
    pub subject: Subject,
    /// The value: a reading or distance in length units, an angle in degrees, a travel
    /// coordinate (pose minus home) in length units or degrees.
    pub value: f64,
    /// The limit it crosses, in the same unit.
    pub limit: f64,
}

/// The JSON form of a [`Violation`]: one of `leg`, `axis` and `legs`.
#[derive(Serialize)]
#[serde(rename = "Violation")]
struct ViolationJson {
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    leg: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    axis: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    legs: Option<[usize; 2]>,
    value: f64,
    limit: f64,
}

impl From<Violation> for ViolationJson {
    fn from(v: Violation) -> Self {
        let (leg, axis, legs) = match v.subject {
            Subject::Leg(i) => (Some(i), None, None),
            Subject::Axis(k) => (None, Some(AXES.get(k).copied().unwrap_or("?")), None),
            Subject::Legs(i, j) => (None, None, Some([i, j])),
        };
        Self {
            kind: v.kind.name(),
            leg,
            axis,
            legs,
            value: v.value,
            limit: v.limit,
        }
    }
}

/// Everything the limits depend on at one pose (internal: the check and the path
/// validation's margins read the same numbers).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LimitState {
    pub(crate) legs: [LegState; 6],
    /// Cosines of the base joint angles, u_i·e_z.
    pub(crate) base_cosines: [f64; 6],
    /// Cosines of the platform joint angles, u_i·R·e_z.
    pub(crate) platform_cosines: [f64; 6],
    /// Pose coordinates minus home (length, degrees); zeros without travel limits.
    pub(crate) travel: [f64; 6],
    /// ry of the pose, radians (bounds the Euler-angle rates).
    pub(crate) ry: f64,
    /// Smallest distance between leg axes and its pair (0-based), with a leg diameter.
    pub(crate) clearance: Option<(f64, usize, usize)>,
}

impl Geometry {
    /// The same geometry with per-axis travel from home; each range must have
    /// min < max and contain 0 (home itself).
    pub fn with_travel(mut self, travel: Option<Travel>) -> Result<Self, ModelError> {
        if let Some(t) = travel {
            for (name, range) in AXES.iter().zip(t.axes()) {
                let Some((min, max)) = range else { continue };
                finite(&format!("travel.{name}.min"), min)?;
                finite(&format!("travel.{name}.max"), max)?;
                if !(min <= 0.0 && 0.0 <= max && min < max) {
                    return Err(ModelError::Limit {
                        field: format!("travel.{name}"),
                        reason: format!(
                            "expected (min, max) with min < max and min ≤ 0 ≤ max (travel is \
                             measured from home), got ({min}, {max})"
                        ),
                    });
                }
            }
        }
        self.travel = travel;
        Ok(self)
    }

    /// The same geometry with a leg diameter for the leg–leg clearance check (`None`:
    /// legs may cross).
    pub fn with_leg_diameter(mut self, diameter: Option<f64>) -> Result<Self, ModelError> {
        if let Some(d) = diameter {
            positive("leg_diameter", d)?;
        }
        self.leg_diameter = diameter;
        Ok(self)
    }

    /// The travel limits, if any.
    pub fn travel(&self) -> Option<Travel> {
        self.travel
    }

    /// The leg diameter of the clearance check, if any.
    pub fn leg_diameter(&self) -> Option<f64> {
        self.leg_diameter
    }

    /// Every limit `pose` (platform frame in the base frame) violates, with the geometry's
    /// leg diameter for clearance. Empty when the pose is valid.
    ///
    /// ```
    /// # use hexapod_model::{LimitKind, Pose, SymmetricLayout, Subject, Travel};
    /// let g = SymmetricLayout::bora_like().build()?
    ///     .with_travel(Some(Travel { tz: Some((-10.0, 10.0)), ..Travel::default() }))?;
    /// let up = g.check(&Pose::new(0.0, 0.0, g.home().tz + 12.0, 0.0, 0.0, 0.0).to_isometry());
    /// assert_eq!(up[0].kind, LimitKind::TravelMax);
    /// assert_eq!(up[0].subject, Subject::Axis(2));
    /// assert!((up[0].value - 12.0).abs() < 1e-9 && up[0].limit == 10.0);
    /// # Ok::<(), hexapod_model::ModelError>(())
    /// ```
    pub fn check(&self, pose: &Isometry3<f64>) -> Vec<Violation> {
        self.check_with(pose, self.leg_diameter)
    }

    /// [`Geometry::check`] with another leg diameter (`None`: no clearance check).
    pub fn check_with(&self, pose: &Isometry3<f64>, leg_diameter: Option<f64>) -> Vec<Violation> {
        let state = self.limit_state(pose, leg_diameter);
        let mut out = Vec::new();
        self.violations(&state, leg_diameter, |v| out.push(v));
        out
    }

    /// Whether `pose` satisfies the stroke, joint-angle and travel limits (no clearance;
    /// no allocation).
    pub fn within_limits(&self, pose: &Isometry3<f64>) -> bool {
        self.is_valid_with(pose, None)
    }

    /// Whether `pose` violates no limit, clearance included for `leg_diameter`.
    pub fn is_valid_with(&self, pose: &Isometry3<f64>, leg_diameter: Option<f64>) -> bool {
        let state = self.limit_state(pose, leg_diameter);
        let mut valid = true;
        self.violations(&state, leg_diameter, |_| valid = false);
        valid
    }

    /// The quantities every limit reads at `pose`.
    pub(crate) fn limit_state(
        &self,
        pose: &Isometry3<f64>,
        leg_diameter: Option<f64>,
    ) -> LimitState {
        let r: Matrix3<f64> = pose.rotation.to_rotation_matrix().into_inner();
        let t = pose.translation.vector;
        let legs: [LegState; 6] = std::array::from_fn(|i| self.leg(i).state(&r, &t));
        let n_b = r.column(2).into_owned();
        let unit = |i: usize| legs[i].leg_vector / legs[i].length;
        let base_cosines = std::array::from_fn(|i| unit(i).z.clamp(-1.0, 1.0));
        let platform_cosines = std::array::from_fn(|i| unit(i).dot(&n_b).clamp(-1.0, 1.0));
        let ry = (-r[(2, 0)]).atan2(r[(0, 0)].hypot(r[(1, 0)]));
        let mut travel = [0.0; 6];
        if self.travel.is_some() {
            let home = self.home.to_array();
            let angles = angles_of(&r);
            for k in 0..3 {
                travel[k] = t[k] - home[k];
                travel[3 + k] = wrap_degrees(angles[k] - home[3 + k]);
            }
        }
        let clearance = leg_diameter.map(|_| self.closest_legs(&legs));
        LimitState {
            legs,
            base_cosines,
            platform_cosines,
            travel,
            ry,
            clearance,
        }
    }

    /// The smallest distance between two leg axes and the pair (0-based), by parry3d.
    fn closest_legs(&self, legs: &[LegState; 6]) -> (f64, usize, usize) {
        let segments: [Segment; 6] = std::array::from_fn(|i| {
            let a = self.base[i];
            Segment::new(Point3::from(a), Point3::from(a + legs[i].leg_vector))
        });
        let id = Isometry3::identity();
        let mut best = (f64::INFINITY, 0, 1);
        for i in 0..6 {
            for j in i + 1..6 {
                let d = query::distance(&id, &segments[i], &id, &segments[j]).unwrap_or(0.0);
                if d < best.0 {
                    best = (d, i, j);
                }
            }
        }
        best
    }

    /// Calls `found` with every violated limit of `state`.
    pub(crate) fn violations(
        &self,
        state: &LimitState,
        leg_diameter: Option<f64>,
        mut found: impl FnMut(Violation),
    ) {
        let mut report = |kind, subject, value: f64, limit: f64| {
            let violated = value.is_nan()
                || if LimitKind::is_minimum(&kind) {
                    value < limit
                } else {
                    value > limit
                };
            if violated {
                found(Violation {
                    kind,
                    subject,
                    value,
                    limit,
                });
            }
        };
        let cone = |max: Option<f64>| max.map(|m| (m, m.to_radians().cos()));
        let (base_cone, platform_cone) = (cone(self.base_max_angle), cone(self.platform_max_angle));
        for (i, leg) in state.legs.iter().enumerate() {
            if let Some(s) = self.stroke {
                if leg.reading < s.min || leg.reading.is_nan() {
                    report(
                        LimitKind::StrokeMin,
                        Subject::Leg(i + 1),
                        leg.reading,
                        s.min,
                    );
                } else {
                    report(
                        LimitKind::StrokeMax,
                        Subject::Leg(i + 1),
                        leg.reading,
                        s.max,
                    );
                }
            }
            // Compared as cosines; the angle is computed only for a violation.
            if let Some((max, _)) = base_cone.filter(|(_, c)| outside(state.base_cosines[i], *c)) {
                let a = state.base_cosines[i].acos().to_degrees();
                report(LimitKind::BaseJointAngle, Subject::Leg(i + 1), a, max);
            }
            if let Some((max, _)) =
                platform_cone.filter(|(_, c)| outside(state.platform_cosines[i], *c))
            {
                let a = state.platform_cosines[i].acos().to_degrees();
                report(LimitKind::PlatformJointAngle, Subject::Leg(i + 1), a, max);
            }
        }
        if let Some(travel) = self.travel {
            for (k, range) in travel.axes().iter().enumerate() {
                let Some((min, max)) = *range else { continue };
                let v = state.travel[k];
                if v.is_nan() || v < min - TRAVEL_ROUNDING {
                    report(LimitKind::TravelMin, Subject::Axis(k), v, min);
                } else if v > max + TRAVEL_ROUNDING {
                    report(LimitKind::TravelMax, Subject::Axis(k), v, max);
                }
            }
        }
        if let (Some(d), Some((distance, i, j))) = (leg_diameter, state.clearance) {
            report(
                LimitKind::LegClearance,
                Subject::Legs(i + 1, j + 1),
                distance,
                d,
            );
        }
    }

    /// The platform pose of home coordinates plus `offset` (tx … rz, degrees): the pose
    /// a travel coordinate refers to.
    pub fn from_home(&self, offset: [f64; 6]) -> Isometry3<f64> {
        let mut p = self.home.to_array();
        for (v, d) in p.iter_mut().zip(offset) {
            *v += d;
        }
        Pose::from_array(p).to_isometry()
    }
}

/// Whether a joint's angle cosine `cos` is outside the cone of cosine `limit` (or NaN).
fn outside(cos: f64, limit: f64) -> bool {
    cos.is_nan() || cos < limit
}

/// Rejects a value that is not finite and positive, naming the field.
pub(crate) fn positive(field: &str, value: f64) -> Result<f64, ModelError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::OutOfRange {
            field: field.to_owned(),
            value,
            expected: "> 0",
        })
    }
}
