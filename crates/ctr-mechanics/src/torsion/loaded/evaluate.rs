//! One integration of the loaded model from the distal end to the plate: the initial
//! state at the tip, the IVP over the sections, and the residuals, Jacobian and base values
//! read at the plate.

use nalgebra::{Rotation3, SMatrix, SVector, Vector3};

use super::LoadedModel;
use super::continuation::Budget;
use super::ivp::Ivp;
use super::state::{
    Columns, ENERGY, FIXED, M0, MAX_COLUMNS, MAX_UNKNOWNS, N0, P0, R0, UnknownMatrix, WORK,
    state_size, unit, var,
};
use crate::numerics::ode::Stages;
use crate::{DormandPrince, MechanicsError, TubeVector};

/// What one evaluation yields.
#[derive(Debug, Clone, Copy)]
pub(super) struct Evaluation {
    /// Residuals (α errors, then the base rotation error), 0 beyond.
    pub(super) residual: SVector<f64, MAX_UNKNOWNS>,
    pub(super) jacobian: UnknownMatrix,
    /// ∂r/∂(F, M) (Wrench columns only).
    pub(super) load_jacobian: SMatrix<f64, MAX_UNKNOWNS, 6>,
    /// ∂p(0)/∂unknowns and ∂p(0)/∂(F, M).
    pub(super) dp_unknowns: SMatrix<f64, 3, MAX_UNKNOWNS>,
    pub(super) dp_load: SMatrix<f64, 3, 6>,
    pub(super) base_position: Vector3<f64>,
    pub(super) base_force: Vector3<f64>,
    pub(super) base_moment: Vector3<f64>,
    pub(super) rates: TubeVector,
    pub(super) elastic_energy: f64,
    /// ∫ f·p_rel ds over [0, L] (p_rel with p(L) = 0).
    pub(super) work: f64,
}

impl LoadedModel {
    /// The initial state at the distal end and the constant dn of every column.
    pub(super) fn initial_state<const N: usize>(
        &self,
        tip_angles: &TubeVector,
        tip_rotation: &Rotation3<f64>,
        fraction: f64,
        columns: usize,
        dn: &mut [[f64; MAX_COLUMNS]; 3],
    ) -> [f64; N] {
        let n = self.n;
        let mut y = [0.0; N];
        let rl = tip_rotation.matrix();
        for r in 0..3 {
            for c in 0..3 {
                y[R0 + 3 * r + c] = rl[(r, c)];
            }
        }
        let force = self.load.tip_force * fraction;
        let moment = self.load.tip_moment * fraction;
        for k in 0..3 {
            y[M0 + k] = moment[k];
            y[N0 + k] = force[k];
        }
        let inner = n - 1;
        for i in 0..n {
            y[FIXED + i] = tip_angles[i];
            let (s, c) = tip_angles[i].sin_cos();
            y[FIXED + 2 * n + i] = c;
            y[FIXED + 3 * n + i] = s;
        }
        // The innermost tube carries the z-component of the tip moment.
        let gj = self.torsional[inner];
        y[FIXED + n + inner] = (rl.transpose() * moment)[2] / gj;
        let at = |entry: usize, col: usize| var(n, columns, entry, col);
        for col in 0..columns {
            if col < n {
                y[at(15 + col, col)] = 1.0;
            } else if col < n + 3 {
                let e = unit(col - n);
                let dr = e.cross_matrix() * rl;
                for r in 0..3 {
                    for c in 0..3 {
                        y[at(3 * r + c, col)] = dr[(r, c)];
                    }
                }
                y[at(15 + n + inner, col)] = (dr.transpose() * moment)[2] / gj;
            } else if col < n + 6 {
                dn[col - n - 3][col] = 1.0;
            } else {
                let axis = col - n - 6;
                y[at(12 + axis, col)] = 1.0;
                y[at(15 + n + inner, col)] = (rl.transpose() * unit(axis))[2] / gj;
            }
        }
        y
    }

    pub(super) fn integrator(&self) -> DormandPrince {
        DormandPrince::new(self.options.tolerance, 0.1 * self.length)
    }

    pub(super) fn ivp<'a, const T: usize, const C: usize>(
        &'a self,
        section: usize,
        fraction: f64,
        dn: &'a [[f64; MAX_COLUMNS]; 3],
    ) -> Ivp<'a, T, C> {
        Ivp {
            c: &self.coefficients[section],
            f: self.distributed[section] * fraction,
            dn,
            scales: [self.length, self.moment_scale, self.force_scale],
        }
    }

    pub(super) fn evaluate(
        &self,
        rotations: &TubeVector,
        tip_angles: &TubeVector,
        tip_rotation: &Rotation3<f64>,
        fraction: f64,
        columns: Columns,
        budget: &Budget,
    ) -> Result<Evaluation, MechanicsError> {
        macro_rules! with_tubes {
            ($t:literal) => {
                match columns {
                    Columns::None => self.evaluate_n::<$t, 0, { state_size($t, 0) }>(
                        rotations,
                        tip_angles,
                        tip_rotation,
                        fraction,
                        budget,
                    ),
                    Columns::Unknowns => self
                        .evaluate_n::<$t, { $t + 3 }, { state_size($t, $t + 3) }>(
                            rotations,
                            tip_angles,
                            tip_rotation,
                            fraction,
                            budget,
                        ),
                    Columns::Wrench => self
                        .evaluate_n::<$t, { $t + 9 }, { state_size($t, $t + 9) }>(
                            rotations,
                            tip_angles,
                            tip_rotation,
                            fraction,
                            budget,
                        ),
                }
            };
        }
        match self.n {
            1 => with_tubes!(1),
            2 => with_tubes!(2),
            3 => with_tubes!(3),
            4 => with_tubes!(4),
            5 => with_tubes!(5),
            _ => with_tubes!(6),
        }
    }

    /// One IVP from the distal end to the plate, for `T` tubes on an `N`-entry state, its
    /// steps spent from `budget` (an integration that would exceed it fails).
    pub(super) fn evaluate_n<const T: usize, const C: usize, const N: usize>(
        &self,
        rotations: &TubeVector,
        tip_angles: &TubeVector,
        tip_rotation: &Rotation3<f64>,
        fraction: f64,
        budget: &Budget,
    ) -> Result<Evaluation, MechanicsError> {
        let mut dn = [[0.0; MAX_COLUMNS]; 3];
        let mut y: [f64; N] = self.initial_state(tip_angles, tip_rotation, fraction, C, &mut dn);
        let mut ode = self.integrator();
        let per_call = ode.max_steps;
        let mut stages = Stages::default();
        for (j, section) in self.sections.as_slice().iter().enumerate().rev() {
            let before = ode.stats.accepted + ode.stats.rejected;
            ode.max_steps = per_call.min(budget.left());
            let integrated = ode.integrate_in(
                &self.ivp::<T, C>(j, fraction, &dn),
                &mut y,
                section.end,
                section.start,
                &mut stages,
            );
            budget.spend(ode.stats.accepted + ode.stats.rejected - before);
            integrated?;
        }
        Ok(self.read_base(&y, rotations, C))
    }

    pub(super) fn read_base<const N: usize>(
        &self,
        y: &[f64; N],
        rotations: &TubeVector,
        count: usize,
    ) -> Evaluation {
        let n = self.n;
        let rot_residual = |at: usize| {
            Vector3::new(
                0.5 * (y[at + 7] - y[at + 5]),
                0.5 * (y[at + 2] - y[at + 6]),
                0.5 * (y[at + 3] - y[at + 1]),
            )
        };
        let mut residual = SVector::<f64, MAX_UNKNOWNS>::zeros();
        let mut rates = TubeVector::zeros();
        let mut energy = -y[ENERGY];
        for i in 0..n {
            let beta = self.translations[i];
            let u = y[FIXED + n + i];
            rates[i] = u;
            residual[i] = y[FIXED + i] + beta * u - rotations[i];
            energy += 0.5 * self.torsional[i] * (-beta) * u * u;
        }
        let rr = rot_residual(R0);
        for k in 0..3 {
            residual[n + k] = rr[k];
        }
        let mut jacobian = UnknownMatrix::identity();
        let mut load_jacobian = SMatrix::<f64, MAX_UNKNOWNS, 6>::zeros();
        let mut dp_unknowns = SMatrix::<f64, 3, MAX_UNKNOWNS>::zeros();
        let mut dp_load = SMatrix::<f64, 3, 6>::zeros();
        let unknowns = self.unknowns();
        for col in 0..count {
            let at = |entry: usize| y[var(n, count, entry, col)];
            let mut column = SVector::<f64, MAX_UNKNOWNS>::zeros();
            for i in 0..n {
                column[i] = at(15 + i) + self.translations[i] * at(15 + n + i);
            }
            column[n] = 0.5 * (at(7) - at(5));
            column[n + 1] = 0.5 * (at(2) - at(6));
            column[n + 2] = 0.5 * (at(3) - at(1));
            let dp = Vector3::new(at(9), at(10), at(11));
            if col < unknowns {
                jacobian.set_column(col, &column);
                dp_unknowns.set_column(col, &dp);
            } else {
                load_jacobian.set_column(col - unknowns, &column);
                dp_load.set_column(col - unknowns, &dp);
            }
        }
        Evaluation {
            residual,
            jacobian,
            load_jacobian,
            dp_unknowns,
            dp_load,
            base_position: Vector3::new(y[P0], y[P0 + 1], y[P0 + 2]),
            base_force: Vector3::new(y[N0], y[N0 + 1], y[N0 + 2]),
            base_moment: Vector3::new(y[M0], y[M0 + 1], y[M0 + 2]),
            rates,
            elastic_energy: energy,
            work: -y[WORK],
        }
    }
}
