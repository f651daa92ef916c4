//! The tip compliance of a loaded equilibrium (module docs of [`super`], # Compliance).

use nalgebra::{Matrix6, Vector3};

use super::continuation::Budget;
use super::state::Columns;
use super::{LoadedEquilibrium, LoadedModel};
use crate::MechanicsError;

impl LoadedModel {
    /// The 6×6 tip compliance ∂(p_tip, φ_tip)/∂(F, M) at the equilibrium `eq` (see the
    /// module docs: rows position then base-frame rotation-vector rate, columns F then M).
    pub fn compliance(&self, eq: &LoadedEquilibrium) -> Result<Matrix6<f64>, MechanicsError> {
        let n = self.n;
        let eval = self.evaluate(
            &eq.rotations,
            &eq.tip_angles,
            &Self::tip_rotation(&eq.tip),
            1.0,
            Columns::Wrench,
            &Budget::unlimited(),
        )?;
        let Some(dx) = eval.jacobian.lu().solve(&(-eval.load_jacobian)) else {
            return Err(MechanicsError::NonFinite {
                quantity: "compliance (the shooting Jacobian is singular: a bifurcation)",
            });
        };
        let dp = -(eval.dp_unknowns * dx + eval.dp_load);
        // The tool frame turns with the Bishop frame and with the innermost tube's angle.
        let axis = eq.tip.rotation * Vector3::z();
        let mut c = Matrix6::zeros();
        for col in 0..6 {
            for k in 0..3 {
                c[(k, col)] = dp[(k, col)];
                c[(3 + k, col)] = dx[(n + k, col)] + axis[k] * dx[(n - 1, col)];
            }
        }
        if c.iter().all(|x| x.is_finite()) {
            Ok(c)
        } else {
            Err(MechanicsError::NonFinite {
                quantity: "compliance",
            })
        }
    }
}
