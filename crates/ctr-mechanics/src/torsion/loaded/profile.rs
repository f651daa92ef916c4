//! The backbone of a loaded equilibrium: frames, tube angles, twist rates, internal force
//! and moment along s.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::state::{FIXED, M0, MAX_COLUMNS, N0, P0, R0, state_size};
use super::{LoadedEquilibrium, LoadedModel, LoadedSample};
use crate::numerics::ode::Stages;
use crate::{MechanicsError, TubeVector};

impl LoadedModel {
    /// The backbone of the equilibrium `eq`: the base point, then `per_section` evenly
    /// spaced samples per section (ends included), with ψ, u_z, n and m.
    pub fn profile(
        &self,
        eq: &LoadedEquilibrium,
        per_section: usize,
    ) -> Result<Vec<LoadedSample>, MechanicsError> {
        match self.n {
            1 => self.profile_n::<1, { state_size(1, 0) }>(eq, per_section),
            2 => self.profile_n::<2, { state_size(2, 0) }>(eq, per_section),
            3 => self.profile_n::<3, { state_size(3, 0) }>(eq, per_section),
            4 => self.profile_n::<4, { state_size(4, 0) }>(eq, per_section),
            5 => self.profile_n::<5, { state_size(5, 0) }>(eq, per_section),
            _ => self.profile_n::<6, { state_size(6, 0) }>(eq, per_section),
        }
    }

    fn profile_n<const T: usize, const N: usize>(
        &self,
        eq: &LoadedEquilibrium,
        per_section: usize,
    ) -> Result<Vec<LoadedSample>, MechanicsError> {
        let n = self.n;
        let per_section = per_section.max(1);
        let mut dn = [[0.0; MAX_COLUMNS]; 3];
        let mut y: [f64; N] = self.initial_state(
            &eq.tip_angles,
            &Self::tip_rotation(&eq.tip),
            1.0,
            0,
            &mut dn,
        );
        let mut ode = self.integrator();
        let mut raw = Vec::with_capacity(1 + per_section * self.sections.len());
        let record = |s: f64, y: &[f64; N], raw: &mut Vec<LoadedSample>| {
            let m = Matrix3::from_row_slice(&y[R0..R0 + 9]);
            let rotation =
                UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
            let rotation = UnitQuaternion::new_normalize(rotation.into_inner());
            let mut angles = TubeVector::zeros();
            let mut rates = TubeVector::zeros();
            for i in 0..n {
                angles[i] = y[FIXED + i];
                rates[i] = y[FIXED + n + i];
            }
            raw.push(LoadedSample {
                s,
                frame: Isometry3::from_parts(
                    Translation3::new(y[P0], y[P0 + 1], y[P0 + 2]),
                    rotation,
                ),
                angles,
                twist_rates: rates,
                force: Vector3::new(y[N0], y[N0 + 1], y[N0 + 2]),
                moment: Vector3::new(y[M0], y[M0 + 1], y[M0 + 2]),
            });
        };
        let mut stages = Stages::default();
        record(self.sections.total_length(), &y, &mut raw);
        for (j, section) in self.sections.as_slice().iter().enumerate().rev() {
            let mut from = section.end;
            for k in (0..per_section).rev() {
                let to = section.start + section.length() * k as f64 / per_section as f64;
                ode.integrate_in(
                    &self.ivp::<T, 0>(j, 1.0, &dn),
                    &mut y,
                    from,
                    to,
                    &mut stages,
                )?;
                record(to, &y, &mut raw);
                from = to;
            }
        }
        let base = Vector3::new(y[P0], y[P0 + 1], y[P0 + 2]);
        raw.reverse();
        for sample in &mut raw {
            sample.frame.translation.vector -= base;
        }
        Ok(raw)
    }
}
