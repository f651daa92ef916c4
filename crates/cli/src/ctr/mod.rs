//! `microkin ctr …`: concentric-tube robots.

mod arcs;

use clap::Subcommand;

use crate::failure::Failure;

pub(crate) use arcs::ArcsArgs;

/// The `ctr` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum CtrCommand {
    /// Chain constant-curvature arcs (Webster & Jones): tip, arc end frames, backbone.
    Arcs(ArcsArgs),
}

/// Runs one `ctr` subcommand.
pub(crate) fn run(command: CtrCommand) -> Result<(), Failure> {
    match command {
        CtrCommand::Arcs(args) => arcs::run(&args),
    }
}

pub(crate) use arcs::{MeshFormat, arcs_from_ron, evaluate as evaluate_arcs, tube_mesh};
