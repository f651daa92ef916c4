//! The JSON form of a design's verified result (docs/formats.md, `ctr design`): each
//! [`TargetResult`] and the [`Margins`] serialize with the keys of docs/formats.md, the [`SnapMethod`] as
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
use serde::{Serialize, Serializer};

use crate::Configuration;
use crate::design::{DesignReport, SnapMethod, TargetResult};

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

/// `target`, `reached`, `error`, `tolerance`, `direction_error` (when a direction is asked
/// for), `rotations`, `translations`, `tip`, `clearance` and `stability` (null when absent).
#[derive(Serialize)]
#[serde(rename = "TargetResult")]
struct TargetResultJson<'a> {
    target: [f64; 3],
    reached: bool,
    error: f64,
    tolerance: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    direction_error: Option<f64>,
    rotations: &'a [f64],
    translations: &'a [f64],
    tip: Frame,
    clearance: Option<f64>,
    stability: Option<f64>,
}

/// Through the borrowing view `TargetResultJson`, whose derive spells the keys: serde's
/// `into` would clone the backbone.
impl Serialize for TargetResult {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        TargetResultJson {
            target: self.target.position.into(),
            reached: self.reached,
            error: self.error,
            tolerance: self.target.tolerance,
            direction_error: self.direction_error,
            rotations: self.actuation.rotations(),
            translations: self.actuation.translations(),
            tip: Frame(self.tip),
            clearance: self.clearance,
            stability: self.stability,
        }
        .serialize(serializer)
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
            ..Configuration::default()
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
    fn a_snap_method_serializes_as_its_name() {
        for method in [
            SnapMethod::Uncoupled,
            SnapMethod::PairTest,
            SnapMethod::Certificate,
            SnapMethod::Sweep,
        ] {
            assert_eq!(ron::to_string(&method).unwrap(), method.name());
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
        // An optional key is serde's `Option`: in RON `Some(…)`, in JSON the bare number.
        assert!(with.contains("tolerance:0.0001,direction_error:Some(0.25),rotations:"));
    }
}
