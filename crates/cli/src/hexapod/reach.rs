//! `microkin hexapod reach GEOM.ron --pose … --direction dx,dy,dz,drx,dry,drz
//! [--frame base|user] [--leg-diameter D]`: the largest valid step along a direction
//! (PI's `TRA?`): the pivot translated by s·(dx, dy, dz) and the object turned by
//! s·(drx, dry, drz) (a rotation vector in degrees) about it, in the frame's axes, with
//! the whole path validated (`hexapod_model::Geometry::reach`).

use std::path::PathBuf;

use clap::Args;
use microkin_report::hexapod::ReachReport;

use crate::hexapod::frame::FrameArgs;
use crate::printer::{self, OutputArgs};
use microkin_app::Failure;
use microkin_app::hexapod::{leg_diameter, load_geometry, model_failure, parse_six};

/// Arguments of `hexapod reach`.
#[derive(Debug, Args)]
pub(crate) struct ReachArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    /// Start pose tx,ty,tz,rx,ry,rz in the --frame.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) pose: String,
    /// Direction dx,dy,dz,drx,dry,drz: the pivot's translation and a rotation vector
    /// about it (degrees), in the --frame's axes.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) direction: String,
    #[command(flatten)]
    pub(crate) frame: FrameArgs,
    /// Leg diameter for the clearance check (default: the geometry's `leg_diameter`).
    #[arg(long)]
    pub(crate) leg_diameter: Option<f64>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `hexapod reach`.
pub(crate) fn run(args: &ReachArgs) -> Result<(), Failure> {
    let mut geometry = load_geometry(&args.geometry)?;
    let d = leg_diameter(&geometry, args.leg_diameter)?;
    geometry = geometry
        .with_leg_diameter(d)
        .map_err(|err| model_failure(&err))?;
    let start = args.frame.platform_pose(&geometry, "--pose", &args.pose)?;
    let direction = parse_six("--direction", &args.direction)?;
    if let Some(v) = direction
        .iter()
        .find(|v| v.abs() > hexapod_model::MAX_MAGNITUDE)
    {
        return Err(Failure::input(format!(
            "--direction: {v} is beyond 1e100; give a direction of moderate size"
        )));
    }
    let frame_pose = geometry.frame_pose(args.frame.get(), &start);
    let reach = geometry
        .reach(args.frame.get(), &frame_pose, &direction)
        .map_err(|err| model_failure(&err))?;
    let pose = args.frame.coordinates(&geometry, &reach.pose);
    let report = ReachReport::new(&reach, pose, args.frame.get());
    printer::print_stdout(&report, args.output.json)
}
