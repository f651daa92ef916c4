//! `microkin hexapod check GEOM.ron --pose … | --poses P.csv [--frame base|user]
//! [--leg-diameter D]`: whether a pose is valid, or every limit it violates (stroke, joint
//! cones, travel from home, leg–leg clearance; `hexapod_model::Geometry::check`), like
//! PI's `VMO?` and SYMETRIE's `VALID_PTP`.

use std::path::PathBuf;

use clap::Args;
use microkin_report::hexapod::{CheckBatchReport, CheckReport};

use crate::hexapod::frame::PoseArgs;
use crate::printer::{self, OutputArgs};
use microkin_app::Failure;
use microkin_app::hexapod::{leg_diameter, load_geometry};

/// Arguments of `hexapod check`.
#[derive(Debug, Args)]
pub(crate) struct CheckArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    #[command(flatten)]
    pub(crate) input: PoseArgs,
    /// Leg diameter for the clearance check (default: the geometry's `leg_diameter`).
    #[arg(long)]
    pub(crate) leg_diameter: Option<f64>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `hexapod check`.
pub(crate) fn run(args: &CheckArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let d = leg_diameter(&geometry, args.leg_diameter)?;
    let mut results: Vec<CheckReport> = args
        .input
        .platforms(&geometry)?
        .iter()
        .map(|(platform, row)| CheckReport::new(geometry.check_with(platform, d), platform, *row))
        .collect();
    match results.pop() {
        Some(report) if args.input.poses.is_none() => {
            printer::print_stdout(&report, args.output.json)
        }
        last => {
            results.extend(last);
            printer::print_stdout(&CheckBatchReport::new(results), args.output.json)
        }
    }
}
