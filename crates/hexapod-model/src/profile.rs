//! A straight move in time: a trapezoidal velocity profile on the path fraction s
//! ([`crate::StraightMove`]) and the leg readings and velocities along it.
//!
//! # Profile
//!
//! The pivot travels D = |Δp| (length) and turns θ (degrees). With a linear speed v and
//! acceleration a and an angular speed ω and acceleration α, the fraction s moves with
//!
//! ```text
//! ṡ ≤ ṡ_max = min(v/D, ω/θ),     |s̈| ≤ s̈_max = min(a/D, α/θ)
//! ```
//!
//! (terms with D = 0 or θ = 0 dropped; no acceleration given: infinite, a rectangular
//! profile): it accelerates at s̈_max for t_a = ṡ_max/s̈_max, cruises, and decelerates
//! symmetrically; when 1/s̈_max < ṡ_max²/s̈_max the cruise vanishes (a triangle with
//! t_a = 1/√s̈_max). Translation and rotation are thus synchronised and each stays within
//! its own limits.
//!
//! # Leg velocities
//!
//! q̇_i = J_i(P(s))·[v_o; ω]·ṡ, with ω = φ (the path's rotation vector, base frame),
//! v_o = Δp + ω × (o − p) the velocity of the platform origin o (p the pivot), and J the
//! platform-origin Jacobian (with the strut-twist term when the geometry has it).

use crate::error::ModelError;
use crate::geometry::Geometry;
use crate::path::StraightMove;
use nalgebra::{Isometry3, Vector6};

/// Speed and acceleration limits of a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionLimits {
    /// Linear speed of the pivot, length units per second.
    pub speed: f64,
    /// Angular speed, degrees per second.
    pub angular_speed: f64,
    /// Linear acceleration, length units per s² (`None`: unlimited).
    pub acceleration: Option<f64>,
    /// Angular acceleration, degrees per s² (`None`: unlimited).
    pub angular_acceleration: Option<f64>,
}

/// A trapezoidal profile of the fraction s over time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    /// Largest ṡ, 1/s.
    pub peak_rate: f64,
    /// s̈ during acceleration and deceleration, 1/s² (∞: rectangular).
    pub acceleration: f64,
    /// Time spent accelerating (and decelerating), s.
    pub ramp: f64,
    /// Total duration, s.
    pub duration: f64,
}

impl Trapezoid {
    /// The profile of `path` under `limits`; every limit must be positive.
    pub fn new(path: &StraightMove, limits: &MotionLimits) -> Result<Self, ModelError> {
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(ModelError::BadValue {
                    field: field.to_owned(),
                    value: v,
                    expected: "a positive finite number",
                })
            }
        };
        let v = positive("speed", limits.speed)?;
        let w = positive("angular speed", limits.angular_speed)?;
        let a = limits
            .acceleration
            .map(|x| positive("acceleration", x))
            .transpose()?;
        let alpha = limits
            .angular_acceleration
            .map(|x| positive("angular acceleration", x))
            .transpose()?;
        let distance = path.distance();
        let angle = path.angle().to_degrees();
        let mut rate = f64::INFINITY;
        let mut accel = f64::INFINITY;
        if distance > 0.0 {
            rate = rate.min(v / distance);
            accel = accel.min(a.map_or(f64::INFINITY, |a| a / distance));
        }
        if angle > 0.0 {
            rate = rate.min(w / angle);
            accel = accel.min(alpha.map_or(f64::INFINITY, |a| a / angle));
        }
        if rate.is_infinite() {
            return Ok(Self {
                peak_rate: 0.0,
                acceleration: accel,
                ramp: 0.0,
                duration: 0.0,
            });
        }
        let (peak_rate, ramp, duration) = if accel.is_infinite() {
            (rate, 0.0, 1.0 / rate)
        } else if rate * rate / accel >= 1.0 {
            let ramp = (1.0 / accel).sqrt();
            (accel * ramp, ramp, 2.0 * ramp)
        } else {
            let ramp = rate / accel;
            (rate, ramp, ramp + 1.0 / rate)
        };
        Ok(Self {
            peak_rate,
            acceleration: accel,
            ramp,
            duration,
        })
    }

    /// How many samples a step of `dt` seconds gives: every `dt` from 0, and the end.
    pub fn sample_count(&self, dt: f64) -> usize {
        let steps = if self.duration > 0.0 && dt > 0.0 {
            (self.duration / dt).ceil()
        } else {
            0.0
        };
        // Saturating: a count beyond usize is refused by the callers anyway.
        (steps as usize).saturating_add(1)
    }

    /// `(s, ṡ)` at time `t` (clamped to [0, duration]).
    pub fn at(&self, t: f64) -> (f64, f64) {
        if self.duration == 0.0 {
            return (1.0, 0.0);
        }
        let t = t.clamp(0.0, self.duration);
        let (r, a, ta, total) = (self.peak_rate, self.acceleration, self.ramp, self.duration);
        if ta == 0.0 {
            return ((r * t).min(1.0), r);
        }
        if t < ta {
            (0.5 * a * t * t, a * t)
        } else if t <= total - ta {
            (0.5 * a * ta * ta + r * (t - ta), r)
        } else {
            let left = total - t;
            (1.0 - 0.5 * a * left * left, a * left)
        }
    }
}

/// One sample of a move in time.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectorySample {
    /// Time, s.
    pub time: f64,
    /// Path fraction s.
    pub fraction: f64,
    /// The platform pose P(s).
    pub pose: Isometry3<f64>,
    /// Actuator readings q_i.
    pub readings: [f64; 6],
    /// Reading rates q̇_i, length units per second.
    pub velocities: [f64; 6],
}

/// The fastest leg of a sampled trajectory: the largest |q̇_i| over the samples and the
/// legs (length units per second; 0 without samples).
pub fn peak_leg_velocity(samples: &[TrajectorySample]) -> f64 {
    samples
        .iter()
        .flat_map(|s| s.velocities.map(f64::abs))
        .fold(0.0, f64::max)
}

impl Geometry {
    /// Leg reading rates dq/ds along `path` at fraction `s` (see the module docs).
    pub fn reading_rates(&self, path: &StraightMove, s: f64) -> [f64; 6] {
        let platform = path.platform_at(s);
        let pivot = path.object_at(s).translation.vector;
        let omega = path.rotation;
        let v_o = path.translation + omega.cross(&(platform.translation.vector - pivot));
        let twist = Vector6::new(v_o.x, v_o.y, v_o.z, omega.x, omega.y, omega.z);
        (self.jacobian(&platform) * twist).into()
    }

    /// `path` under `profile`, sampled every `dt` seconds (and at the end).
    pub fn sample_move(
        &self,
        path: &StraightMove,
        profile: &Trapezoid,
        dt: f64,
    ) -> Vec<TrajectorySample> {
        self.move_samples(path, profile, dt).collect()
    }

    /// The samples of [`Geometry::sample_move`] one at a time, computed as they are asked
    /// for (memory independent of their number; [`Trapezoid::sample_count`] of them).
    pub fn move_samples<'a>(
        &'a self,
        path: &'a StraightMove,
        profile: &'a Trapezoid,
        dt: f64,
    ) -> impl Iterator<Item = TrajectorySample> + 'a {
        let count = profile.sample_count(dt);
        (0..count).map(move |k| {
            let time = (k as f64 * dt).min(profile.duration);
            let (s, rate) = profile.at(time);
            let pose = path.platform_at(s);
            let dq = self.reading_rates(path, s);
            TrajectorySample {
                time,
                fraction: s,
                pose,
                readings: self.readings(&pose),
                velocities: dq.map(|v| v * rate),
            }
        })
    }
}
