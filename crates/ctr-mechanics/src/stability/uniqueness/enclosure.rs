//! The a-priori enclosure of every equilibrium at given rotations (module docs of
//! [`super`]): signed interval bounds on the twist rates and angles, the torque balance,
//! and the maximum-principle box, iterated to a fixed point; it yields the bounds
//! γ_ij ≤ cos(ψ_i − ψ_j) of each section.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::{MAX_PAIRS, UniquenessTest, Weights, pair};
use crate::{MAX_SECTIONS, MAX_TUBES, TubeSet};

/// Per section and tube, a bound (rad, rad/m or rad/m² by use).
type Bounds = [[f64; MAX_TUBES]; MAX_SECTIONS];

/// The fixed point stops when no sine bound moves by more than this.
const SETTLED: f64 = 1e-3;

/// The most iterations (each one valid).
const MAX_ITERATIONS: usize = 15;

/// The enclosure's state: the rotations' representatives, sine bounds and weights.
pub(super) struct Enclosure {
    alpha: [f64; MAX_TUBES],
    /// (min α, max α) of the representatives.
    limits: (f64, f64),
    /// Whether hypothesis H holds (then every angle lies within `limits`).
    ordered: bool,
    sine_lo: Weights,
    sine_hi: Weights,
    weights: Weights,
    iterations: usize,
}

impl Enclosure {
    /// The trivial enclosure at `rotations`: sines in [−1, 1], γ = −1.
    pub(super) fn new(test: &UniquenessTest, rotations: &[f64]) -> Self {
        let (alpha, spread) = representatives(rotations, test.n);
        let lowest = alpha[..test.n]
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        Self {
            alpha,
            limits: (lowest, lowest + spread),
            ordered: false,
            sine_lo: [[-1.0; MAX_PAIRS]; MAX_SECTIONS],
            sine_hi: [[1.0; MAX_PAIRS]; MAX_SECTIONS],
            weights: [[-1.0; MAX_PAIRS]; MAX_SECTIONS],
            iterations: 0,
        }
    }

    /// The weights γ_ij ≤ cos(ψ_i − ψ_j), valid for every equilibrium.
    pub(super) fn weights(&self) -> &Weights {
        &self.weights
    }

    /// Iterations done.
    pub(super) fn iterations(&self) -> usize {
        self.iterations
    }

    /// One iteration: windows of ψ_i − ψ_j from the current sine bounds, then new sine
    /// bounds and weights. Whether the bounds have settled (or the iterations run out).
    pub(super) fn refine(&mut self, test: &UniquenessTest) -> bool {
        let n = test.n;
        let limits = self.ordered.then_some(self.limits);
        let (lo, hi) = test.angle_hulls(&self.sine_lo, &self.sine_hi, &self.alpha, limits);
        let mut inside = true;
        let mut change: f64 = 0.0;
        for j in 0..test.count {
            for i in 0..n {
                for l in i + 1..n {
                    let q = pair(i, l);
                    if test.coupling[j][q] == 0.0 {
                        continue;
                    }
                    let (w_lo, w_hi) = (lo[j][i] - hi[j][l], hi[j][i] - lo[j][l]);
                    inside &= w_lo > -PI && w_hi < PI;
                    let Some(window) = Window::new(w_lo, w_hi) else {
                        continue;
                    };
                    let (s_lo, s_hi) = window.sine();
                    let (s_lo, s_hi) = (s_lo.max(self.sine_lo[j][q]), s_hi.min(self.sine_hi[j][q]));
                    change = change
                        .max(s_lo - self.sine_lo[j][q])
                        .max(self.sine_hi[j][q] - s_hi);
                    self.sine_lo[j][q] = s_lo;
                    self.sine_hi[j][q] = s_hi;
                    self.weights[j][q] = self.weights[j][q].max(window.smallest_cosine());
                }
            }
        }
        // Every coupled difference inside (−π, π) for every equilibrium (hypothesis H of
        // the module docs): from now on every angle lies in [min α, max α].
        let newly_ordered = inside && !self.ordered;
        self.ordered |= inside;
        self.iterations += 1;
        (change < SETTLED && !newly_ordered) || self.iterations >= MAX_ITERATIONS
    }
}

impl UniquenessTest {
    /// The hull of ψ_i(s) over each section for every equilibrium, given the bounds
    /// `sine_lo ≤ sin(ψ_i − ψ_l) ≤ sine_hi` (i < l) and, once hypothesis H holds, the box
    /// `limits` = (min α, max α).
    fn angle_hulls(
        &self,
        sine_lo: &Weights,
        sine_hi: &Weights,
        alpha: &[f64; MAX_TUBES],
        limits: Option<(f64, f64)>,
    ) -> (Bounds, Bounds) {
        let n = self.n;
        // Backward from the tips (u_i(ℓ_i) = 0): on each section u_i' ∈ [d_lo, d_hi], so
        // u_i(t) ∈ [e_lo − (s_e − t) d_hi, e_hi − (s_e − t) d_lo] from its end values e.
        let (mut rate_lo, mut rate_hi) = (
            [[0.0; MAX_TUBES]; MAX_SECTIONS],
            [[0.0; MAX_TUBES]; MAX_SECTIONS],
        );
        let (mut end_lo, mut end_hi) = (
            [[0.0; MAX_TUBES]; MAX_SECTIONS],
            [[0.0; MAX_TUBES]; MAX_SECTIONS],
        );
        let (mut next_lo, mut next_hi) = ([0.0; MAX_TUBES], [0.0; MAX_TUBES]);
        for j in (0..self.count).rev() {
            let h = self.length[j];
            let present = self.present[j];
            let (mut start_lo, mut start_hi) = ([0.0; MAX_TUBES], [0.0; MAX_TUBES]);
            for i in tubes(present, n) {
                let (mut lo, mut hi) = (0.0, 0.0);
                for l in (0..n).filter(|&l| l != i && self.moment[j][l] != 0.0) {
                    let (s_lo, s_hi) = if i < l {
                        (sine_lo[j][pair(i, l)], sine_hi[j][pair(i, l)])
                    } else {
                        (-sine_hi[j][pair(l, i)], -sine_lo[j][pair(l, i)])
                    };
                    lo += self.moment[j][l] * s_lo;
                    hi += self.moment[j][l] * s_hi;
                }
                rate_lo[j][i] = self.rate[j][i] * lo;
                rate_hi[j][i] = self.rate[j][i] * hi;
                end_lo[j][i] = next_lo[i];
                end_hi[j][i] = next_hi[i];
                start_lo[i] = next_lo[i] - h * rate_hi[j][i];
                start_hi[i] = next_hi[i] - h * rate_lo[j][i];
            }
            (next_lo, next_hi) = self.balanced(&start_lo, &start_hi, present);
        }
        // Forward from the plate: ψ_i(0) − α_i = L_ti u_i(0), then the integrals of u_i.
        let (mut twist_lo, mut twist_hi) = ([0.0; MAX_TUBES], [0.0; MAX_TUBES]);
        let first = if self.count > 0 {
            self.present[0]
        } else {
            TubeSet::EMPTY
        };
        for i in tubes(first, n) {
            twist_lo[i] = self.transmission[i] * next_lo[i];
            twist_hi[i] = self.transmission[i] * next_hi[i];
        }
        let clamp = |lo: &mut f64, hi: &mut f64, i: usize| {
            if let Some((lowest, highest)) = limits {
                *lo = lo.max(lowest - alpha[i]);
                *hi = hi.min(highest - alpha[i]);
            }
        };
        let (mut hull_lo, mut hull_hi) = (
            [[0.0; MAX_TUBES]; MAX_SECTIONS],
            [[0.0; MAX_TUBES]; MAX_SECTIONS],
        );
        for j in 0..self.count {
            let h = self.length[j];
            let present = self.present[j];
            let (mut inc_lo, mut inc_hi) = ([0.0; MAX_TUBES], [0.0; MAX_TUBES]);
            for i in tubes(present, n) {
                clamp(&mut twist_lo[i], &mut twist_hi[i], i);
                // ∫_0^x of the linear bounds, x ∈ [0, h] from the section's start.
                let (lo0, lo_slope) = (end_lo[j][i] - h * rate_hi[j][i], rate_hi[j][i]);
                let (hi0, hi_slope) = (end_hi[j][i] - h * rate_lo[j][i], rate_lo[j][i]);
                inc_lo[i] = h * lo0 + 0.5 * lo_slope * h * h;
                inc_hi[i] = h * hi0 + 0.5 * hi_slope * h * h;
                let (mut lo, mut hi) = (
                    twist_lo[i] + extreme_of_integral(lo0, lo_slope, h, f64::min),
                    twist_hi[i] + extreme_of_integral(hi0, hi_slope, h, f64::max),
                );
                clamp(&mut lo, &mut hi, i);
                hull_lo[j][i] = alpha[i] + lo;
                hull_hi[j][i] = alpha[i] + hi;
            }
            let (inc_lo, inc_hi) = self.balanced(&inc_lo, &inc_hi, present);
            for i in tubes(present, n) {
                twist_lo[i] += inc_lo[i];
                twist_hi[i] += inc_hi[i];
            }
        }
        (hull_lo, hull_hi)
    }

    /// Intervals [lo_i, hi_i] of g-weighted quantities with Σ g_i x_i = 0 over the tubes
    /// `present` (twist rates, or their integrals), each tightened by the others.
    fn balanced(
        &self,
        lo: &[f64; MAX_TUBES],
        hi: &[f64; MAX_TUBES],
        present: TubeSet,
    ) -> ([f64; MAX_TUBES], [f64; MAX_TUBES]) {
        let g = &self.torsional;
        let (mut total_lo, mut total_hi) = (0.0, 0.0);
        for i in tubes(present, self.n) {
            total_lo += g[i] * lo[i];
            total_hi += g[i] * hi[i];
        }
        let (mut out_lo, mut out_hi) = (*lo, *hi);
        for i in tubes(present, self.n) {
            // The others' sum is the total less tube i's own term.
            out_lo[i] = lo[i].max(-(total_hi - g[i] * hi[i]) / g[i]);
            out_hi[i] = hi[i].min(-(total_lo - g[i] * lo[i]) / g[i]);
        }
        (out_lo, out_hi)
    }
}

/// The tubes of `set` below `n`.
fn tubes(set: TubeSet, n: usize) -> impl Iterator<Item = usize> {
    (0..n).filter(move |&i| set.contains(i))
}

/// The extreme (`pick` = min or max) over x ∈ [0, h] of ∫_0^x (f0 + slope·t) dt.
fn extreme_of_integral(f0: f64, slope: f64, h: f64, pick: fn(f64, f64) -> f64) -> f64 {
    let at = |x: f64| f0 * x + 0.5 * slope * x * x;
    let mut best = pick(0.0, at(h));
    if slope != 0.0 {
        let x = -f0 / slope;
        if x > 0.0 && x < h {
            best = pick(best, at(x));
        }
    }
    best
}

/// Representatives α_i + 2πk_i of the rotations on the shortest arc holding them all
/// (the equilibria of the two differ by the same 2πk_i), and that arc's length D.
pub(super) fn representatives(rotations: &[f64], n: usize) -> ([f64; MAX_TUBES], f64) {
    let mut wrapped = [0.0; MAX_TUBES];
    for (i, w) in wrapped.iter_mut().enumerate().take(n) {
        *w = rotations.get(i).copied().unwrap_or(0.0).rem_euclid(TAU);
    }
    // The arc starts after the largest gap between consecutive wrapped angles.
    let mut sorted = wrapped;
    sorted[..n].sort_unstable_by(f64::total_cmp);
    let (mut origin, mut gap) = (sorted[0], f64::NEG_INFINITY);
    for k in 0..n {
        let next = if k + 1 < n {
            sorted[k + 1]
        } else {
            sorted[0] + TAU
        };
        if next - sorted[k] > gap {
            gap = next - sorted[k];
            origin = next;
        }
    }
    let mut alpha = [0.0; MAX_TUBES];
    for i in 0..n {
        alpha[i] = origin + (wrapped[i] - origin).rem_euclid(TAU);
    }
    (alpha, TAU - gap)
}

/// A window [lo, hi] of an angle, narrower than a full turn, with the sines and cosines
/// of its ends.
struct Window {
    lo: f64,
    hi: f64,
    ends: [(f64, f64); 2],
}

impl Window {
    /// The window, or `None` when it is not finite or spans a full turn (every bound
    /// trivial).
    fn new(lo: f64, hi: f64) -> Option<Self> {
        (lo.is_finite() && hi.is_finite() && hi - lo < TAU).then(|| Self {
            lo,
            hi,
            ends: [lo.sin_cos(), hi.sin_cos()],
        })
    }

    /// Whether the first point θ₀ + 2kπ at or above lo lies in the window.
    fn holds(&self, theta: f64) -> bool {
        theta + TAU * ((self.lo - theta) / TAU).ceil() <= self.hi
    }

    /// (min sin θ, max sin θ) over the window.
    fn sine(&self) -> (f64, f64) {
        let [(a, _), (b, _)] = self.ends;
        (
            if self.holds(-FRAC_PI_2) {
                -1.0
            } else {
                a.min(b)
            },
            if self.holds(FRAC_PI_2) { 1.0 } else { a.max(b) },
        )
    }

    /// min cos θ over the window.
    fn smallest_cosine(&self) -> f64 {
        let [(_, a), (_, b)] = self.ends;
        if self.holds(PI) { -1.0 } else { a.min(b) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_bound_sine_and_cosine_on_a_fine_grid() {
        for centre in [-7.0, -3.2, -1.0, 0.0, 0.4, 1.5, 2.9, 3.3, 6.0, 12.0] {
            for half in [0.0, 0.05, 0.3, 0.9, 1.4, 1.6, 2.5, 3.0, 3.5, 4.0] {
                let (lo, hi) = (centre - half, centre + half);
                let (mut s_lo, mut s_hi, mut c_lo) = (1.0_f64, -1.0_f64, 1.0_f64);
                for k in 0..=2000 {
                    let t = lo + (hi - lo) * f64::from(k) / 2000.0;
                    s_lo = s_lo.min(t.sin());
                    s_hi = s_hi.max(t.sin());
                    c_lo = c_lo.min(t.cos());
                }
                let Some(window) = Window::new(lo, hi) else {
                    assert!(hi - lo >= TAU);
                    continue;
                };
                let (a, b) = window.sine();
                assert!(
                    a <= s_lo + 1e-12 && a >= s_lo - 1e-5,
                    "{lo} {hi}: {a} {s_lo}"
                );
                assert!(
                    b >= s_hi - 1e-12 && b <= s_hi + 1e-5,
                    "{lo} {hi}: {b} {s_hi}"
                );
                let c = window.smallest_cosine();
                assert!(
                    c <= c_lo + 1e-12 && c >= c_lo - 1e-5,
                    "{lo} {hi}: {c} {c_lo}"
                );
            }
        }
    }

    #[test]
    fn representatives_lie_on_the_shortest_arc() {
        let (alpha, spread) = representatives(&[0.1, 6.2, 3.0 - TAU], 3);
        // Wrapped 0.1, 3.0, 6.2: the largest gap is 3.0 → 6.2, so the arc runs from 6.2
        // through 2π to 3.0 + 2π.
        assert!((spread - (3.0 + TAU - 6.2)).abs() < 1e-12, "{spread}");
        for (a, want) in alpha.iter().zip([0.1 + TAU, 6.2, 3.0 + TAU]) {
            assert!((a - want).abs() < 1e-12, "{alpha:?}");
        }
        let (_, spread) = representatives(&[1.0, 1.0], 2);
        assert!(spread.abs() < 1e-15, "{spread}");
    }

    #[test]
    fn the_integral_extreme_includes_the_interior_turning_point() {
        // ∫_0^x (−1 + 2t) dt = x² − x: minimum −1/4 at x = 1/2 on [0, 2], maximum 2.
        assert!((extreme_of_integral(-1.0, 2.0, 2.0, f64::min) + 0.25).abs() < 1e-15);
        assert!((extreme_of_integral(-1.0, 2.0, 2.0, f64::max) - 2.0).abs() < 1e-15);
    }
}
