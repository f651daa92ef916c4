//! `microkin hexapod reach GEOM.ron --pose … --direction dx,dy,dz,drx,dry,drz
//! [--frame base|user] [--leg-diameter D]`: the largest valid step along a direction
//! (PI's `TRA?`): the pivot translated by s·(dx, dy, dz) and the object turned by
//! s·(drx, dry, drz) (a rotation vector in degrees) about it, in the frame's axes, with
//! the whole path validated (`hexapod_model::Geometry::reach`).

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{FrameArgs, leg_diameter, load_geometry, model_failure, parse_six};
use crate::hexapod::report::{ViolationReport, pose_text};
use crate::printer::{self, Report, num};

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

/// What `hexapod reach` prints.
#[derive(Debug, Serialize)]
struct ReachOut {
    /// The largest valid multiple of the direction.
    step: f64,
    /// The pose there, in the --frame.
    pose: [f64; 6],
    /// The first limit met just beyond (null: none within 4 machine sizes or 180°).
    limiting: Option<ViolationReport>,
    /// Every limit violated just beyond.
    limits: Vec<ViolationReport>,
    samples: usize,
    frame: &'static str,
}

impl Report for ReachOut {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "largest valid step {} × direction, to {} ({} frame, {} limit evaluations)\n",
            num(self.step, 9),
            pose_text(&self.pose),
            self.frame,
            self.samples
        ));
        match &self.limiting {
            None => out.push_str("no limit met within 4 machine sizes or 180°\n"),
            Some(_) => {
                out.push_str("limited by:\n");
                for v in &self.limits {
                    out.push_str(&format!("  {}\n", v.text()));
                }
            }
        }
    }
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
    let limits = ViolationReport::list(&reach.limiting);
    let report = ReachOut {
        step: reach.step,
        pose: args.frame.coordinates(&geometry, &reach.pose),
        limiting: reach.limiting.first().map(ViolationReport::new),
        limits,
        samples: reach.samples,
        frame: args.frame.get().name(),
    };
    printer::print_stdout(&report, args.output.json)
}
