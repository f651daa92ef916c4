//! `microkin hexapod ik GEOM.ron --pose … | --poses P.csv`: the inverse geometric model
//! q_i = ‖R·B_i + t − A_i‖ − L_i with the stroke and joint-angle limits.

use std::path::PathBuf;

use clap::Args;
use microkin_report::hexapod::{IkBatchReport, LegsReport};

use crate::hexapod::frame::PoseArgs;
use crate::printer::{self, OutputArgs};
use microkin_app::Failure;
use microkin_app::hexapod::load_geometry;

/// Arguments of `hexapod ik`.
#[derive(Debug, Args)]
pub(crate) struct IkArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    #[command(flatten)]
    pub(crate) input: PoseArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `hexapod ik`.
pub(crate) fn run(args: &IkArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let mut results: Vec<LegsReport> = args
        .input
        .platforms(&geometry)?
        .iter()
        .map(|(platform, row)| LegsReport::new(&geometry.inverse(platform), *row))
        .collect();
    match results.pop() {
        Some(report) if args.input.poses.is_none() => {
            printer::print_stdout(&report, args.output.json)
        }
        last => {
            results.extend(last);
            printer::print_stdout(&IkBatchReport { results }, args.output.json)
        }
    }
}
