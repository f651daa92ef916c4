//! `microkin ctr …`: concentric-tube robots.

mod arcs;
mod calibrate;
mod design;
mod ik;
mod jacobian;
mod model;
mod shape;
mod stability;
mod workspace;

use clap::Subcommand;

use microkin_app::{Failure, Files};

pub(crate) use arcs::ArcsArgs;
pub(crate) use design::DesignArgs;
pub(crate) use ik::IkArgs;
pub(crate) use jacobian::JacobianArgs;
pub(crate) use shape::ShapeArgs;
pub(crate) use stability::StabilityArgs;
pub(crate) use workspace::WorkspaceArgs;

/// The `ctr` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum CtrCommand {
    /// Chain constant-curvature arcs (Webster & Jones): tip, arc end frames, backbone.
    Arcs(ArcsArgs),
    /// Shape of a concentric-tube robot: bending-only or torsionally compliant model.
    Shape(ShapeArgs),
    /// Snapping: the design test per overlapping pair, S at the given rotations, S-curve.
    Stability(StabilityArgs),
    /// Tip-pose Jacobian with respect to rotations, translations and precurvatures.
    Jacobian(JacobianArgs),
    /// Inverse kinematics: the actuation that puts the tip at a target (or along a path).
    Ik(IkArgs),
    /// Reachable workspace: sampled actuations, tip cloud, volume, optional clearance.
    Workspace(WorkspaceArgs),
    /// Calibrate the tube set from tracked tips and/or section curvatures: precurvatures,
    /// moduli, actuator offsets, tracker registration; identifiability and model choice.
    Calibrate(calibrate::CalibrateArgs),
    /// Tip errors of a robot file on tracked tips, through its measurement frame.
    Validate(calibrate::ValidateArgs),
    /// Choose actuations to measure that make the calibration well conditioned.
    PlanMeasurements(calibrate::PlanArgs),
    /// Design a robot for a task: stock, precurvatures and lengths that reach every
    /// target, snap-free, within strain, clear of obstacles.
    Design(DesignArgs),
}

/// Runs one `ctr` subcommand.
pub(crate) fn run(command: CtrCommand, files: &Files) -> Result<(), Failure> {
    match command {
        CtrCommand::Arcs(args) => arcs::run(&args, files),
        CtrCommand::Shape(args) => shape::run(&args, files),
        CtrCommand::Stability(args) => stability::run(&args, files),
        CtrCommand::Jacobian(args) => jacobian::run(&args, files),
        CtrCommand::Ik(args) => ik::run(&args, files),
        CtrCommand::Workspace(args) => workspace::run(&args, files),
        CtrCommand::Design(args) => design::run(&args, files),
        CtrCommand::Calibrate(args) => calibrate::run_calibrate(&args, files),
        CtrCommand::Validate(args) => calibrate::run_validate(&args, files),
        CtrCommand::PlanMeasurements(args) => calibrate::run_plan(&args, files),
    }
}

pub(crate) use shape::solve as solve_shape;
pub(crate) use stability::analyse as analyse_stability;
pub(crate) use workspace::demo as workspace_demo;
