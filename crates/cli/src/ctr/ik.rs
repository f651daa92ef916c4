//! `microkin ctr ik FILE.ron --target x,y,z [--direction dx,dy,dz] [--targets T.csv]`:
//! inverse kinematics of a concentric-tube robot ([`ctr_mechanics::InverseKinematics`]):
//! damped least squares within docs/formats.md's translation constraints, seeded restarts, started
//! from the file's actuation; with `--targets` every row of the CSV (columns x, y, z and
//! optionally dx, dy, dz) in order, each warm-started from the previous solution. A target
//! out of reach is not an error: the closest point found is reported with
//! `reached: false`. The actuation printed is the one to command: the robot file's
//! offsets subtracted from the true actuation the solver works on.
//!
//! `--obstacles M.obj` adds the constraint that the robot's outer surface (capsules along
//! the backbone) keeps at least `--min-clearance D` (m; default 0: no contact) from the
//! mesh at every accepted iterate and at the solution; the clearance is reported.

use std::path::PathBuf;

use clap::Args;
use ctr_mechanics::{IkOptions, IkTarget, ModelKind};

use crate::ctr::model::{LoadArgs, ModelArg};
use crate::printer::{self, OutputArgs, num};
use crate::scene::{self, SceneArgs};
use microkin_app::ctr::{
    RobotInput, commanded_solutions, follow, ik_options, parse_direction, parse_vector,
    read_optional_obstacles, read_targets, solve_one,
};
use microkin_app::load::CsvTable;
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};

/// Arguments of `ctr ik`.
#[derive(Debug, Args)]
pub(crate) struct IkArgs {
    /// RON file with `tubes`, `rotations` and `translations` (SI units); its actuation is
    /// the first start.
    pub(crate) file: PathBuf,
    /// Target tip position x,y,z (m, base frame).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "targets")]
    pub(crate) target: Option<String>,
    /// Target tip direction dx,dy,dz (the desired tip z axis; normalised).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "targets")]
    pub(crate) direction: Option<String>,
    /// Follow the targets of this CSV (columns x,y,z and optionally dx,dy,dz), row by row.
    #[arg(long, conflicts_with = "target")]
    pub(crate) targets: Option<PathBuf>,
    /// The mechanics model.
    #[arg(long, value_enum, default_value_t = ModelArg::Torsion)]
    pub(crate) model: ModelArg,
    /// Random starts tried after the file's actuation when it does not reach the target.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(0..=10_000))]
    pub(crate) restarts: u32,
    /// Seed of the random starts.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Obstacles: a Wavefront OBJ triangle mesh (m, base frame) the robot must keep clear of.
    #[arg(long)]
    pub(crate) obstacles: Option<PathBuf>,
    /// Minimum clearance between the robot's outer surface and the obstacles (m).
    #[arg(long, requires = "obstacles", allow_hyphen_values = true)]
    pub(crate) min_clearance: Option<f64>,
    /// Position tolerance for `reached` (m).
    #[arg(long, default_value_t = 1e-6, allow_hyphen_values = true)]
    pub(crate) tolerance: f64,
    /// The load of `--model loaded`.
    #[command(flatten)]
    pub(crate) load: LoadArgs,
    #[command(flatten)]
    pub(crate) scene: SceneArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// The solver's options of the arguments.
fn options(args: &IkArgs) -> Result<IkOptions, Failure> {
    ik_options(
        "--tolerance",
        args.tolerance,
        args.restarts as usize,
        args.seed,
    )
}

/// Stages `--gltf`/`--html`: the robot at each solution (written only if every target is
/// reached, as the command then succeeds).
fn stage_scene(
    args: &IkArgs,
    files: &Files,
    input: &RobotInput,
    model: &ModelKind,
    steps: &[(nalgebra::Point3<f64>, &ctr_mechanics::Actuation)],
) -> Result<(), Failure> {
    let mut outputs = Outputs::default();
    let title = format!("ctr ik: {}", input.name);
    args.scene.stage(&mut outputs, &title, || {
        scene::targets(&input.robot, model, steps)
    })?;
    outputs.commit(files)
}

/// Runs `ctr ik`.
pub(crate) fn run(args: &IkArgs, files: &Files) -> Result<(), Failure> {
    let options = options(args)?;
    args.scene.check()?;
    // Validate the targets before the (possibly long) solve.
    let single = match &args.target {
        Some(text) => Some(
            IkTarget {
                position: parse_vector("--target", text)?,
                direction: args
                    .direction
                    .as_deref()
                    .map(|d| parse_direction("--direction", d))
                    .transpose()?,
            }
            .checked()
            .map_err(|err| Failure::input(format!("--target: {err}")))?,
        ),
        None => None,
    };
    let path_targets = match &args.targets {
        Some(path) => Some(read_targets(&CsvTable::read(files, path, "targets")?)?),
        None => None,
    };
    let minimum = args.min_clearance.unwrap_or(0.0);
    if !minimum.is_finite() {
        return Err(Failure::input(format!(
            "--min-clearance: expected a finite length (m), got {minimum}"
        )));
    }
    let obstacles = read_optional_obstacles(files, args.obstacles.as_deref())?;
    let limit = obstacles.as_ref().map(|o| (o, minimum));
    let input = RobotInput::read(files, &args.file)?;
    let model = input.checked(args.load.model(args.model)?)?;
    if let Some(targets) = path_targets {
        let report = follow(&input, &model, options, &targets, limit)?;
        let steps: Vec<_> = report
            .results
            .iter()
            .map(|r| (r.target.position.into(), &r.solution.actuation))
            .collect();
        stage_scene(args, files, &input, &model, &steps)?;
        let mut report = report;
        commanded_solutions(&input.offsets, &mut report.results);
        printer::print_stdout(&report, args.output.json)?;
        let missed: Vec<String> = report.missed_rows().iter().map(usize::to_string).collect();
        if missed.is_empty() {
            return Ok(());
        }
        return Err(Failure::numerical(format!(
            "ctr ik: {} of {} targets not reached (rows {}); the closest points found are \
             reported: try more --restarts, a larger --tolerance, or targets inside the workspace",
            missed.len(),
            report.results.len(),
            missed.join(", ")
        )));
    }
    let Some(target) = single else {
        return Err(Failure::input(
            "--target: expected x,y,z (or --targets T.csv)",
        ));
    };
    let report = solve_one(&input, &model, options, &target, limit)?;
    let solved = &report.solution;
    let steps = [(solved.target.position.into(), &solved.solution.actuation)];
    stage_scene(args, files, &input, &model, &steps)?;
    let mut report = report;
    commanded_solutions(&input.offsets, [&mut report.solution]);
    printer::print_stdout(&report, args.output.json)?;
    let s = &report.solution.solution;
    if s.reached {
        return Ok(());
    }
    Err(Failure::numerical(format!(
        "ctr ik: target not reached: the closest point found is {} m away (tolerance {} m{}); \
         try more --restarts or another --seed, or a target inside the workspace \
         (`ctr workspace`)",
        num(s.residual, 3),
        num(options.tolerance, 3),
        s.direction_error.map_or_else(String::new, |e| format!(
            ", direction error {} rad",
            num(e, 3)
        ))
    )))
}
