//! Minimal-cost path over the ridge response on the 8-connected pixel grid: Dijkstra (1959)
//! guided toward the goal, i.e. A* (Hart, Nilsson & Raphael 1968).
//!
//! Each pixel costs c = 1/(ε + r/r_ref) per unit length, with r the ridge response and
//! r_ref its 99.9th percentile over the image (so the cost does not depend on contrast);
//! a step between neighbours p, q costs |p − q|·(c_p + c_q)/2. Along a clear ridge the cost
//! is ≈ 1 per pixel, across background ≈ 1/ε.
//!
//! The search orders pixels by g + h, g the cost so far and h = c_min·|q − goal|, c_min the
//! smallest pixel cost: no step costs less than c_min per unit length, so h never
//! overestimates what is left and never drops by more than a step costs (admissible and
//! consistent), and the path found is a minimal one, as Dijkstra's, after visiting only the
//! pixels whose g + h is below the path's cost instead of all those whose g is. All
//! buffers are allocated once per [`MinimalPath`] and reused for every leg; only the pixels
//! a leg reached are reset for the next.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::RidgeMap;
use crate::FitError;

/// ε of the cost 1/(ε + r/r_ref).
const EPSILON: f32 = 0.02;

/// Dijkstra's state on one image: the cost map and reusable buffers.
#[derive(Debug)]
pub struct MinimalPath {
    width: usize,
    height: usize,
    cost: Vec<f32>,
    /// The smallest pixel cost: the heuristic's cost per unit length.
    min_cost: f32,
    dist: Vec<f32>,
    prev: Vec<u32>,
    /// The pixels whose `dist` a leg set, to reset before the next.
    touched: Vec<u32>,
    heap: BinaryHeap<Node>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    /// g + h.
    key: f32,
    /// g.
    dist: f32,
    index: u32,
}

impl Eq for Node {}

impl Ord for Node {
    fn cmp(&self, other: &Self) -> Ordering {
        // min-heap on g + h
        other.key.total_cmp(&self.key)
    }
}

impl PartialOrd for Node {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl MinimalPath {
    /// The cost map of `ridge` and empty buffers.
    pub fn new(ridge: &RidgeMap) -> Self {
        let r_ref = percentile(ridge.response(), 0.999).max(f32::MIN_POSITIVE);
        let cost = ridge
            .response()
            .iter()
            .map(|&r| 1.0 / (EPSILON + r / r_ref))
            .collect::<Vec<_>>();
        let n = cost.len();
        let min_cost = cost.iter().copied().fold(f32::INFINITY, f32::min);
        Self {
            width: ridge.width(),
            height: ridge.height(),
            cost,
            min_cost: if min_cost.is_finite() { min_cost } else { 0.0 },
            dist: vec![f32::INFINITY; n],
            prev: vec![u32::MAX; n],
            touched: Vec::with_capacity(1 << 14),
            heap: BinaryHeap::with_capacity(1 << 14),
        }
    }

    /// The cheapest 8-connected pixel path from `from` to `to` (pixel coordinates, rounded),
    /// both ends included.
    pub fn find(&mut self, from: [f64; 2], to: [f64; 2]) -> Result<Vec<[usize; 2]>, FitError> {
        let start = self.pixel(from)?;
        let goal = self.pixel(to)?;
        for &i in &self.touched {
            self.dist[i as usize] = f32::INFINITY;
            self.prev[i as usize] = u32::MAX;
        }
        self.touched.clear();
        self.heap.clear();
        let (w, h) = (self.width, self.height);
        let (gx, gy) = ((goal % w) as f32, (goal / w) as f32);
        let min_cost = self.min_cost;
        let remaining = |x: isize, y: isize| {
            let (dx, dy) = (x as f32 - gx, y as f32 - gy);
            min_cost * (dx * dx + dy * dy).sqrt()
        };
        self.dist[start] = 0.0;
        self.touched.push(start as u32);
        self.heap.push(Node {
            key: remaining((start % w) as isize, (start / w) as isize),
            dist: 0.0,
            index: start as u32,
        });
        const STEPS: [(isize, isize, f32); 8] = [
            (1, 0, 1.0),
            (-1, 0, 1.0),
            (0, 1, 1.0),
            (0, -1, 1.0),
            (1, 1, std::f32::consts::SQRT_2),
            (1, -1, std::f32::consts::SQRT_2),
            (-1, 1, std::f32::consts::SQRT_2),
            (-1, -1, std::f32::consts::SQRT_2),
        ];
        let mut reached = false;
        while let Some(Node { dist, index, .. }) = self.heap.pop() {
            let i = index as usize;
            if i == goal {
                reached = true;
                break;
            }
            if dist > self.dist[i] {
                continue;
            }
            let (x, y) = ((i % w) as isize, (i / w) as isize);
            for &(dx, dy, len) in &STEPS {
                let (nx, ny) = (x + dx, y + dy);
                if nx < 0 || ny < 0 || nx >= w as isize || ny >= h as isize {
                    continue;
                }
                let j = ny as usize * w + nx as usize;
                let d = dist + len * 0.5 * (self.cost[i] + self.cost[j]);
                if d < self.dist[j] {
                    if self.dist[j] == f32::INFINITY {
                        self.touched.push(j as u32);
                    }
                    self.dist[j] = d;
                    self.prev[j] = index;
                    self.heap.push(Node {
                        key: d + remaining(nx, ny),
                        dist: d,
                        index: j as u32,
                    });
                }
            }
        }
        if !reached {
            return Err(FitError::NoPath { from, to });
        }
        let mut path = vec![[goal % w, goal / w]];
        let mut i = goal;
        while i != start {
            i = self.prev[i] as usize;
            path.push([i % w, i / w]);
        }
        path.reverse();
        Ok(path)
    }

    fn pixel(&self, p: [f64; 2]) -> Result<usize, FitError> {
        let (x, y) = (p[0].round(), p[1].round());
        let inside = x >= 0.0 && y >= 0.0 && x < self.width as f64 && y < self.height as f64;
        if !inside {
            return Err(FitError::PointOutside {
                x: p[0],
                y: p[1],
                width: self.width,
                height: self.height,
            });
        }
        Ok(y as usize * self.width + x as usize)
    }
}

/// The q-quantile (0 ≤ q ≤ 1) of the finite values (the value of rank ⌊(n−1)·q⌉ in
/// ascending order), by selection; 0 for an empty slice.
///
/// For a high q on a large image only the values at or above a threshold are selected
/// among: the threshold is a lower quantile of every 16th value, and it is checked to
/// leave the wanted rank above it (else all values are selected among), so the result is
/// exactly the full selection's.
pub(super) fn percentile(values: &[f32], q: f64) -> f32 {
    let q = q.clamp(0.0, 1.0);
    let rank = |n: usize| ((n - 1) as f64 * q).round() as usize;
    if values.len() >= 1 << 16 && q >= 0.9 {
        let mut sample: Vec<f32> = values
            .iter()
            .step_by(16)
            .copied()
            .filter(|x| x.is_finite())
            .collect();
        // 4 times as many values above the threshold as above the quantile, and more
        let below = (q - 4.0 * (1.0 - q) - 0.002).max(0.0);
        if !sample.is_empty() {
            let j = ((sample.len() - 1) as f64 * below).round() as usize;
            let threshold = *sample.select_nth_unstable_by(j, f32::total_cmp).1;
            let (mut n, mut under) = (0, 0);
            let mut top = Vec::with_capacity(values.len() / 64);
            for &x in values.iter().filter(|x| x.is_finite()) {
                n += 1;
                if x.total_cmp(&threshold).is_lt() {
                    under += 1;
                } else {
                    top.push(x);
                }
            }
            if under <= rank(n) {
                return *top
                    .select_nth_unstable_by(rank(n) - under, f32::total_cmp)
                    .1;
            }
        }
    }
    let mut v: Vec<f32> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return 0.0;
    }
    let k = rank(v.len());
    *v.select_nth_unstable_by(k, f32::total_cmp).1
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // the results must be exact, bit for bit
mod tests {
    use super::*;

    #[test]
    fn percentile_is_the_full_selection() {
        // large and small, with ties and non-finite values, every branch
        let mut s = 99_u64;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 41) as f32 / 8.0e6
        };
        let mut values: Vec<f32> = (0..200_000).map(|_| next().powi(3)).collect();
        values[7] = f32::NAN;
        values[8] = f32::INFINITY;
        values[1000..60_000].fill(0.0);
        for q in [0.0, 0.5, 0.9, 0.99, 0.999, 0.9999, 1.0] {
            for v in [
                &values[..],
                &values[..5000],
                &values[..1],
                &values[1000..70_000],
            ] {
                let mut all: Vec<f32> = v.iter().copied().filter(|x| x.is_finite()).collect();
                all.sort_by(f32::total_cmp);
                let k = ((all.len() - 1) as f64 * q).round() as usize;
                assert_eq!(percentile(v, q), all[k], "q = {q}, n = {}", v.len());
            }
        }
        assert_eq!(percentile(&[], 0.5), 0.0);
        assert_eq!(percentile(&[f32::NAN], 0.5), 0.0);
    }
}
