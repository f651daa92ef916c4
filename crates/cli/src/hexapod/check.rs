//! `microkin hexapod check GEOM.ron --pose … | --poses P.csv [--frame base|user]
//! [--leg-diameter D]`: whether a pose is valid, or every limit it violates (stroke, joint
//! cones, travel from home, leg–leg clearance; `hexapod_model::Geometry::check`), like
//! PI's `VMO?` and SYMETRIE's `VALID_PTP`.

use std::path::PathBuf;

use clap::Args;
use hexapod_model::Geometry;
use nalgebra::Isometry3;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{PoseArgs, leg_diameter, load_geometry};
use crate::hexapod::report::{ViolationReport, limits_text, pose_text};
use crate::printer::{self, Report, Table};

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

/// One pose checked.
#[derive(Debug, Serialize)]
struct CheckOut {
    #[serde(skip_serializing_if = "Option::is_none")]
    pose_number: Option<usize>,
    valid: bool,
    violations: Vec<ViolationReport>,
    /// The platform pose in the base frame.
    platform_pose: [f64; 6],
}

impl CheckOut {
    fn new(
        geometry: &Geometry,
        platform: &Isometry3<f64>,
        d: Option<f64>,
        k: Option<usize>,
    ) -> Self {
        let violations = geometry.check_with(platform, d);
        Self {
            pose_number: k,
            valid: violations.is_empty(),
            violations: ViolationReport::list(&violations),
            platform_pose: hexapod_model::Pose::from_isometry(platform).to_array(),
        }
    }
}

impl Report for CheckOut {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{}\nplatform {}\n",
            if self.valid { "valid" } else { "INVALID" },
            pose_text(&self.platform_pose)
        ));
        for v in &self.violations {
            out.push_str(&format!("  {}\n", v.text()));
        }
    }
}

/// What `hexapod check --poses` prints.
#[derive(Debug, Serialize)]
struct BatchOut {
    valid: usize,
    results: Vec<CheckOut>,
}

impl Report for BatchOut {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["pose", "limits"]);
        for r in &self.results {
            table.row(vec![
                r.pose_number.unwrap_or(0).to_string(),
                limits_text(&r.violations),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\n{} of {} poses valid\n",
            self.valid,
            self.results.len()
        ));
    }
}

/// Runs `hexapod check`.
pub(crate) fn run(args: &CheckArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    let d = leg_diameter(&geometry, args.leg_diameter)?;
    let mut results: Vec<CheckOut> = args
        .input
        .platforms(&geometry)?
        .iter()
        .map(|(platform, row)| CheckOut::new(&geometry, platform, d, *row))
        .collect();
    match results.pop() {
        Some(report) if args.input.poses.is_none() => {
            printer::print_stdout(&report, args.output.json)
        }
        last => {
            results.extend(last);
            let valid = results.iter().filter(|r| r.valid).count();
            printer::print_stdout(&BatchOut { valid, results }, args.output.json)
        }
    }
}
