//! `microkin hexapod statics GEOM.ron --pose … [--frame base|user] [--payload m,cx,cy,cz]
//! [--gravity gx,gy,gz] [--wrench fx,fy,fz,mx,my,mz]`: the actuator forces f = J⁻ᵀ·w that
//! carry the load at the pivot and whether they are within `force_limit`; with
//! `leg_stiffness`, the stiffness K = Jᵀ·diag(k)·J at the pivot, the compliance K⁻¹ and the
//! deflection under the load (`hexapod_model::Geometry::statics`).

use std::path::PathBuf;

use clap::Args;
use microkin_report::hexapod::StaticsReport;

use crate::hexapod::frame::FrameArgs;
use crate::printer::{self, OutputArgs};
use microkin_app::Failure;
use microkin_app::hexapod::{load_geometry, model_failure, parse_load};

/// Arguments of `hexapod statics`.
#[derive(Debug, Args)]
pub(crate) struct StaticsArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    /// Pose tx,ty,tz,rx,ry,rz in the --frame.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) pose: String,
    #[command(flatten)]
    pub(crate) frame: FrameArgs,
    /// Payload mass and centre of mass in the object frame: m,cx,cy,cz.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) payload: Option<String>,
    /// Gravity in the base frame (default 0,0,-9.81: forces in newtons for kg).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) gravity: Option<String>,
    /// External wrench at the pivot fx,fy,fz,mx,my,mz in the --frame's axes.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) wrench: Option<String>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `hexapod statics`.
pub(crate) fn run(args: &StaticsArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let platform = args.frame.platform_pose(&geometry, "--pose", &args.pose)?;
    let load = parse_load(
        args.payload.as_deref(),
        args.gravity.as_deref(),
        args.wrench.as_deref(),
    )?;
    let s = geometry
        .statics(args.frame.get(), &platform, &load)
        .map_err(|err| model_failure(&err))?;
    let report = StaticsReport::new(&s, geometry.force_limit(), args.frame.get());
    printer::print_stdout(&report, args.output.json)
}
