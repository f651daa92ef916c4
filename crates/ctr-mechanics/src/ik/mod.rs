//! Inverse kinematics: the actuation (α, β) that puts the tip at a target position, and
//! optionally points the tip's z axis along a target direction.
//!
//! Damped least squares (Levenberg–Marquardt with Marquardt's diagonal scaling and
//! adaptive damping λ: ÷3 after a step that lowers the cost, ×4 after one that does not)
//! on the residual r = (p* − p, w·(d* − t)), t = R·e_z the tip tangent and w a length
//! (m/rad) that weighs direction against position. The Jacobian is
//! [`crate::bending_jacobian`], [`crate::torsion_jacobian`] or, under a load,
//! the actuation columns of [`crate::loaded_jacobian`] (central differences of
//! warm-started solves, without its error estimate), with the direction rows
//! ∂t = ω × t. Translations move in the box coordinates of [`TranslationBox`] and every
//! trial point is clamped into the box, so each iterate satisfies docs/formats.md's constraints
//! (β ≤ 0, bases and tips in order, every tube reaching the plate). A box coordinate at a
//! bound that the gradient pushes through is held there for the step (an active set), so
//! the clamp does not spoil the other coordinates' step. The translation columns are those
//! of group motions in box coordinates (a coordinate moves tubes k…n−1 together): the
//! torsion model integrates them ([`crate::torsion_jacobian`]'s module docs: with the tips
//! aligned, at the box's bound, the sum of per-tube one-sided columns is not the derivative
//! of moving tubes together), the other models sum their per-tube columns. Rotations are
//! wrapped into (−π, π] after each accepted step (the models are 2π-periodic in every α).
//! A reaching descent polishes to 0.1 % of the tolerances; a descent whose cost falls by
//! less than 1 % over 10 iterations stops (blocked at a fold, at a bound or at a local
//! minimum of the distance). The same descent serves every model.
//!
//! Several starts: the given actuation first, then `restarts` seeded random feasible
//! actuations, stopping at the first that reaches the target; otherwise the closest point
//! found is returned with `reached: false` (an unreachable target is not an error). For
//! the torsion and loaded models a restart first runs the bending-only descent from its
//! random point (microseconds), and the model's descent starts where that ends: where
//! tubes twist little and the load is small, the tip there is already near the target.
//!
//! Torsion model: every iterate must be a stable equilibrium (S > 0), warm-started from the
//! previous iterate (a trial's Newton solve gets 8 evaluations: one that needs more is a
//! step too long); a step into an unstable or unsolvable configuration is rejected like
//! one that raises the cost, so the path the solver follows never crosses a fold (where
//! the robot would snap). A random restart starts from the zero-twist equilibrium (any
//! stable branch will do there) and is skipped where that is not stable. The final
//! actuation of a start that reaches the target is re-solved with the full equilibrium
//! search (unless the uniqueness certificate holds there: then the equilibrium followed is
//! the only one), and its least-energy stable equilibrium (the one `ctr shape` returns) is
//! the result: if the solver had followed another branch, the tip reported is that
//! least-energy one and the target counts as not reached from this start. Where no start
//! reaches, only the closest one found gets that check. The loaded
//! model ([`crate::ModelKind::Loaded`]: one fixed load, e.g. gravity or a tip force from
//! tissue) follows the same rules with its own stability test and least-energy equilibrium.
//!
//! An optional minimum clearance to obstacles ([`InverseKinematics::with_clearance`],
//! [`Obstacles::clearance`] of the backbone sampled at [`CLEARANCE_SAMPLES`] points per
//! section) is a further rejection rule: every accepted point keeps the robot at least
//! that far from the mesh, and starts that violate it are skipped.

use nalgebra::{Isometry3, Vector3};

use microkin_rng::SplitMix64;

use crate::model::State;
use crate::{
    Actuation, Clearance, Equilibrium, LoadedEquilibrium, MAX_ACTUATIONS, MAX_COORDINATE,
    MAX_TUBES, MechanicsError, ModelKind, Obstacles, Options, Robot, Rule, TranslationBox,
};

mod descent;

use descent::Start;

/// Backbone points per section where the clearance constraint is evaluated (default of
/// [`IkOptions::clearance_samples`]).
pub const CLEARANCE_SAMPLES: usize = 8;

/// A target: a tip position (m, base frame) and optionally a tip direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkTarget {
    /// Desired tip position (m).
    pub position: Vector3<f64>,
    /// Desired tip z axis (any non-zero length; normalised).
    pub direction: Option<Vector3<f64>>,
}

impl IkTarget {
    /// The target with its direction normalised, or why it is invalid: a position
    /// coordinate that is not finite or beyond ±[`MAX_COORDINATE`] m (no robot reaches
    /// there, and squared distances would overflow), a zero or overflowing direction.
    pub fn checked(&self) -> Result<Self, MechanicsError> {
        let p = self.position;
        if let Some(bad) = p
            .iter()
            .find(|v| !(v.is_finite() && v.abs() <= MAX_COORDINATE))
        {
            return Err(MechanicsError::InvalidTarget {
                field: "position",
                value: *bad,
            });
        }
        let direction = match self.direction {
            None => None,
            Some(d) => {
                let norm = d.norm();
                if !(norm.is_finite() && norm > 0.0) {
                    return Err(MechanicsError::InvalidTarget {
                        field: "direction",
                        value: norm,
                    });
                }
                Some(d / norm)
            }
        };
        Ok(Self {
            position: p,
            direction,
        })
    }
}

/// Tolerances and effort of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// The target is reached when the position error is at most this (m).
    pub tolerance: f64,
    /// … and the direction error at most this (rad), when a direction is asked for.
    pub direction_tolerance: f64,
    /// Length weighing direction against position in the residual (m per rad).
    pub direction_weight: f64,
    /// Most Levenberg–Marquardt iterations per start.
    pub max_iterations: usize,
    /// Random starts tried after the given one.
    pub restarts: usize,
    /// Seed of the random starts.
    pub seed: u64,
    /// Backbone points per section where a minimum clearance is checked.
    pub clearance_samples: usize,
    /// Whether the closest point of a target no start reached is refined by one more
    /// descent when the stall rule stopped it (what `ctr ik` reports for an unreachable
    /// target); a search that only ranks candidates by that distance may skip the cost.
    pub refine_closest: bool,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            direction_tolerance: 1e-6,
            direction_weight: 0.05,
            max_iterations: 100,
            restarts: 8,
            seed: 1,
            clearance_samples: CLEARANCE_SAMPLES,
            refine_closest: true,
        }
    }
}

/// The result of one inverse-kinematics solve.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// The actuation found (feasible; rotations in (−π, π]).
    pub actuation: Actuation,
    /// The tip frame there.
    pub tip: Isometry3<f64>,
    /// Distance from the tip to the target position (m).
    pub residual: f64,
    /// Angle between the tip z axis and the target direction (rad), if one was asked for.
    pub direction_error: Option<f64>,
    /// Whether both errors are within tolerance.
    pub reached: bool,
    /// Iterations spent over all starts.
    pub iterations: usize,
    /// Starts tried (the given one, then the random restarts used).
    pub starts: usize,
    /// The equilibrium (torsion model).
    pub equilibrium: Option<Equilibrium>,
    /// The equilibrium (loaded model).
    pub loaded: Option<LoadedEquilibrium>,
    /// The clearance to the obstacles at the solution, when a minimum was asked for.
    pub clearance: Option<Clearance>,
    /// Which rule decided the solution's equilibrium (None for the bending model):
    /// `certified` (the equilibrium followed is provably the only one) or `searched`.
    pub rule: Option<Rule>,
}

impl IkSolution {
    /// S of the equilibrium (None for the bending model).
    pub fn stability(&self) -> Option<f64> {
        self.equilibrium
            .map(|e| e.stability)
            .or(self.loaded.map(|e| e.stability))
    }
}

/// A minimum clearance to obstacles.
#[derive(Debug, Clone, Copy)]
struct ClearanceConstraint<'a> {
    obstacles: &'a Obstacles,
    minimum: f64,
}

/// An inverse-kinematics solver for one robot and model.
#[derive(Debug, Clone)]
pub struct InverseKinematics<'a> {
    robot: &'a Robot,
    model: ModelKind,
    solver: Options,
    options: IkOptions,
    bounds: TranslationBox,
    clearance: Option<ClearanceConstraint<'a>>,
}

/// α wrapped into (−π, π].
fn wrap(angle: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let w = angle - tau * (angle / tau).round();
    if w <= -std::f64::consts::PI {
        w + tau
    } else {
        w
    }
}

impl<'a> InverseKinematics<'a> {
    /// A solver of `model` solved with `solver`; bad input errors: the robot has no
    /// feasible translation (an inner tube shorter than the tube around it), or the model's
    /// load does not fit the robot ([`ModelKind::check`]).
    pub fn new(
        robot: &'a Robot,
        model: &ModelKind,
        solver: &Options,
        options: IkOptions,
    ) -> Result<Self, MechanicsError> {
        model.check(robot)?;
        Ok(Self {
            robot,
            model: *model,
            solver: *solver,
            options,
            bounds: TranslationBox::new(robot)?,
            clearance: None,
        })
    }

    /// Requires every solution (and every iterate) to keep at least `minimum` (m) between
    /// the robot's outer surface and `obstacles`.
    #[must_use]
    pub fn with_clearance(mut self, obstacles: &'a Obstacles, minimum: f64) -> Self {
        self.clearance = Some(ClearanceConstraint { obstacles, minimum });
        self
    }

    /// Keeps every translation within an actuator stroke `lower` ≤ β_i ≤ `upper` (m), at
    /// every iterate and start ([`TranslationBox::with_stroke`]).
    #[must_use]
    pub fn with_stroke(mut self, lower: f64, upper: f64) -> Self {
        self.bounds = self.bounds.with_stroke(lower, upper);
        self
    }

    /// The options in use.
    pub fn options(&self) -> &IkOptions {
        &self.options
    }

    /// Solves for `target` starting from `start` (any actuation with one value per tube;
    /// it is projected onto the feasible set).
    ///
    /// ```
    /// use ctr_mechanics::{Actuation, IkOptions, IkTarget, InverseKinematics, ModelKind,
    ///     Options, Robot, Tube, bending_tip};
    /// let tube = |od: f64, id: f64, ls: f64, kappa: f64| Tube { outer_diameter: od,
    ///     inner_diameter: id, youngs_modulus: 60e9, poisson_ratio: 0.33, straight_length: ls,
    ///     curved_length: 0.05, curvature: kappa, density: None };
    /// let robot = Robot::new(vec![tube(2e-3, 1.6e-3, 0.1, 8.0), tube(1.4e-3, 1e-3, 0.15, 12.0)]).unwrap();
    /// let goal = Actuation::new(&[0.5, -1.0], &[-0.06, -0.09]).unwrap();
    /// let target = IkTarget { position: bending_tip(&robot, &goal).translation.vector, direction: None };
    /// let ik = InverseKinematics::new(&robot, &ModelKind::Bending, &Options::default(),
    ///     IkOptions::default()).unwrap();
    /// let start = Actuation::new(&[0.0, 0.0], &[-0.05, -0.07]).unwrap();
    /// let solution = ik.solve(&target, &start).unwrap();
    /// assert!(solution.reached && solution.residual <= 1e-6);
    /// ```
    pub fn solve(
        &self,
        target: &IkTarget,
        start: &Actuation,
    ) -> Result<IkSolution, MechanicsError> {
        self.solve_with(target, start, None)
    }

    /// [`Self::solve`] with a warm start for the torsion model (`previous`, an equilibrium
    /// at `start`).
    pub fn solve_with(
        &self,
        target: &IkTarget,
        start: &Actuation,
        previous: Option<&Equilibrium>,
    ) -> Result<IkSolution, MechanicsError> {
        self.solve_from_state(target, start, previous.copied().map(State::Torsion))
    }

    /// [`Self::solve_with`] for any model's warm start.
    fn solve_from_state(
        &self,
        target: &IkTarget,
        start: &Actuation,
        previous: Option<State>,
    ) -> Result<IkSolution, MechanicsError> {
        let target = target.checked()?;
        let n = self.bounds.len();
        let mut z = self.point(start);
        let mut rng = SplitMix64::new(self.options.seed);
        let mut best: Option<(IkSolution, bool, bool)> = None;
        let mut iterations = 0;
        let mut last_error = None;
        let mut tried = 0;
        for attempt in 0..=self.options.restarts {
            tried = attempt + 1;
            if attempt > 0 {
                let mut t = [0.0; MAX_TUBES];
                for i in 0..n {
                    z[i] = std::f64::consts::PI * (2.0 * rng.next_f64() - 1.0);
                    t[i] = rng.next_f64();
                }
                let x = self.bounds.at_fractions(&t);
                z[n..2 * n].copy_from_slice(&x[..n]);
                z = self.rigid_start(&target, z);
            }
            let warm = if attempt == 0 {
                previous.as_ref()
            } else {
                None
            };
            let descent = self
                .descend(
                    &target,
                    z,
                    warm,
                    if attempt > 0 {
                        Start::Random
                    } else {
                        Start::Given
                    },
                )
                .and_then(|(followed, used, blocked)| {
                    iterations += used;
                    // Only a start that reached pays for the least-energy check now; the
                    // best of those that did not is checked once, at the end.
                    if followed.reached {
                        self.settle(&target, followed).map(|s| (s, true, blocked))
                    } else {
                        Ok((followed, false, blocked))
                    }
                });
            match descent {
                Ok((solution, checked, blocked)) => {
                    let better = best.as_ref().is_none_or(|(b, _, _)| {
                        solution.reached && !b.reached
                            || solution.reached == b.reached && solution.residual < b.residual
                    });
                    if better {
                        best = Some((solution, checked, blocked));
                    }
                    if best.as_ref().is_some_and(|(b, _, _)| b.reached) {
                        break;
                    }
                }
                Err(err) => last_error = Some(err),
            }
        }
        // (solution, least-energy check done, stopped by the stall rule)
        let best = match best {
            Some((solution, false, blocked)) => {
                let closest = if blocked && self.options.refine_closest {
                    self.refine(&target, solution, &mut iterations)
                } else {
                    solution
                };
                Some(self.settle(&target, closest)?)
            }
            other => other.map(|(solution, _, _)| solution),
        };
        match best {
            Some(mut solution) => {
                solution.iterations = iterations;
                solution.starts = tried;
                Ok(solution)
            }
            None => Err(match last_error {
                Some(MechanicsError::ClearanceBelowMinimum { .. }) | None => {
                    MechanicsError::NoAdmissibleStart {
                        starts: self.options.restarts + 1,
                    }
                }
                Some(err) => err,
            }),
        }
    }

    /// The point the bending-only model's descent from `z` ends at (it costs
    /// microseconds; where tubes twist little and loads are small, the model's tip there is
    /// near the target): a restart's promise. `z` itself where the rigid descent fails, or
    /// for the bending model, whose own descent from `z` that would be.
    fn rigid_start(&self, target: &IkTarget, z: [f64; MAX_ACTUATIONS]) -> [f64; MAX_ACTUATIONS] {
        if self.model == ModelKind::Bending {
            return z;
        }
        let rigid = Self {
            model: ModelKind::Bending,
            ..self.clone()
        };
        match rigid.descend(target, z, None, Start::Given) {
            Ok((solution, _, _)) => self.point(&solution.actuation),
            Err(_) => z,
        }
    }

    /// The closest point `solution` of starts none of which reached, whose descent the
    /// stall rule stopped, refined by a descent from it ([`Start::Closest`], adding its
    /// iterations to `iterations`); `solution` itself where that descent fails.
    fn refine(
        &self,
        target: &IkTarget,
        solution: IkSolution,
        iterations: &mut usize,
    ) -> IkSolution {
        let warm = solution
            .equilibrium
            .map(State::Torsion)
            .or(solution.loaded.map(State::Loaded));
        let z = self.point(&solution.actuation);
        match self.descend(target, z, warm.as_ref(), Start::Closest) {
            Ok((refined, used, _)) => {
                *iterations += used;
                refined
            }
            Err(_) => solution,
        }
    }

    /// The solver's coordinates of `actuation`: rotations wrapped into (−π, π], then the
    /// translations' box coordinates (projected into the box).
    fn point(&self, actuation: &Actuation) -> [f64; MAX_ACTUATIONS] {
        let n = self.bounds.len();
        let mut z = [0.0; MAX_ACTUATIONS];
        for (i, slot) in z.iter_mut().enumerate().take(n) {
            *slot = wrap(actuation.rotations().get(i).copied().unwrap_or(0.0));
        }
        let x = self.bounds.coordinates(actuation.translations());
        z[n..2 * n].copy_from_slice(&x[..n]);
        z
    }

    /// Follows `targets` in order, each solve warm-started from the previous solution
    /// (the first from `start`); random restarts are used only where the warm start does
    /// not reach its target.
    pub fn follow(
        &self,
        targets: &[IkTarget],
        start: &Actuation,
    ) -> Result<Vec<IkSolution>, MechanicsError> {
        let mut results: Vec<IkSolution> = Vec::with_capacity(targets.len());
        let mut current = *start;
        let mut previous: Option<State> = None;
        for target in targets {
            let solution = self.solve_from_state(target, &current, previous)?;
            current = solution.actuation;
            previous = solution
                .equilibrium
                .map(State::Torsion)
                .or(solution.loaded.map(State::Loaded));
            results.push(solution);
        }
        Ok(results)
    }
}
