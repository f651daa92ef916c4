//! `ctr ik`: the rule on its options, and the path from a robot, a model and targets to
//! the report ([`ctr_mechanics::InverseKinematics`], one target or a path of targets
//! followed in order, each warm-started from the previous solution).

use ctr_mechanics::{IkOptions, IkTarget, InverseKinematics, ModelKind, Obstacles, Options};
use microkin_report::ctr::{IkReport, PathReport};

use super::RobotInput;
use crate::failure::Failure;

/// Obstacles the robot must keep clear of and the least clearance (m).
pub type ClearanceLimit<'a> = Option<(&'a Obstacles, f64)>;

/// The solver's options: `tolerance` (m, the option named `option` in messages) finite and
/// positive, `restarts` random starts from `seed`.
pub fn ik_options(
    option: &str,
    tolerance: f64,
    restarts: usize,
    seed: u64,
) -> Result<IkOptions, Failure> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(Failure::input(format!(
            "{option}: expected a finite length > 0 (m), got {tolerance}"
        )));
    }
    Ok(IkOptions {
        tolerance,
        restarts,
        seed,
        ..IkOptions::default()
    })
}

/// The solver for `input`'s robot with `model`, kept clear of the obstacles of `limit`.
fn solver<'a>(
    input: &'a RobotInput,
    model: &ModelKind,
    options: IkOptions,
    limit: ClearanceLimit<'a>,
) -> Result<InverseKinematics<'a>, Failure> {
    let ik = InverseKinematics::new(&input.robot, model, &Options::default(), options)
        .map_err(|err| input.failure(&err))?;
    Ok(match limit {
        Some((obstacles, minimum)) => ik.with_clearance(obstacles, minimum),
        None => ik,
    })
}

/// One target solved from the file's actuation: the report of `ctr ik --target`.
pub fn solve_one(
    input: &RobotInput,
    model: &ModelKind,
    options: IkOptions,
    target: &IkTarget,
    limit: ClearanceLimit<'_>,
) -> Result<IkReport, Failure> {
    let ik = solver(input, model, options, limit)?;
    let solution = ik
        .solve(target, &input.actuation)
        .map_err(|err| input.failure(&err))?;
    Ok(IkReport::new(model, *target, solution))
}

/// The targets followed in order from the file's actuation: the report of
/// `ctr ik --targets`.
pub fn follow(
    input: &RobotInput,
    model: &ModelKind,
    options: IkOptions,
    targets: &[IkTarget],
    limit: ClearanceLimit<'_>,
) -> Result<PathReport, Failure> {
    let ik = solver(input, model, options, limit)?;
    let solutions = ik
        .follow(targets, &input.actuation)
        .map_err(|err| input.failure(&err))?;
    Ok(PathReport::new(model, targets, solutions))
}
