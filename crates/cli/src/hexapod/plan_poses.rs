//! `microkin hexapod plan-poses GEOM.ron --count N [--out P.csv]`: a calibration pose set
//! chosen by Fedorov exchange to maximise the observability index O1 (D-optimality) of the
//! stacked per-leg identification Jacobians at the nominal geometry (hexapod-calib), from
//! seeded random candidates around home that respect the geometry's limits (stroke, joint
//! angles).

use std::path::PathBuf;

use clap::Args;

use crate::printer::{self, OutputArgs};
use microkin_app::hexapod::{PlanRequest, load_geometry, plan_poses, poses_csv};
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};

/// Arguments of `hexapod plan-poses`.
#[derive(Debug, Args)]
pub(crate) struct PlanPosesArgs {
    /// Nominal hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    /// Number of poses to choose (≥ 7; 20–50 recommended).
    #[arg(long, value_parser = whole_number)]
    pub(crate) count: usize,
    /// Number of random feasible candidates to choose from (at most 100000).
    #[arg(long, default_value_t = 1000, value_parser = whole_number)]
    pub(crate) candidates: usize,
    /// Largest translation from home along x and y (length units; default 0.4 × the
    /// platform radius; z uses half of it).
    #[arg(long)]
    pub(crate) translation: Option<f64>,
    /// Largest rotation about x and y from home (degrees; z uses 1.5 ×).
    #[arg(long, default_value_t = 10.0)]
    pub(crate) rotation: f64,
    /// Seed of the candidate generator and of the random baseline.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Write the chosen poses as CSV (pose,tx,ty,tz,rx,ry,rz).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// A count given as a whole number, also in scientific notation (`1e4`).
fn whole_number(text: &str) -> Result<usize, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("expected a whole number, got `{text}`"))?;
    if v >= 0.0 && v.fract() == 0.0 && v <= 1e15 {
        Ok(v as usize)
    } else {
        Err(format!("expected a whole number ≥ 0, got `{text}`"))
    }
}

/// Runs `hexapod plan-poses`.
pub(crate) fn run(args: &PlanPosesArgs, files: &Files) -> Result<(), Failure> {
    let request = PlanRequest {
        count: args.count,
        candidates: args.candidates,
        translation: args.translation,
        rotation: args.rotation,
        seed: args.seed,
    };
    request.check_counts()?;
    let geometry = load_geometry(files, &args.geometry)?;
    let report = plan_poses(&geometry, &request)?;
    let mut outputs = Outputs::default();
    if let Some(path) = &args.out {
        outputs.add(path, poses_csv(&report.poses).into_bytes());
    }
    outputs.commit(files)?;
    printer::print_stdout(&report, args.output.json)
}
