//! `microkin ctr shape FILE.ron`: the bending-only, the torsionally compliant or the
//! externally loaded model of a concentric-tube robot (docs/formats.md; docs/models.md §2–3b) —
//! [`ctr_mechanics::solve_shape`] for the file's actuation, or a
//! [`ctr_mechanics::BatchSolver`] over every row of `--actuations A.csv`.

use std::path::PathBuf;

use clap::Args;
use ctr_kinematics::swept_triangles;
use ctr_mechanics::{Actuation, BatchSolver, ModelKind, Options, Sections, Shape, solve_shape};
use microkin_report::ctr::{BatchReport, ShapeReport};

use crate::ctr::model::{LoadArgs, ModelArg};
use crate::printer::{self, OutputArgs};
use crate::progress::progress_bar;
use crate::scene::SceneArgs;
use microkin_app::ctr::{RADIAL_SEGMENTS, check_mesh_size, encode, mesh_format};
use microkin_app::ctr::{RobotInput, read_optional_obstacles};
use microkin_app::load::CsvTable;
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};

/// Arguments of `ctr shape`.
#[derive(Debug, Args)]
pub(crate) struct ShapeArgs {
    /// RON file with `tubes`, `rotations` and `translations` (SI units).
    pub(crate) file: PathBuf,
    /// The mechanics model.
    #[arg(long, value_enum, default_value_t = ModelArg::Torsion)]
    pub(crate) model: ModelArg,
    /// Backbone points per section (the base point is added once).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) samples: u32,
    /// Write the backbone in three views, sections coloured by tube set, to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Write every tube's exposed extent, swept with its own diameters along the backbone,
    /// to this mesh file (`.obj` or binary `.stl`).
    #[arg(long)]
    pub(crate) mesh: Option<PathBuf>,
    /// Evaluate every row of this CSV (columns rotation_0…, translation_0…) instead of the
    /// file's actuation, in parallel, warm-starting along the rows.
    #[arg(long, conflicts_with_all = ["svg", "mesh", "obstacles", "gltf", "html"])]
    pub(crate) actuations: Option<PathBuf>,
    /// Triangle mesh (OBJ, metres) to report the robot's clearance to.
    #[arg(long)]
    pub(crate) obstacles: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) load: LoadArgs,
    #[command(flatten)]
    pub(crate) scene: SceneArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Reads `--actuations`: one commanded actuation per row, the robot file's offsets added,
/// checked against the robot.
fn read_actuations(table: &CsvTable, input: &RobotInput) -> Result<Vec<Actuation>, Failure> {
    let n = input.robot.len();
    let names: Vec<String> = (0..n)
        .map(|i| format!("rotation_{i}"))
        .chain((0..n).map(|i| format!("translation_{i}")))
        .collect();
    let columns: Vec<&str> = names.iter().map(String::as_str).collect();
    let rows = table.numeric(&columns)?;
    if rows.is_empty() {
        return Err(Failure::input(format!(
            "{}: no data rows; expected one actuation per row with columns {}",
            table.name(),
            columns.join(",")
        )));
    }
    rows.into_iter()
        .enumerate()
        .map(|(k, row)| {
            input.actuation_of(&row[..n], &row[n..]).map_err(|err| {
                Failure::input(format!("{}:{}: {err}", table.name(), table.line_of(k)))
            })
        })
        .collect()
}

/// `--actuations`: every row through one batch solver.
fn run_batch(
    files: &Files,
    args: &ShapeArgs,
    input: &RobotInput,
    model: &ModelKind,
    path: &std::path::Path,
) -> Result<(), Failure> {
    let table = CsvTable::read(files, path, "actuations")?;
    let rows = read_actuations(&table, input)?;
    let solver = BatchSolver::new(&input.robot, model, &Options::default())
        .map_err(|err| input.failure(&err))?;
    let bar = progress_bar(rows.len() as u64, "rows");
    let results = solver.solve(&rows, &|| bar.inc(1));
    bar.finish_and_clear();
    let results = results
        .into_iter()
        .enumerate()
        .map(|(k, result)| {
            let row = result.map_err(|err| {
                let failure = input.failure(&err);
                Failure::numerical(format!("{}:{}: {failure}", table.name(), table.line_of(k)))
            })?;
            Ok(row)
        })
        .collect::<Result<Vec<_>, Failure>>()?;
    let report = BatchReport::new(model, results);
    printer::print_stdout(&report, args.output.json)
}

/// The shape of the file's actuation with `model`, `samples` backbone points per section.
pub(crate) fn solve(
    input: &RobotInput,
    model: &ModelKind,
    samples: usize,
) -> Result<Shape, Failure> {
    let options = Options {
        backbone_samples: samples,
        ..Options::default()
    };
    solve_shape(&input.robot, &input.actuation, model, &options).map_err(|err| input.failure(&err))
}

/// Refuses, before the solve, a `--mesh` of the file's actuation beyond the mesh limit:
/// each tube is swept through at most every backbone point (`samples` per section).
fn check_mesh(input: &RobotInput, samples: u32) -> Result<(), Failure> {
    let sections = Sections::new(&input.robot, &input.actuation)
        .as_slice()
        .len() as u64;
    let tubes = input.robot.tubes();
    check_mesh_size(
        u64::from(samples),
        |s| sections * s + 1,
        |points| {
            tubes
                .iter()
                .map(|t| swept_triangles(points, t.inner_diameter > 0.0, RADIAL_SEGMENTS))
                .fold(0, u64::saturating_add)
        },
    )
}

/// Runs `ctr shape`.
pub(crate) fn run(args: &ShapeArgs, files: &Files) -> Result<(), Failure> {
    let input = RobotInput::read(files, &args.file)?;
    let mesh_format = args.mesh.as_deref().map(mesh_format).transpose()?;
    args.scene.check()?;
    let obstacles = read_optional_obstacles(files, args.obstacles.as_deref())?;
    let model = input.checked(args.load.model(args.model)?)?;
    if let Some(path) = &args.actuations {
        return run_batch(files, args, &input, &model, path);
    }
    if args.mesh.is_some() {
        check_mesh(&input, args.samples)?;
    }
    let shape = solve(&input, &model, args.samples as usize)?;
    let clearance = obstacles
        .as_ref()
        .and_then(|o| shape.clearance(&input.robot, o));
    let report = ShapeReport::new(&shape, clearance);
    let mut outputs = Outputs::default();
    if let Some(path) = &args.svg {
        let title = format!("ctr shape: {}", input.name);
        outputs.add(path, report.svg(&title).into_bytes());
    }
    if let (Some(path), Some(format)) = (&args.mesh, mesh_format) {
        let mesh = shape.tube_mesh(&input.robot, RADIAL_SEGMENTS);
        outputs.add(path, encode(&mesh, format)?);
    }
    let title = format!("ctr shape: {}", input.name);
    args.scene.stage(&mut outputs, &title, || {
        let with = obstacles.as_ref().map(|o| (o, report.clearance.as_ref()));
        microkin_scene::shape_scene(&input.robot, &shape, with)
    })?;
    outputs.commit(files)?;
    printer::print_stdout(&report, args.output.json)
}
