//! Newton on the loaded model's shooting residuals (the shared shooting-Newton of
//! [`crate::numerics::shooting`], with chord steps) and the equilibrium it yields; the warm start
//! from a nearby equilibrium.

use nalgebra::{Isometry3, Rotation3, SVector, Translation3, UnitQuaternion, Vector3};

use super::continuation::Budget;
use super::evaluate::Evaluation;
use super::state::{Columns, MAX_UNKNOWNS, UnknownMatrix, rotation_vector};
use super::{LoadedEquilibrium, LoadedModel};
use crate::numerics::shooting::{self, CHORD_STEP, Detail, Settings, Shooting};
use crate::numerics::spectrum::no_real_nonpositive_eigenvalue;
use crate::{MechanicsError, TubeVector};

/// The loaded shooting residuals at one fraction of the load as a shooting problem: the
/// point is (ψ_L, R(L)), a step moves ψ_L and turns R(L) by the rotation vector of its
/// last three entries (base frame); an evaluation is the IVP's and which columns it
/// integrated.
struct Residuals<'a> {
    model: &'a LoadedModel,
    rotations: &'a TubeVector,
    fraction: f64,
    budget: &'a Budget,
}

impl Shooting<MAX_UNKNOWNS> for Residuals<'_> {
    type Point = (TubeVector, Rotation3<f64>);
    type Eval = (Evaluation, Columns);

    fn evaluate(
        &self,
        (psi, rotation): &Self::Point,
        detail: Detail,
    ) -> Result<Self::Eval, MechanicsError> {
        let columns = if detail.jacobian {
            Columns::Unknowns
        } else {
            Columns::None
        };
        let eval = self.model.evaluate(
            self.rotations,
            psi,
            rotation,
            self.fraction,
            columns,
            self.budget,
        )?;
        Ok((eval, columns))
    }

    fn residual(&self, eval: &Self::Eval) -> SVector<f64, MAX_UNKNOWNS> {
        eval.0.residual
    }

    fn jacobian(&self, eval: &Self::Eval) -> Option<UnknownMatrix> {
        (eval.1 == Columns::Unknowns).then_some(eval.0.jacobian)
    }

    fn has_extras(&self, _eval: &Self::Eval) -> bool {
        true
    }

    fn extras_error(&self, _eval: &Self::Eval) -> Option<MechanicsError> {
        None
    }

    fn non_finite(&self) -> MechanicsError {
        MechanicsError::NonFinite {
            quantity: "shooting residual or Jacobian of the loaded model",
        }
    }

    fn advance(
        &self,
        (psi, rotation): &Self::Point,
        step: &SVector<f64, MAX_UNKNOWNS>,
    ) -> Self::Point {
        let n = self.model.n;
        let mut trial = *psi;
        for i in 0..n {
            trial[i] += step[i];
        }
        let delta = Vector3::new(step[n], step[n + 1], step[n + 2]);
        (trial, Rotation3::new(delta) * rotation)
    }

    fn trial_detail(&self, size: f64, chord: bool, _settings: &Settings) -> Detail {
        // Chord steps (the last Jacobian reused, about 5× cheaper) near the solution.
        Detail {
            jacobian: !(size < CHORD_STEP && chord),
            extras: true,
        }
    }
}

impl LoadedModel {
    /// Newton's method on the shooting residuals at `fraction` of the load. Once a step is
    /// below [`CHORD_STEP`], the next evaluations skip the variational columns and reuse the
    /// last Jacobian (chord steps), until a chord step reduces the residual less than 10×:
    /// the equilibrium's J and S are then those of an iterate within about 1e-3 rad of the
    /// solution (S to a relative error of that order; the compliance is always evaluated
    /// afresh at the solution). Every integration step is spent from `budget`.
    pub(super) fn newton(
        &self,
        rotations: &TubeVector,
        psi: TubeVector,
        rotation: Rotation3<f64>,
        fraction: f64,
        max_iterations: usize,
        budget: &Budget,
    ) -> Result<LoadedEquilibrium, MechanicsError> {
        let settings = Settings {
            max_evaluations: usize::MAX,
            tolerance: self.options.newton_tolerance,
            stall_tolerance: self.options.tolerance,
            max_iterations,
            extras: true,
        };
        let problem = Residuals {
            model: self,
            rotations,
            fraction,
            budget,
        };
        let solved = shooting::solve(&problem, (psi, rotation), &settings)?;
        let (psi, rotation) = solved.point;
        let mut eval = solved.eval.0;
        eval.jacobian = solved.jacobian;
        self.equilibrium(rotations, psi, rotation, fraction, &eval, solved.iterations)
    }

    fn equilibrium(
        &self,
        rotations: &TubeVector,
        psi: TubeVector,
        rotation: Rotation3<f64>,
        fraction: f64,
        eval: &Evaluation,
        iterations: usize,
    ) -> Result<LoadedEquilibrium, MechanicsError> {
        let stable = no_real_nonpositive_eigenvalue(&eval.jacobian, "loaded shooting Jacobian")?;
        let force = self.load.tip_force * fraction;
        let moment = self.load.tip_moment * fraction;
        let tip_position = -eval.base_position;
        // ∫ f·(p_rel − p_rel(0)) ds = work − p_rel(0)·∫ f ds, ∫ f ds = n(0) − F.
        let load_work = eval.work - eval.base_position.dot(&(eval.base_force - force))
            + force.dot(&tip_position)
            + moment.dot(&rotation_vector(
                &(rotation * Rotation3::from_axis_angle(&Vector3::z_axis(), psi[self.n - 1])),
            ));
        let tip_rotation = UnitQuaternion::from_rotation_matrix(&rotation);
        Ok(LoadedEquilibrium {
            tubes: self.n,
            tip_angles: psi,
            rotations: *rotations,
            base_twist_rates: eval.rates,
            tip: Isometry3::from_parts(Translation3::from(tip_position), tip_rotation),
            base_force: eval.base_force,
            base_moment: eval.base_moment,
            stability: eval.jacobian.determinant(),
            stable,
            jacobian: eval.jacobian,
            energy: eval.elastic_energy - load_work,
            elastic_energy: eval.elastic_energy,
            residual: eval.residual.amax(),
            iterations,
            load_steps: 1,
            integration_steps: 0,
        })
    }

    pub(super) fn tip_rotation(eq_tip: &Isometry3<f64>) -> Rotation3<f64> {
        eq_tip.rotation.to_rotation_matrix()
    }

    /// Newton warm-started from a nearby loaded equilibrium `previous` (a previous row of
    /// a trajectory, or a slightly different load), at the full load, with the first-order
    /// predictor x = x_prev + J_prev⁻¹ (α − α_prev, 0) of the rotation change.
    pub fn solve_near(
        &self,
        rotations: &[f64],
        previous: &LoadedEquilibrium,
    ) -> Result<LoadedEquilibrium, MechanicsError> {
        let n = self.n;
        let target = self.padded(rotations);
        let mut change = SVector::<f64, MAX_UNKNOWNS>::zeros();
        for i in 0..n {
            change[i] = target[i] - previous.rotations[i];
        }
        let step = previous.jacobian.lu().solve(&change).unwrap_or(change);
        let mut psi = previous.tip_angles;
        for i in 0..n {
            psi[i] += step[i];
        }
        let rotation = Rotation3::new(Vector3::new(step[n], step[n + 1], step[n + 2]))
            * Self::tip_rotation(&previous.tip);
        let budget = Budget::new(self.options.max_integration_steps);
        let iterations = self.options.max_iterations;
        self.newton(&target, psi, rotation, 1.0, iterations, &budget)
    }
}
