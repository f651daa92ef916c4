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
//! trial point is clamped into the box, so each iterate satisfies SPEC's constraints
//! (β ≤ 0, bases and tips in order, every tube reaching the plate). Rotations are wrapped
//! into (−π, π] after each accepted step (the models are 2π-periodic in every α).
//!
//! Several starts: the given actuation first, then `restarts` seeded random feasible
//! actuations, stopping at the first that reaches the target; otherwise the closest point
//! found is returned with `reached: false` (an unreachable target is not an error).
//!
//! Torsion model: every iterate must be a stable equilibrium (S > 0), warm-started from the
//! previous iterate; a step into an unstable or unsolvable configuration is rejected like
//! one that raises the cost, so the path the solver follows never crosses a fold (where
//! the robot would snap). The final actuation is re-solved with the full equilibrium
//! search, and its least-energy stable equilibrium (the one `ctr shape` returns) is the
//! result: if the solver had followed another branch, the tip reported is that
//! least-energy one and the target counts as not reached from this start. The loaded
//! model ([`IkModel::Loaded`]: one fixed load, e.g. gravity or a tip force from tissue)
//! follows the same rules with its own stability test and least-energy equilibrium.
//!
//! An optional minimum clearance to obstacles ([`InverseKinematics::with_clearance`],
//! [`Obstacles::clearance`] of the backbone sampled at [`CLEARANCE_SAMPLES`] points per
//! section) is a further rejection rule: every accepted point keeps the robot at least
//! that far from the mesh, and starts that violate it are skipped.

use nalgebra::{Isometry3, SMatrix, SVector, Vector3};

use crate::loaded_jacobian::loaded_actuation_jacobian;
use crate::low_discrepancy::{SPLIT_MIX_GAMMA, split_mix_unit};
use crate::{
    Actuation, BendingShape, Clearance, Equilibrium, Load, LoadedEquilibrium, LoadedModel,
    LoadedOptions, MAX_ACTUATIONS, MAX_TUBES, MechanicsError, Obstacles, Robot, TipJacobian,
    TorsionModel, TorsionOptions, TranslationBox, bending_jacobian, torsion_jacobian,
};

/// Backbone points per section where the clearance constraint is evaluated.
pub const CLEARANCE_SAMPLES: usize = 8;

/// The mechanics model inverse kinematics inverts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkModel {
    /// The bending-only (torsionally rigid) model.
    Bending,
    /// The torsionally compliant model, with its solver options.
    Torsion(TorsionOptions),
    /// The externally loaded model under one fixed load, with its solver options.
    Loaded(Load, LoadedOptions),
}

/// A target: a tip position (m, base frame) and optionally a tip direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkTarget {
    /// Desired tip position (m).
    pub position: Vector3<f64>,
    /// Desired tip z axis (any non-zero length; normalised).
    pub direction: Option<Vector3<f64>>,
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
    model: IkModel,
    options: IkOptions,
    bounds: TranslationBox,
    clearance: Option<ClearanceConstraint<'a>>,
}

/// The equilibrium of a twisting model at an iterate: the warm start of the next one.
/// Held inline (not boxed) so that iterations do not allocate.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy)]
enum Twisted {
    Torsion(Equilibrium),
    Loaded(LoadedEquilibrium),
}

impl Twisted {
    /// Follows a wrap of tube `i`'s rotation by `shift` (a multiple of 2π).
    fn shift_rotation(&mut self, i: usize, shift: f64) {
        let (tip_angles, rotations) = match self {
            Twisted::Torsion(eq) => (&mut eq.tip_angles, &mut eq.rotations),
            Twisted::Loaded(eq) => (&mut eq.tip_angles, &mut eq.rotations),
        };
        tip_angles[i] += shift;
        rotations[i] += shift;
    }
}

/// A model evaluation at one point.
#[derive(Debug, Clone, Copy)]
struct Evaluation {
    jacobian: TipJacobian,
    equilibrium: Option<Twisted>,
    clearance: Option<Clearance>,
    residual: SVector<f64, 6>,
    cost: f64,
}

/// SplitMix64 (Steele, Lea & Flood 2014) for the seeded starts.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_f64(&mut self) -> f64 {
        let u = split_mix_unit(self.0);
        self.0 = self.0.wrapping_add(SPLIT_MIX_GAMMA);
        u
    }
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
    /// A solver; an error if the robot has no feasible translation (an inner tube shorter
    /// than the tube around it).
    pub fn new(
        robot: &'a Robot,
        model: IkModel,
        options: IkOptions,
    ) -> Result<Self, MechanicsError> {
        Ok(Self {
            robot,
            model,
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

    /// The options in use.
    pub fn options(&self) -> &IkOptions {
        &self.options
    }

    /// Solves for `target` starting from `start` (any actuation with one value per tube;
    /// it is projected onto the feasible set).
    ///
    /// ```
    /// use ctr_mechanics::{Actuation, IkModel, IkOptions, IkTarget, InverseKinematics, Robot,
    ///     Tube, bending_tip};
    /// let tube = |od: f64, id: f64, ls: f64, kappa: f64| Tube { outer_diameter: od,
    ///     inner_diameter: id, youngs_modulus: 60e9, poisson_ratio: 0.33, straight_length: ls,
    ///     curved_length: 0.05, curvature: kappa, density: None };
    /// let robot = Robot::new(vec![tube(2e-3, 1.6e-3, 0.1, 8.0), tube(1.4e-3, 1e-3, 0.15, 12.0)]).unwrap();
    /// let goal = Actuation::new(&[0.5, -1.0], &[-0.06, -0.09]).unwrap();
    /// let target = IkTarget { position: bending_tip(&robot, &goal).translation.vector, direction: None };
    /// let ik = InverseKinematics::new(&robot, IkModel::Bending, IkOptions::default()).unwrap();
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
        self.solve_from_state(target, start, previous.copied().map(Twisted::Torsion))
    }

    /// [`Self::solve_with`] for any model's warm start.
    fn solve_from_state(
        &self,
        target: &IkTarget,
        start: &Actuation,
        previous: Option<Twisted>,
    ) -> Result<IkSolution, MechanicsError> {
        let target = self.checked_target(target)?;
        let n = self.bounds.len();
        let mut z = [0.0; MAX_ACTUATIONS];
        for (i, slot) in z.iter_mut().enumerate().take(n) {
            *slot = wrap(start.rotations().get(i).copied().unwrap_or(0.0));
        }
        let x = self.bounds.coordinates(start.translations());
        z[n..2 * n].copy_from_slice(&x[..n]);
        let mut rng = SplitMix64(self.options.seed);
        let mut best: Option<IkSolution> = None;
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
            }
            let warm = if attempt == 0 {
                previous.as_ref()
            } else {
                None
            };
            match self.descend(&target, z, warm) {
                Ok((solution, used)) => {
                    iterations += used;
                    let better = best.as_ref().is_none_or(|b| {
                        solution.reached && !b.reached
                            || solution.reached == b.reached && solution.residual < b.residual
                    });
                    if better {
                        best = Some(solution);
                    }
                    if best.as_ref().is_some_and(|b| b.reached) {
                        break;
                    }
                }
                Err(err) => last_error = Some(err),
            }
        }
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

    /// Follows `targets` in order, each solve warm-started from the previous solution
    /// (the first from `start`); random restarts are used only where the warm start does
    /// not reach its target.
    pub fn follow(
        &self,
        targets: &[IkTarget],
        start: &Actuation,
    ) -> Result<Vec<IkSolution>, MechanicsError> {
        let mut results: Vec<IkSolution> = Vec::with_capacity(targets.len());
        let mut current = start.clone();
        let mut previous: Option<Twisted> = None;
        for target in targets {
            let solution = self.solve_from_state(target, &current, previous)?;
            current = solution.actuation.clone();
            previous = solution
                .equilibrium
                .map(Twisted::Torsion)
                .or(solution.loaded.map(Twisted::Loaded));
            results.push(solution);
        }
        Ok(results)
    }

    fn checked_target(&self, target: &IkTarget) -> Result<IkTarget, MechanicsError> {
        let p = target.position;
        if let Some(bad) = p.iter().find(|v| !v.is_finite()) {
            return Err(MechanicsError::InvalidTarget {
                field: "position",
                value: *bad,
            });
        }
        let direction = match target.direction {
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
        Ok(IkTarget {
            position: p,
            direction,
        })
    }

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

    fn evaluate(
        &self,
        target: &IkTarget,
        actuation: &Actuation,
        warm: Option<&Twisted>,
    ) -> Result<Evaluation, MechanicsError> {
        let (jacobian, equilibrium) = match self.model {
            IkModel::Bending => (bending_jacobian(self.robot, actuation), None),
            IkModel::Torsion(options) => {
                let model = TorsionModel::new(self.robot, actuation, options);
                let eq = match warm {
                    Some(Twisted::Torsion(prev)) => {
                        model.solve_near(actuation.rotations(), prev)?
                    }
                    _ => model.solve(actuation.rotations())?.equilibrium,
                };
                if !eq.is_stable() {
                    return Err(MechanicsError::NoStableEquilibrium { found: 1 });
                }
                let j = torsion_jacobian(self.robot, actuation, &eq.tip_angles, options.tolerance)?;
                (j, Some(Twisted::Torsion(eq)))
            }
            IkModel::Loaded(load, options) => {
                let model = LoadedModel::new(self.robot, actuation, &load, options)?;
                let eq = match warm {
                    Some(Twisted::Loaded(prev)) => model.solve_near(actuation.rotations(), prev)?,
                    _ => model.solve(actuation.rotations())?.equilibrium,
                };
                if !eq.is_stable() {
                    return Err(MechanicsError::NoStableLoadedEquilibrium { found: 1 });
                }
                let j = loaded_actuation_jacobian(self.robot, actuation, &load, &eq, options)?;
                (j, Some(Twisted::Loaded(eq)))
            }
        };
        let clearance = match &self.clearance {
            None => None,
            Some(constraint) => {
                Some(self.clearance_of(constraint, actuation, equilibrium.as_ref())?)
            }
        };
        let residual = self.residual(target, &jacobian.tip);
        Ok(Evaluation {
            jacobian,
            equilibrium,
            clearance,
            residual,
            cost: residual.norm_squared(),
        })
    }

    /// The clearance at `actuation`, an error if below the minimum.
    fn clearance_of(
        &self,
        constraint: &ClearanceConstraint<'_>,
        actuation: &Actuation,
        equilibrium: Option<&Twisted>,
    ) -> Result<Clearance, MechanicsError> {
        let point = |frame: &Isometry3<f64>| nalgebra::Point3::from(frame.translation.vector);
        let clearance = match (self.model, equilibrium) {
            (IkModel::Torsion(options), Some(Twisted::Torsion(eq))) => {
                let model = TorsionModel::new(self.robot, actuation, options);
                let profile = model.profile(&eq.tip_angles, CLEARANCE_SAMPLES)?;
                constraint.obstacles.clearance_along(
                    self.robot,
                    actuation,
                    profile.iter().map(|p| (p.s, point(&p.frame))),
                )
            }
            (IkModel::Loaded(load, options), Some(Twisted::Loaded(eq))) => {
                let model = LoadedModel::new(self.robot, actuation, &load, options)?;
                let profile = model.profile(eq, CLEARANCE_SAMPLES)?;
                constraint.obstacles.clearance_along(
                    self.robot,
                    actuation,
                    profile.iter().map(|p| (p.s, point(&p.frame))),
                )
            }
            _ => {
                let shape = BendingShape::new(self.robot, actuation)?;
                constraint.obstacles.clearance(
                    self.robot,
                    actuation,
                    &shape.backbone(CLEARANCE_SAMPLES),
                )
            }
        };
        match clearance {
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
        // β_i = x_0 − Σ_{1≤k≤i} d_k.
        let mut tail = SVector::<f64, 6>::zeros();
        for i in (0..n).rev() {
            tail += j.column(n + i);
            if i == 0 {
                a.set_column(n, &tail);
            } else {
                a.set_column(n + i, &(-tail));
            }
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

    /// One damped least-squares descent from `z`.
    fn descend(
        &self,
        target: &IkTarget,
        mut z: [f64; MAX_ACTUATIONS],
        warm: Option<&Twisted>,
    ) -> Result<(IkSolution, usize), MechanicsError> {
        let n = self.bounds.len();
        let m = 2 * n;
        let mut actuation = Actuation::zeros(n);
        self.write_actuation(&z, &mut actuation);
        let mut current = self.evaluate(target, &actuation, warm)?;
        let mut lambda = 1e-3;
        let mut iterations = 0;
        let mut stalls = 0;
        while iterations < self.options.max_iterations {
            // Polish to 1 % of the tolerances while it is cheap (quadratic convergence).
            if self.within(target, &current.jacobian.tip, 0.01) {
                break;
            }
            iterations += 1;
            let a = self.model_jacobian(target, &current);
            let mut normal = a.transpose() * a;
            let g = a.transpose() * current.residual;
            let scale = (0..m)
                .map(|k| normal[(k, k)])
                .fold(0.0, f64::max)
                .max(1e-300);
            for k in 0..MAX_ACTUATIONS {
                if k < m {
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
            let evaluation = self
                .evaluate(target, &actuation, current.equilibrium.as_ref())
                .ok();
            match evaluation {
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
                        if let Some(eq) = current.equilibrium.as_mut() {
                            eq.shift_rotation(i, shift);
                        }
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
        let mut tip = current.jacobian.tip;
        let mut equilibrium = current.equilibrium;
        let mut clearance = current.clearance;
        // The result is the least-energy stable equilibrium, as `ctr shape` returns.
        let least = match self.model {
            IkModel::Bending => None,
            IkModel::Torsion(options) => {
                let model = TorsionModel::new(self.robot, &actuation, options);
                let eq = model.solve(actuation.rotations())?.equilibrium;
                Some((eq.tip, Twisted::Torsion(eq)))
            }
            IkModel::Loaded(load, options) => {
                let model = LoadedModel::new(self.robot, &actuation, &load, options)?;
                let eq = model.solve(actuation.rotations())?.equilibrium;
                Some((eq.tip, Twisted::Loaded(eq)))
            }
        };
        if let Some((least_tip, least)) = least {
            if (least_tip.translation.vector - tip.translation.vector).norm() > 1e-8 {
                tip = least_tip;
                equilibrium = Some(least);
                clearance = match &self.clearance {
                    Some(c) => self.clearance_of(c, &actuation, Some(&least)).ok(),
                    None => None,
                };
            }
        }
        let (residual, direction_error, reached) = self.reached(target, &tip);
        Ok((
            IkSolution {
                actuation,
                tip,
                residual,
                direction_error,
                reached,
                iterations,
                starts: 1,
                equilibrium: match equilibrium {
                    Some(Twisted::Torsion(eq)) => Some(eq),
                    _ => None,
                },
                loaded: match equilibrium {
                    Some(Twisted::Loaded(eq)) => Some(eq),
                    _ => None,
                },
                clearance,
            },
            iterations,
        ))
    }
}
