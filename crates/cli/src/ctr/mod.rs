//! `microkin ctr …`: concentric-tube robots.

mod arcs;
mod ik;
mod jacobian;
mod load_args;
mod obstacles;
mod robot_file;
mod shape;
mod stability;
mod views;
mod workspace;

use clap::Subcommand;

use crate::failure::Failure;

pub(crate) use arcs::ArcsArgs;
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
    }
}

pub(crate) use arcs::{MeshFormat, arcs_from_ron, evaluate as evaluate_arcs, tube_mesh};
pub(crate) use ik::{follow as ik_follow, solve_one as ik_solve};
#[allow(unused_imports)] // for `ctr ik --obstacles`
pub(crate) use obstacles::{ClearanceReport, parse_obj, read_obstacles, report_clearance};
pub(crate) use robot_file::robot_from_ron;
pub(crate) use shape::{
    Model, bending_report, loaded_model, loaded_report, shape_svg, torsion_report,
    tubes_mesh as shape_mesh,
};
pub(crate) use stability::{evaluate as stability_report, sweep_svg};
pub(crate) use workspace::demo as workspace_demo;
