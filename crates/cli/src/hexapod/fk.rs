//! `microkin hexapod fk GEOM.ron --legs q1,…,q6 [--guess pose] [--all] | --legs-file Q.csv`:
//! the direct geometric model (Newton on SE(3) from the guess or home; `--all`: every
//! assembly mode by multistart damped Newton, see `hexapod_model::Geometry::assembly_modes`).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use hexapod_model::{AssemblyOptions, FkSolution, Geometry};
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::hexapod::input::{FrameArgs, csv_rows, load_geometry, model_failure, parse_six};
use crate::hexapod::report::pose_text;
use crate::printer::{self, Report, Table, num};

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

/// One pose found.
#[derive(Debug, Serialize)]
struct SolutionOut {
    #[serde(skip_serializing_if = "Option::is_none")]
    row: Option<usize>,
    pose: [f64; 6],
    iterations: usize,
    residual: f64,
}

impl SolutionOut {
    /// The solution with its pose in `frame` of `geometry`.
    fn new(s: &FkSolution, row: Option<usize>, geometry: &Geometry, frame: &FrameArgs) -> Self {
        Self {
            row,
            pose: frame.coordinates(geometry, &s.pose),
            iterations: s.iterations,
            residual: s.residual,
        }
    }
}

impl Report for SolutionOut {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "pose {}\n{} Newton iterations, largest leg residual {}\n",
            pose_text(&self.pose),
            self.iterations,
            num(self.residual, 3)
        ));
    }
}

/// What `hexapod fk --all` prints.
#[derive(Debug, Serialize)]
struct AllOut {
    solutions: Vec<SolutionOut>,
    count: usize,
    seconds: f64,
}

impl Report for AllOut {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} assembly modes (nearest to home first), found in {} s\n\n",
            self.count,
            num(self.seconds, 3)
        ));
        let mut table = Table::new(&[
            "mode", "tx", "ty", "tz", "rx (°)", "ry (°)", "rz (°)", "residual",
        ]);
        for (k, s) in self.solutions.iter().enumerate() {
            let mut row = vec![(k + 1).to_string()];
            row.extend(s.pose.iter().map(|v| num(*v, 7)));
            row.push(num(s.residual, 2));
            table.row(row);
        }
        table.render(out);
    }
}

/// What `hexapod fk --legs-file` prints.
#[derive(Debug, Serialize)]
struct BatchOut {
    results: Vec<SolutionOut>,
}

impl Report for BatchOut {
    fn human(&self, out: &mut String) {
        let mut table = Table::new(&[
            "pose", "tx", "ty", "tz", "rx (°)", "ry (°)", "rz (°)", "iter", "residual",
        ]);
        for s in &self.results {
            let mut row = vec![s.row.unwrap_or(0).to_string()];
            row.extend(s.pose.iter().map(|v| num(*v, 7)));
            row.push(s.iterations.to_string());
            row.push(num(s.residual, 2));
            table.row(row);
        }
        table.render(out);
    }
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
            results.push(SolutionOut::new(&s, Some(k + 1), &geometry, &args.frame));
        }
        return printer::print_stdout(&BatchOut { results }, args.output.json);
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
        let solutions: Vec<SolutionOut> = modes
            .iter()
            .map(|s| SolutionOut::new(s, None, &geometry, &args.frame))
            .collect();
        let report = AllOut {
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
    printer::print_stdout(
        &SolutionOut::new(&solution, None, &geometry, &args.frame),
        args.output.json,
    )
}
