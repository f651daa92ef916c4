//! The JSON form of a design's verified result (SPEC.md, `ctr design`): each
//! [`TargetResult`] and the [`Margins`] serialize with SPEC's keys, the [`SnapMethod`] as
//! its snake-case name, and [`DesignReport::configuration`] is the design as a robot file
//! (`tubes`, `rotations`, `translations`), actuated as for the first target. Units SI (m,
//! rad), base frame; a margin that does not apply is `null`.
//!
//! ```
//! use ctr_mechanics::design::{Margins, SnapMethod};
//! let margins = Margins { strain: Some(0.25), snap: 1.5, clearance: None, nesting: None };
//! let text = ron::to_string(&margins).unwrap(); // any serde format
//! assert_eq!(text, "(strain:Some(0.25),snap:1.5,clearance:None,nesting:None)");
//! assert_eq!(SnapMethod::PairTest.name(), "pair_test");
//! ```

use ctr_kinematics::Frame;
use serde::ser::{Serialize, SerializeStruct, Serializer};

use crate::Configuration;
use crate::design::{DesignReport, Margins, SnapMethod, TargetResult};

impl SnapMethod {
    /// Its name in JSON: `uncoupled`, `pair_test`, `certificate` or `sweep`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Uncoupled => "uncoupled",
            Self::PairTest => "pair_test",
            Self::Certificate => "certificate",
            Self::Sweep => "sweep",
        }
    }
}

impl Serialize for SnapMethod {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

/// `strain`, `snap`, `clearance`, `nesting` (null where a constraint does not apply).
impl Serialize for Margins {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("Margins", 4)?;
        s.serialize_field("strain", &self.strain)?;
        s.serialize_field("snap", &self.snap)?;
        s.serialize_field("clearance", &self.clearance)?;
        s.serialize_field("nesting", &self.nesting)?;
        s.end()
    }
}

/// `target`, `reached`, `error`, `tolerance`, `direction_error` (when a direction is asked
/// for), `rotations`, `translations`, `tip`, `clearance` and `stability` (null when absent).
impl Serialize for TargetResult {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("TargetResult", 10)?;
        let target: [f64; 3] = self.target.position.into();
        s.serialize_field("target", &target)?;
        s.serialize_field("reached", &self.reached)?;
        s.serialize_field("error", &self.error)?;
        s.serialize_field("tolerance", &self.target.tolerance)?;
        if let Some(error) = self.direction_error {
            s.serialize_field("direction_error", &error)?;
        }
        s.serialize_field("rotations", self.actuation.rotations())?;
        s.serialize_field("translations", self.actuation.translations())?;
        s.serialize_field("tip", &Frame(self.tip))?;
        s.serialize_field("clearance", &self.clearance)?;
        s.serialize_field("stability", &self.stability)?;
        s.end()
    }
}

impl DesignReport {
    /// The design as a robot file: its tubes, actuated as for the first target (all zero
    /// without targets).
    pub fn configuration(&self) -> Configuration {
        let first = self.targets.first().map(|t| t.actuation);
        let tubes = self.robot.tubes().to_vec();
        let n = tubes.len();
        Configuration {
            tubes,
            rotations: first.map_or(vec![0.0; n], |a| a.rotations().to_vec()),
            translations: first.map_or(vec![0.0; n], |a| a.translations().to_vec()),
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Vector3};

    use super::*;
    use crate::Actuation;
    use crate::design::DesignTarget;

    fn result(direction_error: Option<f64>) -> TargetResult {
        TargetResult {
            target: DesignTarget {
                position: Vector3::new(0.0, 0.01, 0.1),
                tolerance: 1e-4,
                direction: None,
                angle_tolerance: 0.1,
            },
            reached: true,
            error: 2e-5,
            direction_error,
            actuation: Actuation::new(&[0.5], &[-0.02]).unwrap(),
            tip: Isometry3::translation(0.0, 0.01, 0.1),
            clearance: None,
            stability: Some(3.0),
            backbone: Vec::new(),
        }
    }

    #[test]
    fn a_target_serializes_with_specs_keys_and_its_direction_error_only_when_asked_for() {
        let text = ron::to_string(&result(None)).unwrap();
        assert!(
            text.starts_with("(target:(0.0,0.01,0.1),reached:true,error:2e-5,tolerance:0.0001,")
        );
        assert!(text.contains("rotations:[0.5],translations:[-0.02],tip:("));
        assert!(text.ends_with("clearance:None,stability:Some(3.0))"));
        assert!(!text.contains("direction_error"));
        let with = ron::to_string(&result(Some(0.25))).unwrap();
        assert!(with.contains("tolerance:0.0001,direction_error:0.25,rotations:"));
    }
}
