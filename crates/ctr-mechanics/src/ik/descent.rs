//! One damped least-squares descent of inverse kinematics (module docs of [`super`]): the
//! model and its Jacobian at each iterate, the clearance rule, the step in the solver's
//! coordinates (rotations, then the translation box), and the least-energy check of the
//! result.

use nalgebra::{Isometry3, SMatrix, SVector, Vector3};

use super::{ClearanceConstraint, IkSolution, IkTarget, InverseKinematics, wrap};
use crate::jacobian::state_jacobian;
use crate::jacobian::torsion_group_jacobian;
use crate::model::{self, State};
use crate::{
    Actuation, ActuationMatrix, Clearance, MAX_ACTUATIONS, MAX_TUBES, MechanicsError, ModelKind,
    Rule, TipJacobian, TorsionModel, UniquenessTest,
};

/// How much farther from the target (m) a trial's solve may put the tip than the current
/// point's before it is rejected without its Jacobian: far above the difference between
/// the tips of the solve and of the Jacobian's integration (both at the solver's
/// tolerance), so that only trials that the completed evaluation would reject too are
/// screened out.
const SCREEN_SLACK: f64 = 1e-8;

/// Most IVP evaluations of a trial step's warm torsion solve. Newton from the
/// predictor converges in 2–4 where the step is within reach of the linearisation; a
/// trial that needs more is a step too long (or across a fold), rejected like one that
/// raises the cost, so the damping shortens it instead of Newton wandering for up to
/// [`crate::TorsionOptions::max_iterations`] damped iterations.
const TRIAL_EVALUATIONS: usize = 8;

/// A descent stops when its cost has fallen by less than [`STALL_DECREASE`] over this
/// many iterations: it is blocked (at a fold, where trials fail, or at a local minimum
/// of the distance) and the remaining iterations are better spent on another start. The
/// refinement of the closest point ([`Start::Closest`]) has none left: it stops when the
/// distance has fallen by less than the tolerance over the window.
const STALL_WINDOW: usize = 10;

/// The relative decrease of the cost over [`STALL_WINDOW`] iterations below which a
/// descent is blocked.
const STALL_DECREASE: f64 = 0.01;

/// A descent that reaches the target polishes on to this fraction of the tolerances (one
/// or two more iterations where Gauss–Newton converges quadratically), so that the tip
/// found does not depend on the path to it beyond a small fraction of the tolerance.
const POLISH: f64 = 1e-3;

/// Turns per-tube translation columns n…2n−1 of ∂(p, ω)/∂(α, β) into group columns:
/// column n + k becomes the sum of tubes k…n−1's, the motion of that group together (the
/// columns [`torsion_group_jacobian`] integrates directly).
fn group_columns(j: &mut ActuationMatrix, n: usize) {
    let mut tail = SVector::<f64, 6>::zeros();
    for i in (0..n).rev() {
        tail += j.column(n + i);
        j.set_column(n + i, &tail);
    }
}

/// Where a descent starts, which decides how it begins and whether it may stall.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Start {
    /// The given actuation (warm-started where an equilibrium is given).
    Given,
    /// A random restart ([`InverseKinematics::evaluate_restart`]).
    Random,
    /// The closest point of starts none of which reached: refined until it gains less than
    /// the tolerance over [`STALL_WINDOW`] iterations, as no other start is left to spend
    /// the iterations on.
    Closest,
}

/// A model evaluation at one point.
#[derive(Debug, Clone, Copy)]
pub(super) struct Evaluation {
    /// The tip and ∂(p, ω)/∂(α, β) there, with translation columns per group of tubes
    /// k…n−1 (see [`group_columns`]).
    jacobian: TipJacobian,
    equilibrium: State,
    clearance: Option<Clearance>,
    residual: SVector<f64, 6>,
    cost: f64,
}

impl InverseKinematics<'_> {
    /// Writes the actuation of point `z` into `actuation` (sized already: no allocation).
    fn write_actuation(&self, z: &[f64; MAX_ACTUATIONS], actuation: &mut Actuation) {
        let n = self.bounds.len();
        let mut x = [0.0; MAX_TUBES];
        x[..n].copy_from_slice(&z[n..2 * n]);
        let beta = self.bounds.translations(&x);
        actuation.rotations_mut().copy_from_slice(&z[..n]);
        actuation.translations_mut().copy_from_slice(&beta[..n]);
    }

    fn residual(&self, target: &IkTarget, tip: &Isometry3<f64>) -> SVector<f64, 6> {
        let mut r = SVector::<f64, 6>::zeros();
        let p = tip.translation.vector;
        r.fixed_rows_mut::<3>(0).copy_from(&(target.position - p));
        if let Some(d) = target.direction {
            let t = tip.rotation * Vector3::z();
            r.fixed_rows_mut::<3>(3)
                .copy_from(&(self.options.direction_weight * (d - t)));
        }
        r
    }

    /// The model at `actuation` (warm-started from `warm` where given), its Jacobian at
    /// the solver's tolerance and, under a clearance constraint, its clearance; an error
    /// where the equilibrium is unstable or the clearance too small.
    pub(super) fn evaluate(
        &self,
        target: &IkTarget,
        actuation: &Actuation,
        warm: Option<&State>,
    ) -> Result<Evaluation, MechanicsError> {
        let (state, _) = self.equilibrium(actuation, warm, usize::MAX)?;
        self.complete(target, actuation, state)
    }

    /// The evaluation at a random restart `actuation`. Any stable equilibrium will do as
    /// the branch to follow (the least-energy check comes at the end, [`Self::settle`]),
    /// so for the torsion model the one from zero twist, and where that does not converge
    /// to a stable equilibrium (near a fold, where the descent could not go far anyway)
    /// the restart is skipped rather than paying for a search. The loaded model starts
    /// from its decided equilibrium.
    pub(super) fn evaluate_restart(
        &self,
        target: &IkTarget,
        actuation: &Actuation,
    ) -> Result<Evaluation, MechanicsError> {
        if self.model != ModelKind::Torsion {
            return self.evaluate(target, actuation, None);
        }
        let model = TorsionModel::new(self.robot, actuation, self.solver.torsion);
        match model.solve_zero_twist(actuation.rotations()) {
            Ok(eq) if eq.is_stable() => self.complete(target, actuation, State::Torsion(eq)),
            // Zero twist does not converge or is unstable here: near a fold, a poor start.
            _ => Err(MechanicsError::NoStableEquilibrium { found: 0 }),
        }
    }

    /// The equilibrium at `actuation` (warm-started from `warm` where given) and the tip
    /// its solve returned; an error where it is unstable. A warm torsion solve that needs
    /// more than `budget` evaluations fails (see [`TRIAL_EVALUATIONS`]).
    fn equilibrium(
        &self,
        actuation: &Actuation,
        warm: Option<&State>,
        budget: usize,
    ) -> Result<(State, Isometry3<f64>), MechanicsError> {
        let (state, tip) = match (&self.model, warm) {
            (ModelKind::Torsion, Some(State::Torsion(previous))) => {
                let eq = TorsionModel::new(self.robot, actuation, self.solver.torsion)
                    .solve_near_within(actuation.rotations(), previous, budget)?;
                (State::Torsion(eq), eq.tip)
            }
            (_, Some(previous)) => {
                let solved =
                    model::solve_near(self.robot, actuation, &self.model, &self.solver, previous)?;
                (solved.state, solved.tip)
            }
            (_, None) => {
                let solved =
                    model::solve_decided(self.robot, actuation, &self.model, &self.solver, None)?;
                (solved.state, solved.tip)
            }
        };
        match state {
            State::Torsion(eq) if !eq.is_stable() => {
                Err(MechanicsError::NoStableEquilibrium { found: 1 })
            }
            State::Loaded(eq) if !eq.is_stable() => {
                Err(MechanicsError::NoStableLoadedEquilibrium { found: 1 })
            }
            state => Ok((state, tip)),
        }
    }

    /// The evaluation at the equilibrium `state` of `actuation`: its Jacobian (the
    /// actuation columns alone for the torsion model, which is all the step needs), the
    /// clearance under a constraint, the residual and the cost.
    fn complete(
        &self,
        target: &IkTarget,
        actuation: &Actuation,
        state: State,
    ) -> Result<Evaluation, MechanicsError> {
        let jacobian = match (&self.model, &state) {
            (ModelKind::Torsion, State::Torsion(eq)) => torsion_group_jacobian(
                self.robot,
                actuation,
                &eq.tip_angles,
                self.solver.torsion.tolerance,
            )?,
            _ => {
                let mut j =
                    state_jacobian(self.robot, actuation, &self.model, &self.solver, &state)?;
                group_columns(&mut j.actuation, self.bounds.len());
                j
            }
        };
        let clearance = match &self.clearance {
            None => None,
            Some(constraint) => Some(self.clearance_of(constraint, actuation, &state)?),
        };
        let residual = self.residual(target, &jacobian.tip);
        Ok(Evaluation {
            jacobian,
            equilibrium: state,
            clearance,
            residual,
            cost: residual.norm_squared(),
        })
    }

    /// A trial step's evaluation, or None where it is rejected: unsolvable (within
    /// [`TRIAL_EVALUATIONS`] for the torsion model), unstable, or
    /// (judged from the tip of its solve, before the Jacobian is computed) farther from
    /// the target than `current` by more than [`SCREEN_SLACK`]. Within the slack the
    /// decision is taken on the completed evaluation's tip, as for every accepted step.
    fn trial(
        &self,
        target: &IkTarget,
        actuation: &Actuation,
        current: &Evaluation,
    ) -> Option<Evaluation> {
        let (state, tip) = self
            .equilibrium(actuation, Some(&current.equilibrium), TRIAL_EVALUATIONS)
            .ok()?;
        let screened = self.residual(target, &tip).norm();
        if screened >= current.cost.sqrt() + SCREEN_SLACK {
            return None;
        }
        self.complete(target, actuation, state).ok()
    }

    /// The clearance at `actuation`, an error if below the minimum.
    fn clearance_of(
        &self,
        constraint: &ClearanceConstraint<'_>,
        actuation: &Actuation,
        state: &State,
    ) -> Result<Clearance, MechanicsError> {
        let backbone = model::backbone(
            self.robot,
            actuation,
            &self.model,
            &self.solver,
            state,
            self.options.clearance_samples,
        )?;
        match constraint
            .obstacles
            .clearance(self.robot, actuation, &backbone)
        {
            Some(c) if c.distance >= constraint.minimum => Ok(c),
            other => Err(MechanicsError::ClearanceBelowMinimum {
                clearance: other.map_or(f64::NAN, |c| c.distance),
                minimum: constraint.minimum,
            }),
        }
    }

    /// ∂(p, w·t)/∂z in the solver's coordinates (α, then the box coordinates).
    fn model_jacobian(&self, target: &IkTarget, e: &Evaluation) -> SMatrix<f64, 6, MAX_ACTUATIONS> {
        let n = self.bounds.len();
        let j = &e.jacobian.actuation;
        let mut a = SMatrix::<f64, 6, MAX_ACTUATIONS>::zeros();
        for c in 0..n {
            a.set_column(c, &j.column(c).into_owned());
        }
        // β_i = x_0 − Σ_{1≤k≤i} d_k: x_0 moves every tube (group 0), d_k group k back.
        a.set_column(n, &j.column(n).into_owned());
        for k in 1..n {
            a.set_column(n + k, &(-j.column(n + k)));
        }
        if target.direction.is_some() {
            // Rows 3..6: w·∂t = w·(ω × t) = −w·[t]× ω.
            let t = e.jacobian.tip.rotation * Vector3::z();
            let w = self.options.direction_weight;
            for c in 0..2 * n {
                let omega = Vector3::new(a[(3, c)], a[(4, c)], a[(5, c)]);
                let dt = w * omega.cross(&t);
                a[(3, c)] = dt.x;
                a[(4, c)] = dt.y;
                a[(5, c)] = dt.z;
            }
        } else {
            for c in 0..2 * n {
                for r in 3..6 {
                    a[(r, c)] = 0.0;
                }
            }
        }
        a
    }

    fn within(&self, target: &IkTarget, tip: &Isometry3<f64>, fraction: f64) -> bool {
        let (residual, direction, _) = self.reached(target, tip);
        residual <= fraction * self.options.tolerance
            && direction.is_none_or(|e| e <= fraction * self.options.direction_tolerance)
    }

    fn reached(&self, target: &IkTarget, tip: &Isometry3<f64>) -> (f64, Option<f64>, bool) {
        let residual = (target.position - tip.translation.vector).norm();
        let direction = target.direction.map(|d| {
            let t = tip.rotation * Vector3::z();
            t.cross(&d).norm().atan2(t.dot(&d))
        });
        let reached = residual <= self.options.tolerance
            && direction.is_none_or(|e| e <= self.options.direction_tolerance);
        (residual, direction, reached)
    }

    /// One damped least-squares descent from `z`: the point it ends at, its iterations
    /// and whether the stall rule stopped it (rather than convergence, the damping or the
    /// iteration budget).
    pub(super) fn descend(
        &self,
        target: &IkTarget,
        mut z: [f64; MAX_ACTUATIONS],
        warm: Option<&State>,
        start: Start,
    ) -> Result<(IkSolution, usize, bool), MechanicsError> {
        let n = self.bounds.len();
        let m = 2 * n;
        let mut actuation = Actuation::zeros(n);
        self.write_actuation(&z, &mut actuation);
        let mut current = if start == Start::Random {
            self.evaluate_restart(target, &actuation)?
        } else {
            self.evaluate(target, &actuation, warm)?
        };
        let mut lambda = 1e-3;
        let mut iterations = 0;
        let mut stalls = 0;
        let mut blocked = false;
        // The cost at the last STALL_WINDOW iterations (a ring).
        let mut history = [f64::INFINITY; STALL_WINDOW];
        while iterations < self.options.max_iterations {
            if iterations >= STALL_WINDOW {
                let before = history[iterations % STALL_WINDOW];
                let stalled = match start {
                    // Judged to the tolerance: finer gains do not change the answer.
                    Start::Closest => current.cost.sqrt() > before.sqrt() - self.options.tolerance,
                    Start::Given | Start::Random => current.cost > (1.0 - STALL_DECREASE) * before,
                };
                if stalled {
                    blocked = true;
                    break;
                }
            }
            history[iterations % STALL_WINDOW] = current.cost;
            // Polish while it is cheap (quadratic convergence).
            if self.within(target, &current.jacobian.tip, POLISH) {
                break;
            }
            iterations += 1;
            let a = self.model_jacobian(target, &current);
            let mut normal = a.transpose() * a;
            let mut g = a.transpose() * current.residual;
            // Translation coordinates held at a bound that the descent direction pushes
            // through stay there this step (an active set), so the step of the others is
            // not spoiled by the clamp.
            for k in 0..n {
                let (lo, hi) = self.bounds.bounds(k);
                let v = z[n + k];
                let slack = 1e-12 * (hi - lo).abs().max(1e-300);
                if (v <= lo + slack && g[n + k] < 0.0) || (v >= hi - slack && g[n + k] > 0.0) {
                    g[n + k] = 0.0;
                    for c in 0..MAX_ACTUATIONS {
                        normal[(n + k, c)] = 0.0;
                        normal[(c, n + k)] = 0.0;
                    }
                }
            }
            let scale = (0..m)
                .map(|k| normal[(k, k)])
                .fold(0.0, f64::max)
                .max(1e-300);
            for k in 0..MAX_ACTUATIONS {
                if k < m && normal[(k, k)] > 0.0 {
                    normal[(k, k)] += lambda * (normal[(k, k)] + 1e-9 * scale);
                } else {
                    normal[(k, k)] = 1.0;
                }
            }
            let Some(step) = normal.cholesky().map(|c| c.solve(&g)) else {
                lambda *= 4.0;
                continue;
            };
            let mut trial = z;
            for k in 0..m {
                trial[k] += step[k];
            }
            let mut x = [0.0; MAX_TUBES];
            x[..n].copy_from_slice(&trial[n..m]);
            self.bounds.clamp(&mut x);
            trial[n..m].copy_from_slice(&x[..n]);
            self.write_actuation(&trial, &mut actuation);
            match self.trial(target, &actuation, &current) {
                Some(e) if e.cost < current.cost => {
                    let decrease = current.cost - e.cost;
                    stalls = if decrease <= 1e-12 * current.cost {
                        stalls + 1
                    } else {
                        0
                    };
                    current = e;
                    z = trial;
                    // Wrap the rotations (and the tip angles with them).
                    for (i, angle) in z.iter_mut().enumerate().take(n) {
                        let wrapped = wrap(*angle);
                        let shift = wrapped - *angle;
                        *angle = wrapped;
                        current.equilibrium.shift_rotation(i, shift);
                    }
                    lambda = (lambda / 3.0).max(1e-12);
                    if stalls >= 3 {
                        break;
                    }
                }
                _ => {
                    lambda *= 4.0;
                    if lambda > 1e12 {
                        break;
                    }
                }
            }
        }
        self.write_actuation(&z, &mut actuation);
        let (residual, direction_error, reached) = self.reached(target, &current.jacobian.tip);
        Ok((
            IkSolution {
                actuation,
                tip: current.jacobian.tip,
                residual,
                direction_error,
                reached,
                iterations,
                starts: 1,
                equilibrium: match current.equilibrium {
                    State::Torsion(eq) => Some(eq),
                    _ => None,
                },
                loaded: match current.equilibrium {
                    State::Loaded(eq) => Some(eq),
                    _ => None,
                },
                clearance: current.clearance,
                rule: None,
            },
            iterations,
            blocked,
        ))
    }

    /// The solution a descent ended at, with the equilibrium `ctr shape` returns there:
    /// the least-energy stable one. The certificate proves the equilibrium followed the
    /// only one; otherwise the full search decides, and where its tip differs, the tip,
    /// errors and clearance are the search's (the target may then count as not reached).
    pub(super) fn settle(
        &self,
        target: &IkTarget,
        mut solution: IkSolution,
    ) -> Result<IkSolution, MechanicsError> {
        if self.model == ModelKind::Bending {
            return Ok(solution);
        }
        let actuation = solution.actuation;
        if self.model == ModelKind::Torsion
            && UniquenessTest::new(self.robot, &actuation).at(actuation.rotations())
        {
            solution.rule = Some(Rule::Certified);
            return Ok(solution);
        }
        solution.rule = Some(Rule::Searched);
        let least = model::solve(self.robot, &actuation, &self.model, &self.solver)?;
        if (least.tip.translation.vector - solution.tip.translation.vector).norm() > 1e-8 {
            solution.tip = least.tip;
            solution.clearance = match &self.clearance {
                Some(c) => self.clearance_of(c, &actuation, &least.state).ok(),
                None => None,
            };
            let (residual, direction_error, reached) = self.reached(target, &least.tip);
            solution.residual = residual;
            solution.direction_error = direction_error;
            solution.reached = reached;
            match least.state {
                State::Torsion(eq) => solution.equilibrium = Some(eq),
                State::Loaded(eq) => solution.loaded = Some(eq),
                State::Bending => {}
            }
        }
        Ok(solution)
    }
}
