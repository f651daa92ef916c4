//! An embedded Dormand–Prince 5(4) integrator with error control, on a fixed-size state
//! (`[f64; N]`, of which a system uses the first `dim()` entries): no heap allocation.
//!
//! Dormand & Prince, "A family of embedded Runge–Kutta formulae", J. Comp. Appl. Math.
//! 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.5 (coefficients, FSAL, the step
//! size controller h_new = h·min(5, max(0.2, 0.9·err^(−1/5)))). The error of a step is the
//! largest |e_k| / (tol·(w_k + |y_k|)) over the components, with per-component weights w_k
//! from the system (w_k = ∞ leaves a component out of the control, e.g. quadratures and
//! variational equations). Integration runs forward or backward (`to < from`); callers cut
//! the interval at every discontinuity of the right-hand side (section breakpoints) and
//! carry the step size from one piece to the next.

use crate::MechanicsError;

/// A system of ODEs y' = f(s, y) on the first `dim()` entries of a `[f64; N]` state.
pub(crate) trait System<const N: usize> {
    /// Number of active state components (≤ N).
    fn dim(&self) -> usize;
    /// Writes f(s, y) into the first `dim()` entries of `dy`.
    fn derivative(&self, s: f64, y: &[f64; N], dy: &mut [f64; N]);
    /// The absolute scale w_k of component k in the error norm (∞: not controlled).
    fn weight(&self, k: usize) -> f64;
}

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights minus 4th-order weights (the error estimate).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Counters of the work done.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct OdeStats {
    /// Accepted steps.
    pub(crate) accepted: usize,
    /// Rejected steps.
    pub(crate) rejected: usize,
}

/// A Dormand–Prince 5(4) integrator with its step-size memory.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DormandPrince {
    /// Relative and (weighted) absolute tolerance per step.
    pub(crate) tolerance: f64,
    /// The step size to try next (m, magnitude); 0 lets the integrator choose.
    pub(crate) step: f64,
    /// Work counters.
    pub(crate) stats: OdeStats,
    /// Most steps allowed in one call of [`Self::integrate_in`].
    pub(crate) max_steps: usize,
    /// Largest step size (m); ∞ by default.
    pub(crate) max_step: f64,
}

impl DormandPrince {
    /// An integrator with tolerance `tolerance` and initial step `step` (magnitude).
    pub(crate) fn new(tolerance: f64, step: f64) -> Self {
        Self {
            tolerance,
            step,
            stats: OdeStats::default(),
            max_steps: 100_000,
            max_step: f64::INFINITY,
        }
    }

    /// Integrates `y` from `from` to `to` (either direction) in place, in the storage
    /// `stages`, which the pieces of one integration (the sections and samples of a
    /// backbone) share: only the first `dim()` entries are touched, so that no piece
    /// clears a whole `[f64; N]` state seven times over.
    pub(crate) fn integrate_in<const N: usize, S: System<N>>(
        &mut self,
        system: &S,
        y: &mut [f64; N],
        from: f64,
        to: f64,
        stages: &mut Stages<N>,
    ) -> Result<(), MechanicsError> {
        let span = to - from;
        if span == 0.0 {
            return Ok(());
        }
        let dim = system.dim().min(N);
        let direction = span.signum();
        let Stages { k, stage, weights } = stages;
        // Components of infinite weight (sensitivities) never set the error: the norm
        // runs up to the last of finite weight.
        let mut error_dim = 0;
        for (c, w) in weights.iter_mut().enumerate().take(dim) {
            *w = system.weight(c);
            if w.is_finite() {
                error_dim = c + 1;
            }
        }
        let mut h = if self.step > 0.0 {
            self.step
        } else {
            0.25 * span.abs()
        }
        .min(self.max_step);
        let mut s = from;
        system.derivative(s, y, &mut k[0]);
        let mut steps = 0;
        loop {
            let remaining = (to - s) * direction;
            let last = h >= remaining;
            let h_try = if last { remaining } else { h };
            let hs = h_try * direction;
            for i in 1..7 {
                combine(stage, y, k, &A[i], i, hs, dim);
                let (_, rest) = k.split_at_mut(i);
                system.derivative(s + C[i] * hs, stage, &mut rest[0]);
            }
            // `stage` holds the 5th-order solution (row 7 of A) and k[6] = f there (FSAL).
            let mut err = 0.0_f64;
            for c in 0..error_dim {
                let e = E[0] * k[0][c]
                    + E[2] * k[2][c]
                    + E[3] * k[3][c]
                    + E[4] * k[4][c]
                    + E[5] * k[5][c]
                    + E[6] * k[6][c];
                let scale = self.tolerance * (weights[c] + y[c].abs().max(stage[c].abs()));
                err = err.max((hs * e).abs() / scale);
            }
            if !err.is_finite() {
                return Err(MechanicsError::IntegrationFailed { s, step: h_try });
            }
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 {
                y[..dim].copy_from_slice(&stage[..dim]);
                let (first, rest) = k.split_at_mut(6);
                first[0][..dim].copy_from_slice(&rest[0][..dim]);
                self.stats.accepted += 1;
                if last {
                    // A step cut short by the interval end keeps the size it had.
                    let next = if h_try < h { h } else { h_try * factor };
                    self.step = next.min(self.max_step);
                    return Ok(());
                }
                s += hs;
                h = (h_try * factor).min(self.max_step);
            } else {
                self.stats.rejected += 1;
                h = h_try * factor.min(1.0);
            }
            steps += 1;
            if steps > self.max_steps || h < 1e-13 * span.abs() {
                return Err(MechanicsError::IntegrationFailed { s, step: h });
            }
        }
    }
}

/// The stage storage of [`DormandPrince::integrate_in`]: the seven slopes (k_1…k_7, FSAL),
/// the stage state and the error weights.
pub(crate) struct Stages<const N: usize> {
    k: [[f64; N]; 7],
    stage: [f64; N],
    weights: [f64; N],
}

impl<const N: usize> Default for Stages<N> {
    /// Cleared storage.
    fn default() -> Self {
        Self {
            k: [[0.0; N]; 7],
            stage: [0.0; N],
            weights: [f64::INFINITY; N],
        }
    }
}

/// stage = y + h·Σ_{j<i} a_j k_j on the first `dim` entries, unrolled per stage so that
/// the loop over components vectorises.
#[inline(always)]
fn combine<const N: usize>(
    stage: &mut [f64; N],
    y: &[f64; N],
    k: &[[f64; N]; 7],
    a: &[f64; 6],
    i: usize,
    h: f64,
    dim: usize,
) {
    let (stage, y) = (&mut stage[..dim], &y[..dim]);
    let (k0, k1, k2, k3, k4, k5) = (
        &k[0][..dim],
        &k[1][..dim],
        &k[2][..dim],
        &k[3][..dim],
        &k[4][..dim],
        &k[5][..dim],
    );
    let a = a.map(|x| x * h);
    match i {
        1 => {
            for c in 0..dim {
                stage[c] = y[c] + a[0] * k0[c];
            }
        }
        2 => {
            for c in 0..dim {
                stage[c] = y[c] + a[0] * k0[c] + a[1] * k1[c];
            }
        }
        3 => {
            for c in 0..dim {
                stage[c] = y[c] + a[0] * k0[c] + a[1] * k1[c] + a[2] * k2[c];
            }
        }
        4 => {
            for c in 0..dim {
                stage[c] = y[c] + a[0] * k0[c] + a[1] * k1[c] + a[2] * k2[c] + a[3] * k3[c];
            }
        }
        5 => {
            for c in 0..dim {
                stage[c] =
                    y[c] + a[0] * k0[c] + a[1] * k1[c] + a[2] * k2[c] + a[3] * k3[c] + a[4] * k4[c];
            }
        }
        _ => {
            for c in 0..dim {
                stage[c] =
                    y[c] + a[0] * k0[c] + a[2] * k2[c] + a[3] * k3[c] + a[4] * k4[c] + a[5] * k5[c];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = −y (harmonic oscillator) plus the quadrature of y²: known closed forms.
    struct Oscillator;

    impl System<4> for Oscillator {
        fn dim(&self) -> usize {
            3
        }
        fn derivative(&self, _s: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
            dy[0] = y[1];
            dy[1] = -y[0];
            dy[2] = y[0] * y[0];
        }
        fn weight(&self, k: usize) -> f64 {
            if k < 2 { 1.0 } else { f64::INFINITY }
        }
    }

    #[test]
    fn oscillator_forward_and_backward() {
        for tol in [1e-6, 1e-9, 1e-12] {
            let mut ode = DormandPrince::new(tol, 0.0);
            let mut y = [1.0, 0.0, 0.0, 0.0];
            ode.integrate_in(&Oscillator, &mut y, 0.0, 10.0, &mut Stages::default())
                .unwrap();
            assert!((y[0] - 10f64.cos()).abs() < 50.0 * tol, "{tol}: {}", y[0]);
            assert!((y[1] + 10f64.sin()).abs() < 50.0 * tol);
            // ∫ cos² = s/2 + sin 2s / 4
            assert!((y[2] - (5.0 + 20f64.sin() / 4.0)).abs() < 500.0 * tol);
            ode.integrate_in(&Oscillator, &mut y, 10.0, 0.0, &mut Stages::default())
                .unwrap();
            assert!((y[0] - 1.0).abs() < 100.0 * tol);
            assert!(y[1].abs() < 100.0 * tol);
        }
    }

    #[test]
    fn fifth_order_convergence() {
        // Halving a fixed step (error control effectively off) divides the error by ~32.
        let run = |h: f64| {
            let mut ode = DormandPrince::new(1e30, h);
            ode.max_step = h;
            let mut y = [1.0, 0.0, 0.0, 0.0];
            ode.integrate_in(&Oscillator, &mut y, 0.0, 2.0, &mut Stages::default())
                .unwrap();
            (y[0] - 2f64.cos()).abs()
        };
        let ratio = run(0.04) / run(0.02);
        assert!((25.0..45.0).contains(&ratio), "ratio {ratio}");
    }
}
