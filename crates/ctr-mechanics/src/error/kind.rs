//! What kind of failure each [`MechanicsError`] is: bad input (with the configuration
//! field it is about) or a numerical failure of valid input.

use super::MechanicsError;

impl MechanicsError {
    /// The input field the error is about, as a path into the configuration file
    /// (`tubes[1].inner_diameter`, `translations[2]`, `tubes[0]`), or `None` for a
    /// numerical failure. The CLI maps it to the field's line and column.
    pub fn field_path(&self) -> Option<String> {
        match self {
            Self::NoTubes | Self::TooManyTubes { .. } => Some("tubes".to_owned()),
            Self::InvalidTube { index, field, .. } => Some(format!("tubes[{index}].{field}")),
            Self::TubeDoesNotFit { inner, .. } => Some(format!("tubes[{inner}].outer_diameter")),
            Self::CountMismatch { field, .. } => Some((*field).to_owned()),
            Self::InvalidActuation { field, index, .. } => Some(format!("{field}[{index}]")),
            Self::BaseInFront { inner, .. } | Self::TipBehind { inner, .. } => {
                Some(format!("translations[{inner}]"))
            }
            Self::MissingDensity { index } => Some(format!("tubes[{index}]")),
            _ => None,
        }
    }

    /// Whether the error is bad input (the robot, the actuation, a load, a target or an
    /// obstacle mesh is invalid: exit status 2 in the CLI) rather than a numerical failure
    /// of valid input (no convergence, no stable equilibrium, a bifurcation: exit 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Self::NoTubes
            | Self::TooManyTubes { .. }
            | Self::InvalidTube { .. }
            | Self::TubeDoesNotFit { .. }
            | Self::CountMismatch { .. }
            | Self::InvalidActuation { .. }
            | Self::BaseInFront { .. }
            | Self::TipBehind { .. }
            | Self::SweepNeedsTwoTubes { .. }
            | Self::EmptyObstacles { .. }
            | Self::InvalidVertex { .. }
            | Self::VertexIndexOutOfRange { .. }
            | Self::DegenerateTriangle { .. }
            | Self::Obj { .. }
            | Self::NoFeasibleTranslation { .. }
            | Self::InvalidTarget { .. }
            | Self::InvalidLoad { .. }
            | Self::MissingDensity { .. }
            | Self::InvalidVoxelSize { .. } => true,
            Self::Kinematics(err) => err.is_bad_input(),
            Self::IntegrationFailed { .. }
            | Self::NonFinite { .. }
            | Self::IterationLimit { .. }
            | Self::NotConverged { .. }
            | Self::NoStableEquilibrium { .. }
            | Self::SingularEquilibrium { .. }
            | Self::ClearanceBelowMinimum { .. }
            | Self::NoAdmissibleStart { .. }
            | Self::NoStableLoadedEquilibrium { .. }
            | Self::EmptyWorkspace { .. }
            | Self::LoadNotReached { .. } => false,
        }
    }
}
