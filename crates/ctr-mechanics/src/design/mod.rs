//! Design of a concentric-tube robot for a task: which stock sizes, precurvatures, curved
//! and straight lengths reach these targets, around these obstacles, without snapping and
//! without overstraining the tubes (in the spirit of Bergeles, Gosline, Vasilyev, Codd,
//! del Nido & Dupont, "Concentric tube robot design and optimization based on task and
//! anatomical constraints", TRO 2015, who searched curvature, curved length and base
//! location with MATLAB's `fminsearchbnd`).
//!
//! - [`task`](TaskFile): the task (SPEC.md's design task file) and its validation, every
//!   error naming its field's path ([`TaskError`]).
//! - Constraints: nesting and strain ([`nesting_margin`], [`strain_margin`],
//!   κ ≤ [`strain_curvature_limit`] = 2ε/(OD(1−ε))); snap-free over every rotation and
//!   the whole stroke ([`snap_check`]: the two-tube design test λ < λ* with transmission,
//!   the uniqueness certificate and a stability sweep for more tubes).
//! - Evaluation ([`evaluate`]): one design's constraints, then every target reached by
//!   inverse kinematics with the task's model, within the stroke, clear of the obstacles;
//!   a lexicographic [`Score`] (constraints, then reach, then the least margin).
//! - Search ([`search`]): differential evolution over the continuous variables of each
//!   stock set, the stock as a discrete outer loop, parallel and deterministic for a seed.
//! - Verification ([`verify`]): the best design re-solved target by target as `ctr shape`
//!   would, with every margin ([`DesignReport`]).
//!
//! [`design`] runs the search and the verification in one call.
//!
//! Units SI (m, rad, 1/m, Pa); base frame at the front plate, z along insertion
//! (SPEC.md). Tubes outermost first.
//!
//! ```no_run
//! use ctr_mechanics::design::{DesignOptions, DesignTask, TaskFile, design};
//! let text = std::fs::read_to_string("fixtures/ctr-design-two-tube.ron").unwrap();
//! let file: TaskFile = ron::Options::default()
//!     .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
//!     .from_str(&text).unwrap();
//! let task = DesignTask::new(file, None).unwrap();
//! let report = design(&task, &DesignOptions::default(), &|_| {}).unwrap();
//! println!("feasible {}: {:?}", report.feasible, report.robot.tubes());
//! ```

mod constraints;
mod evaluate;
mod report;
mod search;
mod snap;
mod task;

pub use constraints::{nesting_margin, strain_curvature_limit, strain_margin};
pub use evaluate::{
    DesignSpace, Evaluation, EvaluationOptions, Score, TargetReach, UNREACHABLE,
    VARIABLES_PER_TUBE, default_start, evaluate,
};
pub use report::{DesignReport, Margins, TargetResult, VerifyOptions, verify};
pub use search::{MARGIN_PROGRESS, Progress, SearchOptions, SearchResult, search};
pub use snap::{SnapCheck, SnapMethod, SnapOptions, snap_check, stability_sweep};
pub use task::{
    DesignBounds, DesignTarget, DesignTask, Material, StockSize, TargetFile, TaskError, TaskFile,
};

use crate::MechanicsError;

/// The search's and the verification's options.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DesignOptions {
    /// The search.
    pub search: SearchOptions,
    /// The verification of the best design.
    pub verify: VerifyOptions,
}

/// Searches `task` and verifies the best design found ([`search`], then [`verify`]);
/// `progress` is called after every evaluation. An infeasible best design is a report with
/// `feasible: false`, not an error.
pub fn design(
    task: &DesignTask,
    options: &DesignOptions,
    progress: &(dyn Fn(&Progress) + Sync),
) -> Result<DesignReport, MechanicsError> {
    let found = search(task, &options.search, progress)?;
    verify(
        task,
        &found.best,
        &options.search.evaluation,
        &options.verify,
        (found.evaluations, found.generations),
    )
}
