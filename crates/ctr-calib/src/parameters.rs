//! The unknowns of a tube-set calibration, their names (field paths of the robot file) and
//! how a parameter vector becomes a robot, offsets and registration.
//!
//! Per tube i: `tubes[i].curvature` (κ_i, 1/m), `tubes[i].youngs_modulus` (E_i, Pa; solved
//! for as the ratio E_i/E_i,nominal), `rotation_offsets[i]` (δα_i, rad),
//! `translation_offsets[i]` (δβ_i, m); optionally `tubes[i].poisson_ratio` and
//! `tubes[i].curved_length` (m). Then the registration of the base in the tracker frame:
//! `measurement_frame.rotation.{x,y,z}` (rad, a rotation vector ω in the base frame) and
//! `measurement_frame.translation.{x,y,z}` (m, a base-frame shift u), with
//! p_tracker = R₀·exp([ω]×)·(p_base + u) + t₀ about the starting registration (R₀, t₀).

use ctr_mechanics::{Actuation, MechanicsError, Robot, Tube};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// The optional per-tube unknowns (`--free`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FreeParameter {
    /// Each tube's Poisson's ratio ν (torsion model only: the bending model does not see it).
    PoissonRatio,
    /// Each tube's curved length.
    CurvedLength,
}

impl FreeParameter {
    /// The robot-file field: `poisson_ratio` or `curved_length`.
    pub fn field(&self) -> &'static str {
        match self {
            Self::PoissonRatio => "poisson_ratio",
            Self::CurvedLength => "curved_length",
        }
    }
}

impl std::str::FromStr for FreeParameter {
    type Err = String;

    fn from_str(name: &str) -> Result<Self, String> {
        match name {
            "poisson_ratio" => Ok(Self::PoissonRatio),
            "curved_length" => Ok(Self::CurvedLength),
            other => Err(format!(
                "expected `poisson_ratio` or `curved_length`, got {other:?}"
            )),
        }
    }
}

/// One unknown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Unknown {
    Curvature(usize),
    Modulus(usize),
    Poisson(usize),
    CurvedLength(usize),
    RotationOffset(usize),
    TranslationOffset(usize),
    /// Registration rotation vector component (base frame).
    Rotation(usize),
    /// Registration translation component (base frame).
    Translation(usize),
}

impl Unknown {
    /// The field path of the parameter.
    pub(crate) fn name(&self) -> String {
        const AXES: [&str; 3] = ["x", "y", "z"];
        match *self {
            Self::Curvature(i) => format!("tubes[{i}].curvature"),
            Self::Modulus(i) => format!("tubes[{i}].youngs_modulus"),
            Self::Poisson(i) => format!("tubes[{i}].poisson_ratio"),
            Self::CurvedLength(i) => format!("tubes[{i}].curved_length"),
            Self::RotationOffset(i) => format!("rotation_offsets[{i}]"),
            Self::TranslationOffset(i) => format!("translation_offsets[{i}]"),
            Self::Rotation(a) => format!("measurement_frame.rotation.{}", AXES[a]),
            Self::Translation(a) => format!("measurement_frame.translation.{}", AXES[a]),
        }
    }

    /// Whether the unknown belongs to the registration (not the robot).
    pub(crate) fn is_registration(&self) -> bool {
        matches!(self, Self::Rotation(_) | Self::Translation(_))
    }

    /// Difference step of the unknown (internal units).
    pub(crate) fn step(&self) -> f64 {
        match self {
            Self::Curvature(_) => 1e-4,
            Self::Modulus(_) => 1e-4,
            Self::Poisson(_) => 1e-4,
            Self::CurvedLength(_) => 1e-6,
            Self::RotationOffset(_) | Self::Rotation(_) => 1e-6,
            Self::TranslationOffset(_) | Self::Translation(_) => 1e-7,
        }
    }
}

/// The unknowns of a robot of `tubes` tubes with the optional ones in `free`, in report
/// order: per tube curvature, modulus, the free ones; then rotation and translation
/// offsets; then the registration.
pub(crate) fn unknowns(tubes: usize, free: &[FreeParameter]) -> Vec<Unknown> {
    let mut out = Vec::new();
    for i in 0..tubes {
        out.push(Unknown::Curvature(i));
        out.push(Unknown::Modulus(i));
        if free.contains(&FreeParameter::PoissonRatio) {
            out.push(Unknown::Poisson(i));
        }
        if free.contains(&FreeParameter::CurvedLength) {
            out.push(Unknown::CurvedLength(i));
        }
    }
    out.extend((0..tubes).map(Unknown::RotationOffset));
    out.extend((0..tubes).map(Unknown::TranslationOffset));
    out.extend((0..3).map(Unknown::Rotation));
    out.extend((0..3).map(Unknown::Translation));
    out
}

/// A robot, its offsets and registration: what a parameter vector describes.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotState {
    /// The tubes.
    pub robot: Robot,
    /// δα_i (rad).
    pub rotation_offsets: Vec<f64>,
    /// δβ_i (m).
    pub translation_offsets: Vec<f64>,
    /// The robot base in the tracker frame: p_tracker = registration · p_base.
    pub registration: Isometry3<f64>,
}

impl RobotState {
    /// The true actuation of commanded `rotations` and `translations`: the offsets added,
    /// checked against the robot (one value per tube, translations in range).
    pub fn actuation(
        &self,
        rotations: &[f64],
        translations: &[f64],
    ) -> Result<Actuation, MechanicsError> {
        let add =
            |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + y).collect() };
        self.robot.actuation(
            &add(rotations, &self.rotation_offsets),
            &add(translations, &self.translation_offsets),
        )
    }
}

/// The nominal state and the registration's starting point: maps parameter vectors
/// (internal units) to states.
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    pub(crate) unknowns: Vec<Unknown>,
    nominal: RobotState,
    start: Isometry3<f64>,
}

impl Layout {
    pub(crate) fn new(unknowns: Vec<Unknown>, nominal: RobotState, start: Isometry3<f64>) -> Self {
        Self {
            unknowns,
            nominal,
            start,
        }
    }

    /// The starting registration (R₀, t₀).
    pub(crate) fn start(&self) -> &Isometry3<f64> {
        &self.start
    }

    pub(crate) fn nominal(&self) -> &RobotState {
        &self.nominal
    }

    /// The internal value of unknown `u` in `state` (the registration relative to the
    /// start).
    pub(crate) fn value(&self, u: Unknown, state: &RobotState) -> f64 {
        let tube = |i: usize| &state.robot.tubes()[i];
        let nominal = |i: usize| &self.nominal.robot.tubes()[i];
        let relative = self.start.inverse() * state.registration;
        match u {
            Unknown::Curvature(i) => tube(i).curvature,
            Unknown::Modulus(i) => tube(i).youngs_modulus / nominal(i).youngs_modulus,
            Unknown::Poisson(i) => tube(i).poisson_ratio,
            Unknown::CurvedLength(i) => tube(i).curved_length,
            Unknown::RotationOffset(i) => state.rotation_offsets[i],
            Unknown::TranslationOffset(i) => state.translation_offsets[i],
            Unknown::Rotation(a) => relative.rotation.scaled_axis()[a],
            Unknown::Translation(a) => {
                (relative.rotation.inverse() * relative.translation.vector)[a]
            }
        }
    }

    /// The internal values of every unknown at the nominal state and starting registration.
    pub(crate) fn nominal_values(&self) -> Vec<f64> {
        let mut at_start = self.nominal.clone();
        at_start.registration = self.start;
        // The registration unknowns are 0 at the start by definition (no rounding of
        // start⁻¹·start).
        self.unknowns
            .iter()
            .map(|&u| {
                if u.is_registration() {
                    0.0
                } else {
                    self.value(u, &at_start)
                }
            })
            .collect()
    }

    /// The value reported for unknown `u` at internal value `v` (Pa for the moduli).
    pub(crate) fn reported(&self, u: Unknown, v: f64) -> f64 {
        match u {
            Unknown::Modulus(i) => v * self.nominal.robot.tubes()[i].youngs_modulus,
            _ => v,
        }
    }

    /// The state of the internal values `values` (one per unknown). Errors: tubes the
    /// values make invalid (a negative curvature, lengths out of order…).
    pub(crate) fn state(&self, values: &[f64]) -> Result<RobotState, MechanicsError> {
        let mut tubes: Vec<Tube> = self.nominal.robot.tubes().to_vec();
        let mut rotation_offsets = self.nominal.rotation_offsets.clone();
        let mut translation_offsets = self.nominal.translation_offsets.clone();
        let (mut omega, mut shift) = (Vector3::zeros(), Vector3::zeros());
        for (&u, &v) in self.unknowns.iter().zip(values) {
            match u {
                Unknown::Curvature(i) => tubes[i].curvature = v,
                Unknown::Modulus(i) => {
                    tubes[i].youngs_modulus = v * self.nominal.robot.tubes()[i].youngs_modulus
                }
                Unknown::Poisson(i) => tubes[i].poisson_ratio = v,
                Unknown::CurvedLength(i) => tubes[i].curved_length = v,
                Unknown::RotationOffset(i) => rotation_offsets[i] = v,
                Unknown::TranslationOffset(i) => translation_offsets[i] = v,
                Unknown::Rotation(a) => omega[a] = v,
                Unknown::Translation(a) => shift[a] = v,
            }
        }
        let turn = UnitQuaternion::from_scaled_axis(omega);
        let relative = Isometry3::from_parts(Translation3::from(turn * shift), turn);
        Ok(RobotState {
            robot: Robot::new(tubes)?,
            rotation_offsets,
            translation_offsets,
            registration: self.start * relative,
        })
    }
}

/// The rigid transform (R, t) minimising Σ‖R·x_k + t − y_k‖² (Kabsch/Horn, by the SVD of
/// the cross-covariance; a reflection is turned into the nearest rotation). Identity for
/// fewer than three points.
pub(crate) fn best_fit_transform(x: &[Vector3<f64>], y: &[Vector3<f64>]) -> Isometry3<f64> {
    let n = x.len().min(y.len());
    if n < 3 {
        return Isometry3::identity();
    }
    let mx = x[..n].iter().sum::<Vector3<f64>>() / n as f64;
    let my = y[..n].iter().sum::<Vector3<f64>>() / n as f64;
    let mut h = nalgebra::Matrix3::zeros();
    for (a, b) in x[..n].iter().zip(&y[..n]) {
        h += (a - mx) * (b - my).transpose();
    }
    let svd = h.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Isometry3::identity();
    };
    let v = v_t.transpose();
    let d = (v * u.transpose()).determinant().signum();
    let correction = nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d));
    let r = Rotation3::from_matrix_unchecked(v * correction * u.transpose());
    let t = my - r * mx;
    Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_best_fit_transform_recovers_a_rigid_motion() {
        let truth = Isometry3::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.3, -0.5, 1.1));
        let x: Vec<Vector3<f64>> = (0..7)
            .map(|k| {
                let a = k as f64;
                Vector3::new(a.sin(), (1.7 * a).cos(), 0.3 * a)
            })
            .collect();
        let y: Vec<Vector3<f64>> = x
            .iter()
            .map(|p| truth * nalgebra::Point3::from(*p))
            .map(|p| p.coords)
            .collect();
        let fit = best_fit_transform(&x, &y);
        assert!((fit.to_homogeneous() - truth.to_homogeneous()).amax() < 1e-12);
    }
}
