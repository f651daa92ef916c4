//! `microkin ctr workspace FILE.ron --samples N`: the reachable tip workspace of a
//! concentric-tube robot. Actuations are drawn from a Sobol, Halton or seeded random
//! sequence over every rotation in [0, 2π) and every feasible translation (the unit-cube
//! map of `ctr_mechanics::ActuationSpace`), optionally holding the file's rotations or
//! translations; tips are computed in parallel with the bending-only or the torsion model
//! (unstable and failed torsion solves are excluded and counted). Reports the extent, the
//! volume by voxel count and, with `--obstacles`, each sample's clearance.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use ctr_mechanics::{
    ActuationSpace, Excluded, Extent, LoadedOptions, Obstacles, PointSequence, Robot, Sequence,
    TipSample, TorsionOptions, VoxelVolume, Workspace, WorkspaceModel, default_voxel_size,
};
use nalgebra::Point3;
use rayon::prelude::*;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::ctr::load_args::LoadArgs;
use crate::ctr::obstacles::{ClearanceReport, read_obstacles};
use crate::ctr::robot_file;
use crate::ctr::shape::{Model, loaded_model};
use crate::ctr::views::three_views_with_key;
use crate::failure::Failure;
use crate::load;
use crate::outputs::Outputs;
use crate::plot::{Item, Panel, Shape, Stroke, colour};
use crate::printer::{self, Report, Table, num};
use crate::progress::progress_bar;

/// The point sequence of the actuation samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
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
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..=10_000_000))]
    pub(crate) samples: u32,
    /// The mechanics model (bending is about 1000× faster).
    #[arg(long, value_enum, default_value_t = Model::Bending)]
    pub(crate) model: Model,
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
    /// The load of `--model loaded`, the same for every sample.
    #[command(flatten)]
    pub(crate) load: LoadArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Cloud file formats, chosen by the extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CloudFormat {
    Csv,
    Ply,
}

impl CloudFormat {
    fn from_path(path: &Path) -> Result<Self, Failure> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("csv") => Ok(Self::Csv),
            Some("ply") => Ok(Self::Ply),
            _ => Err(Failure::input(format!(
                "--out {}: expected a file ending in .csv or .ply",
                path.display()
            ))),
        }
    }
}

/// Samples left out of the cloud.
#[derive(Debug, Default, Serialize)]
pub(crate) struct ExcludedReport {
    /// Every equilibrium found was unstable (the robot snaps there).
    unstable: usize,
    /// The model failed to converge.
    not_converged: usize,
}

/// Clearance over the samples.
#[derive(Debug, Serialize)]
pub(crate) struct WorkspaceClearance {
    /// Samples that touch or penetrate the mesh.
    colliding: usize,
    /// Samples with a clearance (some tube in front of the plate).
    evaluated: usize,
    /// The sample of least clearance (its index in the sequence) and that clearance.
    sample: u64,
    min: ClearanceReport,
}

/// What `ctr workspace` prints.
#[derive(Debug, Serialize)]
pub(crate) struct WorkspaceReport {
    model: Model,
    sampler: Sampler,
    #[serde(skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    /// Samples drawn.
    samples: usize,
    /// Samples in the cloud (for the bending model every sample).
    stable: usize,
    excluded: ExcludedReport,
    /// Reachable volume estimate (m³): occupied voxels × voxel_size³.
    volume: f64,
    /// Voxel edge (m).
    voxel_size: f64,
    voxels: usize,
    /// Where the voxel size came from.
    resolution: String,
    /// [min, max] of the tips per axis (m).
    extent: ExtentReport,
    /// [min, max] insertion depth (backbone length in front of the plate) over the cloud (m).
    depth: [f64; 2],
    /// Free coordinates sampled (2 per tube unless held).
    dimension: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    clearance: Option<WorkspaceClearance>,
}

/// An extent in JSON.
#[derive(Debug, Serialize)]
pub(crate) struct ExtentReport {
    x: [f64; 2],
    y: [f64; 2],
    z: [f64; 2],
}

impl Report for WorkspaceReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "workspace: {} {} samples over {} free coordinates, {} model\n\
             in the cloud: {} (excluded: {} unstable, {} not converged)\n\n",
            self.samples,
            match self.sampler {
                Sampler::Sobol => "Sobol",
                Sampler::Halton => "Halton",
                Sampler::Random => "random",
            },
            self.dimension,
            self.model.describe(),
            self.stable,
            self.excluded.unstable,
            self.excluded.not_converged
        ));
        let mut table = Table::new(&["axis", "min (mm)", "max (mm)"]);
        for (axis, range) in [
            ("x", self.extent.x),
            ("y", self.extent.y),
            ("z", self.extent.z),
        ] {
            table.row(vec![
                axis.to_owned(),
                num(range[0] * 1e3, 5),
                num(range[1] * 1e3, 5),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\nvolume {} cm³ ({} voxels of {} mm, {})\ninsertion depth {}–{} mm\n",
            num(self.volume * 1e6, 5),
            self.voxels,
            num(self.voxel_size * 1e3, 4),
            self.resolution,
            num(self.depth[0] * 1e3, 5),
            num(self.depth[1] * 1e3, 5)
        ));
        if let Some(c) = &self.clearance {
            out.push_str(&format!(
                "obstacles: {} of {} samples colliding; least {} (sample {})\n",
                c.colliding,
                c.evaluated,
                c.min.human(),
                c.sample
            ));
        }
    }
}

fn parse_resolution(text: &str) -> Result<f64, Failure> {
    let value: f64 = load::number_list("--resolution", text, 1)?
        .first()
        .copied()
        .unwrap_or(0.0);
    if value > 0.0 {
        Ok(value)
    } else {
        Err(Failure::input(format!(
            "--resolution: expected a voxel edge > 0 (m), got {value}"
        )))
    }
}

/// The evaluated samples, in sequence order, and the exclusion counts.
fn evaluate(
    workspace: &Workspace<'_>,
    samples: u64,
) -> (Vec<TipSample>, ExcludedReport, Option<String>) {
    let bar = progress_bar(samples, "samples");
    let outcomes: Vec<Result<TipSample, Excluded>> = (0..samples)
        .into_par_iter()
        .map_with(bar.clone(), |bar, i| {
            let outcome = workspace.evaluate(i);
            bar.inc(1);
            outcome
        })
        .collect();
    bar.finish_and_clear();
    let mut excluded = ExcludedReport::default();
    let mut first_failure = None;
    let mut cloud = Vec::with_capacity(outcomes.len());
    for outcome in outcomes {
        match outcome {
            Ok(sample) => cloud.push(sample),
            Err(Excluded::Unstable) => excluded.unstable += 1,
            Err(Excluded::Failed(err)) => {
                excluded.not_converged += 1;
                first_failure.get_or_insert_with(|| err.to_string());
            }
        }
    }
    (cloud, excluded, first_failure)
}

fn cloud_csv(cloud: &[TipSample], n: usize, torsion: bool, obstacles: bool) -> String {
    let mut header: Vec<String> = ["sample", "x", "y", "z", "depth"]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
    header.extend((0..n).map(|i| format!("rotation_{i}")));
    header.extend((0..n).map(|i| format!("translation_{i}")));
    if torsion {
        header.push("stability".to_owned());
    }
    if obstacles {
        header.push("clearance".to_owned());
    }
    let mut text = header.join(",");
    text.push('\n');
    for s in cloud {
        let mut row = vec![
            s.index.to_string(),
            format!("{:e}", s.tip.x),
            format!("{:e}", s.tip.y),
            format!("{:e}", s.tip.z),
            format!("{:e}", s.depth),
        ];
        row.extend(s.actuation.rotations().iter().map(|v| format!("{v:e}")));
        row.extend(s.actuation.translations().iter().map(|v| format!("{v:e}")));
        if torsion {
            row.push(s.stability.map_or_else(String::new, |v| format!("{v:e}")));
        }
        if obstacles {
            row.push(
                s.clearance
                    .map_or_else(String::new, |c| format!("{:e}", c.distance)),
            );
        }
        text.push_str(&row.join(","));
        text.push('\n');
    }
    text
}

fn cloud_ply(cloud: &[TipSample]) -> String {
    let mut text = format!(
        "ply\nformat ascii 1.0\ncomment microkin ctr workspace: tip cloud (m), depth = \
         insertion depth (m)\nelement vertex {}\nproperty double x\nproperty double y\n\
         property double z\nproperty double depth\nend_header\n",
        cloud.len()
    );
    for s in cloud {
        text.push_str(&format!(
            "{:e} {:e} {:e} {:e}\n",
            s.tip.x, s.tip.y, s.tip.z, s.depth
        ));
    }
    text
}

/// A sequential colour scale (viridis, 8 steps) for the depth bins.
const DEPTH_COLOURS: [&str; 8] = [
    "#440154", "#46327E", "#365C8D", "#277F8E", "#1FA187", "#4AC16D", "#A0DA39", "#FDE725",
];

/// Most points drawn per view (the first ones of the sequence).
const MAX_PLOTTED: usize = 6000;

fn cloud_svg(cloud: &[TipSample], title: &str, report: &WorkspaceReport) -> String {
    // The first samples, not every k-th: a prefix of a low-discrepancy sequence is evenly
    // spread, a stride of it is not (every 4th Sobol point has u_0 < 1/2).
    let shown: Vec<&TipSample> = cloud.iter().take(MAX_PLOTTED).collect();
    let [lo, hi] = report.depth;
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let bins = DEPTH_COLOURS.len();
    let bin_of = |d: f64| (((d - lo) / span * bins as f64) as usize).min(bins - 1);
    let colliding = |s: &TipSample| s.clearance.is_some_and(|c| c.distance <= 0.0);
    let edge = |b: usize| (lo + span * b as f64 / bins as f64) * 1e3;
    // The colour bar: one thick segment per depth bin on a depth axis.
    let mut key =
        Panel::new("colour: insertion depth", "", "insertion depth (mm)").without_x_ticks();
    for (b, &fill) in DEPTH_COLOURS.iter().enumerate() {
        key.line(
            vec![[0.0, edge(b)], [0.0, edge(b + 1)]],
            Stroke::solid(fill, 60.0),
            None,
        );
    }
    let mut first = true;
    let mut figure = three_views_with_key(title, key, |panel, mm| {
        for (b, &fill) in DEPTH_COLOURS.iter().enumerate() {
            let points: Vec<[f64; 2]> = shown
                .iter()
                .filter(|s| bin_of(s.depth) == b && !colliding(s))
                .map(|s| mm(&s.tip.coords.into()))
                .collect();
            panel.push(Item::Markers {
                points,
                shape: Shape::Dot,
                colour: fill,
                size: 1.6,
                label: None,
            });
        }
        let hits: Vec<[f64; 2]> = shown
            .iter()
            .filter(|s| colliding(s))
            .map(|s| mm(&s.tip.coords.into()))
            .collect();
        if !hits.is_empty() {
            panel.push(Item::Markers {
                points: hits,
                shape: Shape::Cross,
                colour: colour(1),
                size: 2.5,
                label: first.then(|| "colliding".to_owned()),
            });
        }
        if let Some(c) = &report.clearance {
            c.min.draw(panel, mm);
        }
        first = false;
    });
    figure.caption(format!(
        "{} of {} tips in the cloud ({} shown), coloured by insertion depth {}–{} mm",
        report.stable,
        report.samples,
        shown.len(),
        num(lo * 1e3, 4),
        num(hi * 1e3, 4)
    ));
    figure.caption(format!(
        "volume {} cm³ by {} voxels of {} mm ({})",
        num(report.volume * 1e6, 4),
        report.voxels,
        num(report.voxel_size * 1e3, 3),
        report.resolution
    ));
    if let Some(c) = &report.clearance {
        figure.caption(format!(
            "{} of {} samples collide with the obstacles; least clearance {} mm (dashed)",
            c.colliding,
            c.evaluated,
            num(c.min.distance * 1e3, 4)
        ));
    }
    figure.render()
}

/// The clearance summary over the cloud.
fn clearance_summary(cloud: &[TipSample]) -> Option<WorkspaceClearance> {
    let with: Vec<(u64, &ctr_mechanics::Clearance)> = cloud
        .iter()
        .filter_map(|s| s.clearance.as_ref().map(|c| (s.index, c)))
        .collect();
    let (sample, min) = with
        .iter()
        .min_by(|a, b| a.1.distance.total_cmp(&b.1.distance))?;
    Some(WorkspaceClearance {
        colliding: with.iter().filter(|(_, c)| c.distance <= 0.0).count(),
        evaluated: with.len(),
        sample: *sample,
        min: ClearanceReport::from(*min),
    })
}

/// Computes the workspace report and the cloud for a robot.
pub(crate) fn compute(
    name: &str,
    robot: &Robot,
    actuation: &ctr_mechanics::Actuation,
    args: &WorkspaceArgs,
    obstacles: Option<&Obstacles>,
) -> Result<(WorkspaceReport, Vec<TipSample>), Failure> {
    let resolution = args
        .resolution
        .as_deref()
        .map(parse_resolution)
        .transpose()?;
    let mut space =
        ActuationSpace::new(robot).map_err(|err| Failure::input(format!("{name}: {err}")))?;
    if args.fixed_rotations {
        space = space.with_fixed_rotations(actuation);
    }
    if args.fixed_translations {
        space = space.with_fixed_translations(actuation);
    }
    let dimension = space.dimension();
    let sequence = match args.sampler {
        Sampler::Sobol => Sequence::Sobol,
        Sampler::Halton => Sequence::Halton,
        Sampler::Random => Sequence::Random { seed: args.seed },
    };
    let model = match args.model {
        Model::Bending => WorkspaceModel::Bending,
        Model::Torsion => WorkspaceModel::Torsion(TorsionOptions::default()),
        Model::Loaded => WorkspaceModel::Loaded(
            args.load.load(Model::Loaded)?.unwrap_or_default(),
            LoadedOptions::default(),
        ),
    };
    let mut workspace =
        Workspace::new(robot, space, PointSequence::new(sequence, dimension), model);
    if let Some(obstacles) = obstacles {
        workspace = workspace.with_obstacles(obstacles, args.clearance_samples as usize);
    }
    let samples = u64::from(args.samples);
    let (cloud, excluded, first_failure) = evaluate(&workspace, samples);
    let tips: Vec<Point3<f64>> = cloud.iter().map(|s| s.tip).collect();
    let Some(extent) = Extent::of(&tips) else {
        return Err(Failure::numerical(format!(
            "no sample reached an equilibrium ({} unstable, {} not converged{}); try the \
             bending model or more samples",
            excluded.unstable,
            excluded.not_converged,
            first_failure.map_or_else(String::new, |e| format!("; first failure: {e}"))
        )));
    };
    let (voxel_size, source) = match resolution {
        Some(h) => (h, "--resolution".to_owned()),
        None => {
            let h = default_voxel_size(&extent, cloud.len());
            (h, "default: longest side / clamp(∛N/2, 8, 100)".to_owned())
        }
    };
    let volume = VoxelVolume::of(&tips, voxel_size);
    let depth = cloud
        .iter()
        .fold([f64::INFINITY, f64::NEG_INFINITY], |d, s| {
            [d[0].min(s.depth), d[1].max(s.depth)]
        });
    let report = WorkspaceReport {
        model: args.model,
        sampler: args.sampler,
        seed: (args.sampler == Sampler::Random).then_some(args.seed),
        samples: samples as usize,
        stable: cloud.len(),
        excluded,
        volume: volume.volume,
        voxel_size,
        voxels: volume.voxels,
        resolution: source,
        // + 0.0 turns the −0 of tips on an axis into 0.
        extent: ExtentReport {
            x: extent.x.map(|v| v + 0.0),
            y: extent.y.map(|v| v + 0.0),
            z: extent.z.map(|v| v + 0.0),
        },
        depth,
        dimension,
        clearance: obstacles.and_then(|_| clearance_summary(&cloud)),
    };
    Ok((report, cloud))
}

/// Runs `ctr workspace`.
pub(crate) fn run(args: &WorkspaceArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let text = load::read_text(&args.file, robot_file::WHAT)?;
    let (robot, actuation) = robot_file::robot_from_ron(&name, &text)?;
    let format = args
        .out
        .as_deref()
        .map(CloudFormat::from_path)
        .transpose()?;
    let obstacles = args.obstacles.as_deref().map(read_obstacles).transpose()?;
    if let Some(load) = args.load.load(args.model)? {
        // Validated once here so that a bad load or a missing density is an input error
        // naming the flag or the tube's line, not a failure of every sample.
        loaded_model(&name, &text, &robot, &actuation, &load)?;
    }
    let (report, cloud) = compute(&name, &robot, &actuation, args, obstacles.as_ref())?;
    let mut outputs = Outputs::default();
    if let (Some(path), Some(format)) = (&args.out, format) {
        let text = match format {
            CloudFormat::Csv => cloud_csv(
                &cloud,
                robot.len(),
                args.model != Model::Bending,
                obstacles.is_some(),
            ),
            CloudFormat::Ply => cloud_ply(&cloud),
        };
        outputs.add(path, text.into_bytes());
    }
    if let Some(path) = &args.svg {
        let svg = cloud_svg(&cloud, &format!("ctr workspace: {name}"), &report);
        outputs.add(path, svg.into_bytes());
    }
    outputs.commit()?;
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
    let (name, text) = robot;
    let (robot, actuation) = robot_file::robot_from_ron(name, text)?;
    let mesh = crate::ctr::obstacles::parse_obj(obstacles.0, obstacles.1)?;
    let args = WorkspaceArgs {
        file: PathBuf::from(name),
        samples,
        model: Model::Bending,
        sampler: Sampler::Sobol,
        seed: 1,
        resolution: None,
        fixed_rotations: false,
        fixed_translations: false,
        out: None,
        svg: None,
        obstacles: None,
        clearance_samples: 10,
        load: LoadArgs {
            tip_force: None,
            tip_moment: None,
            gravity: None,
        },
        output: OutputArgs { json: false },
    };
    let (report, cloud) = compute(name, &robot, &actuation, &args, Some(&mesh))?;
    let line = format!(
        "ctr workspace {name}: {} samples, volume {} cm³ ({} mm voxels), {} colliding with {}",
        report.samples,
        num(report.volume * 1e6, 4),
        num(report.voxel_size * 1e3, 3),
        report.clearance.as_ref().map_or(0, |c| c.colliding),
        obstacles.0
    );
    let svg = cloud_svg(&cloud, &format!("ctr workspace: {name}"), &report);
    Ok((line, svg, cloud_ply(&cloud)))
}
