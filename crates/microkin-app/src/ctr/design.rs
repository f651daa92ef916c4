//! `ctr design`: the design task file (obstacle paths relative to the task file), the
//! search options and what a feasible design writes: the robot file (loadable by every
//! `ctr` command, actuated as for the first target); an infeasible design is a numerical
//! failure naming the targets it misses.

use ctr_mechanics::Obstacles;
use ctr_mechanics::design::{
    DesignOptions, DesignTask, SearchOptions, TaskFile, design,
};
use microkin_report::ctr::DesignSummary;

use crate::failure::Failure;
use crate::load;

/// What a task file is, for messages.
pub const TASK_FILE: &str = "a CTR design task `( tubes: N, stock: [...], material: (...), bounds: (...), \
                    model: \"bending\", targets: [...] )`";

/// The search options of these arguments.
pub fn options(seed: u64, population: u32, generations: u32) -> DesignOptions {
    DesignOptions {
        search: SearchOptions::with_effort(seed, population as usize, generations as usize),
        ..DesignOptions::default()
    }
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
    let report = design(&task, &options(1, 12, 12), &|_| {})
        .map_err(|err| Failure::numerical(format!("ctr design: {err}")))?;
    let summary = DesignSummary::new(&task, &report);
    let line = format!("ctr design   {name}: {}", summary.summary());
    let svg = summary.svg(&format!("ctr design: {name}"));
    Ok((line, svg))
}
