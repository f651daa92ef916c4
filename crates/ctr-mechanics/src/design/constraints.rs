//! The constraints a design must meet that need no mechanics model: the tubes nest, and
//! no tube is overstrained when straightened.
//!
//! **Nesting.** Tubes outermost first, with play ID_i − OD_(i+1) ≥ g (the task's
//! `nesting_gap`); the margin is min_i (ID_i − OD_(i+1) − g) (m).
//!
//! **Strain.** A tube of precurvature κ straightened inside a stiffer one (or pulled
//! through a straight outer tube) bends its outer fibre by ε = (OD/2)·κ / (1 + (OD/2)·κ),
//! the strain of the outer fibre relative to the precurved neutral axis (Dupont, Lock,
//! Itkowitz & Butler, TRO 2010, the strain bound of their design section). ε ≤ ε_max is
//!
//! ```text
//! κ ≤ κ_max = 2 ε_max / (OD (1 − ε_max))
//! ```
//!
//! (*derived*: solve ε(κ) = ε_max). The margin is 1 − κ/κ_max (relative; positive within
//! the limit), the least over the tubes.

use super::DesignTask;
use crate::Robot;

/// κ_max = 2ε/(OD(1 − ε)) (1/m) of a tube of outer diameter `outer_diameter` (m).
///
/// ```
/// use ctr_mechanics::design::strain_curvature_limit;
/// // Nitinol (6 %) at OD 1.2 mm: 1/κ_max ≈ 9.4 mm.
/// let k = strain_curvature_limit(1.2e-3, 0.06);
/// assert!((k - 2.0 * 0.06 / (1.2e-3 * 0.94)).abs() < 1e-9);
/// // The strain of a tube bent to κ_max is ε_max.
/// let r = 0.5 * 1.2e-3 * k;
/// assert!((r / (1.0 + r) - 0.06).abs() < 1e-12);
/// ```
pub fn strain_curvature_limit(outer_diameter: f64, strain_limit: f64) -> f64 {
    2.0 * strain_limit / (outer_diameter * (1.0 - strain_limit))
}

/// The strain margin of `robot` against ε_max: min over tubes of 1 − κ_i/κ_max,i.
///
/// ```
/// use ctr_mechanics::{Robot, Tube, design::{strain_curvature_limit, strain_margin}};
/// let limit = strain_curvature_limit(1e-3, 0.06);
/// let tube = |kappa| Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3,
///     youngs_modulus: 50e9, poisson_ratio: 0.3, straight_length: 0.1,
///     curved_length: 0.05, curvature: kappa, density: None };
/// let fine = Robot::new(vec![tube(0.5 * limit)]).unwrap();
/// assert!((strain_margin(&fine, 0.06) - 0.5).abs() < 1e-12);
/// let overbent = Robot::new(vec![tube(1.2 * limit)]).unwrap();
/// assert!(strain_margin(&overbent, 0.06) < 0.0);
/// ```
pub fn strain_margin(robot: &Robot, strain_limit: f64) -> f64 {
    robot
        .tubes()
        .iter()
        .map(|t| 1.0 - t.curvature / strain_curvature_limit(t.outer_diameter, strain_limit))
        .fold(f64::INFINITY, f64::min)
}

/// The nesting margin of `robot` with play `gap`: min_i (ID_i − OD_(i+1) − gap) (m); `None`
/// for one tube.
///
/// ```
/// use ctr_mechanics::{Robot, Tube, design::nesting_margin};
/// let tube = |od, id| Tube { outer_diameter: od, inner_diameter: id,
///     youngs_modulus: 50e9, poisson_ratio: 0.3, straight_length: 0.1,
///     curved_length: 0.05, curvature: 5.0, density: None };
/// let robot = Robot::new(vec![tube(2.3e-3, 1.9e-3), tube(1.7e-3, 1.4e-3)]).unwrap();
/// let margin = nesting_margin(&robot, 1e-4).unwrap();
/// assert!((margin - 1e-4).abs() < 1e-12); // 1.9 − 1.7 − 0.1 mm
/// assert!(nesting_margin(&robot, 3e-4).unwrap() < 0.0);
/// ```
pub fn nesting_margin(robot: &Robot, gap: f64) -> Option<f64> {
    robot
        .tubes()
        .windows(2)
        .map(|pair| pair[0].inner_diameter - pair[1].outer_diameter - gap)
        .reduce(f64::min)
}

impl DesignTask {
    /// Every choice of `tubes` stock sizes that nests with the task's play, outermost
    /// first (indices into `stock`), in a fixed order (by decreasing outer diameters,
    /// lexicographically).
    pub fn stock_sets(&self) -> Vec<Vec<usize>> {
        let mut order: Vec<usize> = (0..self.stock.len()).collect();
        order.sort_by(|&a, &b| {
            self.stock[b]
                .outer_diameter
                .total_cmp(&self.stock[a].outer_diameter)
                .then(a.cmp(&b))
        });
        let mut sets = Vec::new();
        let mut current = Vec::with_capacity(self.tubes);
        self.extend_sets(&order, 0, &mut current, &mut sets);
        sets
    }

    fn extend_sets(
        &self,
        order: &[usize],
        from: usize,
        current: &mut Vec<usize>,
        sets: &mut Vec<Vec<usize>>,
    ) {
        if current.len() == self.tubes {
            sets.push(current.clone());
            return;
        }
        for (k, &candidate) in order.iter().enumerate().skip(from) {
            let fits = current.last().is_none_or(|&outer| {
                self.stock[outer].inner_diameter - self.stock[candidate].outer_diameter
                    >= self.nesting_gap - 1e-15
            });
            if fits {
                current.push(candidate);
                self.extend_sets(order, k + 1, current, sets);
                current.pop();
            }
        }
    }

    /// The largest precurvature allowed for stock size `size` (1/m): the upper curvature
    /// bound, lowered to κ_max of the strain limit.
    pub fn curvature_limit(&self, size: usize) -> f64 {
        let upper = self.bounds.curvature.1;
        match (self.strain_limit, self.stock.get(size)) {
            (Some(eps), Some(s)) => upper.min(strain_curvature_limit(s.outer_diameter, eps)),
            _ => upper,
        }
    }
}
