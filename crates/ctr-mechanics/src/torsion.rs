//! The torsionally compliant model in free space (Dupont, Lock, Itkowitz & Butler, TRO
//! 2010; Rucker, Jones & Webster, TRO 2010; MODELS.md §3), solved in the tip-angle form of
//! Gilbert, Hendrick & Webster (TRO 2016).
//!
//! ψ_i(s) is tube i's material angle in the Bishop frame and u_iz = ψ_i' its twist rate.
//! With k_i = E_i I_i, G_iJ_i = k_i/(1 + ν_i), K = Σ k_j and κ_j the precurvature of the
//! tubes present in a section (0 where straight):
//!
//! ```text
//! ψ_i' = u_iz,   u_iz' = (k_i κ_i / (G_iJ_i K)) Σ_j k_j κ_j sin(ψ_i − ψ_j)
//! b = (1/K) Σ_j k_j κ_j (cos ψ_j, sin ψ_j),   u = [−b_y, b_x, 0],   p' = R e_z,   R' = R [u]×
//! ```
//!
//! Each tip is torque-free (u_iz(ℓ_i) = 0) and each straight transmission [β_i, 0] twists
//! freely, so α_i = ψ_i(0) + β_i u_iz(0). Instead of shooting from the base, the unknowns
//! are the tip angles ψ_L: one initial-value problem from the distal end to the plate gives
//! α(ψ_L), its Jacobian ∂α/∂ψ_L (variational equations integrated on the same steps, so it
//! is the exact derivative of the discrete map) and the tip frame relative to the base
//! (Q = R(ℓ)ᵀR(s), Q' = Q[u]×, q' = Q e_z, integrated from Q(ℓ) = I). Newton's method on
//! α(ψ_L) = α_commanded then converges quadratically, and S = det(∂α/∂ψ_L) is Gilbert et
//! al.'s stability measure: S > 0 stable, S = 0 a bifurcation.
//!
//! The elastic energy integrated along the way is
//! E = Σ_i ∫ ½ G_iJ_i u_iz² ds + ½ ∫ (Σ k_i κ_i² − K |b|²) ds + Σ_i ½ G_iJ_i (−β_i) u_iz(0)²
//! (twist, bending about the precurved shapes, and twist of the transmissions).
//!
//! The integrator is an embedded Dormand–Prince 5(4) ([`DormandPrince`]) with steps cut at
//! every section breakpoint, on a fixed-size state of [`STATE_CAPACITY`] entries; cos ψ_i
//! and sin ψ_i are integrated alongside ψ_i ((cos ψ)' = −u sin ψ, (sin ψ)' = u cos ψ) so
//! that the right-hand side needs no trigonometric function.

use nalgebra::{Isometry3, Matrix3, Rotation3, SMatrix, SVector, Translation3, UnitQuaternion};

use crate::coefficients::{Coefficients, section_coefficients, torsional_stiffnesses};
use crate::{
    Actuation, DormandPrince, MAX_SECTIONS, MAX_TUBES, MechanicsError, Robot, Sections, System,
};

/// State entries: ψ and u_z per tube, their derivatives with respect to the tip angles
/// of tubes 1…n−1 (the derivative along the common rotation of all tip angles is exactly
/// ∂α = (1, …, 1), so tube 0's column follows from the others), the relative frame Q (9)
/// and position q (3), and the energy.
pub const STATE_CAPACITY: usize = 2 * MAX_TUBES * MAX_TUBES + 2 * MAX_TUBES + 13;

/// Where the variational column of tip angle `col` ≥ 1 starts (after ψ, u_z, and
/// cos ψ, sin ψ, carried as states so that no step evaluates a trigonometric function).
const fn column_offset(n: usize, col: usize) -> usize {
    4 * n + 2 * n * (col - 1)
}

/// Where the frame states start (after the n − 1 variational columns).
const fn frames_offset(n: usize) -> usize {
    2 * n * n + 2 * n
}

/// A square matrix over the tubes; rows and columns beyond the tube count are identity.
pub type TubeMatrix = SMatrix<f64, MAX_TUBES, MAX_TUBES>;

/// A vector over the tubes; entries beyond the tube count are 0.
pub type TubeVector = SVector<f64, MAX_TUBES>;

/// Newton iterations allowed per start of the multi-start search.
const SEARCH_ITERATIONS: usize = 15;

/// Accuracy and effort of the torsion solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionOptions {
    /// Integration tolerance per step (relative, and absolute in rad, rad/m scaled by the
    /// robot length, and m scaled likewise).
    pub tolerance: f64,
    /// Newton stops when every |α_i(ψ_L) − α_i| is below this (rad).
    pub newton_tolerance: f64,
    /// Most Newton iterations per start.
    pub max_iterations: usize,
    /// Starts per tube of the multi-start equilibrium search (0: by tube count).
    pub starts_per_tube: usize,
}

impl Default for TorsionOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            newton_tolerance: 1e-10,
            max_iterations: 40,
            starts_per_tube: 0,
        }
    }
}

/// One evaluation of the tip-angle initial-value problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipAngleEvaluation {
    /// The base rotations α(ψ_L) these tip angles need (rad).
    pub rotations: TubeVector,
    /// ∂α/∂ψ_L.
    pub jacobian: TubeMatrix,
    /// Twist rates u_iz(0) at the front plate (rad/m).
    pub base_twist_rates: TubeVector,
    /// Elastic energy (J).
    pub energy: f64,
    /// The tip frame (Bishop frame at the distal end) in the base frame.
    pub tip: Isometry3<f64>,
    /// Integration steps taken (accepted, rejected).
    pub steps: (usize, usize),
}

/// One backbone sample of the torsion model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionSample {
    /// Arc length (m).
    pub s: f64,
    /// Bishop frame in the base frame.
    pub frame: Isometry3<f64>,
    /// ψ_i(s) (rad); tubes that ended before s keep their tip angle.
    pub angles: TubeVector,
    /// u_iz(s) (rad/m); 0 for tubes that ended before s.
    pub twist_rates: TubeVector,
}

/// An equilibrium of the torsion model at commanded rotations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    tubes: usize,
    /// Tip angles ψ_i(ℓ_i) in the Bishop frame (rad).
    pub tip_angles: TubeVector,
    /// The commanded base rotations α_i (rad).
    pub rotations: TubeVector,
    /// Twist rates u_iz(0) at the plate (rad/m).
    pub base_twist_rates: TubeVector,
    /// Gilbert et al.'s S = det(∂α/∂ψ_L): > 0 stable.
    pub stability: f64,
    /// ∂α/∂ψ_L at the solution (identity beyond the tube count).
    pub jacobian: TubeMatrix,
    /// Elastic energy (J).
    pub energy: f64,
    /// Tip frame in the base frame.
    pub tip: Isometry3<f64>,
    /// Largest |α_i(ψ_L) − α_i| left (rad).
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

impl Equilibrium {
    /// Number of tubes.
    pub fn len(&self) -> usize {
        self.tubes
    }

    /// Always false: a robot has tubes.
    pub fn is_empty(&self) -> bool {
        self.tubes == 0
    }

    /// Each tube's total twist from its base to its tip, ψ_i(ℓ_i) − α_i (rad).
    pub fn twist(&self) -> TubeVector {
        self.tip_angles - self.rotations
    }

    /// Whether S > 0.
    pub fn is_stable(&self) -> bool {
        self.stability > 0.0
    }
}

/// All equilibria found for one actuation and the one the model returns.
#[derive(Debug, Clone, PartialEq)]
pub struct TorsionSolution {
    /// The least-energy stable equilibrium.
    pub equilibrium: Equilibrium,
    /// Every distinct equilibrium found (stable or not), by increasing energy.
    pub equilibria: Vec<Equilibrium>,
}

/// The torsion model of one robot at one set of translations.
#[derive(Debug, Clone)]
pub struct TorsionModel {
    n: usize,
    sections: Sections,
    coefficients: [Coefficients; MAX_SECTIONS],
    torsional: [f64; MAX_TUBES],
    translations: [f64; MAX_TUBES],
    length: f64,
    options: TorsionOptions,
}

/// The tip-angle IVP restricted to one section.
struct Ivp<'a> {
    n: usize,
    c: &'a Coefficients,
    length: f64,
    /// Whether the frame and energy states are integrated too.
    frames: bool,
}

impl System<STATE_CAPACITY> for Ivp<'_> {
    fn dim(&self) -> usize {
        frames_offset(self.n) + if self.frames { 13 } else { 0 }
    }

    #[inline]
    fn derivative(&self, _s: f64, y: &[f64; STATE_CAPACITY], dy: &mut [f64; STATE_CAPACITY]) {
        let n = self.n;
        let c = self.c;
        let mut sin = [0.0; MAX_TUBES];
        let mut cos = [0.0; MAX_TUBES];
        let (mut cx, mut cy) = (0.0, 0.0);
        for j in 0..n {
            let (cj, sj) = (y[2 * n + j], y[3 * n + j]);
            sin[j] = sj;
            cos[j] = cj;
            cx += c.m[j] * cj;
            cy += c.m[j] * sj;
        }
        let mut twist_energy = 0.0;
        for i in 0..n {
            let u = y[n + i];
            dy[i] = u;
            dy[n + i] = c.a[i] * (sin[i] * cx - cos[i] * cy);
            dy[2 * n + i] = -sin[i] * u;
            dy[3 * n + i] = cos[i] * u;
            twist_energy += c.torsional[i] * u * u;
        }
        for col in 1..n {
            let base = column_offset(n, col);
            let (mut dcx, mut dcy) = (0.0, 0.0);
            for j in 0..n {
                let d = y[base + j];
                dcx -= c.m[j] * sin[j] * d;
                dcy += c.m[j] * cos[j] * d;
            }
            for i in 0..n {
                let d = y[base + i];
                dy[base + i] = y[base + n + i];
                dy[base + n + i] =
                    c.a[i] * ((cos[i] * cx + sin[i] * cy) * d + sin[i] * dcx - cos[i] * dcy);
            }
        }
        if !self.frames {
            return;
        }
        let f = frames_offset(n);
        let ux = -cy * c.inverse_stiffness;
        let uy = cx * c.inverse_stiffness;
        for r in 0..3 {
            let (q0, q1, q2) = (y[f + 3 * r], y[f + 3 * r + 1], y[f + 3 * r + 2]);
            dy[f + 3 * r] = -q2 * uy;
            dy[f + 3 * r + 1] = q2 * ux;
            dy[f + 3 * r + 2] = q0 * uy - q1 * ux;
            dy[f + 9 + r] = q2;
        }
        dy[f + 12] =
            0.5 * (twist_energy + c.bending_constant - (cx * cx + cy * cy) * c.inverse_stiffness);
    }

    fn weight(&self, k: usize) -> f64 {
        let n = self.n;
        let f = frames_offset(n);
        if k < n {
            1.0
        } else if k < 2 * n {
            1.0 / self.length
        } else if k < 4 * n {
            1.0
        } else if k < f {
            f64::INFINITY
        } else if k < f + 9 {
            1.0
        } else if k < f + 12 {
            self.length
        } else {
            f64::INFINITY
        }
    }
}

impl TorsionModel {
    /// The model of `robot` at the translations of `actuation` (its rotations are the
    /// commands given later). The actuation must have passed [`Robot::check`].
    pub fn new(robot: &Robot, actuation: &Actuation, options: TorsionOptions) -> Self {
        let n = robot.len().min(MAX_TUBES);
        let sections = Sections::new(robot, actuation);
        let torsional = torsional_stiffnesses(robot, n);
        let mut translations = [0.0; MAX_TUBES];
        for (i, t) in translations.iter_mut().enumerate().take(n) {
            *t = actuation.translations.get(i).copied().unwrap_or(0.0);
        }
        let coefficients = section_coefficients(robot, &sections, n);
        Self {
            n,
            length: sections.total_length().max(1e-3),
            sections,
            coefficients,
            torsional,
            translations,
            options,
        }
    }

    /// The options in use.
    pub fn options(&self) -> &TorsionOptions {
        &self.options
    }

    /// The sections.
    pub fn sections(&self) -> &Sections {
        &self.sections
    }

    /// Number of tubes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: a robot has tubes.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    fn initial_state(&self, tip_angles: &TubeVector) -> [f64; STATE_CAPACITY] {
        let n = self.n;
        let mut y = [0.0; STATE_CAPACITY];
        for i in 0..n {
            y[i] = tip_angles[i];
            let (sin, cos) = tip_angles[i].sin_cos();
            y[2 * n + i] = cos;
            y[3 * n + i] = sin;
        }
        for col in 1..n {
            y[column_offset(n, col) + col] = 1.0;
        }
        let f = frames_offset(n);
        for r in 0..3 {
            y[f + 4 * r] = 1.0;
        }
        y
    }

    fn ivp(&self, section: usize, frames: bool) -> Ivp<'_> {
        Ivp {
            n: self.n,
            c: &self.coefficients[section],
            length: self.length,
            frames,
        }
    }

    fn integrator(&self) -> DormandPrince {
        DormandPrince::new(self.options.tolerance, 0.1 * self.length)
    }

    /// Solves the tip-angle initial-value problem from the distal end to the plate:
    /// α(ψ_L), ∂α/∂ψ_L, the base twist rates, the energy and the tip frame. No allocation.
    pub fn evaluate(&self, tip_angles: &TubeVector) -> Result<TipAngleEvaluation, MechanicsError> {
        self.evaluate_with(tip_angles, true)
    }

    /// [`Self::evaluate`]; without `frames` the tip frame is the identity and the energy 0.
    fn evaluate_with(
        &self,
        tip_angles: &TubeVector,
        frames: bool,
    ) -> Result<TipAngleEvaluation, MechanicsError> {
        let mut y = self.initial_state(tip_angles);
        let mut ode = self.integrator();
        for (j, section) in self.sections.as_slice().iter().enumerate().rev() {
            ode.integrate(&self.ivp(j, frames), &mut y, section.end, section.start)?;
        }
        let mut eval = self.read_base(&y);
        eval.steps = (ode.stats.accepted, ode.stats.rejected);
        Ok(eval)
    }

    fn read_base(&self, y: &[f64; STATE_CAPACITY]) -> TipAngleEvaluation {
        let n = self.n;
        let mut rotations = TubeVector::zeros();
        let mut rates = TubeVector::zeros();
        let mut jacobian = TubeMatrix::identity();
        let mut energy = -y[frames_offset(n) + 12];
        for i in 0..n {
            let beta = self.translations[i];
            rates[i] = y[n + i];
            rotations[i] = y[i] + beta * y[n + i];
            energy += 0.5 * self.torsional[i] * (-beta) * y[n + i] * y[n + i];
            let mut others = 0.0;
            for col in 1..n {
                let base = column_offset(n, col);
                jacobian[(i, col)] = y[base + i] + beta * y[base + n + i];
                others += jacobian[(i, col)];
            }
            // A common rotation of every tip angle rotates every base by the same amount.
            jacobian[(i, 0)] = 1.0 - others;
        }
        let (q_rot, q_pos) = self.relative_frame(y);
        // Q(0) = R(ℓ)ᵀ R(0) with R(0) = I; q(0) = R(ℓ)ᵀ (p(0) − p(ℓ)), p(0) = 0.
        let tip_rotation = q_rot.inverse();
        let tip_position = -(tip_rotation * q_pos);
        TipAngleEvaluation {
            rotations,
            jacobian,
            base_twist_rates: rates,
            energy,
            tip: Isometry3::from_parts(Translation3::from(tip_position), tip_rotation),
            steps: (0, 0),
        }
    }

    fn relative_frame(
        &self,
        y: &[f64; STATE_CAPACITY],
    ) -> (UnitQuaternion<f64>, nalgebra::Vector3<f64>) {
        let f = frames_offset(self.n);
        let m = Matrix3::from_row_slice(&y[f..f + 9]);
        // Q is orthonormal to the integration tolerance: Shepperd's quaternion, normalised.
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
        let rotation = UnitQuaternion::new_normalize(rotation.into_inner());
        (
            rotation,
            nalgebra::Vector3::new(y[f + 9], y[f + 10], y[f + 11]),
        )
    }

    /// The backbone of the equilibrium with tip angles `tip_angles`: the base point, then
    /// `per_section` evenly spaced samples per section (ends included), with ψ and u_z.
    pub fn profile(
        &self,
        tip_angles: &TubeVector,
        per_section: usize,
    ) -> Result<Vec<TorsionSample>, MechanicsError> {
        let n = self.n;
        let per_section = per_section.max(1);
        let mut y = self.initial_state(tip_angles);
        let mut ode = self.integrator();
        // Samples from the tip back to the plate, in the frame of the tip.
        let mut raw = Vec::with_capacity(1 + per_section * self.sections.len());
        let record = |s: f64, y: &[f64; STATE_CAPACITY], raw: &mut Vec<_>| {
            let (rotation, position) = self.relative_frame(y);
            let mut angles = TubeVector::zeros();
            let mut rates = TubeVector::zeros();
            for i in 0..n {
                angles[i] = y[i];
                rates[i] = y[n + i];
            }
            raw.push((s, rotation, position, angles, rates));
        };
        let end = self.sections.total_length();
        record(end, &y, &mut raw);
        for (j, section) in self.sections.as_slice().iter().enumerate().rev() {
            let mut from = section.end;
            for k in (0..per_section).rev() {
                let to = section.start + section.length() * k as f64 / per_section as f64;
                ode.integrate(&self.ivp(j, true), &mut y, from, to)?;
                record(to, &y, &mut raw);
                from = to;
            }
        }
        let base = self.read_base(&y);
        let tip = base.tip;
        Ok(raw
            .into_iter()
            .rev()
            .map(
                |(s, rotation, position, angles, twist_rates)| TorsionSample {
                    s,
                    frame: tip * Isometry3::from_parts(Translation3::from(position), rotation),
                    angles,
                    twist_rates,
                },
            )
            .collect())
    }

    fn padded(&self, values: &[f64]) -> TubeVector {
        let mut v = TubeVector::zeros();
        for (i, &x) in values.iter().enumerate().take(self.n) {
            v[i] = x;
        }
        v
    }

    /// Newton's method on α(ψ_L) = `rotations` from the tip angles `guess`.
    pub fn solve_from(
        &self,
        rotations: &[f64],
        guess: &TubeVector,
    ) -> Result<Equilibrium, MechanicsError> {
        self.newton(
            &self.padded(rotations),
            *guess,
            self.options.newton_tolerance,
            true,
            self.options.max_iterations,
        )
    }

    /// Newton's method warm-started from a nearby equilibrium `previous` (for example the
    /// previous row of a trajectory), with the first-order predictor
    /// ψ_L = ψ_L,prev + (∂α/∂ψ_L)⁻¹ (α − α_prev).
    pub fn solve_near(
        &self,
        rotations: &[f64],
        previous: &Equilibrium,
    ) -> Result<Equilibrium, MechanicsError> {
        let target = self.padded(rotations);
        let change = target - previous.rotations;
        let step = previous.jacobian.lu().solve(&change).unwrap_or(change);
        self.newton(
            &target,
            previous.tip_angles + step,
            self.options.newton_tolerance,
            true,
            self.options.max_iterations,
        )
    }

    /// Newton's method started from zero twist (ψ_L = α): the classic single solve.
    pub fn solve_zero_twist(&self, rotations: &[f64]) -> Result<Equilibrium, MechanicsError> {
        let target = self.padded(rotations);
        self.newton(
            &target,
            target,
            self.options.newton_tolerance,
            true,
            self.options.max_iterations,
        )
    }

    /// The equilibrium at tip angles `psi` whose evaluation `eval` meets `target` to
    /// `residual`.
    fn equilibrium(
        &self,
        psi: TubeVector,
        target: &TubeVector,
        eval: &TipAngleEvaluation,
        residual: f64,
        iterations: usize,
    ) -> Equilibrium {
        Equilibrium {
            tubes: self.n,
            tip_angles: psi,
            rotations: *target,
            base_twist_rates: eval.base_twist_rates,
            stability: eval.jacobian.determinant(),
            jacobian: eval.jacobian,
            energy: eval.energy,
            tip: eval.tip,
            residual,
            iterations,
        }
    }

    fn newton(
        &self,
        target: &TubeVector,
        start: TubeVector,
        tolerance: f64,
        with_frames: bool,
        max_iterations: usize,
    ) -> Result<Equilibrium, MechanicsError> {
        let mut psi = start;
        // Frames and energy are integrated only where convergence is expected (after a
        // small step); a converged evaluation without them is repeated with them.
        let mut frames = false;
        let mut eval = self.evaluate_with(&psi, frames)?;
        let mut r = eval.rotations - target;
        let mut norm = r.norm();
        let mut iterations = 0;
        loop {
            let residual = r.amax();
            if !(residual.is_finite() && eval.jacobian.iter().all(|x| x.is_finite())) {
                return Err(MechanicsError::NonFinite {
                    quantity: "base rotation or Jacobian",
                });
            }
            if frames
                && !(eval.energy.is_finite() && eval.tip.translation.vector.norm().is_finite())
            {
                return Err(MechanicsError::NonFinite {
                    quantity: "tip position or energy",
                });
            }
            if residual <= tolerance && with_frames && !frames {
                frames = true;
                eval = self.evaluate_with(&psi, true)?;
                r = eval.rotations - target;
                norm = r.norm();
                continue;
            }
            if residual <= tolerance {
                return Ok(self.equilibrium(psi, target, &eval, residual, iterations));
            }
            if iterations >= max_iterations {
                return Err(MechanicsError::NotConverged {
                    residual,
                    iterations,
                });
            }
            iterations += 1;
            let mut step = match eval.jacobian.lu().solve(&(-r)) {
                Some(step) if step.iter().all(|x| x.is_finite()) => step,
                _ => {
                    // Singular Jacobian (a fold): a Levenberg–Marquardt step instead.
                    let jt = eval.jacobian.transpose();
                    let mut normal = jt * eval.jacobian;
                    let mu = 1e-6 * normal.trace().max(1e-12);
                    for k in 0..MAX_TUBES {
                        normal[(k, k)] += mu;
                    }
                    normal.lu().solve(&(-(jt * r))).unwrap_or_else(|| -r)
                }
            };
            let big = step.amax();
            if big > 1.0 {
                step /= big;
            }
            frames = with_frames && big < 1e-4;
            // Backtracking on ‖r‖.
            let mut accepted = false;
            for _ in 0..8 {
                let trial = psi + step;
                let trial_eval = self.evaluate_with(&trial, frames)?;
                let trial_r = trial_eval.rotations - target;
                let trial_norm = trial_r.norm();
                if trial_norm < norm || trial_norm <= tolerance {
                    psi = trial;
                    eval = trial_eval;
                    r = trial_r;
                    norm = trial_norm;
                    accepted = true;
                    break;
                }
                step *= 0.5;
            }
            if !accepted {
                // No step lowers ‖r‖: Newton has reached the noise of the integration.
                // Below the integration tolerance that is convergence, not failure.
                let residual = r.amax();
                if residual > tolerance.max(self.options.tolerance) {
                    return Err(MechanicsError::NotConverged {
                        residual,
                        iterations,
                    });
                }
                if with_frames {
                    // `frames` describes the rejected trials, not necessarily `eval`.
                    eval = self.evaluate_with(&psi, true)?;
                    r = eval.rotations - target;
                }
                return Ok(self.equilibrium(psi, target, &eval, r.amax(), iterations));
            }
        }
    }

    /// The multi-start equilibrium search: Newton from a grid of tip angles ψ_L = α + δ
    /// (δ_0 = 0, δ_i for the other tubes on an even grid over [−π, π), zero twist
    /// included), to a loose tolerance, then each distinct root polished. Returns the
    /// least-energy stable equilibrium and every equilibrium found.
    pub fn solve(&self, rotations: &[f64]) -> Result<TorsionSolution, MechanicsError> {
        let target = self.padded(rotations);
        let per_tube = match (self.options.starts_per_tube, self.n) {
            (0, 0 | 1) => 1,
            (0, 2) => 16,
            (0, 3) => 8,
            (0, 4) => 6,
            (0, _) => 4,
            (m, _) => m,
        };
        let free = self.n.saturating_sub(1);
        let total = per_tube.pow(free as u32);
        let mut roots: Vec<TubeVector> = Vec::new();
        let mut last_error = None;
        for index in 0..total {
            let mut start = target;
            let mut rest = index;
            for i in 1..self.n {
                let k = rest % per_tube;
                rest /= per_tube;
                // Grid point 0 is δ = 0 (zero twist), then alternately ±.
                let offset = std::f64::consts::TAU * k as f64 / per_tube as f64;
                start[i] += if offset >= std::f64::consts::PI {
                    offset - std::f64::consts::TAU
                } else {
                    offset
                };
            }
            // Starts that have not converged after a few damped steps are abandoned: the
            // roots they would reach are reached from nearer starts.
            match self.newton(&target, start, 1e-7, false, SEARCH_ITERATIONS) {
                Ok(eq) => {
                    if !roots.iter().any(|r| (r - eq.tip_angles).amax() < 1e-5) {
                        roots.push(eq.tip_angles);
                    }
                }
                Err(err) => last_error = Some(err),
            }
        }
        let mut equilibria: Vec<Equilibrium> = Vec::with_capacity(roots.len());
        for root in roots {
            match self.newton(
                &target,
                root,
                self.options.newton_tolerance,
                true,
                self.options.max_iterations,
            ) {
                Ok(eq) => {
                    if !equilibria
                        .iter()
                        .any(|e| (e.tip_angles - eq.tip_angles).amax() < 1e-7)
                    {
                        equilibria.push(eq);
                    }
                }
                Err(err) => last_error = Some(err),
            }
        }
        equilibria.sort_by(|a, b| a.energy.total_cmp(&b.energy));
        match equilibria.iter().find(|e| e.is_stable()) {
            Some(best) => Ok(TorsionSolution {
                equilibrium: *best,
                equilibria,
            }),
            None if !equilibria.is_empty() => Err(MechanicsError::NoStableEquilibrium {
                found: equilibria.len(),
            }),
            None => Err(last_error.unwrap_or(MechanicsError::NotConverged {
                residual: f64::NAN,
                iterations: 0,
            })),
        }
    }
}
