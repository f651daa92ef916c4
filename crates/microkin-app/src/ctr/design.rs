//! `ctr design`: the design task file (obstacle paths relative to the task file), the
//! search options and what a feasible design writes: the robot file (loadable by every
//! `ctr` command, actuated as for the first target); an infeasible design is a numerical
//! failure naming the targets it misses.

use ctr_mechanics::design::{
    DesignOptions, DesignTask, SearchOptions, TaskError, TaskFile, design,
};
use ctr_mechanics::{ModelKind, Obstacles};
use microkin_report::ctr::DesignSummary;

use crate::failure::Failure;
use crate::load;

/// What a task file is, for messages.
pub const TASK_FILE: &str = "a CTR design task `( tubes: N, stock: [...], material: (...), bounds: (...), \
                    model: \"bending\", targets: [...] )`";

/// The most target solves a design search may make: its evaluation budget (designs) times
/// the task's targets, weighted by the model ([`solve_weight`]). About a minute of one core
/// (a bending target solve of a two-tube design costs about 0.2 ms, a torsion one 0.5 ms);
/// the default search of a four-target task uses a few per cent of it.
const MAX_TARGET_SOLVES: u64 = 300_000;

/// The cost of one target solve of `model`, in bending target solves.
fn solve_weight(model: &ModelKind) -> u64 {
    match model {
        ModelKind::Bending => 1,
        _ => 3,
    }
}

/// The search options of these arguments for `task`; a search whose evaluation budget
/// implies more than [`MAX_TARGET_SOLVES`] weighted target solves is refused up front
/// (bad input), with its estimate.
pub fn options(
    task: &DesignTask,
    seed: u64,
    population: u32,
    generations: u32,
) -> Result<DesignOptions, Failure> {
    let search = SearchOptions::with_effort(seed, population as usize, generations as usize);
    let designs = search.budget(task.stock_sets().len()) as u64;
    let solves = designs
        .saturating_mul(task.targets.len() as u64)
        .saturating_mul(solve_weight(&task.model));
    if solves > MAX_TARGET_SOLVES {
        return Err(Failure::input(format!(
            "--population {population} × --generations {generations}: the search may evaluate \
             {designs} designs × {} targets = {solves} target solves{}, more than the \
             {MAX_TARGET_SOLVES} allowed (about a minute of one core); lower --population or \
             --generations",
            task.targets.len(),
            if solve_weight(&task.model) > 1 {
                format!(
                    " (a {} solve counts {})",
                    task.model.name(),
                    solve_weight(&task.model)
                )
            } else {
                String::new()
            },
        )));
    }
    Ok(DesignOptions {
        search,
        ..DesignOptions::default()
    })
}

/// Parses and validates the task in `text` (from `name`), its obstacles read through
/// `obstacle`; errors name the file, line and field.
pub fn task_from_ron(
    name: &str,
    text: &str,
    obstacle: impl Fn(&str) -> Result<Obstacles, Failure>,
) -> Result<DesignTask, Failure> {
    let file: TaskFile = load::ron_str(name, text, TASK_FILE)?;
    let meshes = file
        .obstacles
        .iter()
        .map(|path| obstacle(path))
        .collect::<Result<Vec<_>, _>>()?;
    let obstacles = Obstacles::merge(meshes)
        .map_err(|err| Failure::input(format!("{name}: obstacles: {err}")))?;
    DesignTask::new(file, obstacles).map_err(|err| Failure::input(load::located(name, text, &err)))
}

impl load::FieldError for TaskError {
    fn field_path(&self) -> Option<String> {
        self.field_path()
    }
}

/// The numerical failure of an infeasible design, naming what it misses.
pub fn infeasible(summary: &DesignSummary<'_>) -> Failure {
    Failure::numerical(format!(
        "ctr design: no feasible design found: the best one is reported ({}); try more \
         --generations or another --seed, wider bounds, or targets inside the reach of the stock",
        summary.shortfalls()
    ))
}

/// The design as a robot file (RON), loadable by every `ctr` command.
pub fn robot_ron(summary: &DesignSummary<'_>) -> Result<String, Failure> {
    let pretty = ron::ser::PrettyConfig::new().depth_limit(2);
    ron::ser::to_string_pretty(&summary.design, pretty)
        .map(|mut text| {
            text.push('\n');
            text
        })
        .map_err(|err| Failure::numerical(format!("cannot encode the design as RON: {err}")))
}

/// The demo's design: the task `text` of the bundled file `name` with a small budget;
/// one summary line and the SVG.
pub fn demo(name: &str, text: &str) -> Result<(String, String), Failure> {
    let task = task_from_ron(name, text, |path| {
        Err(Failure::input(format!(
            "{name}: obstacles: {path}: not bundled"
        )))
    })?;
    let report = design(&task, &options(&task, 1, 12, 12)?, &|_| {})
        .map_err(|err| Failure::numerical(format!("ctr design: {err}")))?;
    let summary = DesignSummary::new(&task, &report);
    let line = format!("ctr design   {name}: {}", summary.summary());
    let svg = summary.svg(&format!("ctr design: {name}"));
    Ok((line, svg))
}
