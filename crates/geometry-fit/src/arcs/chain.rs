//! The chain's geometry in the conditioned local frame: parameters → section starts, the
//! assignment of points to sections, residuals and the normal equations.
//!
//! Parameters: `p[0] = θ₀`, `p[1] = s₀`, `p[2 + 2j] = κ_j` (j = 0…K−1) and
//! `p[3 + 2j] = b_j`, the arc length from the chain's start to the end of section j
//! (j = 0…K−2), so that section j spans `[b_{j−1}, b_j]` (`b_{−1} = 0`).

use nalgebra::{Point2, Vector2};

use crate::Circle;
use crate::circle::{chord, signed_distance};

/// The start of one section: point, heading and curvature, with the unit tangent and
/// normal at the start precomputed (distances and feet are evaluated for every point).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Start {
    pub(super) point: Point2<f64>,
    pub(super) heading: f64,
    pub(super) curvature: f64,
    tangent: Vector2<f64>,
    normal: Vector2<f64>,
}

impl Start {
    fn new(point: Point2<f64>, heading: f64, curvature: f64) -> Self {
        let (sin, cos) = heading.sin_cos();
        Self {
            point,
            heading,
            curvature,
            tangent: Vector2::new(cos, sin),
            normal: Vector2::new(-sin, cos),
        }
    }

    pub(super) fn circle(&self) -> Circle {
        Circle {
            anchor: self.point,
            heading: self.heading,
            curvature: self.curvature,
        }
    }

    /// Signed orthogonal distance of `x` from the section's circle.
    #[inline]
    pub(super) fn distance(&self, x: &Point2<f64>) -> f64 {
        signed_distance(self.curvature, &(x - self.point), &self.normal)
    }

    /// The point at arc length `s` from the start.
    fn point_at(&self, s: f64) -> Point2<f64> {
        let (along, across) = chord(self.curvature, s);
        self.point + along * self.tangent + across * self.normal
    }
}

/// The points (local frame) and the number of sections.
pub(super) struct Chain<'a> {
    pub(super) local: &'a [Point2<f64>],
    pub(super) k: usize,
}

/// Index of κ_j in the parameter vector.
pub(super) const fn kappa_index(j: usize) -> usize {
    2 + 2 * j
}

/// Index of b_j (the end of section j) in the parameter vector.
pub(super) const fn break_index(j: usize) -> usize {
    3 + 2 * j
}

impl Chain<'_> {
    /// Number of parameters, `2K + 1`.
    pub(super) fn parameters(&self) -> usize {
        2 * self.k + 1
    }

    /// Section j's length (`∞` for the last, which extends forward).
    pub(super) fn length(&self, p: &[f64], j: usize) -> f64 {
        if j + 1 == self.k {
            f64::INFINITY
        } else if j == 0 {
            p[break_index(0)]
        } else {
            p[break_index(j)] - p[break_index(j - 1)]
        }
    }

    /// The section starts of parameters `p` into `out` (length K).
    pub(super) fn starts(&self, p: &[f64], out: &mut [Start]) {
        let theta = p[0];
        let normal = Vector2::new(-theta.sin(), theta.cos());
        let mut start = Start::new(self.local[0] + p[1] * normal, theta, p[kappa_index(0)]);
        out[0] = start;
        for j in 1..self.k {
            let length = self.length(p, j - 1);
            let heading = start.heading + start.curvature * length;
            start = Start::new(start.point_at(length), heading, p[kappa_index(j)]);
            out[j] = start;
        }
    }

    /// Whether every section but the last has a positive length.
    pub(super) fn lengths_positive(&self, p: &[f64]) -> bool {
        (0..self.k.saturating_sub(1)).all(|j| self.length(p, j) > 0.0)
    }

    /// Assigns every point to the section whose arc holds its foot (the nearest end
    /// otherwise). Section j's arc runs from its start to the next section's start; the
    /// foot of a point near the curve lies before the start exactly when the point lies
    /// behind the normal line there, `(x − P_j)·t_j < 0` (and beyond the end when
    /// `(x − P_{j+1})·t_{j+1} > 0`), which spares an arctangent per point and section.
    pub(super) fn assign(&self, starts: &[Start], assignment: &mut [usize]) {
        let last = starts.len() - 1;
        for (slot, x) in assignment.iter_mut().zip(self.local) {
            let mut best = (0, f64::INFINITY);
            for (j, s) in starts.iter().enumerate() {
                let before = j > 0 && (x - s.point).dot(&s.tangent) < 0.0;
                let end = &starts[(j + 1).min(last)];
                let beyond = j < last && (x - end.point).dot(&end.tangent) > 0.0;
                let d = if before {
                    (x - s.point).norm()
                } else if beyond {
                    (x - end.point).norm()
                } else {
                    s.distance(x).abs()
                };
                if d < best.1 {
                    best = (j, d);
                }
            }
            *slot = best.0;
        }
    }

    /// Whether every section holds at least `min_points` points, or at least as many as
    /// in `current` (so that a start below the minimum can still improve): a section with
    /// fewer does not determine its curvature, and shrinking a section onto one point is a
    /// degenerate optimum, not an answer. `counts` receives the trial's counts.
    pub(super) fn supported(
        &self,
        assignment: &[usize],
        min_points: usize,
        current: &[usize],
        counts: &mut [usize],
    ) -> bool {
        counts.fill(0);
        for &j in assignment {
            counts[j] += 1;
        }
        counts
            .iter()
            .zip(current)
            .all(|(&c, &now)| c >= min_points.min(now).max(1))
    }

    /// Signed residuals of the points to their sections; returns their sum of squares.
    pub(super) fn residuals(&self, starts: &[Start], assignment: &[usize], out: &mut [f64]) -> f64 {
        let mut rss = 0.0;
        for ((r, x), &j) in out.iter_mut().zip(self.local).zip(assignment) {
            *r = starts[j].distance(x);
            rss += *r * *r;
        }
        rss
    }

    /// The normal equations `JᵀJ` (row-major, `free.len()`²) and `Jᵀr` over the free
    /// parameters at `p` (whose starts are `starts`), with the assignment held, into
    /// `normal`; nothing is allocated. The chain's part is by forward differences, on the
    /// K section starts only: `D_j = ∂(P_j, θ_j, κ_j)/∂p`. The point's part is analytic:
    /// with `w = x − P`, `F = κ|w|²/2 − n·w`, `Q = √(1 + 2κF)` (so `dδ/dF = 1/Q`),
    ///
    /// ```text
    /// ∂δ/∂P = (n − κw)/Q,   ∂δ/∂θ = (t·w)/Q,   ∂δ/∂κ = (|w|² − δ²)/(2Q),
    /// ```
    ///
    /// and each row is `∂δ/∂(P, θ, κ) · D_j`: one square root per point, whatever the
    /// number of parameters.
    pub(super) fn normal_equations(
        &self,
        p: &mut [f64],
        free: &[usize],
        starts: &[Start],
        fit: (&[usize], &[f64]),
        normal: &mut Normal,
    ) {
        let (assignment, residuals) = fit;
        let (k, m) = (self.k, free.len());
        let Normal {
            perturbed,
            chain,
            jtj,
            jtr,
        } = normal;
        for (c, &index) in free.iter().enumerate() {
            let h = 1e-7 * (1.0 + p[index].abs());
            let saved = p[index];
            p[index] = saved + h;
            // the exact step representable in floating point
            let step = p[index] - saved;
            self.starts(p, &mut perturbed[c * k..(c + 1) * k]);
            p[index] = saved;
            for j in 0..k {
                let (a, b) = (&perturbed[c * k + j], &starts[j]);
                chain[j * m + c] = [
                    (a.point.x - b.point.x) / step,
                    (a.point.y - b.point.y) / step,
                    (a.heading - b.heading) / step,
                    (a.curvature - b.curvature) / step,
                ];
            }
        }
        jtj.fill(0.0);
        jtr.fill(0.0);
        let mut row = [0.0_f64; MAX_PARAMETERS];
        for ((x, &j), &r) in self.local.iter().zip(assignment).zip(residuals) {
            let s = &starts[j];
            let kappa = s.curvature;
            let w = x - s.point;
            let (w2, wn, wt) = (w.norm_squared(), w.dot(&s.normal), w.dot(&s.tangent));
            let f = 0.5 * kappa * w2 - wn;
            let inv_q = 1.0 / (1.0 + 2.0 * kappa * f).max(1e-24).sqrt();
            let g = [
                (s.normal.x - kappa * w.x) * inv_q,
                (s.normal.y - kappa * w.y) * inv_q,
                wt * inv_q,
                0.5 * (w2 - r * r) * inv_q,
            ];
            let d = &chain[j * m..(j + 1) * m];
            for (slot, dc) in row[..m].iter_mut().zip(d) {
                *slot = g[0] * dc[0] + g[1] * dc[1] + g[2] * dc[2] + g[3] * dc[3];
            }
            for a in 0..m {
                let ra = row[a];
                jtr[a] += ra * r;
                let line = &mut jtj[a * m..(a + 1) * m];
                for (slot, &rb) in line[a..].iter_mut().zip(&row[a..m]) {
                    *slot += ra * rb;
                }
            }
        }
        for a in 0..m {
            for b in 0..a {
                jtj[a * m + b] = jtj[b * m + a];
            }
        }
    }
}

/// Buffers of the normal equations, sized once per fit.
pub(super) struct Normal {
    /// The section starts of each perturbed parameter vector (`free × K`).
    pub(super) perturbed: Vec<Start>,
    /// `∂(P_x, P_y, θ, κ)` of each section's start per free parameter (`K × free`).
    pub(super) chain: Vec<[f64; 4]>,
    /// `JᵀJ`, row-major.
    pub(super) jtj: Vec<f64>,
    /// `Jᵀr`.
    pub(super) jtr: Vec<f64>,
}

impl Normal {
    pub(super) fn new(free: usize, k: usize) -> Self {
        Self {
            perturbed: vec![Start::default(); free * k],
            chain: vec![[0.0; 4]; free * k],
            jtj: vec![0.0; free * free],
            jtr: vec![0.0; free],
        }
    }
}

/// Most parameters of a chain (20 sections).
pub(super) const MAX_PARAMETERS: usize = 41;
