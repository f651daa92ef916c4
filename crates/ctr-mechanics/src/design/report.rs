//! The verified result of a design search ([`DesignReport`]): the best design found, each
//! target re-solved by [`solve_shape`] at its actuation (the full equilibrium search of the
//! task's model, as `ctr shape` does), and every constraint's margin.
//!
//! Targets the search left unreached get one more inverse-kinematics solve with more
//! restarts first. The snap check is repeated on a finer translation grid. The design is
//! feasible when every constraint margin is ≥ 0 (snap > 0) and every target is reached:
//! tip within tolerance, direction within its tolerance, clearance kept, and (torsion
//! model) a stable equilibrium — the least-energy one `ctr shape` returns.
//!
//! Each target also reports S of the torsion model's equilibrium at its actuation, for the
//! bending model too: a snap-free design is stable there.

use nalgebra::{Isometry3, Point3, Vector3};

use super::{
    DesignTarget, DesignTask, Evaluation, EvaluationOptions, SnapCheck, SnapOptions, TargetReach,
    snap_check,
};
use crate::{
    Actuation, IkOptions, IkTarget, InverseKinematics, MechanicsError, ModelKind, Options, Robot,
    TorsionModel, solve_shape,
};

/// One target as the design reaches it, verified.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetResult {
    /// The target.
    pub target: DesignTarget,
    /// Tip within tolerance (and direction, clearance and stability as in the module docs).
    pub reached: bool,
    /// Tip position error (m).
    pub error: f64,
    /// Tip direction error (rad), if a direction is asked for.
    pub direction_error: Option<f64>,
    /// The actuation.
    pub actuation: Actuation,
    /// The tip frame there.
    pub tip: Isometry3<f64>,
    /// Clearance to the obstacles (m), if any.
    pub clearance: Option<f64>,
    /// S of the torsion model's equilibrium at the actuation.
    pub stability: Option<f64>,
    /// The backbone (base frame, m), for plots.
    pub backbone: Vec<Point3<f64>>,
}

/// Every constraint's margin (≥ 0 holds; snap > 0); `null` in JSON where a constraint
/// does not apply.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Margins {
    /// Strain: min over tubes of 1 − κ/κ_max (relative), if the strain is limited.
    pub strain: Option<f64>,
    /// Snap: the least margin over the stroke ([`SnapCheck`]).
    pub snap: f64,
    /// Clearance: min over targets of clearance − min_clearance (m), with obstacles.
    pub clearance: Option<f64>,
    /// Nesting: min over pairs of ID_i − OD_(i+1) − gap (m), two or more tubes.
    pub nesting: Option<f64>,
}

/// The verified best design of a task.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignReport {
    /// Every constraint holds and every target is reached.
    pub feasible: bool,
    /// The design.
    pub robot: Robot,
    /// Its stock sizes (indices into the task's `stock`), outermost first.
    pub sizes: Vec<usize>,
    /// Each target, in the task's order.
    pub targets: Vec<TargetResult>,
    /// Every constraint's margin.
    pub margins: Margins,
    /// The snap check over the stroke.
    pub snap: SnapCheck,
    /// Designs evaluated by the search.
    pub evaluations: usize,
    /// Generations the search ran.
    pub generations: usize,
}

impl DesignReport {
    /// The targets not reached (0-based indices).
    pub fn missed(&self) -> Vec<usize> {
        (0..self.targets.len())
            .filter(|&k| !self.targets[k].reached)
            .collect()
    }
}

/// Effort of the verification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerifyOptions {
    /// Inverse-kinematics restarts for a target the search left unreached.
    pub restarts: usize,
    /// The final snap check.
    pub snap: SnapOptions,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        Self {
            restarts: 16,
            snap: SnapOptions {
                resolution: 11,
                certificate_margins: 6,
                sweeps: 4,
                sweep_points: 16,
            },
        }
    }
}

/// Verifies `best` against `task` (module docs).
pub fn verify(
    task: &DesignTask,
    best: &Evaluation,
    evaluation: &EvaluationOptions,
    options: &VerifyOptions,
    search: (usize, usize),
) -> Result<DesignReport, MechanicsError> {
    let robot = &best.robot;
    let solver = &evaluation.solver;
    let mut targets = Vec::with_capacity(task.targets.len());
    for (k, target) in task.targets.iter().enumerate() {
        let found = best.targets.get(k);
        let mut actuation = found.map_or_else(
            || super::default_start(robot, task.stroke()),
            |t| t.actuation,
        );
        if !found.is_some_and(|t| t.reached) {
            if let Some(better) = retry(task, robot, target, &actuation, evaluation, options, k) {
                actuation = better.actuation;
            }
        }
        targets.push(
            check_target(task, robot, target, &actuation, solver)
                .unwrap_or_else(|_| unsolved(target, &actuation)),
        );
    }
    let snap = snap_check(robot, task.stroke(), &options.snap);
    let clearance = task.obstacles.as_ref().map(|_| {
        targets
            .iter()
            .map(|t| t.clearance.unwrap_or(f64::NEG_INFINITY) - task.min_clearance)
            .fold(f64::INFINITY, f64::min)
    });
    let margins = Margins {
        strain: best.strain,
        snap: snap.margin,
        clearance,
        nesting: best.nesting,
    };
    let feasible = targets.iter().all(|t| t.reached)
        && margins.strain.is_none_or(|m| m >= 0.0)
        && margins.nesting.is_none_or(|m| m >= 0.0)
        && best.shortfall <= 0.0
        && snap.snap_free();
    Ok(DesignReport {
        feasible,
        robot: robot.clone(),
        sizes: best.sizes.clone(),
        targets,
        margins,
        snap,
        evaluations: search.0,
        generations: search.1,
    })
}

/// One more inverse-kinematics solve with more restarts, if it reaches the target.
fn retry(
    task: &DesignTask,
    robot: &Robot,
    target: &DesignTarget,
    start: &Actuation,
    evaluation: &EvaluationOptions,
    options: &VerifyOptions,
    index: usize,
) -> Option<TargetReach> {
    let ik_options = IkOptions {
        tolerance: 0.5 * target.tolerance,
        direction_tolerance: 0.5 * target.angle_tolerance,
        restarts: options.restarts,
        max_iterations: 100,
        seed: evaluation.ik.seed ^ 0x5EED ^ index as u64,
        refine_closest: true,
        ..evaluation.ik
    };
    let (lower, upper) = task.stroke();
    let mut ik = InverseKinematics::new(robot, &task.model, &evaluation.solver, ik_options)
        .ok()?
        .with_stroke(lower, upper);
    if let Some(obstacles) = &task.obstacles {
        ik = ik.with_clearance(obstacles, task.min_clearance);
    }
    let ik_target = IkTarget {
        position: target.position,
        direction: target.direction,
    };
    let solution = ik.solve(&ik_target, start).ok()?;
    solution.reached.then(|| TargetReach {
        actuation: solution.actuation,
        error: solution.residual,
        direction_error: solution.direction_error,
        reached: true,
        clearance: solution.clearance.map(|c| c.distance),
        stability: solution.stability(),
        excess: 0.0,
    })
}

/// A target the design cannot even be actuated for (an infeasible design: no
/// translation fits its tubes) or whose shape cannot be solved: missed.
fn unsolved(target: &DesignTarget, actuation: &Actuation) -> TargetResult {
    TargetResult {
        target: *target,
        reached: false,
        error: f64::INFINITY,
        direction_error: None,
        actuation: *actuation,
        tip: Isometry3::identity(),
        clearance: None,
        stability: None,
        backbone: Vec::new(),
    }
}

/// A target re-solved at `actuation` with the full search of the task's model.
fn check_target(
    task: &DesignTask,
    robot: &Robot,
    target: &DesignTarget,
    actuation: &Actuation,
    solver: &Options,
) -> Result<TargetResult, MechanicsError> {
    robot.check(actuation)?;
    let shape = solve_shape(robot, actuation, &task.model, solver)?;
    let tip = shape.tip;
    let error = (tip.translation.vector - target.position).norm();
    let tangent = tip.rotation * Vector3::z();
    let direction_error = target
        .direction
        .map(|d| tangent.cross(&d).norm().atan2(tangent.dot(&d)));
    let clearance = task
        .obstacles
        .as_ref()
        .and_then(|o| shape.clearance(robot, o))
        .map(|c| c.distance);
    let stability = match (&task.model, &shape.equilibrium) {
        (ModelKind::Torsion, Some(eq)) => Some(eq.stability),
        _ => TorsionModel::new(robot, actuation, solver.torsion)
            .solve(actuation.rotations())
            .ok()
            .map(|s| s.equilibrium.stability),
    };
    let (lower, upper) = task.stroke();
    let within_stroke = actuation
        .translations()
        .iter()
        .all(|&b| b >= lower - 1e-12 && b <= upper + 1e-12);
    let reached = error <= target.tolerance
        && direction_error.is_none_or(|e| e <= target.angle_tolerance)
        && clearance.is_none_or(|c| c >= task.min_clearance)
        && (task.model != ModelKind::Torsion || stability.is_some_and(|s| s > 0.0))
        && within_stroke;
    Ok(TargetResult {
        target: *target,
        reached,
        error,
        direction_error,
        actuation: *actuation,
        tip,
        clearance,
        stability,
        backbone: shape.backbone.iter().map(|p| p.position()).collect(),
    })
}
