//! `microkin ctr stability FILE.ron`: the snapping design test of Gilbert, Hendrick &
//! Webster (TRO 2016) for every pair of tubes whose curved parts overlap, the stability
//! measure S of the equilibrium at the file's rotations, and for two tubes the S-curve
//! (`--sweep`, `--sweep-csv`): [`ctr_mechanics::analyse_stability`].

use std::path::PathBuf;

use clap::Args;
use ctr_mechanics::{Options, StabilityAnalysis, analyse_stability};
use microkin_report::ctr::StabilityReport;

use crate::printer::{self, OutputArgs};
use crate::scene::SceneArgs;
use microkin_app::ctr::RobotInput;
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};

/// Arguments of `ctr stability`.
#[derive(Debug, Args)]
pub(crate) struct StabilityArgs {
    /// RON file with `tubes`, `rotations` and `translations` (SI units).
    pub(crate) file: PathBuf,
    /// Plot the S-curve (relative tip angle against relative base rotation over a full
    /// turn) of a two-tube robot to this SVG file.
    #[arg(long)]
    pub(crate) sweep: Option<PathBuf>,
    /// Write the S-curve points to this CSV file (columns tip_angle, base_rotation, stability).
    #[arg(long)]
    pub(crate) sweep_csv: Option<PathBuf>,
    /// Approximate number of points along the S-curve (it holds at most 4 times as many:
    /// the base-rotation axis of a curve that winds through many turns is shrunk).
    #[arg(long, default_value_t = 360, value_parser = clap::value_parser!(u32).range(8..=100_000))]
    pub(crate) points: u32,
    #[command(flatten)]
    pub(crate) scene: SceneArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `ctr stability`.
pub(crate) fn run(args: &StabilityArgs, files: &Files) -> Result<(), Failure> {
    args.scene.check()?;
    let input = RobotInput::read(files, &args.file)?;
    let wants_sweep = args.sweep.is_some() || args.sweep_csv.is_some() || args.scene.wanted();
    let analysis = analyse(&input, wants_sweep.then_some(args.points as usize))?;
    let report = StabilityReport(&analysis);
    let mut outputs = Outputs::default();
    let title = format!("ctr stability: {}", input.name);
    // Each figure is drawn only when its file is asked for.
    if let Some(path) = &args.sweep
        && let Some(svg) = report.sweep_svg(&input.actuation, &title)
    {
        outputs.add(path, svg.into_bytes());
    }
    if let Some(path) = &args.sweep_csv
        && let Some(csv) = report.sweep_csv()
    {
        outputs.add(path, csv.into_bytes());
    }
    if let Some(curve) = &analysis.curve {
        args.scene.stage(&mut outputs, &title, || {
            let options = Options::default();
            microkin_scene::stability_scene(&input.robot, &input.actuation, curve, &options)
        })?;
    }
    outputs.commit(files)?;
    printer::print_stdout(&report, args.output.json)
}

/// The stability analysis of the file's robot and actuation, with an S-curve of about
/// `points` points.
pub(crate) fn analyse(
    input: &RobotInput,
    points: Option<usize>,
) -> Result<StabilityAnalysis, Failure> {
    analyse_stability(&input.robot, &input.actuation, &Options::default(), points)
        .map_err(|err| input.failure(&err))
}
