//! Starting breakpoints: the split of the ordered points into K contiguous ranges that
//! minimises the sum of the ranges' circle-fit residuals.
//!
//! Every range is costed by `n·η`, η the smallest generalised eigenvalue of Pratt's fit
//! (the mean squared algebraic distance under `B² + C² − 4AD = 1`, which approximates the
//! mean squared orthogonal distance; Pratt's fit is invariant under translation and
//! rotation, so one conditioned frame serves every range). Prefix sums of the nine moment
//! terms make any range's moments, hence its cost, O(1): memory O(n), and no range is
//! refitted point by point.
//!
//! The search is coarse to fine: dynamic programming over at most [`BLOCKS`] candidate
//! cuts (evenly spaced, plus every forced cut), BLOCKS²/2 range costs and O(K·BLOCKS²) additions, then each free
//! cut moves to its best position at full resolution between the neighbouring candidates
//! (O(n/BLOCKS) costs per cut, two sweeps). A forced cut (a breakpoint held by the caller)
//! is never crossed by a range.

use nalgebra::Point2;

use crate::algebraic::{Constraint, Moments, add_terms, smallest_eta};

/// Most candidate cuts of the coarse search.
pub(super) const BLOCKS: usize = 64;

/// Prefix sums of the moment terms of the points (local frame).
pub(super) struct Prefix {
    sums: Vec<[f64; 9]>,
}

impl Prefix {
    pub(super) fn of(local: &[Point2<f64>]) -> Self {
        let mut sums = Vec::with_capacity(local.len() + 1);
        let mut running = [0.0; 9];
        sums.push(running);
        for q in local {
            add_terms(&mut running, q);
            sums.push(running);
        }
        Self { sums }
    }

    /// `n·η` of the points `a..b` (∞ below three points).
    pub(super) fn cost(&self, a: usize, b: usize) -> f64 {
        if b < a + 3 {
            return f64::INFINITY;
        }
        let (lo, hi) = (&self.sums[a], &self.sums[b]);
        let mut range = [0.0; 9];
        for ((r, h), l) in range.iter_mut().zip(hi).zip(lo) {
            *r = h - l;
        }
        let n = (b - a) as f64;
        let eta = smallest_eta(&Moments::from_sums(&range, n), Constraint::Pratt);
        if eta.is_finite() {
            n * eta.max(0.0)
        } else {
            f64::INFINITY
        }
    }
}

/// The `k − 1` cuts (each the first point index of the next range) of the best split of
/// `n` points into `k` ranges of at least `min_points` points each that cross no cut in
/// `forced` (sorted; every forced cut is one of the cuts). `None` when no such split
/// exists.
pub(super) fn best_cuts(
    prefix: &Prefix,
    n: usize,
    k: usize,
    forced: &[usize],
    min_points: usize,
) -> Option<Vec<usize>> {
    let min_points = min_points.max(3);
    if k == 0 || n < min_points * k || forced.len() + 1 > k {
        return None;
    }
    if k == 1 {
        return Some(Vec::new());
    }
    // candidate cuts: evenly spaced plus the forced ones
    let blocks = BLOCKS.min(n);
    let mut candidates: Vec<usize> = (0..=blocks).map(|i| i * n / blocks).collect();
    candidates.extend_from_slice(forced);
    candidates.sort_unstable();
    candidates.dedup();
    let m = candidates.len();
    let crosses = |a: usize, b: usize| forced.iter().any(|&f| a < f && f < b);
    // the cost of every candidate range, once (O(BLOCKS²), reused for every count)
    let mut table = vec![f64::INFINITY; m * m];
    for ia in 0..m {
        for ib in ia + 1..m {
            let (a, b) = (candidates[ia], candidates[ib]);
            if b >= a + min_points && !crosses(a, b) {
                table[ia * m + ib] = prefix.cost(a, b);
            }
        }
    }
    let cost = |ia: usize, ib: usize| table[ia * m + ib];
    // best[j][i]: least cost of j + 1 ranges covering points[..candidates[i]]
    let mut best = vec![f64::INFINITY; k * m];
    let mut from = vec![0_usize; k * m];
    for (i, b) in best.iter_mut().enumerate().take(m).skip(1) {
        *b = cost(0, i);
    }
    for j in 1..k {
        for i in 1..m {
            for h in 1..i {
                let previous = best[(j - 1) * m + h];
                if !previous.is_finite() {
                    continue;
                }
                let c = previous + cost(h, i);
                if c < best[j * m + i] {
                    best[j * m + i] = c;
                    from[j * m + i] = h;
                }
            }
        }
    }
    if !best[(k - 1) * m + m - 1].is_finite() {
        return None;
    }
    let mut cuts = vec![0; k - 1];
    let mut i = m - 1;
    for j in (1..k).rev() {
        i = from[j * m + i];
        cuts[j - 1] = i;
    }
    // refine the free cuts at full resolution between their neighbouring candidates
    let mut positions: Vec<usize> = cuts.iter().map(|&i| candidates[i]).collect();
    for _ in 0..2 {
        for j in 0..positions.len() {
            if forced.contains(&positions[j]) {
                continue;
            }
            let left = if j == 0 { 0 } else { positions[j - 1] };
            let right = positions.get(j + 1).copied().unwrap_or(n);
            let index = cuts[j];
            let lo = candidates[index.saturating_sub(1)].max(left + min_points);
            let hi = candidates[(index + 1).min(m - 1)].min(right.saturating_sub(min_points));
            let mut best_position = (positions[j], f64::INFINITY);
            for t in lo..=hi {
                if crosses(left, t) || crosses(t, right) {
                    continue;
                }
                let c = prefix.cost(left, t) + prefix.cost(t, right);
                if c < best_position.1 {
                    best_position = (t, c);
                }
            }
            positions[j] = best_position.0;
        }
    }
    Some(positions)
}
