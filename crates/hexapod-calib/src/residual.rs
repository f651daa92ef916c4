//! One leg's residuals as a least-squares problem for `microkin-lstsq`'s
//! Levenberg–Marquardt: `√w_k·r_k(p)` with `r` the explicit residual `q(p) − q_k`
//! (`‖R_k·B + t_k − A‖ − (q_k + L)` for the classical leg) or, for the classical leg, the
//! implicit one `(q_k + L)² − ‖R_k·B + t_k − A‖²` (docs/models.md §6), and their gradients from
//! the leg models (`models.rs`).

use crate::measurement::Observation;
use crate::models::LegModel;
use faer::Mat;
use microkin_lstsq::{LmSettings, LmWorkspace, Problem, minimise};
use nalgebra::{Const, SVector};

/// Which residual the solver minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum ResidualKind {
    /// `‖R·B + t − A‖ − (q + L)`, in length units (the default).
    #[default]
    Explicit,
    /// `(q + L)² − ‖R·B + t − A‖²`, the form of the original course (≈ −2ρ·r); classical
    /// legs only (the twist model always minimises the explicit residual).
    Implicit,
}

impl ResidualKind {
    /// `explicit` or `implicit`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Explicit => "explicit",
            Self::Implicit => "implicit",
        }
    }
}

impl std::str::FromStr for ResidualKind {
    type Err = String;

    /// The kind of [`ResidualKind::name`]; the error says what was expected.
    fn from_str(name: &str) -> Result<Self, String> {
        match name {
            "explicit" => Ok(Self::Explicit),
            "implicit" => Ok(Self::Implicit),
            other => Err(format!(
                "expected \"explicit\" or \"implicit\", got {other:?}"
            )),
        }
    }
}

/// The weighted residuals of one leg's readings in one model.
struct LegResiduals<'a, M> {
    model: &'a M,
    observations: &'a [Observation],
    sqrt_weights: &'a [f64],
    kind: ResidualKind,
}

impl<const N: usize, M: LegModel<N>> Problem<Const<N>> for LegResiduals<'_, M> {
    fn evaluate(&mut self, p: &SVector<f64, N>, residuals: &mut [f64], jacobian: &mut Mat<f64>) {
        let p: [f64; N] = (*p).into();
        for (k, (o, &w)) in self.observations.iter().zip(self.sqrt_weights).enumerate() {
            let (r, g) = match self.kind {
                ResidualKind::Implicit => self
                    .model
                    .implicit(o, &p)
                    .unwrap_or_else(|| self.model.explicit(o, &p)),
                ResidualKind::Explicit => self.model.explicit(o, &p),
            };
            residuals[k] = w * r;
            for (j, gj) in g.iter().enumerate() {
                jacobian[(k, j)] = w * gj;
            }
        }
    }
}

/// Levenberg–Marquardt on `model` from `start`: `sqrt_weights[k]` multiplies residual `k`
/// (0 removes it). Returns the parameters, `½ Σ w r²` there and the iterations; never a
/// worse point than `start`.
pub(crate) fn minimise_leg<const N: usize, M: LegModel<N>>(
    model: &M,
    observations: &[Observation],
    sqrt_weights: &[f64],
    kind: ResidualKind,
    start: &[f64; N],
    settings: &LmSettings,
) -> ([f64; N], f64, usize) {
    debug_assert_eq!(sqrt_weights.len(), observations.len());
    let mut ws = LmWorkspace::new(observations.len().max(N), Const::<N>);
    let mut problem = LegResiduals {
        model,
        observations,
        sqrt_weights,
        kind,
    };
    let out = minimise(&mut ws, &mut problem, &SVector::from(*start), settings);
    (out.params.into(), out.cost, out.iterations)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::Classical;
    use nalgebra::{Isometry3, UnitQuaternion, Vector3};

    const N: usize = 7;

    fn data(truth: &[f64; N]) -> Vec<Observation> {
        let mut out = Vec::new();
        for k in 0..24 {
            let a = k as f64;
            let pose = Isometry3::from_parts(
                Vector3::new(
                    5.0 * (a * 0.7).sin(),
                    4.0 * (a * 1.3).cos(),
                    140.0 + a % 5.0,
                )
                .into(),
                UnitQuaternion::from_euler_angles(
                    0.1 * (a * 0.9).sin(),
                    0.12 * (a * 1.7).cos(),
                    0.2 * (a * 0.4).sin(),
                ),
            );
            let mut o = Observation::new(&pose, 0.0);
            o.reading = Classical.explicit(&o, truth).0;
            out.push(o);
        }
        out
    }

    #[test]
    fn recovers_noise_free_parameters_with_both_residuals() {
        let truth = [2.0, 70.0, 30.0, 1.0, 40.0, 25.0, -2.0];
        let obs = data(&truth);
        let w = vec![1.0; obs.len()];
        let start = [0.0, 72.0, 28.0, 0.0, 41.0, 23.0, 0.0];
        for kind in [ResidualKind::Explicit, ResidualKind::Implicit] {
            let (params, _, _) =
                minimise_leg(&Classical, &obs, &w, kind, &start, &LmSettings::default());
            for (got, want) in params.iter().zip(truth) {
                assert!((got - want).abs() < 1e-9, "{kind:?}: {params:?}");
            }
        }
    }

    #[test]
    fn zero_weight_removes_a_reading() {
        let truth = [2.0, 70.0, 30.0, 1.0, 40.0, 25.0, -2.0];
        let mut obs = data(&truth);
        obs[3].reading += 5.0;
        let mut w = vec![1.0; obs.len()];
        w[3] = 0.0;
        let (params, _, _) = minimise_leg(
            &Classical,
            &obs,
            &w,
            ResidualKind::Explicit,
            &truth,
            &LmSettings::default(),
        );
        for (got, want) in params.iter().zip(truth) {
            assert!((got - want).abs() < 1e-9);
        }
    }
}
