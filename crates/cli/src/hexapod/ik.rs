//! `microkin hexapod ik GEOM.ron --pose … | --poses P.csv`: the inverse geometric model
//! q_i = ‖R·B_i + t − A_i‖ − L_i with the stroke and joint-angle limits.

use std::path::PathBuf;

use clap::Args;
use microkin_report::hexapod::{IkBatchReport, LegsReport};

use crate::hexapod::frame::PoseArgs;
use crate::printer::{self, OutputArgs};
use crate::scene::HexapodSceneArgs;
use microkin_app::hexapod::load_geometry;
use microkin_app::{Failure, Files};

/// Arguments of `hexapod ik`.
#[derive(Debug, Args)]
pub(crate) struct IkArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    #[command(flatten)]
    pub(crate) input: PoseArgs,
    #[command(flatten)]
    pub(crate) scene: HexapodSceneArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `hexapod ik`.
pub(crate) fn run(args: &IkArgs, files: &Files) -> Result<(), Failure> {
    args.scene
        .single(args.input.poses.is_some().then_some("--poses"))?;
    let geometry = load_geometry(files, &args.geometry)?;
    let platforms = args.input.platforms(files, &geometry)?;
    if let Some((platform, _)) = platforms.first() {
        let title = format!("hexapod ik: {}", args.geometry.display());
        args.scene.write(files, &title, |unit| {
            let legs = geometry.inverse(platform);
            microkin_scene::pose_scene(&geometry, platform, &legs.violations, None, unit)
        })?;
    }
    let mut results: Vec<LegsReport> = platforms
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
