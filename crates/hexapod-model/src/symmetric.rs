//! The common symmetric 6-6 layout: joints in pairs on two circles. Base joints of legs
//! 2k+1 and 2k+2 (k = 0, 1, 2) sit at angles φ₀ + 120°k ∓ α_A on the base circle of
//! radius r_A at height z_A; platform joints of legs 2k+2 and 2k+3 (leg 7 ≡ leg 1) at
//! φ₀ + 60° + 120°k ∓ α_P on the platform circle of radius r_P at height z_P (platform
//! frame). Each leg thus runs from one base pair to a neighbouring platform pair.
//!
//! The PI H-811 of docs/models.md §7 is φ₀ = 60°, α_A = 47.07°, α_P = 41.18°,
//! r_A = 57.22 mm, r_P = 39.00 mm (see the tests).

use nalgebra::Vector3;

use crate::error::ModelError;
use crate::finite::finite;
use crate::geometry::{Geometry, Stroke};
use crate::pose::Pose;

/// Parameters of the symmetric layout (lengths in the user's unit, angles in degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SymmetricLayout {
    /// Base circle radius r_A.
    pub base_radius: f64,
    /// Platform circle radius r_P.
    pub platform_radius: f64,
    /// Half the angle between the two base joints of a pair, α_A (degrees).
    pub base_half_angle: f64,
    /// Half the angle between the two platform joints of a pair, α_P (degrees).
    pub platform_half_angle: f64,
    /// Angle φ₀ of the first base pair's centre (degrees).
    pub phase: f64,
    /// Height z_A of the base joints in the base frame.
    pub base_height: f64,
    /// Height z_P of the platform joints in the platform frame.
    pub platform_height: f64,
    /// Home height: tz of the home pose (identity orientation, tx = ty = 0).
    pub home_height: f64,
    /// Actuator reading at home, the same for every leg: the leg offsets are chosen so
    /// that q_i = `home_reading` at home (0 gives L_i = ρ_i at home).
    pub home_reading: f64,
    /// Optional stroke on the readings.
    pub stroke: Option<Stroke>,
    /// Optional base and platform joint-angle limits (degrees).
    pub joint_max_angles: (Option<f64>, Option<f64>),
}

impl SymmetricLayout {
    /// A plausible SYMETRIE BORA-like layout (mm): base radius 85.2, platform radius 50.2,
    /// pair half-angles 10° and 25.6°, platform joints 21.1 below the platform frame, home
    /// 144 above the base with readings 115.35, stroke [100, 131]. Fitted by hand to
    /// public-domain knowledge of the machine class; not the manufacturer's data.
    pub fn bora_like() -> Self {
        Self {
            base_radius: 85.2,
            platform_radius: 50.2,
            base_half_angle: 10.0,
            platform_half_angle: 25.6,
            phase: 240.0,
            base_height: 0.0,
            platform_height: -21.1,
            home_height: 144.0,
            home_reading: 115.35,
            stroke: Some(Stroke {
                min: 100.0,
                max: 131.0,
            }),
            joint_max_angles: (Some(50.0), Some(50.0)),
        }
    }

    /// The nominal BORA-class geometry of the calibration examples and tests (mm): base
    /// joints on a circle of radius 80 at 120°·k ∓ 10°, platform joints on a circle of
    /// radius 50 at 120°·k + 60° ∓ 10° (legs 2k+2, 2k+3), both in their frame's z = 0
    /// plane, home 144 above the base with every reading 115; no limits. The starting
    /// point for calibrating the real set (the course's BORA measurements), written out as
    /// `fixtures/hexapod-calib-nominal.ron`.
    pub fn bora_nominal() -> Self {
        Self {
            base_radius: 80.0,
            platform_radius: 50.0,
            base_half_angle: 10.0,
            platform_half_angle: 10.0,
            phase: 0.0,
            base_height: 0.0,
            platform_height: 0.0,
            home_height: 144.0,
            home_reading: 115.0,
            stroke: None,
            joint_max_angles: (None, None),
        }
    }

    /// The geometry of this layout.
    pub fn build(&self) -> Result<Geometry, ModelError> {
        for (field, v) in [
            ("base_radius", self.base_radius),
            ("platform_radius", self.platform_radius),
            ("base_half_angle", self.base_half_angle),
            ("platform_half_angle", self.platform_half_angle),
            ("phase", self.phase),
            ("base_height", self.base_height),
            ("platform_height", self.platform_height),
            ("home_height", self.home_height),
            ("home_reading", self.home_reading),
        ] {
            finite(field, v)?;
        }
        for (field, v) in [
            ("base_radius", self.base_radius),
            ("platform_radius", self.platform_radius),
        ] {
            if v <= 0.0 {
                return Err(ModelError::OutOfRange {
                    field: field.to_owned(),
                    value: v,
                    expected: "> 0",
                });
            }
        }
        let on_circle = |r: f64, angle: f64, z: f64| {
            let a = angle.to_radians();
            Vector3::new(r * a.cos(), r * a.sin(), z)
        };
        let base = std::array::from_fn(|i| {
            let k = (i / 2) as f64;
            let sign = if i % 2 == 0 { -1.0 } else { 1.0 };
            on_circle(
                self.base_radius,
                self.phase + 120.0 * k + sign * self.base_half_angle,
                self.base_height,
            )
        });
        let platform = std::array::from_fn(|i| {
            // Leg i+1 (1-based) belongs to the platform pair of legs (2k+2, 2k+3).
            let j = (i + 5) % 6; // 0-based position in the pair sequence starting at leg 2
            let k = (j / 2) as f64;
            let sign = if j % 2 == 0 { -1.0 } else { 1.0 };
            on_circle(
                self.platform_radius,
                self.phase + 60.0 + 120.0 * k + sign * self.platform_half_angle,
                self.platform_height,
            )
        });
        let home = Pose::new(0.0, 0.0, self.home_height, 0.0, 0.0, 0.0);
        let bare = Geometry::new(base, platform, [0.0; 6])?;
        let rho = bare.leg_lengths(&home.to_isometry());
        let offsets = rho.map(|r| r - self.home_reading);
        let mut g = bare.with_legs(base, platform, offsets)?.with_home(home)?;
        if let Some(s) = self.stroke {
            g = g.with_stroke(s)?;
        }
        g.with_joint_max_angles(self.joint_max_angles.0, self.joint_max_angles.1)
    }
}
