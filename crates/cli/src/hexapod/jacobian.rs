//! `microkin hexapod jacobian GEOM.ron --pose …`: the inverse Jacobian, rows
//! [u_iᵀ, ((R·B_i) × u_i)ᵀ] (ρ̇ = J·[v; ω], ω in the base frame), its condition number
//! with the rotation columns scaled by the platform radius, its determinant (unscaled)
//! and the smallest singular value (scaled). With `--frame user` the pose is the object
//! frame in the user frame and the Jacobian is with respect to the pivot's twist in user
//! axes (J·T·B, `hexapod_model::Geometry::frame_jacobian_report`).

use std::path::PathBuf;

use clap::Args;
use microkin_report::hexapod::InverseJacobian;

use crate::hexapod::frame::FrameArgs;
use crate::printer::{self, OutputArgs};
use microkin_app::Failure;
use microkin_app::hexapod::load_geometry;

/// Arguments of `hexapod jacobian`.
#[derive(Debug, Args)]
pub(crate) struct JacobianArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    /// Pose `tx,ty,tz,rx,ry,rz` (length units, degrees).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) pose: String,
    #[command(flatten)]
    pub(crate) frame: FrameArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `hexapod jacobian`.
pub(crate) fn run(args: &JacobianArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let pose = args.frame.platform_pose(&geometry, "--pose", &args.pose)?;
    let r = geometry.frame_jacobian_report(args.frame.get(), &pose);
    printer::print_stdout(&InverseJacobian::new(&r), args.output.json)
}
