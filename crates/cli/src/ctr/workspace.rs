//! `microkin ctr workspace FILE.ron --samples N`: the reachable tip workspace of a
//! concentric-tube robot. Actuations are drawn from a Sobol, Halton or seeded random
//! sequence over every rotation in [0, 2π) and every feasible translation (the unit-cube
//! map of `ctr_mechanics::ActuationSpace`), optionally holding the file's rotations or
//! translations; tips are computed in parallel with the bending-only or the torsion model
//! (unstable and failed torsion solves are excluded and counted). Reports the extent, the
//! volume by voxel count and, with `--obstacles`, each sample's clearance: a
//! [`ctr_mechanics::WorkspaceSampling`] turned into a [`ctr_mechanics::Workspace`] and
//! computed, the cloud written as a [`ctr_mechanics::CloudFormat`] with each sample's actuation
//! as commanded (the robot file's offsets subtracted).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use ctr_mechanics::{
    CloudFormat, MechanicsError, ModelKind, Obstacles, Sequence, WorkspaceSampling,
    WorkspaceSummary,
};
use microkin_report::ctr::{MAX_PLOTTED, WorkspaceReport, duration};

use crate::ctr::model::{LoadArgs, ModelArg};
use crate::printer::{self, OutputArgs};
use crate::progress::progress_bar;
use crate::scene::SceneArgs;
use microkin_app::ctr::{
    MAX_SAMPLES, RobotInput, check_cloud_size, check_estimate, check_resolution, commanded_cloud,
    parse_obstacles, read_optional_obstacles,
};
use microkin_app::load;
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};

/// The point sequence of the actuation samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Sampler {
    /// Sobol low-discrepancy sequence (Joe–Kuo direction numbers).
    Sobol,
    /// Halton low-discrepancy sequence (prime bases).
    Halton,
    /// Independent uniform samples from `--seed`.
    Random,
}

/// Arguments of `ctr workspace`.
#[derive(Debug, Args)]
pub(crate) struct WorkspaceArgs {
    /// RON file with `tubes`, `rotations` and `translations` (SI units); the actuation is
    /// used only where `--fixed-rotations`/`--fixed-translations` hold it.
    pub(crate) file: PathBuf,
    /// Number of actuation samples, 1 to 10 000 000.
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SAMPLES)))]
    pub(crate) samples: u32,
    /// The mechanics model (bending is about 1000× faster).
    #[arg(long, value_enum, default_value_t = ModelArg::Bending)]
    pub(crate) model: ModelArg,
    /// The sample sequence.
    #[arg(long, value_enum, default_value_t = Sampler::Sobol)]
    pub(crate) sampler: Sampler,
    /// Seed of `--sampler random`.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Voxel edge of the volume estimate (m); default: the cloud's longest side divided by
    /// ∛N/2 (8 to 100 voxels per side).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) resolution: Option<String>,
    /// Hold every tube's rotation at the file's value (sample translations only).
    #[arg(long)]
    pub(crate) fixed_rotations: bool,
    /// Hold every tube's translation at the file's value (sample rotations only).
    #[arg(long)]
    pub(crate) fixed_translations: bool,
    /// Write the tip cloud to this file: `.csv` (x,y,z,depth, the actuation, …) or `.ply`
    /// (ASCII, x y z depth).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Write the cloud in three views, coloured by insertion depth, to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Triangle mesh (OBJ, metres) to compute every sample's clearance to.
    #[arg(long)]
    pub(crate) obstacles: Option<PathBuf>,
    /// Backbone points per section for the clearance.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub(crate) clearance_samples: u32,
    /// Refuse a run estimated (from its first samples) to take longer than this (minutes).
    #[arg(long, default_value_t = 60.0, value_parser = positive_minutes)]
    pub(crate) max_minutes: f64,
    /// The load of `--model loaded`, the same for every sample.
    #[command(flatten)]
    pub(crate) load: LoadArgs,
    #[command(flatten)]
    pub(crate) scene: SceneArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// The cloud format of `--out PATH`, from its extension.
fn cloud_format(path: &Path) -> Result<CloudFormat, Failure> {
    CloudFormat::from_path(path).ok_or_else(|| {
        Failure::input(format!(
            "--out {}: expected a file ending in .csv or .ply",
            path.display()
        ))
    })
}

fn positive_minutes(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v > 0.0 => Ok(v),
        _ => Err(format!("expected a duration > 0 (minutes), got `{text}`")),
    }
}

fn parse_resolution(text: &str) -> Result<f64, Failure> {
    let value: f64 = load::number_list("--resolution", text, 1)?
        .first()
        .copied()
        .unwrap_or(0.0);
    check_resolution("--resolution", value)
}

/// How long a run may take, how large its voxels are and how many samples of the cloud
/// it keeps (all for `--out`, those plotted for `--svg`).
#[derive(Debug, Clone, Copy)]
struct Budget {
    samples: u64,
    resolution: Option<f64>,
    max_minutes: f64,
    keep: usize,
}

/// Runs the workspace of `input` with `model` sampled by `sampling`; refuses a run
/// estimated to exceed the budget's minutes. Returns the summary and its free coordinates.
fn compute(
    input: &RobotInput,
    model: &ModelKind,
    sampling: &WorkspaceSampling,
    budget: Budget,
    obstacles: Option<&Obstacles>,
) -> Result<(WorkspaceSummary, usize), Failure> {
    let workspace = sampling
        .workspace(&input.robot, &input.actuation, model, obstacles)
        .map_err(|err| input.failure(&err))?;
    let samples = budget.samples;
    let estimate = check_estimate(&workspace, samples, model, budget.max_minutes)?;
    if estimate > 10.0 {
        eprintln!(
            "ctr workspace: {samples} samples, about {} on this machine (estimated from its first samples)",
            duration(estimate)
        );
    }
    let bar = progress_bar(samples, "samples");
    let summary = workspace
        .compute_kept(samples, budget.resolution, budget.keep, &|| bar.inc(1))
        .map_err(|err| match err {
            MechanicsError::InvalidVoxelSize { .. } => {
                Failure::input(format!("--resolution: {err}"))
            }
            _ => input.failure(&err),
        })?;
    bar.finish_and_clear();
    Ok((summary, workspace.space().dimension()))
}

/// Runs `ctr workspace`.
pub(crate) fn run(args: &WorkspaceArgs, files: &Files) -> Result<(), Failure> {
    let input = RobotInput::read(files, &args.file)?;
    let format = args.out.as_deref().map(cloud_format).transpose()?;
    args.scene.check()?;
    let obstacles = read_optional_obstacles(files, args.obstacles.as_deref())?;
    let model = input.checked(args.load.model(args.model)?)?;
    let sampling = WorkspaceSampling {
        sequence: match args.sampler {
            Sampler::Sobol => Sequence::Sobol,
            Sampler::Halton => Sequence::Halton,
            Sampler::Random => Sequence::Random { seed: args.seed },
        },
        fixed_rotations: args.fixed_rotations,
        fixed_translations: args.fixed_translations,
        clearance_samples: args.clearance_samples as usize,
    };
    let budget = Budget {
        samples: u64::from(args.samples),
        resolution: args
            .resolution
            .as_deref()
            .map(parse_resolution)
            .transpose()?,
        max_minutes: args.max_minutes,
        keep: if args.out.is_some() {
            check_cloud_size(u64::from(args.samples), input.robot.len())?;
            usize::MAX
        } else if args.svg.is_some() {
            MAX_PLOTTED
        } else {
            0
        },
    };
    let (mut summary, dimension) = compute(&input, &model, &sampling, budget, obstacles.as_ref())?;
    // The cloud's actuations as the user commands them (the file's offsets subtracted).
    commanded_cloud(&input.offsets, &mut summary.cloud);
    let report = WorkspaceReport::new(sampling.sequence, &model, &summary, dimension);
    let mut outputs = Outputs::default();
    if let (Some(path), Some(format)) = (&args.out, format) {
        let (tubes, with_obstacles) = (input.robot.len(), obstacles.is_some());
        let bytes = format
            .encode(&summary.cloud, tubes, &model, with_obstacles)
            .map_err(|err| Failure::numerical(format!("cannot encode the cloud: {err}")))?;
        outputs.add(path, bytes);
    }
    if let Some(path) = &args.svg {
        let title = format!("ctr workspace: {}", input.name);
        outputs.add(path, report.cloud_svg(&title).into_bytes());
    }
    let title = format!("ctr workspace: {}", input.name);
    args.scene.stage(&mut outputs, &title, || {
        microkin_scene::ctr_workspace_scene(&summary, obstacles.as_ref())
    })?;
    outputs.commit(files)?;
    printer::print_stdout(&report, args.output.json)
}

/// What `demo` shows: the workspace of the robot in `robot` (file name, RON text) with
/// `samples` Sobol samples of the bending model, and the clearance to the obstacle mesh
/// `obstacles` (file name, OBJ text). Returns a summary line, the SVG and the PLY cloud.
pub(crate) fn demo(
    robot: (&str, &str),
    obstacles: (&str, &str),
    samples: u32,
) -> Result<(String, String, String), Failure> {
    let input = RobotInput::parse(robot.0, robot.1)?;
    let mesh = parse_obstacles(obstacles.0, obstacles.1)?;
    let sampling = WorkspaceSampling::default();
    let budget = Budget {
        samples: u64::from(samples),
        resolution: None,
        max_minutes: f64::INFINITY,
        keep: usize::MAX,
    };
    let model = ModelKind::Bending;
    let (summary, dimension) = compute(&input, &model, &sampling, budget, Some(&mesh))?;
    let report = WorkspaceReport::new(sampling.sequence, &model, &summary, dimension);
    let line = format!(
        "ctr workspace {}: {}",
        input.name,
        report.summary(obstacles.0)
    );
    let svg = report.cloud_svg(&format!("ctr workspace: {}", input.name));
    let ply = CloudFormat::Ply
        .encode(&summary.cloud, input.robot.len(), &model, true)
        .map_err(|err| Failure::numerical(format!("cannot encode the cloud: {err}")))?;
    Ok((line, svg, String::from_utf8_lossy(&ply).into_owned()))
}
