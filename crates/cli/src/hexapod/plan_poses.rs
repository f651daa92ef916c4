//! `microkin hexapod plan-poses GEOM.ron --count N [--out P.csv]`: a calibration pose set
//! chosen by Fedorov exchange to maximise the observability index O1 (D-optimality) of the
//! stacked per-leg identification Jacobians at the nominal geometry (hexapod-calib), from
//! seeded random candidates around home that respect the geometry's limits (stroke, joint
//! angles).

use std::path::PathBuf;

use clap::Args;
use hexapod_calib::{CandidateBox, LEG_UNKNOWNS, MAX_CANDIDATES, candidate_poses, design_poses};
use hexapod_model::Pose;
use microkin_report::hexapod::PlanReport;

use crate::printer::{self, OutputArgs};
use microkin_app::Failure;
use microkin_app::hexapod::load_geometry;
use microkin_app::outputs::Outputs;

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
pub(crate) fn run(args: &PlanPosesArgs) -> Result<(), Failure> {
    if args.count < LEG_UNKNOWNS {
        return Err(Failure::input(format!(
            "--count: {} poses cannot identify the {LEG_UNKNOWNS} parameters of each leg \
             (offset, base joint, platform joint); give at least {LEG_UNKNOWNS}, 20–50 recommended",
            args.count
        )));
    }
    if args.candidates > MAX_CANDIDATES {
        return Err(Failure::input(format!(
            "--candidates: {} is more than the limit of {MAX_CANDIDATES}: every candidate keeps \
             six identification rows and each exchange sweep visits all of them, so the time \
             grows with the candidates (about 5–10 s at the limit on 2 cores); 1000–10000 are plenty",
            args.candidates
        )));
    }
    let geometry = load_geometry(&args.geometry)?;
    if args.candidates < args.count.max(7) {
        return Err(Failure::input(format!(
            "--candidates: {} is fewer than --count {}",
            args.candidates, args.count
        )));
    }
    let bounds = CandidateBox {
        translation: args
            .translation
            .unwrap_or(CandidateBox::around(&geometry).translation),
        rotation: args.rotation,
    };
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !(positive(bounds.translation) && positive(bounds.rotation)) {
        return Err(Failure::input(
            "--translation and --rotation: expected positive finite numbers".to_string(),
        ));
    }
    let found = candidate_poses(&geometry, &bounds, args.candidates, args.seed);
    let (candidates, attempts) = (found.poses, found.attempts);
    let design = design_poses(&geometry, &candidates, args.count, args.seed).map_err(|err| {
        Failure::numerical(format!(
            "{err} (found {} feasible poses in {attempts} random tries; try smaller \
                 --translation/--rotation)",
            candidates.len()
        ))
    })?;
    let poses: Vec<[f64; 6]> = design
        .selected
        .iter()
        .map(|&k| Pose::from_isometry(&candidates[k]).to_array())
        .collect();
    let mut outputs = Outputs::default();
    if let Some(path) = &args.out {
        let mut csv = String::from("pose,tx,ty,tz,rx,ry,rz\n");
        for (k, p) in poses.iter().enumerate() {
            let cells: Vec<String> = p.iter().map(|v| format!("{v:.6}")).collect();
            csv.push_str(&format!("{},{}\n", k + 1, cells.join(",")));
        }
        outputs.add(path, csv.into_bytes());
    }
    outputs.commit()?;
    let report = PlanReport::new(&design, poses, candidates.len());
    printer::print_stdout(&report, args.output.json)
}
