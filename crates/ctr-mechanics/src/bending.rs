//! The bending-only (torsionally rigid) model: each section is a circular arc of its
//! equilibrium curvature κ in its absolute bending direction φ ([`crate::Sections`]), and
//! the arcs are chained in twist-free form, T = Π Rz(φ_j)·A(κ_j, ℓ_j)·Rz(−φ_j)
//! (ctr-kinematics, `Directions::Absolute`). Frames are Bishop frames; base frame at s = 0.

use ctr_kinematics::{Arc, ArcChain, Directions, chain_tip};
use nalgebra::Isometry3;

use crate::{Actuation, BackbonePoint, MAX_SECTIONS, MechanicsError, Robot, Sections};

/// The arcs of the sections, in a fixed-size array, and how many there are.
pub(crate) fn section_arcs(sections: &Sections) -> ([Arc; MAX_SECTIONS], usize) {
    let mut arcs = [Arc::new(0.0, 0.0, 0.0); MAX_SECTIONS];
    for (arc, section) in arcs.iter_mut().zip(sections.as_slice()) {
        *arc = Arc::new(
            section.curvature,
            section.bending_direction,
            section.length(),
        );
    }
    (arcs, sections.len())
}

/// The bending-only tip frame (Bishop frame at the distal end), without allocating.
/// The actuation must have passed [`Robot::check`].
///
/// ```
/// use ctr_mechanics::{Actuation, Robot, Tube, bending_tip};
/// let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
///     poisson_ratio: 0.3, straight_length: 0.1, curved_length: 0.1, curvature: 10.0,
///     density: None };
/// let robot = Robot::new(vec![tube]).unwrap();
/// let actuation = Actuation::new(&[0.0], &[-0.1]).unwrap();
/// let tip = bending_tip(&robot, &actuation);
/// // One arc of κ = 10 1/m over 0.1 m: p = (1 − cos 1, 0, sin 1)/10.
/// assert!((tip.translation.vector.x - (1.0 - 1f64.cos()) / 10.0).abs() < 1e-15);
/// ```
pub fn bending_tip(robot: &Robot, actuation: &Actuation) -> Isometry3<f64> {
    let sections = Sections::new(robot, actuation);
    let (arcs, len) = section_arcs(&sections);
    chain_tip(&arcs[..len], Directions::Absolute)
}

/// The bending-only shape: the sections chained as an [`ArcChain`] for queries along s.
#[derive(Debug, Clone)]
pub struct BendingShape {
    sections: Sections,
    chain: ArcChain,
}

impl BendingShape {
    /// Evaluates the model. The actuation must have passed [`Robot::check`]; the error
    /// (non-finite arcs) cannot occur for a checked robot and actuation.
    pub fn new(robot: &Robot, actuation: &Actuation) -> Result<Self, MechanicsError> {
        let sections = Sections::new(robot, actuation);
        let (arcs, len) = section_arcs(&sections);
        let chain = ArcChain::new(&arcs[..len], Directions::Absolute)?;
        Ok(Self { sections, chain })
    }

    /// The sections.
    pub fn sections(&self) -> &Sections {
        &self.sections
    }

    /// The chained arcs.
    pub fn chain(&self) -> &ArcChain {
        &self.chain
    }

    /// The Bishop frame at the distal end.
    pub fn tip(&self) -> Isometry3<f64> {
        self.chain.bishop_tip()
    }

    /// The backbone: the base point, then `per_section` evenly spaced points in each
    /// section (its end included).
    pub fn backbone(&self, per_section: usize) -> Vec<BackbonePoint> {
        let mut points = vec![BackbonePoint {
            s: 0.0,
            frame: Isometry3::identity(),
        }];
        for section in self.sections.as_slice() {
            for k in 1..=per_section {
                let s = section.start + section.length() * k as f64 / per_section as f64;
                points.push(BackbonePoint {
                    s,
                    frame: self.chain.bishop_frame_at(s),
                });
            }
        }
        points
    }
}
