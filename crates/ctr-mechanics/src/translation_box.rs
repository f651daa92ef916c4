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

use crate::{MAX_TUBES, MERGE_TOLERANCE, MechanicsError, Robot};

/// The box of feasible translation coordinates of one robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TranslationBox {
    n: usize,
    lower: [f64; MAX_TUBES],
    upper: [f64; MAX_TUBES],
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
        Ok(Self { n, lower, upper })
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

    /// Clamps coordinates into the box (a NaN goes to the lower bound).
    pub fn clamp(&self, x: &mut [f64; MAX_TUBES]) {
        for ((v, lo), hi) in x.iter_mut().zip(&self.lower).zip(&self.upper).take(self.n) {
            *v = if *v >= *lo { v.min(*hi) } else { *lo };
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

    /// A point of the box at fractions `t` ∈ [0, 1] of each coordinate's range.
    pub fn at_fractions(&self, t: &[f64; MAX_TUBES]) -> [f64; MAX_TUBES] {
        let mut x = [0.0; MAX_TUBES];
        for k in 0..self.n {
            x[k] = self.lower[k] + t[k] * (self.upper[k] - self.lower[k]);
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
