//! The hexapod geometry (docs/formats.md): six base joints A_i in the base frame, six
//! platform joints B_i in the platform frame, leg offsets L_i (ρ_i = q_i + L_i, q_i the
//! actuator reading), an optional stroke on q_i, optional joint-angle limits (degrees;
//! base joints from the base +z axis, platform joints from the platform −z axis) and the
//! home pose (initial guess of the direct model and centre of the workspace), and
//! optionally the strut twist through the screw of every leg (docs/models.md §6b, see
//! [`crate::Leg`]): `screw_leads`, `base_axes`, `platform_axes`, all three or none.
//! Optional vendor-controller settings: the user and object frames ([`crate::Frame`]),
//! per-axis `travel` from home and a leg diameter for leg–leg clearance
//! ([`crate::Travel`], [`Geometry::check`]), and a `force_limit` and `leg_stiffness`
//! for statics ([`Geometry::statics`]).
//!
//! The serde form is the RON file format itself (`base_joints: [(x, y, z), …]`, …), in
//! both directions: a [`Geometry`] deserializes with every check of [`Geometry::new`]
//! (so a file with five joints or a NaN is rejected with the field and index named) and
//! serializes back to the same format, loadable again (used to write calibrated
//! geometries). Optional fields that are absent are not written.

mod file;

pub use file::GeometryFile;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::finite::finite;
use crate::leg::{Leg, ScrewTwist};
use crate::pose::Pose;
use crate::travel::Travel;

/// Limits on the actuator readings q_i (length units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stroke {
    /// Smallest allowed reading.
    pub min: f64,
    /// Largest allowed reading.
    pub max: f64,
}

impl Stroke {
    /// A stroke `[min, max]`; rejects non-finite values and `min ≥ max`.
    pub fn new(min: f64, max: f64) -> Result<Self, ModelError> {
        finite("stroke.min", min)?;
        finite("stroke.max", max)?;
        if min >= max {
            return Err(ModelError::StrokeOrder { min, max });
        }
        Ok(Self { min, max })
    }

    /// Whether `q` lies in `[min, max]`.
    pub fn contains(&self, q: f64) -> bool {
        (self.min..=self.max).contains(&q)
    }
}

/// A validated hexapod geometry. Joint positions are vectors from the origin of their
/// frame (base joints in the base frame, platform joints in the platform frame).
///
/// ```
/// use hexapod_model::{Geometry, Pose};
/// use nalgebra::Vector3;
/// let base = [0.0f64, 60.0, 120.0, 180.0, 240.0, 300.0]
///     .map(|a| Vector3::new(80.0 * a.to_radians().cos(), 80.0 * a.to_radians().sin(), 0.0));
/// let platform = [30.0f64, 90.0, 150.0, 210.0, 270.0, 330.0]
///     .map(|a| Vector3::new(50.0 * a.to_radians().cos(), 50.0 * a.to_radians().sin(), 0.0));
/// let geometry = Geometry::new(base, platform, [0.0; 6])?
///     .with_home(Pose::new(0.0, 0.0, 100.0, 0.0, 0.0, 0.0))?;
/// let rho = geometry.leg_lengths(&geometry.home().to_isometry());
/// assert!(rho.iter().all(|r| (r - rho[0]).abs() < 1e-12));
/// # Ok::<(), hexapod_model::ModelError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "crate::GeometryFile", into = "crate::GeometryFile")]
pub struct Geometry {
    pub(crate) base: [Vector3<f64>; 6],
    pub(crate) platform: [Vector3<f64>; 6],
    pub(crate) offsets: [f64; 6],
    pub(crate) stroke: Option<Stroke>,
    pub(crate) base_max_angle: Option<f64>,
    pub(crate) platform_max_angle: Option<f64>,
    pub(crate) home: Pose,
    pub(crate) home_given: bool,
    pub(crate) twist: Option<[ScrewTwist; 6]>,
    pub(crate) user_frame: Option<Pose>,
    pub(crate) object_frame: Option<Pose>,
    pub(crate) travel: Option<Travel>,
    pub(crate) leg_diameter: Option<f64>,
    pub(crate) force_limit: Option<f64>,
    pub(crate) leg_stiffness: Option<f64>,
}

impl Geometry {
    /// A geometry from its joints and leg offsets, without limits; until
    /// [`Geometry::with_home`] sets it, the home pose is the identity orientation at the
    /// height where the mean leg is at mid-stroke (mean offset plus stroke centre; 1.5 base
    /// radii when that is not positive).
    pub fn new(
        base_joints: [Vector3<f64>; 6],
        platform_joints: [Vector3<f64>; 6],
        leg_offsets: [f64; 6],
    ) -> Result<Self, ModelError> {
        for (field, joints) in [
            ("base_joints", &base_joints),
            ("platform_joints", &platform_joints),
        ] {
            for (i, p) in joints.iter().enumerate() {
                for (axis, v) in ["x", "y", "z"].iter().zip(p.iter()) {
                    finite(&format!("{field}[{i}].{axis}"), *v)?;
                }
            }
        }
        for (i, &l) in leg_offsets.iter().enumerate() {
            finite(&format!("leg_offsets[{i}]"), l)?;
        }
        // Two joints coincide when they agree to 1e-9 of their own distance from the
        // origin (a relative test per pair, so one far joint does not merge the others).
        for (field, joints) in [
            ("base_joints", &base_joints),
            ("platform_joints", &platform_joints),
        ] {
            for i in 0..6 {
                for j in i + 1..6 {
                    let scale = joints[i].norm().max(joints[j].norm()).max(1e-300);
                    if (joints[i] - joints[j]).norm() <= 1e-9 * scale {
                        return Err(ModelError::CoincidentJoints {
                            field,
                            first: i,
                            second: j,
                        });
                    }
                }
            }
        }
        let mut geometry = Self {
            base: base_joints,
            platform: platform_joints,
            offsets: leg_offsets,
            stroke: None,
            base_max_angle: None,
            platform_max_angle: None,
            home: Pose::default(),
            home_given: false,
            twist: None,
            user_frame: None,
            object_frame: None,
            travel: None,
            leg_diameter: None,
            force_limit: None,
            leg_stiffness: None,
        };
        geometry.home = geometry.default_home();
        Ok(geometry)
    }

    /// The same geometry with a stroke on the actuator readings.
    pub fn with_stroke(mut self, stroke: Stroke) -> Result<Self, ModelError> {
        self.stroke = Some(Stroke::new(stroke.min, stroke.max)?);
        if !self.home_given {
            self.home = self.default_home();
        }
        Ok(self)
    }

    /// The same geometry with joint-angle limits in degrees, each in (0, 180] (`None`:
    /// unlimited).
    pub fn with_joint_max_angles(
        mut self,
        base: Option<f64>,
        platform: Option<f64>,
    ) -> Result<Self, ModelError> {
        for (field, value) in [
            ("base_joint_max_angle", base),
            ("platform_joint_max_angle", platform),
        ] {
            if let Some(v) = value {
                if !(v > 0.0 && v <= 180.0) {
                    return Err(ModelError::OutOfRange {
                        field: field.to_owned(),
                        value: v,
                        expected: "in (0, 180] degrees",
                    });
                }
            }
        }
        self.base_max_angle = base;
        self.platform_max_angle = platform;
        Ok(self)
    }

    /// The same geometry with another home pose.
    pub fn with_home(mut self, home: Pose) -> Result<Self, ModelError> {
        for (name, v) in ["tx", "ty", "tz", "rx", "ry", "rz"]
            .iter()
            .zip(home.to_array())
        {
            finite(&format!("home.{name}"), v)?;
        }
        self.home = home;
        self.home_given = true;
        self.check_twist()?;
        Ok(self)
    }

    /// The same geometry with other joints and offsets (limits, frames and home kept),
    /// validated as in [`Geometry::new`]; for calibration results.
    pub fn with_legs(
        &self,
        base_joints: [Vector3<f64>; 6],
        platform_joints: [Vector3<f64>; 6],
        leg_offsets: [f64; 6],
    ) -> Result<Self, ModelError> {
        let fresh = Self::new(base_joints, platform_joints, leg_offsets)?;
        let mut g = Self {
            base: fresh.base,
            platform: fresh.platform,
            offsets: fresh.offsets,
            ..self.clone()
        };
        if !self.home_given {
            g.home = g.default_home();
        }
        g.check_twist()?;
        Ok(g)
    }

    /// The same geometry with the legs `legs` (joints, offsets and twist; limits and home
    /// kept): the legs of a calibration. Either every leg has a twist term or none has.
    pub fn with_leg_models(&self, legs: &[Leg; 6]) -> Result<Self, ModelError> {
        let g = self.with_legs(
            legs.map(|l| l.base_joint),
            legs.map(|l| l.platform_joint),
            legs.map(|l| l.offset),
        )?;
        let with = legs.iter().filter(|l| l.twist.is_some()).count();
        if with == 0 {
            return g.with_twist(None);
        }
        let all: Option<Vec<ScrewTwist>> = legs.iter().map(|l| l.twist).collect();
        match all.and_then(|v| <[ScrewTwist; 6]>::try_from(v).ok()) {
            Some(twist) => g.with_twist(Some(twist)),
            None => Err(ModelError::Twist {
                field: "screw_leads".to_owned(),
                reason: format!("{with} of the 6 legs have a screw twist; give it to all or none"),
            }),
        }
    }

    /// The same geometry with (or without) the strut twist through the screw of every leg
    /// (docs/models.md §6b). Axes are normalised; each must be finite and non-zero, and at home
    /// neither may be parallel to its leg (the spin would be undefined).
    pub fn with_twist(mut self, twist: Option<[ScrewTwist; 6]>) -> Result<Self, ModelError> {
        self.twist = match twist {
            None => None,
            Some(list) => {
                let mut out = list;
                for (i, (t, o)) in list.iter().zip(out.iter_mut()).enumerate() {
                    finite(&format!("screw_leads[{i}]"), t.lead)?;
                    o.base_axis = unit_axis(&format!("base_axes[{i}]"), &t.base_axis)?;
                    o.platform_axis = unit_axis(&format!("platform_axes[{i}]"), &t.platform_axis)?;
                }
                Some(out)
            }
        };
        self.check_twist()?;
        Ok(self)
    }

    /// Checks that no joint axis is parallel to its leg at home.
    fn check_twist(&self) -> Result<(), ModelError> {
        let Some(twist) = &self.twist else {
            return Ok(());
        };
        let home = self.home.to_isometry();
        let r = home.rotation.to_rotation_matrix().into_inner();
        for (i, t) in twist.iter().enumerate() {
            let d = r * self.platform[i] + home.translation.vector - self.base[i];
            let u = d / d.norm();
            for (field, axis) in [
                ("base_axes", t.base_axis),
                ("platform_axes", r * t.platform_axis),
            ] {
                let sin = axis.cross(&u).norm();
                if sin.is_nan() || sin <= 1e-3 {
                    return Err(ModelError::Twist {
                        field: format!("{field}[{i}]"),
                        reason: format!(
                            "the axis is within {:.3}° of leg {} at home, so the strut's spin \
                             about its own axis is undefined; joint axes are across the leg",
                            sin.clamp(0.0, 1.0).asin().to_degrees(),
                            i + 1
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    /// Base joints A_i (base frame).
    pub fn base_joints(&self) -> &[Vector3<f64>; 6] {
        &self.base
    }

    /// Platform joints B_i (platform frame).
    pub fn platform_joints(&self) -> &[Vector3<f64>; 6] {
        &self.platform
    }

    /// Leg offsets L_i: ρ_i = q_i + L_i.
    pub fn leg_offsets(&self) -> &[f64; 6] {
        &self.offsets
    }

    /// The stroke on q_i, if limited.
    pub fn stroke(&self) -> Option<Stroke> {
        self.stroke
    }

    /// Largest base joint angle from the base +z axis, degrees, if limited.
    pub fn base_joint_max_angle(&self) -> Option<f64> {
        self.base_max_angle
    }

    /// Largest platform joint angle from the platform −z axis, degrees, if limited.
    pub fn platform_joint_max_angle(&self) -> Option<f64> {
        self.platform_max_angle
    }

    /// The home pose.
    pub fn home(&self) -> Pose {
        self.home
    }

    /// The strut twist of every leg, if the geometry models it.
    pub fn twist(&self) -> Option<&[ScrewTwist; 6]> {
        self.twist.as_ref()
    }

    /// Leg `i` (0-based): joints, offset and twist.
    #[inline]
    pub fn leg(&self, i: usize) -> Leg {
        Leg {
            offset: self.offsets[i],
            base_joint: self.base[i],
            platform_joint: self.platform[i],
            twist: self.twist.map(|t| t[i]),
        }
    }

    /// The six legs.
    pub fn legs(&self) -> [Leg; 6] {
        std::array::from_fn(|i| self.leg(i))
    }

    /// The platform radius: mean distance of the platform joints from the platform
    /// origin. The characteristic length that scales rotations in condition numbers.
    pub fn platform_radius(&self) -> f64 {
        self.platform.iter().map(|b| b.norm()).sum::<f64>() / 6.0
    }

    /// A length describing the size of the machine: the largest joint distance from
    /// its frame origin or leg length at home. Tolerances scale with it.
    pub fn size(&self) -> f64 {
        let home = self.leg_lengths(&self.home.to_isometry());
        self.base
            .iter()
            .chain(&self.platform)
            .map(|p| p.norm())
            .chain(home)
            .fold(0.0, f64::max)
            .max(1e-300)
    }

    /// Whether all base joints share one plane z = c and all platform joints lie in the
    /// platform plane z = 0 (to 1e-9 of the size): then every assembly mode has a mirror
    /// image with the same leg lengths (docs/models.md §5). Returns c.
    pub fn planar_base_height(&self) -> Option<f64> {
        let scale = self
            .base
            .iter()
            .chain(&self.platform)
            .map(|p| p.norm())
            .fold(0.0, f64::max);
        let c = self.base[0].z;
        let tol = 1e-9 * scale.max(1e-300);
        (self.base.iter().all(|a| (a.z - c).abs() <= tol)
            && self.platform.iter().all(|b| b.z.abs() <= tol))
        .then_some(c)
    }

    /// Identity orientation at the height where the mean leg length is the mid-stroke
    /// length (mean offset plus stroke centre), or 1.5 base radii if that is not positive.
    fn default_home(&self) -> Pose {
        let mid = self.stroke.map_or(0.0, |s| 0.5 * (s.min + s.max));
        let target = self.offsets.iter().sum::<f64>() / 6.0 + mid;
        let base_radius = self.base.iter().map(|a| a.xy().norm()).sum::<f64>() / 6.0;
        let horizontal2 = (0..6)
            .map(|i| (self.platform[i].xy() - self.base[i].xy()).norm_squared())
            .sum::<f64>()
            / 6.0;
        let dz = (0..6)
            .map(|i| self.base[i].z - self.platform[i].z)
            .sum::<f64>()
            / 6.0;
        let target = if target > 0.0 {
            target
        } else {
            1.5 * base_radius.max(1e-300)
        };
        let height = (target * target - horizontal2)
            .max((0.25 * target).powi(2))
            .sqrt();
        Pose::new(0.0, 0.0, dz + height, 0.0, 0.0, 0.0)
    }
}

/// A unit vector along `v`, or an error naming `field` when it is not finite or zero.
pub(crate) fn unit_axis(field: &str, v: &Vector3<f64>) -> Result<Vector3<f64>, ModelError> {
    for (axis, c) in ["x", "y", "z"].iter().zip(v.iter()) {
        finite(&format!("{field}.{axis}"), *c)?;
    }
    let n = v.norm();
    if !(n > 0.0 && n.is_finite()) {
        return Err(ModelError::Twist {
            field: field.to_owned(),
            reason: "expected a non-zero axis direction (x, y, z)".to_owned(),
        });
    }
    Ok(v / n)
}
