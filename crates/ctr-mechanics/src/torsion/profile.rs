//! The backbone of a torsion equilibrium: frames, tube angles and twist rates along s.

use nalgebra::{Isometry3, Translation3};

use super::ivp::STATE_CAPACITY;
use super::{TorsionModel, TorsionSample, TubeVector};
use crate::MechanicsError;
use crate::numerics::ode::Stages;

impl TorsionModel {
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
        let mut ode = self.integrator(self.options.tolerance);
        let mut stages = Stages::default();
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
                ode.integrate_in(&self.ivp(j, true), &mut y, from, to, &mut stages)?;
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
}
