//! Levenberg–Marquardt for a least-squares problem of `n` parameters (a compile-time
//! dimension such as `Const<7>`, or `Dyn`), given by a [`Problem`] that fills the residuals
//! and their Jacobian.
//!
//! Minimises `½ Σ_k r_k(p)²` (weights are the problem's: it returns `√w_k·r_k`). Each
//! step solves the damped, column-scaled least-squares problem
//! `min ‖[Ĵ; √λ·I]·h + [r; 0]‖` by QR (`Ĵ = J·D⁻¹`, `D` the running maximum of the
//! column norms, Moré 1978), and λ follows Nielsen's rule (Madsen, Nielsen & Tingleff,
//! *Methods for non-linear least squares problems*, 2004, §3.2): on a step with gain ratio
//! ϱ > 0, λ ← λ·max(⅓, 1 − (2ϱ − 1)³), ν ← 2; otherwise λ ← λ·ν, ν ← 2ν.
//! With a compile-time dimension the iteration itself does not allocate: [`LmWorkspace`]
//! owns every buffer and the parameter vectors live on the stack.

use crate::lstsq::DampedQr;
use faer::Mat;
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OVector, U1};

/// Starting damping on the column-scaled problem (columns of unit norm). Small, because a
/// failed trial step costs only one small QR solve: Gauss–Newton steps are tried first,
/// which matters for small singular values (σ² ~ 1e-5) of a scaled Jacobian.
const INITIAL_LAMBDA: f64 = 1e-9;

/// A least-squares problem: `m` residuals of `n` parameters.
pub trait Problem<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Fills `residuals` (length `m`) and `jacobian` (`m × n`, row `k` = `∂r_k/∂p`) at `p`.
    /// A point where the model cannot be evaluated gives a non-finite residual.
    fn evaluate(&mut self, p: &OVector<f64, D>, residuals: &mut [f64], jacobian: &mut Mat<f64>);
}

/// Stopping rules of the Levenberg–Marquardt iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmSettings {
    /// Most iterations (Jacobian evaluations).
    pub max_iterations: usize,
    /// Stop when the scaled step `‖D·h‖ ≤ xtol·(‖D·p‖ + xtol)`.
    pub xtol: f64,
    /// Stop when every column of `Ĵ` makes a cosine `≤ gtol` with `r`.
    pub gtol: f64,
    /// Stop when the predicted reduction is `≤ ftol·cost`.
    pub ftol: f64,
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
#[derive(Debug, Clone, PartialEq)]
pub struct LmOutcome<D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// The parameters reached.
    pub params: OVector<f64, D>,
    /// `½ Σ r²` at `params`.
    pub cost: f64,
    /// Iterations run.
    pub iterations: usize,
    /// Whether a stopping rule (not the iteration limit) ended the run.
    pub converged: bool,
}

/// Buffers for a problem with a fixed number of residuals and unknowns.
pub struct LmWorkspace<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    dim: D,
    jacobian: Mat<f64>,
    trial_jacobian: Mat<f64>,
    scaled: Mat<f64>,
    residuals: Vec<f64>,
    trial_residuals: Vec<f64>,
    rhs: Vec<f64>,
    qr: DampedQr<D>,
}

impl<D: Dim> LmWorkspace<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Storage for `residuals × n` problems (`n` from `dim`), `residuals ≥ n`.
    #[track_caller]
    pub fn new(residuals: usize, dim: D) -> Self {
        let n = dim.value();
        Self {
            dim,
            jacobian: Mat::zeros(residuals, n),
            trial_jacobian: Mat::zeros(residuals, n),
            scaled: Mat::zeros(residuals, n),
            residuals: vec![0.0; residuals],
            trial_residuals: vec![0.0; residuals],
            rhs: vec![0.0; residuals],
            qr: DampedQr::new(residuals, dim),
        }
    }
}

/// The residuals and Jacobian of `problem` at `p`, and the cost `½ Σ r²`.
fn evaluate<D: Dim, P: Problem<D>>(
    problem: &mut P,
    p: &OVector<f64, D>,
    residuals: &mut [f64],
    jacobian: &mut Mat<f64>,
) -> f64
where
    DefaultAllocator: Allocator<D>,
{
    problem.evaluate(p, residuals, jacobian);
    let mut cost = 0.0;
    for r in residuals.iter() {
        cost += 0.5 * r * r;
    }
    cost
}

/// Runs Levenberg–Marquardt on `problem` from `start`. Never returns a worse point than
/// `start`.
pub fn minimise<D: Dim, P: Problem<D>>(
    ws: &mut LmWorkspace<D>,
    problem: &mut P,
    start: &OVector<f64, D>,
    settings: &LmSettings,
) -> LmOutcome<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let m = ws.residuals.len();
    let n = ws.dim.value();
    let mut p = start.clone();
    let mut cost = evaluate(problem, &p, &mut ws.residuals, &mut ws.jacobian);
    let mut outcome = LmOutcome {
        params: p.clone(),
        cost,
        iterations: 0,
        converged: false,
    };
    if !cost.is_finite() {
        return outcome;
    }
    let mut scale = OVector::<f64, D>::zeros_generic(ws.dim, U1);
    let mut gradient = OVector::<f64, D>::zeros_generic(ws.dim, U1);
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
        let residual_norm = (2.0 * cost).sqrt();
        for j in 0..n {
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
            let mut trial = p.clone();
            let mut step_norm2 = 0.0;
            let mut p_norm2 = 0.0;
            let mut predicted = 0.0;
            for j in 0..n {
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
                problem,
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
        outcome.params.copy_from(&p);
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
    use nalgebra::{Const, DVector, Dyn, SVector};

    /// `y = a·exp(b·x) + c` at 20 abscissae, noise-free.
    struct Exponential {
        x: Vec<f64>,
        y: Vec<f64>,
    }

    fn exponential(truth: [f64; 3]) -> Exponential {
        let x: Vec<f64> = (0..20).map(|k| k as f64 * 0.1).collect();
        let y = x
            .iter()
            .map(|x| truth[0] * (truth[1] * x).exp() + truth[2])
            .collect();
        Exponential { x, y }
    }

    impl<D: Dim> Problem<D> for Exponential
    where
        DefaultAllocator: Allocator<D>,
    {
        fn evaluate(&mut self, p: &OVector<f64, D>, r: &mut [f64], jacobian: &mut Mat<f64>) {
            for (k, (x, y)) in self.x.iter().zip(&self.y).enumerate() {
                let e = (p[1] * x).exp();
                r[k] = p[0] * e + p[2] - y;
                jacobian[(k, 0)] = e;
                jacobian[(k, 1)] = p[0] * x * e;
                jacobian[(k, 2)] = 1.0;
            }
        }
    }

    #[test]
    fn recovers_noise_free_parameters_in_both_dimensions() {
        let truth = [2.0, -1.3, 0.5];
        let mut problem = exponential(truth);
        let mut ws = LmWorkspace::new(20, Const::<3>);
        let fixed = minimise(
            &mut ws,
            &mut problem,
            &SVector::from([1.0, 0.0, 0.0]),
            &LmSettings::default(),
        );
        let mut ws = LmWorkspace::new(20, Dyn(3));
        let dynamic = minimise(
            &mut ws,
            &mut problem,
            &DVector::from_vec(vec![1.0, 0.0, 0.0]),
            &LmSettings::default(),
        );
        assert!(fixed.converged && dynamic.converged);
        for (j, want) in truth.iter().enumerate() {
            assert!((fixed.params[j] - want).abs() < 1e-9, "{}", fixed.params);
            // The same arithmetic whichever way the dimension is known.
            assert_eq!(fixed.params[j].to_bits(), dynamic.params[j].to_bits());
        }
    }

    #[test]
    fn a_start_where_the_model_fails_is_returned_unchanged() {
        let mut problem = exponential([2.0, -1.3, 0.5]);
        let mut ws = LmWorkspace::new(20, Const::<3>);
        let out = minimise(
            &mut ws,
            &mut problem,
            &SVector::from([1.0, f64::NAN, 0.0]),
            &LmSettings::default(),
        );
        assert!(!out.converged);
        assert_eq!(out.iterations, 0);
    }
}
