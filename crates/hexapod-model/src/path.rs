//! Straight moves, validated along their whole length, and the reach along a direction
//! (PI's `VMO?` and `TRA?`, SYMETRIE's `VALID_PTP` for a path).
//!
//! # The path
//!
//! The object frame Y = P·O (base frame; [`crate::Frame`]) moves from Y₀ to Y₁ with its
//! origin, the pivot, on a straight line and its rotation on the geodesic about it:
//!
//! ```text
//! p(s) = p₀ + s·Δp,     R(s) = exp(s·[φ]×)·R₀,     s ∈ [0, 1],
//! ```
//!
//! φ the rotation vector of R₁·R₀ᵀ (angle θ = |φ| ≤ π). A rigid change of frame maps
//! lines to lines and geodesics to geodesics, so the path is the same whether the ends
//! are given in the base or the user frame. The platform is at P(s) = Y(s)·O⁻¹.
//!
//! # Validation without gaps
//!
//! Every point of the platform at distance r from the pivot moves by at most
//! (|Δp| + θ·r)·δs when s changes by δs, so platform joint i moves at most v_i·δs with
//! v_i = |Δp| + θ·|B_i − pivot|. From that, each limit's value has a bound on its rate
//! along s (per unit s):
//!
//! - leg length: |ρ̇_i| ≤ v_i; leg direction: |u̇_i| ≤ v_i/ρ_i (while ρ_i ≥ ρ_i(s)/2 ahead,
//!   so 2·v_i/ρ_i is used and the step is kept below ρ_i/(2·v_i));
//! - base joint angle: ≤ |u̇_i|; platform joint angle: ≤ |u̇_i| + θ;
//! - strut spin (twist term): the spin is π/2 minus the angle between n̂_b and n̂_p, so it
//!   moves at most |ṅ_b| + |ṅ_p| ≤ 2|u̇|/|w_b| + (θ + |u̇|)/|w_p| (with |w_b|, |w_p| not
//!   dropping below half their value over the step, which bounds the step), times |p|/2π;
//! - travel: tx, ty, tz at the speed of the platform origin along that base axis
//!   (≤ |Δp_k| + θ·|O's origin|); ry at ≤ θ, rx and rz at ≤ θ/cos ry (Euler rates of
//!   Rz·Ry·Rx, with ry kept below (|ry| + 90°)/2 over the step);
//! - clearance: two leg axes approach at most at v_i + v_j.
//!
//! The next sample is placed where the first limit could at the earliest be reached:
//! δs = min_k margin_k / rate_k (and the step bounds above), so a limit is never crossed
//! between two valid samples. Near a limit the steps shrink geometrically; they never go
//! below the step over which no joint moves more than `tolerance` (1e-9 of the machine
//! size by default), the only violations that can be missed being shallower than that.
//! The first invalid sample is then bisected against the last valid one to 1e-13 in s.
//! The count of samples is reported.
//!
//! # Reach
//!
//! From a pose, along a direction d = (dx, dy, dz, drx, dry, drz) (length units and
//! degrees, in the frame's axes: the pivot's translation and a rotation vector about the
//! pivot), the largest s for which the whole path Y(σ), σ ∈ [0, s], is valid: the same
//! validation from s = 0 up to 4 machine sizes of translation or 180° of rotation, the
//! limit found by bisection.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::ModelError;
use crate::frames::Frame;
use crate::geometry::Geometry;
use crate::limits::{LimitState, Violation};

/// The straight path of the object frame between two poses (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightMove {
    /// Y₀ = P₀·O, base frame.
    pub start: Isometry3<f64>,
    /// Δp, the pivot's displacement (base frame).
    pub translation: Vector3<f64>,
    /// φ, the rotation vector (base frame, radians).
    pub rotation: Vector3<f64>,
    object_inverse: Isometry3<f64>,
}

impl StraightMove {
    /// The object frame in the base frame at fraction `s`.
    pub fn object_at(&self, s: f64) -> Isometry3<f64> {
        let rotation = UnitQuaternion::from_scaled_axis(self.rotation * s) * self.start.rotation;
        let origin = self.start.translation.vector + self.translation * s;
        Isometry3::from_parts(Translation3::from(origin), rotation)
    }

    /// The platform pose P(s) = Y(s)·O⁻¹.
    pub fn platform_at(&self, s: f64) -> Isometry3<f64> {
        self.object_at(s) * self.object_inverse
    }

    /// The pivot's path length |Δp|.
    pub fn distance(&self) -> f64 {
        self.translation.norm()
    }

    /// The rotation angle θ = |φ|, radians.
    pub fn angle(&self) -> f64 {
        self.rotation.norm()
    }
}

/// The first violation along a path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathViolation {
    /// Where, as a fraction s of the path (0 at the start).
    pub fraction: f64,
    /// The platform pose there.
    pub pose: Isometry3<f64>,
    /// Every limit violated there.
    pub violations: Vec<Violation>,
}

/// The result of validating a path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathCheck {
    /// The first violation, `None` when the whole path is valid.
    pub first_violation: Option<PathViolation>,
    /// The largest s up to which the path is known valid (1 when valid).
    pub valid_until: f64,
    /// Limit evaluations (samples and bisection steps).
    pub samples: usize,
}

impl PathCheck {
    /// Whether the whole path is valid.
    pub fn is_valid(&self) -> bool {
        self.first_violation.is_none()
    }
}

/// The largest valid step along a direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Reach {
    /// The largest valid multiple s of the direction.
    pub step: f64,
    /// The platform pose at that step.
    pub pose: Isometry3<f64>,
    /// The limits violated just beyond it (empty: no limit within the search range).
    pub limiting: Vec<Violation>,
    /// Limit evaluations.
    pub samples: usize,
}

/// Most limit evaluations along one path before the validation gives up.
pub const MAX_PATH_SAMPLES: usize = 1_000_000;

impl Geometry {
    /// The straight move between `from` and `to`, poses in `frame`.
    pub fn straight_move(
        &self,
        frame: Frame,
        from: &Isometry3<f64>,
        to: &Isometry3<f64>,
    ) -> StraightMove {
        let o = self.object_frame();
        let y0 = self.platform_pose(frame, from) * o;
        let y1 = self.platform_pose(frame, to) * o;
        StraightMove {
            start: y0,
            translation: y1.translation.vector - y0.translation.vector,
            rotation: (y1.rotation * y0.rotation.inverse()).scaled_axis(),
            object_inverse: o.inverse(),
        }
    }

    /// The move from `from` (a pose in `frame`) by `direction` (translation of the pivot
    /// and rotation vector about it, length units and degrees, frame axes) times `scale`.
    pub fn directed_move(
        &self,
        frame: Frame,
        from: &Isometry3<f64>,
        direction: &[f64; 6],
        scale: f64,
    ) -> StraightMove {
        let o = self.object_frame();
        let axes = self.frame_axes(frame);
        let dp = Vector3::new(direction[0], direction[1], direction[2]);
        let dr = Vector3::new(direction[3], direction[4], direction[5]).map(f64::to_radians);
        StraightMove {
            start: self.platform_pose(frame, from) * o,
            translation: axes * dp * scale,
            rotation: axes * dr * scale,
            object_inverse: o.inverse(),
        }
    }

    /// Validates `path` against every limit of [`Geometry::check`] along its whole length
    /// (see the module docs), missing no violation deeper than 1e-9 of the machine size.
    pub fn validate_move(&self, path: &StraightMove) -> Result<PathCheck, ModelError> {
        self.validate_move_with(path, self.leg_diameter, 1e-9 * self.size())
    }

    /// [`Geometry::validate_move`] with another leg diameter and the smallest joint
    /// motion per step `tolerance` (length units).
    pub fn validate_move_with(
        &self,
        path: &StraightMove,
        leg_diameter: Option<f64>,
        tolerance: f64,
    ) -> Result<PathCheck, ModelError> {
        let speeds = self.speeds(path);
        let fastest = speeds.joints.iter().copied().fold(speeds.origin, f64::max);
        let floor = if fastest > 0.0 {
            (tolerance / fastest).min(1.0)
        } else {
            1.0
        };
        let mut samples = 0;
        let valid = |s: f64, samples: &mut usize| {
            *samples += 1;
            let state = self.limit_state(&path.platform_at(s), leg_diameter);
            let mut ok = true;
            self.violations(&state, leg_diameter, |_| ok = false);
            (ok, state)
        };
        let mut s = 0.0;
        let (ok, mut state) = valid(s, &mut samples);
        if !ok {
            return Ok(self.violation_at(path, 0.0, 0.0, samples, leg_diameter));
        }
        while s < 1.0 {
            if samples >= MAX_PATH_SAMPLES {
                return Err(ModelError::PathBudget {
                    samples,
                    fraction: s,
                });
            }
            let step = self.safe_step(&state, &speeds, leg_diameter).max(floor);
            let next = (s + step).min(1.0);
            let (ok, next_state) = valid(next, &mut samples);
            if ok {
                s = next;
                state = next_state;
                continue;
            }
            let (mut good, mut bad) = (s, next);
            while bad - good > 1e-13 {
                let mid = 0.5 * (good + bad);
                if valid(mid, &mut samples).0 {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
            return Ok(self.violation_at(path, bad, good, samples, leg_diameter));
        }
        Ok(PathCheck {
            first_violation: None,
            valid_until: 1.0,
            samples,
        })
    }

    /// The largest valid step from `from` (a pose in `frame`) along `direction`
    /// (see the module docs).
    ///
    /// ```
    /// # use hexapod_model::{Frame, SymmetricLayout, Travel};
    /// let g = SymmetricLayout::bora_like().build()?
    ///     .with_travel(Some(Travel { tx: Some((-20.0, 20.0)), ..Travel::default() }))?;
    /// let r = g.reach(Frame::Base, &g.home().to_isometry(), &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0])?;
    /// assert!((r.step - 20.0).abs() < 1e-9);
    /// # Ok::<(), hexapod_model::ModelError>(())
    /// ```
    pub fn reach(
        &self,
        frame: Frame,
        from: &Isometry3<f64>,
        direction: &[f64; 6],
    ) -> Result<Reach, ModelError> {
        let translation = Vector3::new(direction[0], direction[1], direction[2]).norm();
        let rotation = Vector3::new(direction[3], direction[4], direction[5]).norm();
        if !(translation.is_finite() && rotation.is_finite()) || translation + rotation == 0.0 {
            return Err(ModelError::BadValue {
                field: "direction".to_owned(),
                value: translation + rotation,
                expected: "a finite, non-zero direction (dx, dy, dz, drx, dry, drz)",
            });
        }
        let mut range = f64::INFINITY;
        if translation > 0.0 {
            range = range.min(4.0 * self.size() / translation);
        }
        if rotation > 0.0 {
            range = range.min(180.0 / rotation);
        }
        let path = self.directed_move(frame, from, direction, range);
        let check = self.validate_move(&path)?;
        let (limiting, until) = match check.first_violation {
            Some(v) => (v.violations, check.valid_until),
            None => (Vec::new(), 1.0),
        };
        Ok(Reach {
            step: until * range,
            pose: path.platform_at(until),
            limiting,
            samples: check.samples,
        })
    }

    fn violation_at(
        &self,
        path: &StraightMove,
        fraction: f64,
        valid_until: f64,
        samples: usize,
        leg_diameter: Option<f64>,
    ) -> PathCheck {
        let pose = path.platform_at(fraction);
        PathCheck {
            first_violation: Some(PathViolation {
                fraction,
                pose,
                violations: self.check_with(&pose, leg_diameter),
            }),
            valid_until,
            samples: samples + 1,
        }
    }

    /// Bounds on how fast the platform moves along `path`, per unit s.
    fn speeds(&self, path: &StraightMove) -> Speeds {
        let theta = path.angle();
        let pivot = self.pivot();
        let dp = path.translation.norm();
        let arm = pivot.norm();
        Speeds {
            theta,
            joints: std::array::from_fn(|i| dp + theta * (self.platform[i] - pivot).norm()),
            origin: dp + theta * arm,
            origin_axes: path.translation.map(|c| c.abs() + theta * arm),
        }
    }

    /// The step in s over which no limit can be crossed from `state` (see the module docs).
    fn safe_step(&self, state: &LimitState, speeds: &Speeds, leg_diameter: Option<f64>) -> f64 {
        let mut step = f64::INFINITY;
        let mut limit = |margin: f64, rate: f64| {
            if rate > 0.0 {
                step = step.min(margin.max(0.0) / rate);
            }
        };
        let theta = speeds.theta;
        for (i, leg) in state.legs.iter().enumerate() {
            let v = speeds.joints[i];
            let rho = leg.length;
            limit(0.5 * rho, v);
            let du = 2.0 * v / rho;
            let mut reading_rate = v;
            if let Some(t) = self.leg(i).twist {
                let u = leg.leg_vector / rho;
                let w_b = (t.base_axis - u * t.base_axis.dot(&u)).norm();
                let w_p = leg.rotated_platform_axis.cross(&u).norm();
                limit(0.5 * w_b, 2.0 * du);
                limit(0.5 * w_p, theta + du);
                let spin = 4.0 * du / w_b + 2.0 * (theta + du) / w_p;
                reading_rate += t.lead.abs() / std::f64::consts::TAU * spin;
            }
            if let Some(s) = self.stroke {
                limit((leg.reading - s.min).min(s.max - leg.reading), reading_rate);
            }
            if let Some(max) = self.base_max_angle {
                limit(max.to_radians() - state.base_cosines[i].acos(), du);
            }
            if let Some(max) = self.platform_max_angle {
                limit(
                    max.to_radians() - state.platform_cosines[i].acos(),
                    du + theta,
                );
            }
        }
        if let Some(travel) = self.travel {
            let gimbal = std::f64::consts::FRAC_PI_2 - state.ry.abs();
            limit(0.5 * gimbal, theta);
            let cos = (0.5 * (state.ry.abs() + std::f64::consts::FRAC_PI_2)).cos();
            let degrees = theta.to_degrees();
            let rates = [
                speeds.origin_axes[0],
                speeds.origin_axes[1],
                speeds.origin_axes[2],
                degrees / cos,
                degrees,
                degrees / cos,
            ];
            for (k, range) in travel.axes().iter().enumerate() {
                if let Some((min, max)) = *range {
                    let v = state.travel[k];
                    limit((v - min).min(max - v), rates[k]);
                }
            }
        }
        if let (Some(d), Some((distance, _, _))) = (leg_diameter, state.clearance) {
            let fastest = speeds.joints.iter().copied().fold(0.0, f64::max);
            limit(distance - d, 2.0 * fastest);
        }
        step
    }
}

/// Speed bounds of a path, per unit s.
struct Speeds {
    /// θ, radians.
    theta: f64,
    /// Bound on the speed of each platform joint.
    joints: [f64; 6],
    /// Bound on the speed of the platform origin.
    origin: f64,
    /// Bound on each base-axis component of the platform origin's velocity.
    origin_axes: Vector3<f64>,
}
