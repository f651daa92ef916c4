//! `microkin ctr …`: concentric-tube robots.

mod arcs;
mod design;
mod ik;
mod jacobian;
mod model;
mod shape;
mod stability;
mod workspace;

use clap::Subcommand;

use microkin_app::Failure;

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
    /// Design a robot for a task: stock, precurvatures and lengths that reach every
    /// target, snap-free, within strain, clear of obstacles.
    Design(DesignArgs),
}

/// Runs one `ctr` subcommand.
pub(crate) fn run(command: CtrCommand) -> Result<(), Failure> {
    match command {
        CtrCommand::Arcs(args) => arcs::run(&args),
        CtrCommand::Shape(args) => shape::run(&args),
        CtrCommand::Stability(args) => stability::run(&args),
        CtrCommand::Jacobian(args) => jacobian::run(&args),
        CtrCommand::Ik(args) => ik::run(&args),
        CtrCommand::Workspace(args) => workspace::run(&args),
        CtrCommand::Design(args) => design::run(&args),
    }
}

pub(crate) use ik::{follow as ik_follow, solve_one as ik_solve};
pub(crate) use shape::solve as solve_shape;
pub(crate) use stability::analyse as analyse_stability;
pub(crate) use workspace::demo as workspace_demo;
