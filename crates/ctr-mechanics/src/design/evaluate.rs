//! One design evaluated against its task: the design variables of one stock set
//! ([`DesignSpace`]), the constraints, and every target reached by inverse kinematics.
//!
//! **Variables.** Per tube, outermost first: precurvature κ_i ∈ [κ⁻, min(κ⁺, κ_max,i)]
//! (the strain limit of the stock size, [`super::strain_curvature_limit`]), curved length
//! and straight length within the task's bounds. An inner tube shorter than the tube
//! around it (no feasible translation) has its straight part lengthened to match, within
//! its bound; what remains is a length violation.
//!
//! **Score** ([`Score`]), compared lexicographically: first the constraint violation
//! c = Σ max(0, −margin) over strain, snap and nesting (relative margins) plus the length
//! violation (m per 10 mm); where c > 0 the targets are not tried. Then the reach
//! violation r = Σ_targets max(0, e/tol − 1) + max(0, e_dir/tol_dir − 1), the errors of
//! the inverse-kinematics solution in units of their tolerances (a target with no
//! admissible start counts [`UNREACHABLE`]). Feasible designs (c = r = 0) rank by their
//! least margin m = min(snap, strain, clearance), higher better, the clearance margin
//! relative to max(min_clearance, 1 mm).
//!
//! **Reaching** uses the task's model through [`InverseKinematics`] within the stroke
//! ([`InverseKinematics::with_stroke`]) and, with obstacles, the minimum clearance: every
//! iterate is a stable equilibrium (torsion model) clear of the obstacles.

use nalgebra::Vector3;
use rayon::prelude::*;

use super::{DesignTask, SnapCheck, SnapOptions, nesting_margin, snap_check, strain_margin};
use crate::{
    Actuation, IkOptions, IkTarget, InverseKinematics, MAX_TUBES, MechanicsError, Options, Robot,
    TranslationBox, Tube,
};

/// The reach violation of a target no start could be tried for (in tolerances).
pub const UNREACHABLE: f64 = 1e3;

/// Variables per tube: curvature, curved length, straight length.
pub const VARIABLES_PER_TUBE: usize = 3;

/// The continuous design variables of one stock set.
#[derive(Debug, Clone)]
pub struct DesignSpace<'a> {
    task: &'a DesignTask,
    sizes: Vec<usize>,
    bounds: Vec<[f64; 2]>,
}

impl<'a> DesignSpace<'a> {
    /// The variables of `task` with stock sizes `sizes` (outermost first, one per tube).
    pub fn new(task: &'a DesignTask, sizes: &[usize]) -> Self {
        let b = &task.bounds;
        let mut bounds = Vec::with_capacity(VARIABLES_PER_TUBE * sizes.len());
        for &size in sizes {
            let limit = task.curvature_limit(size).max(b.curvature.0);
            bounds.push([b.curvature.0, limit]);
            bounds.push([b.curved_length.0, b.curved_length.1]);
            bounds.push([b.straight_length.0, b.straight_length.1]);
        }
        Self {
            task,
            sizes: sizes.to_vec(),
            bounds,
        }
    }

    /// The stock sizes, outermost first.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// (lower, upper) of every variable.
    pub fn bounds(&self) -> &[[f64; 2]] {
        &self.bounds
    }

    /// The robot of variables `x` (lengths repaired as in the module docs) and what
    /// remains of an inner tube's shortfall (m).
    pub fn robot(&self, x: &[f64]) -> Result<(Robot, f64), MechanicsError> {
        let m = &self.task.material;
        let mut tubes: Vec<Tube> = Vec::with_capacity(self.sizes.len());
        let mut shortfall = 0.0;
        for (i, &size) in self.sizes.iter().enumerate() {
            let v = |k: usize| {
                let [lo, hi] = self.bounds[VARIABLES_PER_TUBE * i + k];
                x.get(VARIABLES_PER_TUBE * i + k)
                    .copied()
                    .unwrap_or(lo)
                    .clamp(lo, hi)
            };
            let (curvature, curved, mut straight) = (v(0), v(1), v(2));
            if let Some(outer) = tubes.last() {
                let need = outer.length() - curved;
                if straight < need {
                    straight = need.min(self.bounds[VARIABLES_PER_TUBE * i + 2][1]);
                }
                shortfall += (outer.length() - (straight + curved)).max(0.0);
            }
            let stock = self.task.stock[size];
            tubes.push(Tube {
                outer_diameter: stock.outer_diameter,
                inner_diameter: stock.inner_diameter,
                youngs_modulus: m.youngs_modulus,
                poisson_ratio: m.poisson_ratio,
                straight_length: straight,
                curved_length: curved,
                curvature,
                density: m.density,
            });
        }
        Ok((Robot::new(tubes)?, shortfall))
    }

    /// The variables of a robot with these sizes (its tubes' curvature and lengths).
    pub fn variables(robot: &Robot) -> Vec<f64> {
        robot
            .tubes()
            .iter()
            .flat_map(|t| [t.curvature, t.curved_length, t.straight_length])
            .collect()
    }
}

/// A design's score (module docs): compare with `<` (less is better).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// Constraint violation c (≥ 0).
    pub constraints: f64,
    /// Reach violation r (≥ 0; +∞ where the targets were not tried).
    pub reach: f64,
    /// The least margin m (feasible designs rank by it, higher better).
    pub margin: f64,
}

impl Score {
    /// Whether every constraint holds and every target is reached.
    pub fn feasible(&self) -> bool {
        self.constraints == 0.0 && self.reach == 0.0
    }

    /// The key compared: (c, r, −m), NaN as +∞.
    fn key(&self) -> [f64; 3] {
        let clean = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
        [
            clean(self.constraints),
            clean(self.reach),
            clean(-self.margin),
        ]
    }
}

impl PartialOrd for Score {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        let (a, b) = (self.key(), other.key());
        Some(
            a[0].total_cmp(&b[0])
                .then(a[1].total_cmp(&b[1]))
                .then(a[2].total_cmp(&b[2])),
        )
    }
}

/// One target as the design reaches it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetReach {
    /// The actuation found.
    pub actuation: Actuation,
    /// Tip position error (m).
    pub error: f64,
    /// Tip direction error (rad), if a direction is asked for.
    pub direction_error: Option<f64>,
    /// Both within tolerance (and the clearance kept).
    pub reached: bool,
    /// Clearance to the obstacles there (m), if any.
    pub clearance: Option<f64>,
    /// S of the equilibrium (torsion model).
    pub stability: Option<f64>,
    /// Its share of the reach violation.
    pub excess: f64,
}

/// A design evaluated (module docs).
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// The robot.
    pub robot: Robot,
    /// Its stock sizes, outermost first.
    pub sizes: Vec<usize>,
    /// Each target (empty where the constraints failed first).
    pub targets: Vec<TargetReach>,
    /// The snap check over the stroke.
    pub snap: SnapCheck,
    /// Strain margin (relative), if the strain is limited.
    pub strain: Option<f64>,
    /// Nesting margin (m), two or more tubes.
    pub nesting: Option<f64>,
    /// An inner tube's remaining shortfall (m).
    pub shortfall: f64,
    /// The score.
    pub score: Score,
}

/// Effort of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvaluationOptions {
    /// Inverse kinematics per target (tolerances are set from the target's).
    pub ik: IkOptions,
    /// The models' accuracy.
    pub solver: Options,
    /// The snap check.
    pub snap: SnapOptions,
}

impl Default for EvaluationOptions {
    fn default() -> Self {
        Self {
            // The search ranks an unreached target by its distance: the closest point is
            // not refined (the verification of the best design refines it).
            ik: IkOptions {
                restarts: 2,
                max_iterations: 60,
                refine_closest: false,
                ..IkOptions::default()
            },
            solver: Options::default(),
            snap: SnapOptions::default(),
        }
    }
}

/// A start for every target: rotations 0, translations at the middle of the stroke
/// (clamped into the robot's box).
pub fn default_start(robot: &Robot, stroke: (f64, f64)) -> Actuation {
    let n = robot.len();
    let mut actuation = Actuation::zeros(n);
    if let Ok(b) = TranslationBox::new(robot) {
        let b = b.with_stroke(stroke.0, stroke.1);
        let beta = b.translations(&b.at_fractions(&[0.5; MAX_TUBES]));
        actuation.translations_mut().copy_from_slice(&beta[..n]);
    }
    actuation
}

/// Evaluates the design `robot` (stock `sizes`, inner shortfall `shortfall`) against
/// `task`, starting each target's inverse kinematics from `starts[k]` (or
/// [`default_start`]).
pub fn evaluate(
    task: &DesignTask,
    robot: Robot,
    sizes: &[usize],
    shortfall: f64,
    starts: &[Actuation],
    options: &EvaluationOptions,
) -> Evaluation {
    let strain = task.strain_limit.map(|eps| strain_margin(&robot, eps));
    let nesting = nesting_margin(&robot, task.nesting_gap);
    let snap = snap_check(&robot, task.stroke(), &options.snap);
    let violation = |m: Option<f64>| m.map_or(0.0, |m| (-m).max(0.0));
    let constraints = violation(strain)
        + violation(nesting.map(|m| m / task.nesting_gap.max(1e-4)))
        + violation(Some(snap.margin))
        + shortfall / 0.01;
    let mut evaluation = Evaluation {
        robot,
        sizes: sizes.to_vec(),
        targets: Vec::new(),
        snap,
        strain,
        nesting,
        shortfall,
        score: Score {
            constraints,
            reach: f64::INFINITY,
            margin: f64::NEG_INFINITY,
        },
    };
    if constraints > 0.0 {
        return evaluation;
    }
    evaluation.targets = reach_targets(task, &evaluation.robot, starts, options);
    let reach = evaluation.targets.iter().map(|t| t.excess).sum();
    let clearance_scale = task.min_clearance.max(1e-3);
    let clearance = evaluation
        .targets
        .iter()
        .filter_map(|t| t.clearance)
        .map(|c| (c - task.min_clearance) / clearance_scale)
        .fold(f64::INFINITY, f64::min);
    let margin = [Some(snap.margin), strain, Some(clearance)]
        .into_iter()
        .flatten()
        .fold(1.0, f64::min);
    evaluation.score = Score {
        constraints,
        reach,
        margin,
    };
    evaluation
}

/// Every target reached by inverse kinematics (in parallel; each seeded by its index).
fn reach_targets(
    task: &DesignTask,
    robot: &Robot,
    starts: &[Actuation],
    options: &EvaluationOptions,
) -> Vec<TargetReach> {
    let fallback = default_start(robot, task.stroke());
    task.targets
        .par_iter()
        .enumerate()
        .map(|(k, target)| {
            let ik_options = IkOptions {
                tolerance: 0.5 * target.tolerance,
                direction_tolerance: 0.5 * target.angle_tolerance,
                seed: options.ik.seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
                ..options.ik
            };
            let start = starts
                .get(k)
                .filter(|s| s.len() == robot.len())
                .unwrap_or(&fallback);
            reach_one(
                task,
                robot,
                target.position,
                target.direction,
                start,
                ik_options,
                options,
            )
            .unwrap_or(TargetReach {
                actuation: *start,
                error: f64::INFINITY,
                direction_error: None,
                reached: false,
                clearance: None,
                stability: None,
                excess: UNREACHABLE,
            })
        })
        .collect()
}

fn reach_one(
    task: &DesignTask,
    robot: &Robot,
    position: Vector3<f64>,
    direction: Option<Vector3<f64>>,
    start: &Actuation,
    ik_options: IkOptions,
    options: &EvaluationOptions,
) -> Result<TargetReach, MechanicsError> {
    let (lower, upper) = task.stroke();
    let mut ik = InverseKinematics::new(robot, &task.model, &options.solver, ik_options)?
        .with_stroke(lower, upper);
    if let Some(obstacles) = &task.obstacles {
        ik = ik.with_clearance(obstacles, task.min_clearance);
    }
    let solution = ik.solve(
        &IkTarget {
            position,
            direction,
        },
        start,
    )?;
    let tolerance = 2.0 * ik_options.tolerance;
    let angle_tolerance = 2.0 * ik_options.direction_tolerance;
    let mut excess = (solution.residual / tolerance - 1.0).max(0.0);
    if let Some(e) = solution.direction_error {
        excess += (e / angle_tolerance - 1.0).max(0.0);
    }
    let clearance = solution.clearance.map(|c| c.distance);
    let clear = clearance.is_none_or(|c| c >= task.min_clearance);
    if !clear {
        excess += 1.0;
    }
    Ok(TargetReach {
        actuation: solution.actuation,
        error: solution.residual,
        direction_error: solution.direction_error,
        reached: excess == 0.0,
        clearance,
        stability: solution.stability(),
        excess,
    })
}
