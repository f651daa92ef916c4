//! Levenberg–Marquardt for one leg's `N` parameters (7 classical, 8 or 10 with the
//! strut twist; see `models.rs`).
//!
//! Minimises `½ Σ_k w_k r_k(p)²` with `r` the explicit residual `q(p) − q_k`
//! (`‖R_k·B + t_k − A‖ − (q_k + L)` for the classical leg) or, for the classical leg, the
//! implicit one `(q_k + L)² − ‖R_k·B + t_k − A‖²` (docs/models.md §6). Each
//! step solves the damped, column-scaled least-squares problem
//! `min ‖[Ĵ; √λ·I]·h + [r; 0]‖` by QR (`Ĵ = J·D⁻¹`, `D` the running maximum of the
//! column norms, Moré 1978), and λ follows Nielsen's rule (Madsen, Nielsen & Tingleff,
//! *Methods for non-linear least squares problems*, 2004, §3.2): on a step with gain ratio
//! ϱ > 0, λ ← λ·max(⅓, 1 − (2ϱ − 1)³), ν ← 2; otherwise λ ← λ·ν, ν ← 2ν.
//! The iteration itself does not allocate: [`LmWorkspace`] owns every buffer.

use crate::lstsq::DampedQr;
use crate::measurement::Observation;
use crate::models::LegModel;
use faer::Mat;

/// Starting damping on the column-scaled problem (columns of unit norm). Small, because a
/// failed trial step costs only a 14 × 7 QR: Gauss–Newton steps are tried first, which
/// matters for the small singular values (σ² ~ 1e-5) of a leg's scaled Jacobian.
const INITIAL_LAMBDA: f64 = 1e-9;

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

/// Stopping rules of the Levenberg–Marquardt iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LmSettings {
    pub(crate) max_iterations: usize,
    /// Stop when the scaled step `‖D·h‖ ≤ xtol·(‖D·p‖ + xtol)`.
    pub(crate) xtol: f64,
    /// Stop when every column of `Ĵ` makes a cosine `≤ gtol` with `r`.
    pub(crate) gtol: f64,
    /// Stop when the predicted reduction is `≤ ftol·cost`.
    pub(crate) ftol: f64,
}

impl Default for LmSettings {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            xtol: 1e-13,
            gtol: 1e-13,
            ftol: 1e-15,
        }
    }
}

/// Result of one Levenberg–Marquardt run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LmOutcome<const N: usize> {
    pub(crate) params: [f64; N],
    /// `½ Σ w r²` at `params`.
    pub(crate) cost: f64,
    pub(crate) iterations: usize,
    pub(crate) converged: bool,
}

/// Buffers for one leg with a fixed number of observations and `N` unknowns.
pub(crate) struct LmWorkspace<const N: usize> {
    jacobian: Mat<f64>,
    trial_jacobian: Mat<f64>,
    scaled: Mat<f64>,
    residuals: Vec<f64>,
    trial_residuals: Vec<f64>,
    rhs: Vec<f64>,
    qr: DampedQr<N>,
}

impl<const N: usize> LmWorkspace<N> {
    pub(crate) fn new(observations: usize) -> Self {
        Self {
            jacobian: Mat::zeros(observations, N),
            trial_jacobian: Mat::zeros(observations, N),
            scaled: Mat::zeros(observations, N),
            residuals: vec![0.0; observations],
            trial_residuals: vec![0.0; observations],
            rhs: vec![0.0; observations],
            qr: DampedQr::new(observations),
        }
    }
}

/// Weighted residuals and Jacobian rows (`√w_k` times each), and the cost `½ Σ (√w r)²`.
fn evaluate<const N: usize, M: LegModel<N>>(
    model: &M,
    observations: &[Observation],
    sqrt_weights: &[f64],
    kind: ResidualKind,
    p: &[f64; N],
    residuals: &mut [f64],
    jacobian: &mut Mat<f64>,
) -> f64 {
    let mut cost = 0.0;
    for (k, (o, &w)) in observations.iter().zip(sqrt_weights).enumerate() {
        let (r, g) = match kind {
            ResidualKind::Implicit => model.implicit(o, p).unwrap_or_else(|| model.explicit(o, p)),
            ResidualKind::Explicit => model.explicit(o, p),
        };
        residuals[k] = w * r;
        for (j, gj) in g.iter().enumerate() {
            jacobian[(k, j)] = w * gj;
        }
        cost += 0.5 * residuals[k] * residuals[k];
    }
    cost
}

/// Runs Levenberg–Marquardt from `start`. `sqrt_weights[k]` multiplies residual `k`
/// (0 removes it). Never returns a worse point than `start`.
pub(crate) fn minimise<const N: usize, M: LegModel<N>>(
    ws: &mut LmWorkspace<N>,
    model: &M,
    observations: &[Observation],
    sqrt_weights: &[f64],
    kind: ResidualKind,
    start: &[f64; N],
    settings: &LmSettings,
) -> LmOutcome<N> {
    let m = observations.len();
    debug_assert_eq!(sqrt_weights.len(), m);
    debug_assert_eq!(ws.residuals.len(), m);
    let mut p = *start;
    let mut cost = evaluate(
        model,
        observations,
        sqrt_weights,
        kind,
        &p,
        &mut ws.residuals,
        &mut ws.jacobian,
    );
    let mut outcome = LmOutcome {
        params: p,
        cost,
        iterations: 0,
        converged: false,
    };
    if !cost.is_finite() {
        return outcome;
    }
    let mut scale = [0.0_f64; N];
    let mut lambda = INITIAL_LAMBDA;
    let mut nu = 2.0;
    for iteration in 1..=settings.max_iterations {
        outcome.iterations = iteration;
        if cost == 0.0 {
            outcome.converged = true;
            break;
        }
        // Column scaling D (running maximum of the column norms) and Ĵ = J·D⁻¹.
        for (j, s) in scale.iter_mut().enumerate() {
            let norm = (0..m)
                .map(|k| ws.jacobian[(k, j)] * ws.jacobian[(k, j)])
                .sum::<f64>()
                .sqrt();
            *s = s.max(norm);
        }
        let mut gradient = [0.0; N];
        let residual_norm = (2.0 * cost).sqrt();
        for j in 0..N {
            let d = if scale[j] > 0.0 { scale[j] } else { 1.0 };
            let mut g = 0.0;
            for k in 0..m {
                let v = ws.jacobian[(k, j)] / d;
                ws.scaled[(k, j)] = v;
                g += v * ws.residuals[k];
            }
            gradient[j] = g;
        }
        if gradient
            .iter()
            .all(|g| g.abs() <= settings.gtol * residual_norm)
        {
            outcome.converged = true;
            break;
        }
        for (b, r) in ws.rhs.iter_mut().zip(&ws.residuals) {
            *b = -r;
        }
        ws.qr.factor(ws.scaled.as_ref(), &ws.rhs);
        // Inner loop: increase λ until the step reduces the cost.
        loop {
            let Some(step) = ws
                .qr
                .solve(lambda)
                .filter(|s| s.iter().all(|v| v.is_finite()))
            else {
                // A singular or non-finite factor (e.g. a NaN Jacobian row): damp harder,
                // and give up where no damping helps.
                if lambda.is_nan() || lambda >= 1e20 {
                    outcome.converged = false;
                    break;
                }
                lambda = lambda.max(1e-12) * nu;
                nu *= 2.0;
                continue;
            };
            let mut trial = p;
            let mut step_norm2 = 0.0;
            let mut p_norm2 = 0.0;
            let mut predicted = 0.0;
            for j in 0..N {
                let d = if scale[j] > 0.0 { scale[j] } else { 1.0 };
                trial[j] += step[j] / d;
                step_norm2 += step[j] * step[j];
                p_norm2 += (d * p[j]) * (d * p[j]);
                predicted += 0.5 * step[j] * (lambda * step[j] - gradient[j]);
            }
            if predicted.is_nan() || predicted <= settings.ftol * cost {
                // The model promises nothing measurable: p is a minimum to precision.
                outcome.converged = true;
                break;
            }
            let trial_cost = evaluate(
                model,
                observations,
                sqrt_weights,
                kind,
                &trial,
                &mut ws.trial_residuals,
                &mut ws.trial_jacobian,
            );
            let small_step = step_norm2.sqrt() <= settings.xtol * (p_norm2.sqrt() + settings.xtol);
            let gain = (cost - trial_cost) / predicted;
            if trial_cost.is_finite() && gain > 0.0 {
                p = trial;
                cost = trial_cost;
                std::mem::swap(&mut ws.residuals, &mut ws.trial_residuals);
                std::mem::swap(&mut ws.jacobian, &mut ws.trial_jacobian);
                lambda *= (1.0 - (2.0 * gain - 1.0).powi(3)).max(1.0 / 3.0);
                nu = 2.0;
                if small_step {
                    outcome.converged = true;
                }
                break;
            }
            if small_step || lambda > 1e20 {
                outcome.converged = true;
                break;
            }
            lambda *= nu;
            nu *= 2.0;
        }
        outcome.params = p;
        outcome.cost = cost;
        if outcome.converged {
            break;
        }
    }
    outcome.params = p;
    outcome.cost = cost;
    outcome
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
            let mut ws = LmWorkspace::<N>::new(obs.len());
            let out = minimise(
                &mut ws,
                &Classical,
                &obs,
                &w,
                kind,
                &start,
                &LmSettings::default(),
            );
            assert!(out.converged, "{kind:?}");
            for (got, want) in out.params.iter().zip(truth) {
                assert!((got - want).abs() < 1e-9, "{kind:?}: {:?}", out.params);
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
        let mut ws = LmWorkspace::<N>::new(obs.len());
        let out = minimise(
            &mut ws,
            &Classical,
            &obs,
            &w,
            ResidualKind::Explicit,
            &truth,
            &LmSettings::default(),
        );
        for (got, want) in out.params.iter().zip(truth) {
            assert!((got - want).abs() < 1e-9);
        }
    }
}
