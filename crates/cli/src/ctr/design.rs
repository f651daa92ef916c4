//! `microkin ctr design TASK.ron [--out DESIGN.ron] [--actuations A.csv] [--svg F]
//! [--seed N] [--population N] [--generations N] [--json]`: a concentric-tube robot
//! designed for a task ([`ctr_mechanics::design::design`]): stock sizes, precurvatures,
//! curved and straight lengths that reach every target with the task's model, snap-free
//! over every rotation and the whole stroke, within the strain limit, nested, clear of the
//! obstacles. Obstacle paths are relative to the task file.
//!
//! The best design is printed whether or not it is feasible; an infeasible one exits 1
//! naming the targets it misses, and nothing is written. A feasible one writes the robot
//! file (`--out`, loadable by every `ctr` command, actuated as for the first target), the
//! actuations of every target (`--actuations`, the CSV `ctr shape --actuations` reads) and
//! the SVG of every target's shape with the obstacles (`--svg`).

use std::path::{Path, PathBuf};

use clap::Args;
use ctr_mechanics::design::design;
use microkin_app::ctr::{TASK_FILE, infeasible, options, read_obstacles, robot_ron, task_from_ron};
use microkin_app::load;
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files};
use microkin_report::ctr::DesignSummary;

use crate::printer::{self, OutputArgs};
use crate::progress::progress_bar;
use crate::scene::{self, SceneArgs};

/// Arguments of `ctr design`.
#[derive(Debug, Args)]
pub(crate) struct DesignArgs {
    /// RON design task (docs/formats.md): tubes, stock, material, bounds, targets, obstacles.
    pub(crate) file: PathBuf,
    /// Write the design as a robot file (RON), actuated as for the first target.
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Write every target's actuation (CSV: target, rotation_i, translation_i, x, y, z).
    #[arg(long)]
    pub(crate) actuations: Option<PathBuf>,
    /// Write every target's shape with the obstacles (SVG, three views).
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Seed of the search (same seed, same design).
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Designs per generation of the search.
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u32).range(4..=10_000))]
    pub(crate) population: u32,
    /// Most generations of the main search (each stock set is screened for a sixth of it).
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) generations: u32,
    #[command(flatten)]
    pub(crate) scene: SceneArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `ctr design`.
pub(crate) fn run(args: &DesignArgs, files: &Files) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    args.scene.check()?;
    let text = load::read_text(files, &args.file, TASK_FILE)?;
    let base = args.file.parent().unwrap_or(Path::new(".")).to_owned();
    let task = task_from_ron(&name, &text, |path| read_obstacles(files, &base.join(path)))?;
    let options = options(&task, args.seed, args.population, args.generations)?;
    let budget = options.search.budget(task.stock_sets().len());
    let bar = progress_bar(budget as u64, "designs");
    let report = design(&task, &options, &|_| bar.inc(1))
        .map_err(|err| Failure::numerical(format!("ctr design: the search failed: {err}")))?;
    bar.finish_and_clear();
    let summary = DesignSummary::new(&task, &report);
    if !report.feasible {
        printer::print_stdout(&summary, args.output.json)?;
        return Err(infeasible(&summary));
    }
    let mut outputs = Outputs::default();
    if let Some(path) = &args.out {
        outputs.add(path, robot_ron(&summary)?.into_bytes());
    }
    if let Some(path) = &args.actuations {
        outputs.add(path, summary.actuations_csv().into_bytes());
    }
    if let Some(path) = &args.svg {
        let title = format!("ctr design: {name}");
        outputs.add(path, summary.svg(&title).into_bytes());
    }
    args.scene
        .stage(&mut outputs, &format!("ctr design: {name}"), || {
            let steps: Vec<_> = report
                .targets
                .iter()
                .map(|t| (t.target.position.into(), &t.actuation))
                .collect();
            scene::targets(&report.robot, &task.model, &steps)
        })?;
    outputs.commit(files)?;
    printer::print_stdout(&summary, args.output.json)
}
