//! The feasible translations as a box: bounded steps of inverse kinematics, and the
//! unit-cube map of the workspace sampler ([`crate::ActuationSpace`]).
//!
//! SPEC's constraints on the translations (tubes outermost first, lengths L_i): β_i ≤ 0;
//! an inner base never in front of its outer base, β_i ≤ β_{i−1}; an inner tip never
//! behind its outer tip, β_i + L_i ≥ β_{i−1} + L_{i−1}; and (tube lengths) the outermost
//! tip not behind the plate, β_0 ≥ −L_0, so every tube reaches the plate. In the
//! coordinates x_0 = β_0, d_i = β_{i−1} − β_i (i ≥ 1) these are the box
//!
//! ```text
//! −L_0 ≤ x_0 ≤ 0,    0 ≤ d_i ≤ L_i − L_{i−1},
//! ```
//!
//! non-empty iff no inner tube is shorter than the tube around it. Projection onto the
//! feasible set is then a clamp, and β = M·(x_0, d) with M lower triangular
//! (∂β_i/∂x_0 = 1, ∂β_i/∂d_k = −1 for 1 ≤ k ≤ i).
//!
//! An actuator stroke b⁻ ≤ β_i ≤ b⁺ for every tube ([`TranslationBox::with_stroke`]) narrows
//! x_0 to [max(−L_0, b⁻), min(0, b⁺)] and adds one constraint, x_0 − Σ d_k ≥ b⁻ (the
//! innermost base, the lowest); the clamp then scales the d_k down by a common factor
//! where it is violated, which keeps every other constraint.

use crate::{MAX_TUBES, MERGE_TOLERANCE, MechanicsError, Robot};

/// The box of feasible translation coordinates of one robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TranslationBox {
    n: usize,
    lower: [f64; MAX_TUBES],
    upper: [f64; MAX_TUBES],
    /// The stroke's lower bound b⁻ on every β_i (−∞ without a stroke).
    stroke_lower: f64,
}

impl TranslationBox {
    /// The box of `robot`; an error if an inner tube is shorter than its outer tube.
    pub fn new(robot: &Robot) -> Result<Self, MechanicsError> {
        let tubes = robot.tubes();
        let n = tubes.len().min(MAX_TUBES);
        let mut lower = [0.0; MAX_TUBES];
        let mut upper = [0.0; MAX_TUBES];
        lower[0] = -tubes[0].length();
        for i in 1..n {
            let spare = tubes[i].length() - tubes[i - 1].length();
            if spare < -MERGE_TOLERANCE {
                return Err(MechanicsError::NoFeasibleTranslation {
                    inner: i,
                    inner_length: tubes[i].length(),
                    outer_length: tubes[i - 1].length(),
                });
            }
            upper[i] = spare.max(0.0);
        }
        Ok(Self {
            n,
            lower,
            upper,
            stroke_lower: f64::NEG_INFINITY,
        })
    }

    /// The box within an actuator stroke `lower` ≤ β_i ≤ `upper` (m) for every tube (module
    /// docs). Where the stroke leaves no room for the outermost base (its tip would stay
    /// behind the plate, `upper` < −L_0, or `lower` > 0), x_0 is pinned to the nearest
    /// end of its range, so the box is never empty: check the stroke against the robot
    /// first where that matters.
    ///
    /// ```
    /// use ctr_mechanics::{Robot, TranslationBox, Tube};
    /// let tube = |od: f64, id: f64, ls: f64| Tube { outer_diameter: od, inner_diameter: id,
    ///     youngs_modulus: 60e9, poisson_ratio: 0.3, straight_length: ls, curved_length: 0.05,
    ///     curvature: 5.0, density: None };
    /// let robot = Robot::new(vec![tube(2e-3, 1.6e-3, 0.2), tube(1.4e-3, 1e-3, 0.3)]).unwrap();
    /// let limited = TranslationBox::new(&robot).unwrap().with_stroke(-0.1, 0.0);
    /// assert_eq!(limited.bounds(0), (-0.1, 0.0));
    /// let mut x = [-0.05, 0.08, 0.0, 0.0, 0.0, 0.0]; // innermost base at −0.13: beyond the stroke
    /// limited.clamp(&mut x);
    /// let beta = limited.translations(&x);
    /// assert!((beta[1] + 0.1).abs() < 1e-15 && beta[0] == -0.05);
    /// ```
    #[must_use]
    pub fn with_stroke(mut self, lower: f64, upper: f64) -> Self {
        let hi = self.upper[0].min(upper).max(self.lower[0]);
        let lo = self.lower[0].max(lower).min(hi);
        self.lower[0] = lo;
        self.upper[0] = hi;
        self.stroke_lower = lower.min(hi);
        self
    }

    /// Number of tubes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: a robot has tubes.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Lower and upper bound of coordinate `k` (0: x_0, k ≥ 1: d_k), in m.
    pub fn bounds(&self, k: usize) -> (f64, f64) {
        (self.lower[k], self.upper[k])
    }

    /// The coordinates of translations `beta`, clamped into the box.
    pub fn coordinates(&self, beta: &[f64]) -> [f64; MAX_TUBES] {
        let mut x = [0.0; MAX_TUBES];
        for (k, slot) in x.iter_mut().enumerate().take(self.n) {
            let b = beta.get(k).copied().unwrap_or(0.0);
            *slot = if k == 0 {
                b
            } else {
                beta.get(k - 1).copied().unwrap_or(0.0) - b
            };
        }
        self.clamp(&mut x);
        x
    }

    /// Clamps coordinates into the box (a NaN goes to the lower bound), then into the
    /// stroke (module docs).
    pub fn clamp(&self, x: &mut [f64; MAX_TUBES]) {
        for ((v, lo), hi) in x.iter_mut().zip(&self.lower).zip(&self.upper).take(self.n) {
            *v = if *v >= *lo { v.min(*hi) } else { *lo };
        }
        let spread: f64 = x[1..self.n.max(1)].iter().sum();
        let room = x[0] - self.stroke_lower;
        if spread > room {
            let scale = (room / spread).clamp(0.0, 1.0);
            for v in &mut x[1..self.n.max(1)] {
                *v *= scale;
            }
        }
    }

    /// The translations β of coordinates `x` (m).
    pub fn translations(&self, x: &[f64; MAX_TUBES]) -> [f64; MAX_TUBES] {
        let mut beta = [0.0; MAX_TUBES];
        let mut b = x[0];
        for k in 0..self.n {
            if k > 0 {
                b -= x[k];
            }
            beta[k] = b;
        }
        beta
    }

    /// A point of the box at fractions `t` ∈ [0, 1] of each coordinate's range (clamped
    /// into the stroke).
    pub fn at_fractions(&self, t: &[f64; MAX_TUBES]) -> [f64; MAX_TUBES] {
        let mut x = [0.0; MAX_TUBES];
        for k in 0..self.n {
            x[k] = self.lower[k] + t[k] * (self.upper[k] - self.lower[k]);
        }
        if self.stroke_lower > f64::NEG_INFINITY {
            self.clamp(&mut x);
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Actuation, Tube};

    fn tube(straight: f64, curved: f64) -> Tube {
        Tube {
            outer_diameter: 1e-3,
            inner_diameter: 0.5e-3,
            youngs_modulus: 60e9,
            poisson_ratio: 0.3,
            straight_length: straight,
            curved_length: curved,
            curvature: 5.0,
            density: None,
        }
    }

    #[test]
    fn every_corner_of_the_box_passes_the_robot_check() {
        let mut tubes = vec![tube(0.1, 0.05), tube(0.15, 0.05), tube(0.2, 0.06)];
        for t in tubes.iter_mut().skip(1) {
            t.outer_diameter = 0.4e-3;
            t.inner_diameter = 0.2e-3;
        }
        tubes[2].outer_diameter = 0.2e-3;
        tubes[2].inner_diameter = 0.1e-3;
        let robot = Robot::new(tubes).unwrap();
        let b = TranslationBox::new(&robot).unwrap();
        for corner in 0..8 {
            let t = [0, 1, 2].map(|k| f64::from((corner >> k) & 1));
            let x = b.at_fractions(&[t[0], t[1], t[2], 0.0, 0.0, 0.0]);
            let beta = b.translations(&x);
            let a = Actuation::new(&[0.0; 3], &beta[..3]).unwrap();
            robot.check(&a).unwrap();
            let back = b.coordinates(a.translations());
            assert!((0..3).all(|k| (back[k] - x[k]).abs() < 1e-15));
        }
    }

    #[test]
    fn a_shorter_inner_tube_has_no_feasible_translation() {
        let mut tubes = vec![tube(0.1, 0.05), tube(0.05, 0.05)];
        tubes[1].outer_diameter = 0.4e-3;
        tubes[1].inner_diameter = 0.2e-3;
        let robot = Robot::new(tubes).unwrap();
        assert!(matches!(
            TranslationBox::new(&robot),
            Err(MechanicsError::NoFeasibleTranslation { inner: 1, .. })
        ));
    }
}
