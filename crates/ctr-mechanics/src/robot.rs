//! A robot (tubes listed outermost first), its actuation, and the configuration file that
//! holds both.
//!
//! Arc length s = 0 is the front plate. Tube i's base sits at s = β_i ≤ 0 (its
//! translation), so it spans [β_i, β_i + L_i]; it is rotated by α_i at its base. An inner
//! tube's base is never in front of its outer tube's base (β_{i+1} ≤ β_i) and its tip is
//! never behind the outer tube's tip (β_{i+1} + L_{i+1} ≥ β_i + L_i), both up to
//! [`MERGE_TOLERANCE`] so that coincident tips computed in floating point are accepted.

use serde::{Deserialize, Serialize};

use crate::{MAX_TUBES, MERGE_TOLERANCE, MechanicsError, Tube};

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

    /// Checks an actuation against this robot: one finite rotation and one translation
    /// β_i ≤ 0 per tube, bases and tips in order.
    pub fn check(&self, actuation: &Actuation) -> Result<(), MechanicsError> {
        let n = self.tubes.len();
        for (field, values) in [
            ("rotations", &actuation.rotations),
            ("translations", &actuation.translations),
        ] {
            if values.len() != n {
                return Err(MechanicsError::CountMismatch {
                    field,
                    expected: n,
                    found: values.len(),
                });
            }
        }
        for (index, &value) in actuation.rotations.iter().enumerate() {
            if !value.is_finite() {
                return Err(MechanicsError::InvalidActuation {
                    field: "rotations",
                    index,
                    value,
                    expected: "a finite angle (rad)",
                });
            }
        }
        for (index, &value) in actuation.translations.iter().enumerate() {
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
                actuation.translations[inner],
                actuation.translations[inner - 1],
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

/// Base rotations α_i (rad) and translations β_i (m, ≤ 0), one per tube.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Actuation {
    /// Rotation α_i of each tube's base (rad); at 0 the tube bends toward +x.
    pub rotations: Vec<f64>,
    /// Position β_i ≤ 0 of each tube's base along s (m).
    pub translations: Vec<f64>,
}

/// A configuration file: the tubes and one actuation at top level (SPEC.md's CTR format).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Configuration {
    /// The tubes, outermost first.
    pub tubes: Vec<Tube>,
    /// Base rotations α_i (rad).
    pub rotations: Vec<f64>,
    /// Base translations β_i ≤ 0 (m).
    pub translations: Vec<f64>,
}

impl Configuration {
    /// Validates the file's contents into a robot and an actuation.
    ///
    /// ```
    /// use ctr_mechanics::{Configuration, Tube};
    /// let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
    ///     poisson_ratio: 0.3, straight_length: 0.1, curved_length: 0.05, curvature: 10.0,
    ///     density: None };
    /// let config = Configuration { tubes: vec![tube], rotations: vec![0.0], translations: vec![0.1] };
    /// let err = config.validate().unwrap_err();
    /// assert!(err.to_string().starts_with("translations[0]"));
    /// ```
    pub fn validate(&self) -> Result<(Robot, Actuation), MechanicsError> {
        let robot = Robot::new(self.tubes.clone())?;
        let actuation = Actuation {
            rotations: self.rotations.clone(),
            translations: self.translations.clone(),
        };
        robot.check(&actuation)?;
        Ok((robot, actuation))
    }
}
