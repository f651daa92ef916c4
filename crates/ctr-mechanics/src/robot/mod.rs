//! A robot (tubes listed outermost first), its actuation, and the configuration file that
//! holds both.
//!
//! Arc length s = 0 is the front plate. Tube i's base sits at s = β_i ≤ 0 (its
//! translation), so it spans [β_i, β_i + L_i]; it is rotated by α_i at its base. An inner
//! tube's base is never in front of its outer tube's base (β_{i+1} ≤ β_i) and its tip is
//! never behind the outer tube's tip (β_{i+1} + L_{i+1} ≥ β_i + L_i), both up to
//! [`MERGE_TOLERANCE`] so that coincident tips computed in floating point are accepted.

mod backbone;
pub(crate) mod breakpoints;
pub(crate) mod coefficients;
mod offsets;
mod sections;
mod translation_box;
mod tube;

pub use backbone::BackbonePoint;
pub use offsets::{MeasurementFrame, Offsets};
pub use sections::{MAX_SECTIONS, MERGE_TOLERANCE, Section, Sections, TubeSet};
pub use translation_box::TranslationBox;
pub(crate) use tube::within;
pub use tube::{
    MAX_CURVATURE, MAX_DENSITY, MAX_DIAMETER, MAX_LENGTH, MAX_MODULUS, MIN_DIAMETER, MIN_MODULUS,
    Tube,
};

use serde::{Deserialize, Serialize};

use crate::{MAX_TUBES, MechanicsError};

/// A validated set of nested tubes, outermost first (at most [`MAX_TUBES`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    tubes: Vec<Tube>,
}

impl Robot {
    /// Validates the tubes (each field, and that each fits in its outer neighbour's bore).
    pub fn new(tubes: Vec<Tube>) -> Result<Self, MechanicsError> {
        if tubes.is_empty() {
            return Err(MechanicsError::NoTubes);
        }
        if tubes.len() > MAX_TUBES {
            return Err(MechanicsError::TooManyTubes {
                count: tubes.len(),
                max: MAX_TUBES,
            });
        }
        for (index, tube) in tubes.iter().enumerate() {
            tube.validate(index)?;
        }
        for (inner, pair) in tubes.windows(2).enumerate() {
            if pair[1].outer_diameter > pair[0].inner_diameter {
                return Err(MechanicsError::TubeDoesNotFit {
                    inner: inner + 1,
                    outer_diameter: pair[1].outer_diameter,
                    bore: pair[0].inner_diameter,
                });
            }
        }
        Ok(Self { tubes })
    }

    /// The tubes, outermost first.
    pub fn tubes(&self) -> &[Tube] {
        &self.tubes
    }

    /// Number of tubes.
    pub fn len(&self) -> usize {
        self.tubes.len()
    }

    /// Always false: a robot has at least one tube.
    pub fn is_empty(&self) -> bool {
        self.tubes.is_empty()
    }

    /// The actuation of these rotations and translations, checked against this robot
    /// (as [`Robot::check`]).
    pub fn actuation(
        &self,
        rotations: &[f64],
        translations: &[f64],
    ) -> Result<Actuation, MechanicsError> {
        self.check_counts(rotations, translations)?;
        let actuation = Actuation::new(rotations, translations)?;
        self.check(&actuation)?;
        Ok(actuation)
    }

    /// One rotation and one translation per tube.
    fn check_counts(&self, rotations: &[f64], translations: &[f64]) -> Result<(), MechanicsError> {
        let n = self.tubes.len();
        for (field, values) in [("rotations", rotations), ("translations", translations)] {
            if values.len() != n {
                return Err(MechanicsError::CountMismatch {
                    field,
                    expected: n,
                    found: values.len(),
                });
            }
        }
        Ok(())
    }

    /// Checks an actuation against this robot: one finite rotation and one translation
    /// β_i ≤ 0 per tube, bases and tips in order.
    pub fn check(&self, actuation: &Actuation) -> Result<(), MechanicsError> {
        self.check_counts(actuation.rotations(), actuation.translations())?;
        let n = self.tubes.len();
        for (index, &value) in actuation.rotations().iter().enumerate() {
            if !value.is_finite() {
                return Err(MechanicsError::InvalidActuation {
                    field: "rotations",
                    index,
                    value,
                    expected: "a finite angle (rad)",
                });
            }
        }
        for (index, &value) in actuation.translations().iter().enumerate() {
            if !(value.is_finite() && value <= 0.0) {
                return Err(MechanicsError::InvalidActuation {
                    field: "translations",
                    index,
                    value,
                    expected: "a finite base position β ≤ 0 (m; the base is behind the front plate)",
                });
            }
        }
        for inner in 1..n {
            let (b_in, b_out) = (
                actuation.translations()[inner],
                actuation.translations()[inner - 1],
            );
            if b_in > b_out + MERGE_TOLERANCE {
                return Err(MechanicsError::BaseInFront {
                    inner,
                    inner_base: b_in,
                    outer_base: b_out,
                });
            }
            let tip_in = b_in + self.tubes[inner].length();
            let tip_out = b_out + self.tubes[inner - 1].length();
            if tip_in < tip_out - MERGE_TOLERANCE {
                return Err(MechanicsError::TipBehind {
                    inner,
                    inner_tip: tip_in,
                    outer_tip: tip_out,
                });
            }
        }
        Ok(())
    }
}

/// Base rotations α_i (rad) and translations β_i (m, ≤ 0), one per tube, held inline (at
/// most [`MAX_TUBES`] tubes): building, copying or changing an actuation never allocates,
/// so a workspace sample or an inverse-kinematics iterate costs no heap traffic.
///
/// ```
/// use ctr_mechanics::Actuation;
/// let mut actuation = Actuation::new(&[0.0, 1.5], &[-0.02, -0.03]).unwrap();
/// actuation.rotations_mut()[1] += 0.1;
/// assert_eq!(actuation.rotations(), &[0.0, 1.6]);
/// assert_eq!(actuation.len(), 2);
/// assert!(Actuation::new(&[0.0], &[-0.02, -0.03]).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    len: usize,
    rotations: [f64; MAX_TUBES],
    translations: [f64; MAX_TUBES],
}

impl Actuation {
    /// One rotation α_i (rad) and one translation β_i (m) per tube. Errors: more than
    /// [`MAX_TUBES`] values, or not as many translations as rotations (the values
    /// themselves are checked against a robot by [`Robot::check`]).
    pub fn new(rotations: &[f64], translations: &[f64]) -> Result<Self, MechanicsError> {
        if rotations.len() > MAX_TUBES {
            return Err(MechanicsError::TooManyTubes {
                count: rotations.len(),
                max: MAX_TUBES,
            });
        }
        if translations.len() != rotations.len() {
            return Err(MechanicsError::CountMismatch {
                field: "translations",
                expected: rotations.len(),
                found: translations.len(),
            });
        }
        let mut actuation = Self::zeros(rotations.len());
        actuation.rotations_mut().copy_from_slice(rotations);
        actuation.translations_mut().copy_from_slice(translations);
        Ok(actuation)
    }

    /// Every rotation and translation 0 for `tubes` tubes (at most [`MAX_TUBES`]).
    pub(crate) fn zeros(tubes: usize) -> Self {
        Self {
            len: tubes.min(MAX_TUBES),
            rotations: [0.0; MAX_TUBES],
            translations: [0.0; MAX_TUBES],
        }
    }

    /// The rotations α_i (rad); at 0 a tube bends toward +x.
    pub fn rotations(&self) -> &[f64] {
        &self.rotations[..self.len]
    }

    /// The translations β_i ≤ 0 (m): tube i's base sits at s = β_i.
    pub fn translations(&self) -> &[f64] {
        &self.translations[..self.len]
    }

    /// The rotations, to change in place.
    pub fn rotations_mut(&mut self) -> &mut [f64] {
        &mut self.rotations[..self.len]
    }

    /// The translations, to change in place.
    pub fn translations_mut(&mut self) -> &mut [f64] {
        &mut self.translations[..self.len]
    }

    /// Number of tubes actuated.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no tube is actuated.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// A configuration file: the tubes and one commanded actuation at top level (docs/formats.md's
/// CTR format), with optional actuator offsets and tracker registration ([`Offsets`],
/// [`MeasurementFrame`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Configuration {
    /// The tubes, outermost first.
    pub tubes: Vec<Tube>,
    /// Commanded base rotations α_i (rad).
    pub rotations: Vec<f64>,
    /// Commanded base translations β_i (m; with the offsets, ≤ 0).
    pub translations: Vec<f64>,
    /// δα_i added to every commanded rotation (rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_offsets: Option<Vec<f64>>,
    /// δβ_i added to every commanded translation (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub translation_offsets: Option<Vec<f64>>,
    /// The robot base in a tracker's frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measurement_frame: Option<MeasurementFrame>,
}

impl Configuration {
    /// Validates the file's contents into a robot and an actuation.
    ///
    /// ```
    /// use ctr_mechanics::{Configuration, Tube};
    /// let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
    ///     poisson_ratio: 0.3, straight_length: 0.1, curved_length: 0.05, curvature: 10.0,
    ///     density: None };
    /// let config = Configuration { tubes: vec![tube], rotations: vec![0.0],
    ///     translations: vec![0.1], ..Configuration::default() };
    /// let err = config.validate().unwrap_err();
    /// assert!(err.to_string().starts_with("translations[0]"));
    /// ```
    ///
    /// The actuation returned is the true one: the commanded one plus the offsets.
    pub fn validate(&self) -> Result<(Robot, Actuation), MechanicsError> {
        let robot = Robot::new(self.tubes.clone())?;
        let offsets = self.offsets()?;
        let (rotations, translations) = offsets.apply(&self.rotations, &self.translations);
        let actuation = robot.actuation(&rotations, &translations)?;
        Ok((robot, actuation))
    }

    /// The file's actuator offsets (zero where absent).
    pub fn offsets(&self) -> Result<Offsets, MechanicsError> {
        Offsets::new(
            self.tubes.len(),
            self.rotation_offsets.as_deref(),
            self.translation_offsets.as_deref(),
        )
    }
}
