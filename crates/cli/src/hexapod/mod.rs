//! `microkin hexapod …`: Gough–Stewart hexapods. One file per subcommand; shared
//! loading (geometry RON both ways, pose options) lives in `input.rs`; the reports and
//! figures are `microkin_report::hexapod`'s.

mod calibrate;
mod check;
mod fk;
mod frame;
mod ik;
mod jacobian;
mod moves;
mod plan_poses;
mod reach;
mod statics;
mod validate;
mod workspace;

use clap::Subcommand;

use microkin_app::Failure;

pub(crate) use frame::{FrameArg, FrameArgs};
pub(crate) use moves::plan as plan_move;

/// The `hexapod` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum HexapodCommand {
    /// Inverse geometric model: leg readings and lengths of a pose, and the limits.
    Ik(ik::IkArgs),
    /// Direct geometric model: the pose of leg readings (Newton on SE(3)), or every
    /// assembly mode with --all.
    Fk(fk::FkArgs),
    /// The inverse Jacobian at a pose and its conditioning.
    Jacobian(jacobian::JacobianArgs),
    /// Constant-orientation workspace: volume, extent and single-axis limits.
    Workspace(workspace::WorkspaceArgs),
    /// Per-leg kinematic calibration from measured poses and leg readings.
    Calibrate(calibrate::CalibrateArgs),
    /// Residuals of a geometry on a measurement set (cross-validation).
    Validate(validate::ValidateArgs),
    /// Choose a calibration pose set maximising the observability index O1.
    PlanPoses(plan_poses::PlanPosesArgs),
    /// Whether a pose is valid, or every limit it violates (stroke, joints, travel,
    /// clearance).
    Check(check::CheckArgs),
    /// A straight move validated along its whole length; with --speed, a trapezoidal
    /// profile in time with leg readings and velocities.
    Move(moves::MoveArgs),
    /// The largest valid step along a direction.
    Reach(reach::ReachArgs),
    /// Actuator forces under a payload and wrench; stiffness, compliance and deflection.
    Statics(statics::StaticsArgs),
}

/// Runs one `hexapod` subcommand.
pub(crate) fn run(command: HexapodCommand) -> Result<(), Failure> {
    match command {
        HexapodCommand::Ik(args) => ik::run(&args),
        HexapodCommand::Fk(args) => fk::run(&args),
        HexapodCommand::Jacobian(args) => jacobian::run(&args),
        HexapodCommand::Workspace(args) => workspace::run(&args),
        HexapodCommand::Calibrate(args) => calibrate::run(&args),
        HexapodCommand::Validate(args) => validate::run(&args),
        HexapodCommand::PlanPoses(args) => plan_poses::run(&args),
        HexapodCommand::Check(args) => check::run(&args),
        HexapodCommand::Move(args) => moves::run(&args),
        HexapodCommand::Reach(args) => reach::run(&args),
        HexapodCommand::Statics(args) => statics::run(&args),
    }
}
