//! The direct geometric model (docs/models.md §5): given actuator readings q*, find the pose x
//! with q(x) = q*, q the reading of [`crate::Leg`] (ρ − L, plus the strut-twist correction
//! of docs/models.md §6b when the geometry has it). Newton's method on SE(3): solve
//! J(x)·δ = −(q(x) − q*) for δ = [δv; δω] (J = ∂q/∂x of [`Geometry::jacobian`], twist
//! included), then t ← t + α·δv and
//! R ← exp([α·δω]×)·R, with α = 1 unless a backtracking line search on ‖ρ(x) − ρ*‖ has to
//! shorten the step (damped Newton). Convergence is quadratic near a solution: about four
//! iterations from home for poses in the workspace. All linear algebra is fixed-size on
//! the stack (`Matrix6`, LU with partial pivoting): an iteration never allocates.
//!
//! The residual reported is the largest reading error max_i |q_i(x) − q*_i| (length units;
//! without twist the leg-length error).

use nalgebra::{Isometry3, Matrix3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};
use rayon::prelude::*;

use crate::error::ModelError;
use crate::geometry::Geometry;

/// A pose found by the direct model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSolution {
    /// The platform pose.
    pub pose: Isometry3<f64>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Largest reading residual max_i |q_i(x) − q*_i|, length units.
    pub residual: f64,
}

/// Settings of the Newton solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkOptions {
    /// Iteration limit.
    pub max_iterations: usize,
    /// Convergence threshold on the largest reading residual, as a fraction of the
    /// longest leg (q* + L).
    pub relative_tolerance: f64,
}

impl Default for FkOptions {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            relative_tolerance: 1e-14,
        }
    }
}

/// Residual f = q(x) − q* and Jacobian ∂q/∂x at (R, t), in one pass over the legs.
#[inline]
fn residual_and_jacobian(
    g: &Geometry,
    r: &Matrix3<f64>,
    t: &Vector3<f64>,
    readings: &[f64; 6],
) -> (Vector6<f64>, Matrix6<f64>) {
    let mut f = Vector6::zeros();
    let mut j = Matrix6::zeros();
    for i in 0..6 {
        let state = g.leg(i).state(r, t);
        f[i] = state.reading - readings[i];
        j.set_row(i, &state.pose_row());
    }
    (f, j)
}

impl Geometry {
    /// The pose with actuator readings `readings` nearest, in Newton's sense, to `guess`.
    ///
    /// ```
    /// # use hexapod_model::{Pose, SymmetricLayout};
    /// let g = SymmetricLayout::bora_like().build()?;
    /// let target = Pose::new(3.0, -2.0, 146.0, 2.0, 1.0, -4.0).to_isometry();
    /// let q = g.readings(&target);
    /// let found = g.forward(&q, &g.home().to_isometry())?;
    /// assert!((found.pose.translation.vector - target.translation.vector).norm() < 1e-9);
    /// # Ok::<(), hexapod_model::ModelError>(())
    /// ```
    pub fn forward(
        &self,
        readings: &[f64; 6],
        guess: &Isometry3<f64>,
    ) -> Result<FkSolution, ModelError> {
        self.forward_with(readings, guess, FkOptions::default())
    }

    /// Checks readings before a direct model: finite, within [`crate::MAX_MAGNITUDE`], and
    /// giving positive leg lengths q_i + L_i (the correction of a twist term aside).
    pub fn check_readings(&self, readings: &[f64; 6]) -> Result<(), ModelError> {
        for (i, &q) in readings.iter().enumerate() {
            let field = format!("q{} (leg {})", i + 1, i + 1);
            crate::finite::finite(&field, q)?;
            if q + self.offsets[i] <= 0.0 {
                return Err(ModelError::BadValue {
                    field,
                    value: q,
                    expected: "a reading with a positive leg length q + L (check the reading \
                               and leg_offsets)",
                });
            }
        }
        Ok(())
    }

    /// [`Geometry::forward`] with explicit solver settings.
    pub fn forward_with(
        &self,
        readings: &[f64; 6],
        guess: &Isometry3<f64>,
        options: FkOptions,
    ) -> Result<FkSolution, ModelError> {
        // Tolerances scale with the leg lengths (no per-call geometry work).
        let scale = readings
            .iter()
            .zip(&self.offsets)
            .fold(0.0f64, |m, (q, l)| m.max((q + l).abs()))
            .max(1e-300);
        let tol = options.relative_tolerance * scale;
        let mut rot = guess.rotation;
        let mut t = guess.translation.vector;
        let (mut f, mut j) =
            residual_and_jacobian(self, &rot.to_rotation_matrix().into_inner(), &t, readings);
        let mut norm2 = f.norm_squared();
        for iteration in 0..=options.max_iterations {
            let worst = f.amax();
            if !worst.is_finite() {
                return Err(ModelError::NoAssembly {
                    iterations: iteration,
                    residual: worst,
                });
            }
            let done = move |worst: f64| FkSolution {
                pose: Isometry3::from_parts(Translation3::from(t), rot),
                iterations: iteration,
                residual: worst,
            };
            if worst <= tol {
                return Ok(done(worst));
            }
            if iteration == options.max_iterations {
                break;
            }
            let Some(step) = j.lu().solve(&(-f)) else {
                return Err(ModelError::Singular {
                    iterations: iteration,
                    residual: worst,
                });
            };
            // Backtracking line search on ‖f‖ (Armijo, c = 1e-4); the accepted trial's
            // residual and Jacobian serve the next iteration.
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..12 {
                let dv = Vector3::new(step[0], step[1], step[2]) * alpha;
                let dw = Vector3::new(step[3], step[4], step[5]) * alpha;
                let rot_new = UnitQuaternion::from_scaled_axis(dw) * rot;
                let t_new = t + dv;
                let (f_new, j_new) = residual_and_jacobian(
                    self,
                    &rot_new.to_rotation_matrix().into_inner(),
                    &t_new,
                    readings,
                );
                let norm2_new = f_new.norm_squared();
                let bound = 1.0 - 1e-4 * alpha;
                if norm2_new <= bound * bound * norm2 || f_new.amax() <= tol {
                    rot = rot_new;
                    t = t_new;
                    (f, j, norm2) = (f_new, j_new, norm2_new);
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                // At the rounding floor no step can decrease ‖f‖ any more: converged.
                if worst <= 100.0 * tol {
                    return Ok(done(worst));
                }
                // A local minimum of ‖f‖ that is not a solution.
                return Err(ModelError::NoAssembly {
                    iterations: iteration + 1,
                    residual: worst,
                });
            }
        }
        Err(ModelError::NoAssembly {
            iterations: options.max_iterations,
            residual: f.amax(),
        })
    }

    /// The direct model for many sets of readings, in parallel: rows are split into
    /// chunks of `chunk` consecutive rows; within a chunk each row starts from the previous
    /// row's solution (trajectories change little from row to row) and falls back to home
    /// when that fails.
    pub fn forward_batch(
        &self,
        rows: &[[f64; 6]],
        chunk: usize,
    ) -> Vec<Result<FkSolution, ModelError>> {
        let home = self.home.to_isometry();
        rows.par_chunks(chunk.max(1))
            .flat_map_iter(|rows| {
                let mut guess = home;
                rows.iter()
                    .map(|readings| {
                        let result = self.forward(readings, &guess).or_else(|err| {
                            if guess == home {
                                Err(err)
                            } else {
                                self.forward(readings, &home)
                            }
                        });
                        if let Ok(solution) = &result {
                            guess = solution.pose;
                        }
                        result
                    })
                    .collect::<Vec<_>>()
            })
            .collect()
    }
}
