//! `microkin hexapod fk GEOM.ron --legs q1,…,q6 [--guess pose] [--all] | --legs-file Q.csv`:
//! the direct geometric model (Newton on SE(3) from the guess or home; `--all`: every
//! assembly mode by multistart damped Newton, see `hexapod_model::Geometry::assembly_modes`).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use hexapod_model::AssemblyOptions;
use microkin_report::hexapod::{AssemblyModesReport, FkBatchReport, FkReport};

use crate::hexapod::frame::FrameArgs;
use crate::printer::{self, OutputArgs};
use microkin_app::Failure;
use microkin_app::hexapod::{csv_rows, load_geometry, model_failure, parse_six};

/// Arguments of `hexapod fk`.
#[derive(Debug, Args)]
pub(crate) struct FkArgs {
    /// Hexapod geometry (RON).
    pub(crate) geometry: PathBuf,
    /// Leg readings q1,…,q6 (ρ_i = q_i + L_i).
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "legs_file",
        conflicts_with = "legs_file"
    )]
    pub(crate) legs: Option<String>,
    /// Starting pose tx,ty,tz,rx,ry,rz for Newton, in the --frame (default: the
    /// geometry's home).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "all")]
    pub(crate) guess: Option<String>,
    /// Find every real assembly mode.
    #[arg(long)]
    pub(crate) all: bool,
    /// CSV of leg readings with columns q1,…,q6, one pose per row (solved in parallel,
    /// each row warm-started from the previous one).
    #[arg(long, conflicts_with = "all")]
    pub(crate) legs_file: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) frame: FrameArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `hexapod fk`.
pub(crate) fn run(args: &FkArgs) -> Result<(), Failure> {
    let geometry = load_geometry(&args.geometry)?;
    if let Some(path) = &args.legs_file {
        let (table, rows) = csv_rows(path, &["q1", "q2", "q3", "q4", "q5", "q6"], "leg readings")?;
        for (k, q) in rows.iter().enumerate() {
            geometry.check_readings(q).map_err(|err| {
                Failure::input(format!("{}:{}: {err}", table.name(), table.line_of(k)))
            })?;
        }
        let solved = geometry.forward_batch(&rows, 64);
        let mut results = Vec::with_capacity(solved.len());
        for (k, s) in solved.into_iter().enumerate() {
            let s = s.map_err(|err| {
                Failure::numerical(format!("{}:{}: {err}", table.name(), table.line_of(k)))
            })?;
            let pose = args.frame.coordinates(&geometry, &s.pose);
            results.push(FkReport::new(&s, Some(k + 1), pose));
        }
        return printer::print_stdout(&FkBatchReport { results }, args.output.json);
    }
    let q = parse_six("--legs", args.legs.as_deref().unwrap_or_default())?;
    geometry
        .check_readings(&q)
        .map_err(|err| Failure::input(format!("--legs: {err}")))?;
    if args.all {
        let start = Instant::now();
        let modes = geometry.assembly_modes(&q, AssemblyOptions::default());
        let seconds = start.elapsed().as_secs_f64();
        if modes.is_empty() {
            return Err(Failure::numerical(
                "no assembly mode found for these leg readings: they are unreachable for this geometry \
                 (check the readings and the leg_offsets)",
            ));
        }
        let solutions: Vec<FkReport> = modes
            .iter()
            .map(|s| FkReport::new(s, None, args.frame.coordinates(&geometry, &s.pose)))
            .collect();
        let report = AssemblyModesReport {
            count: solutions.len(),
            solutions,
            seconds,
        };
        return printer::print_stdout(&report, args.output.json);
    }
    let guess = match &args.guess {
        Some(text) => args.frame.platform_pose(&geometry, "--guess", text)?,
        None => geometry.home().to_isometry(),
    };
    let solution = geometry
        .forward(&q, &guess)
        .map_err(|err| model_failure(&err))?;
    let pose = args.frame.coordinates(&geometry, &solution.pose);
    printer::print_stdout(&FkReport::new(&solution, None, pose), args.output.json)
}
