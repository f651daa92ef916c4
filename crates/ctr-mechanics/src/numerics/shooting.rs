//! The damped shooting-Newton shared by the torsion model ([`crate::TorsionModel`]) and the
//! loaded model ([`crate::LoadedModel`]).
//!
//! Both models are shooting problems r(x) = 0 with an exact Jacobian J = ∂r/∂x from
//! variational equations: x the tip angles ψ_L (and, under a load, the tip orientation), r
//! the base-rotation errors α(x) − α (and the base frame's rotation). Each iteration takes
//! the Newton step δ = −J⁻¹r, or at a singular J (a fold) the Levenberg–Marquardt step
//! δ = −(JᵀJ + μI)⁻¹Jᵀr with μ = [`SINGULAR_DAMPING`]·tr(JᵀJ); scales it down to at most
//! [`MAX_STEP`] rad in any component; and backtracks (halving δ, at most [`BACKTRACKS`]
//! trials) until ‖r‖₂ decreases or max|r| meets the tolerance. Newton stops when
//! max|r| ≤ tolerance. When no trial lowers ‖r‖, Newton has reached the noise of the
//! integration: below the integration tolerance that is convergence, above it a
//! [`MechanicsError::NotConverged`] failure that says how far it got.
//!
//! Models save work in two ways, each deciding from the step size what a trial integrates
//! ([`Detail`]): the torsion model leaves out the tip frame and the energy far from the
//! solution (they do not change the iterates); the loaded model, once steps are below
//! [`CHORD_STEP`], leaves out the variational equations and reuses the last Jacobian (chord
//! steps), refreshing it when a chord step contracts ‖r‖ by less than
//! [`CHORD_CONTRACTION`] or a chord trial is rejected.

use nalgebra::{Const, DimMin, SMatrix, SVector};

use crate::MechanicsError;

/// Largest component of a Newton step (rad); longer steps are scaled down to it.
pub(crate) const MAX_STEP: f64 = 1.0;

/// Trials per iteration: the step, then halvings, before ‖r‖ counts as not decreasing.
pub(crate) const BACKTRACKS: usize = 12;

/// Levenberg–Marquardt damping at a singular Jacobian, relative to tr(JᵀJ).
pub(crate) const SINGULAR_DAMPING: f64 = 1e-6;

/// Steps (rad) below which a model may reuse the last Jacobian (chord steps).
pub(crate) const CHORD_STEP: f64 = 1e-3;

/// A chord step that does not shrink ‖r‖ below this fraction refreshes the Jacobian.
pub(crate) const CHORD_CONTRACTION: f64 = 0.1;

/// Steps (rad) below which trials also integrate what the result needs (the torsion
/// model's tip frame and energy), as convergence is near.
pub(crate) const FINISH_STEP: f64 = 1e-4;

/// What one evaluation integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Detail {
    /// The variational equations (a fresh Jacobian).
    pub(crate) jacobian: bool,
    /// The quantities the result needs beyond r and J.
    pub(crate) extras: bool,
}

/// How one solve runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Settings {
    /// Newton stops at max|r| ≤ this.
    pub(crate) tolerance: f64,
    /// A stall (no trial lowers ‖r‖) below this counts as converged: the integration
    /// tolerance, the noise floor of r.
    pub(crate) stall_tolerance: f64,
    /// Most iterations.
    pub(crate) max_iterations: usize,
    /// Most evaluations (the first, then every trial of every iteration): a budget that
    /// stops a start wandering between backtracks (a search's first pass).
    pub(crate) max_evaluations: usize,
    /// Whether the result needs the extras.
    pub(crate) extras: bool,
}

/// A shooting problem of `D` unknowns (padded: entries beyond the problem's size are 0 in
/// r and identity in J).
pub(crate) trait Shooting<const D: usize> {
    /// A point of the unknowns.
    type Point: Copy;
    /// One evaluation.
    type Eval;
    /// Evaluates r (and what `detail` asks for) at `point`.
    fn evaluate(&self, point: &Self::Point, detail: Detail) -> Result<Self::Eval, MechanicsError>;
    /// r of an evaluation.
    fn residual(&self, eval: &Self::Eval) -> SVector<f64, D>;
    /// J of an evaluation, if it integrated the variational equations.
    fn jacobian(&self, eval: &Self::Eval) -> Option<SMatrix<f64, D, D>>;
    /// Whether an evaluation holds the extras.
    fn has_extras(&self, eval: &Self::Eval) -> bool;
    /// The error of a non-finite extra, if any (checked on evaluations that hold them).
    fn extras_error(&self, eval: &Self::Eval) -> Option<MechanicsError>;
    /// The error of a non-finite r or J.
    fn non_finite(&self) -> MechanicsError;
    /// `point` moved by `step`.
    fn advance(&self, point: &Self::Point, step: &SVector<f64, D>) -> Self::Point;
    /// What a trial after a step of largest component `size` integrates; `chord`: whether
    /// the last chord step contracted well (or none was taken).
    fn trial_detail(&self, size: f64, chord: bool, settings: &Settings) -> Detail;
    /// Whether the solve may stop at `point` before the tolerance: it is so close to a
    /// root found before that it would converge there (a search's later starts).
    fn settled(&self, _point: &Self::Point) -> bool {
        false
    }
}

/// A converged solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Solved<P, E, const D: usize> {
    /// The solution.
    pub(crate) point: P,
    /// Its evaluation (with the extras when the settings asked for them).
    pub(crate) eval: E,
    /// The last fresh Jacobian (at the solution, or at an iterate within a chord step).
    pub(crate) jacobian: SMatrix<f64, D, D>,
    /// Iterations used.
    pub(crate) iterations: usize,
}

/// The Newton step −J⁻¹r, or the Levenberg–Marquardt step at a singular J, with its
/// largest component before scaling; scaled to at most [`MAX_STEP`].
fn step<const D: usize>(
    jacobian: &SMatrix<f64, D, D>,
    r: &SVector<f64, D>,
) -> (SVector<f64, D>, f64)
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    let mut step = match jacobian.lu().solve(&(-r)) {
        Some(step) if step.iter().all(|x| x.is_finite()) => step,
        _ => {
            let jt = jacobian.transpose();
            let mut normal = jt * jacobian;
            let mu = SINGULAR_DAMPING * normal.trace().max(1e-12);
            for k in 0..D {
                normal[(k, k)] += mu;
            }
            normal.lu().solve(&(-(jt * r))).unwrap_or_else(|| -r)
        }
    };
    let big = step.amax();
    if big > MAX_STEP {
        step /= big / MAX_STEP;
    }
    (step, big)
}

/// `point` evaluated with everything (the Jacobian, now fresh, and the extras).
fn complete<S: Shooting<D>, const D: usize>(
    problem: &S,
    point: &S::Point,
    jacobian: &mut SMatrix<f64, D, D>,
) -> Result<S::Eval, MechanicsError> {
    let eval = problem.evaluate(
        point,
        Detail {
            jacobian: true,
            extras: true,
        },
    )?;
    if let Some(fresh) = problem.jacobian(&eval) {
        *jacobian = fresh;
    }
    Ok(eval)
}

/// Damped Newton on `problem` from `start` (module docs). No allocation.
pub(crate) fn solve<S: Shooting<D>, const D: usize>(
    problem: &S,
    start: S::Point,
    settings: &Settings,
) -> Result<Solved<S::Point, S::Eval, D>, MechanicsError>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    let tolerance = settings.tolerance;
    let mut point = start;
    let mut eval = problem.evaluate(
        &point,
        Detail {
            jacobian: true,
            extras: false,
        },
    )?;
    let mut jacobian = problem.jacobian(&eval).unwrap_or_else(SMatrix::identity);
    let mut chord = true;
    let mut norm = problem.residual(&eval).norm();
    let mut iterations = 0;
    let mut evaluations = 1;
    loop {
        let r = problem.residual(&eval);
        let residual = r.amax();
        if !(residual.is_finite() && jacobian.iter().all(|x| x.is_finite())) {
            return Err(problem.non_finite());
        }
        if problem.has_extras(&eval) {
            if let Some(err) = problem.extras_error(&eval) {
                return Err(err);
            }
        }
        if residual <= tolerance && settings.extras && !problem.has_extras(&eval) {
            eval = complete(problem, &point, &mut jacobian)?;
            norm = problem.residual(&eval).norm();
            continue;
        }
        if residual <= tolerance {
            return Ok(Solved {
                point,
                eval,
                jacobian,
                iterations,
            });
        }
        if problem.settled(&point) {
            return Ok(Solved {
                point,
                eval,
                jacobian,
                iterations,
            });
        }
        if iterations >= settings.max_iterations || evaluations >= settings.max_evaluations {
            return Err(MechanicsError::NotConverged {
                residual,
                iterations,
            });
        }
        iterations += 1;
        let (mut delta, size) = step(&jacobian, &r);
        let mut detail = problem.trial_detail(size, chord, settings);
        let mut accepted = false;
        for _ in 0..BACKTRACKS {
            if evaluations >= settings.max_evaluations {
                break;
            }
            evaluations += 1;
            let trial_point = problem.advance(&point, &delta);
            let trial = problem.evaluate(&trial_point, detail)?;
            let trial_r = problem.residual(&trial);
            let trial_norm = trial_r.norm();
            if trial_norm < norm || trial_r.amax() <= tolerance {
                point = trial_point;
                eval = trial;
                match problem.jacobian(&eval) {
                    Some(fresh) => {
                        jacobian = fresh;
                        chord = true;
                    }
                    // The old Jacobian no longer contracts well: refresh it next.
                    None if trial_norm > CHORD_CONTRACTION * norm => chord = false,
                    None => {}
                }
                norm = trial_norm;
                accepted = true;
                break;
            }
            if !detail.jacobian {
                // Retry the same point with a fresh Jacobian before damping.
                detail.jacobian = true;
                continue;
            }
            delta *= 0.5;
        }
        if !accepted {
            // No step lowers ‖r‖: Newton has reached the noise of the integration.
            let residual = problem.residual(&eval).amax();
            if residual > tolerance.max(settings.stall_tolerance) {
                return Err(MechanicsError::NotConverged {
                    residual,
                    iterations,
                });
            }
            if settings.extras && !problem.has_extras(&eval) {
                eval = complete(problem, &point, &mut jacobian)?;
            }
            return Ok(Solved {
                point,
                eval,
                jacobian,
                iterations,
            });
        }
    }
}
