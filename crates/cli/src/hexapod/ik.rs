//! `microkin hexapod ik GEOM.ron --pose … | --poses P.csv`: the inverse geometric model
//! q_i = ‖R·B_i + t − A_i‖ − L_i with the stroke and joint-angle limits.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{PoseArgs, load_geometry};
use crate::hexapod::report::LegsReport;
use crate::printer::{self, Report, Table, num};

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

impl Report for LegsReport {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["leg", "q", "ρ", "base angle (°)", "platform angle (°)"]);
        for i in 0..6 {
            table.row(vec![
                (i + 1).to_string(),
                num(self.legs[i], 9),
                num(self.lengths[i], 9),
                num(self.base_joint_angles[i], 4),
                num(self.platform_joint_angles[i], 4),
            ]);
        }
        table.render(out);
        out.push_str(&format!("\n{}\n", self.limits_text()));
    }
}

/// What `hexapod ik --poses` prints.
#[derive(Debug, Serialize)]
struct BatchReport {
    results: Vec<LegsReport>,
}

impl Report for BatchReport {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&["pose", "q1", "q2", "q3", "q4", "q5", "q6", "limits"]);
        for r in &self.results {
            let mut row = vec![r.pose.unwrap_or(0).to_string()];
            row.extend(r.legs.iter().map(|q| num(*q, 8)));
            row.push(r.limits_text());
            table.row(row);
        }
        table.render(out);
    }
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
            printer::print_stdout(&BatchReport { results }, args.output.json)
        }
    }
}
