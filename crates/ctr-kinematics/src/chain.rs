//! Chains of arcs: the product of the arc transforms, end frames, and arc-length lookup.
//!
//! With relative directions the chain is T = Π Rz(φ_j)·A(κ_j, ℓ_j) (Webster & Jones);
//! with absolute directions it is T = Π Rz(Φ_j)·A(κ_j, ℓ_j)·Rz(−Φ_j), which never twists.
//! A relative chain's frame inside arc j equals the twist-free frame times Rz(Φ_j),
//! where Φ_j = φ_0 + … + φ_j, so both are computed from the twist-free one.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

use crate::{Arc, KinematicsError, bishop_transform, relative_transform};

/// How the bending directions of a chain are measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Directions {
    /// Each φ_j in the end frame of the previous arc (Webster & Jones' product).
    #[default]
    Relative,
    /// Each φ_j in the twist-free (Bishop) frame, i.e. in the base frame's x–y
    /// directions carried along the backbone without twist.
    Absolute,
}

/// The tip frame of `arcs` chained with `directions`, without allocating.
/// Arcs are not validated here; use [`ArcChain::new`] for input from users.
#[inline]
pub fn chain_tip(arcs: &[Arc], directions: Directions) -> Isometry3<f64> {
    let mut tip = Isometry3::identity();
    match directions {
        Directions::Relative => {
            for arc in arcs {
                tip *= relative_transform(arc.curvature, arc.bending_direction, arc.length);
            }
        }
        Directions::Absolute => {
            for arc in arcs {
                tip *= bishop_transform(arc.curvature, arc.bending_direction, arc.length);
            }
        }
    }
    tip
}

/// A validated chain of arcs with its twist-free start frames precomputed, for repeated
/// queries along the backbone.
#[derive(Debug, Clone)]
pub struct ArcChain {
    arcs: Vec<Arc>,
    directions: Directions,
    /// Absolute bending direction Φ_j of each arc.
    absolute: Vec<f64>,
    /// Arc length at the start of each arc, plus the total length at the end.
    starts: Vec<f64>,
    /// Twist-free frame at the start of each arc, plus the tip frame at the end.
    frames: Vec<Isometry3<f64>>,
}

impl ArcChain {
    /// Builds a chain, checking every arc (finite fields, length ≥ 0).
    pub fn new(arcs: &[Arc], directions: Directions) -> Result<Self, KinematicsError> {
        for (index, arc) in arcs.iter().enumerate() {
            arc.validate(index)?;
        }
        let mut absolute = Vec::with_capacity(arcs.len());
        let mut starts = Vec::with_capacity(arcs.len() + 1);
        let mut frames = Vec::with_capacity(arcs.len() + 1);
        let (mut phi, mut s, mut frame) = (0.0, 0.0, Isometry3::identity());
        for arc in arcs {
            phi = match directions {
                Directions::Relative => phi + arc.bending_direction,
                Directions::Absolute => arc.bending_direction,
            };
            absolute.push(phi);
            starts.push(s);
            frames.push(frame);
            s += arc.length;
            frame *= bishop_transform(arc.curvature, phi, arc.length);
        }
        starts.push(s);
        frames.push(frame);
        Ok(Self {
            arcs: arcs.to_vec(),
            directions,
            absolute,
            starts,
            frames,
        })
    }

    /// The arcs as given.
    pub fn arcs(&self) -> &[Arc] {
        &self.arcs
    }

    /// How the bending directions were given.
    pub fn directions(&self) -> Directions {
        self.directions
    }

    /// Absolute (twist-free frame) bending direction Φ_j of arc `j`.
    pub fn absolute_direction(&self, j: usize) -> f64 {
        self.absolute[j]
    }

    /// Arc length s (m) at which arc `j` starts; `j = len()` gives the total length.
    pub fn arc_start(&self, j: usize) -> f64 {
        self.starts[j]
    }

    /// Number of arcs.
    pub fn len(&self) -> usize {
        self.arcs.len()
    }

    /// Whether the chain has no arcs (its tip is the base frame).
    pub fn is_empty(&self) -> bool {
        self.arcs.is_empty()
    }

    /// Total arc length (m).
    pub fn total_length(&self) -> f64 {
        self.starts[self.arcs.len()]
    }

    /// The frame that the chain's own convention gives at the end of arc `j`:
    /// Webster & Jones' product for relative chains, the twist-free frame for absolute ones.
    pub fn end_frame(&self, j: usize) -> Isometry3<f64> {
        self.convention_frame(self.frames[j + 1], self.absolute[j])
    }

    /// The end frames of all arcs in the chain's own convention (see [`Self::end_frame`]).
    pub fn end_frames(&self) -> impl ExactSizeIterator<Item = Isometry3<f64>> + '_ {
        (0..self.arcs.len()).map(|j| self.end_frame(j))
    }

    /// The tip frame in the chain's own convention; the base frame for an empty chain.
    pub fn tip(&self) -> Isometry3<f64> {
        match self.arcs.len() {
            0 => Isometry3::identity(),
            n => self.end_frame(n - 1),
        }
    }

    /// Twist-free frame at the start of arc `j` (`j = len()`: at the tip).
    pub fn bishop_start_frame(&self, j: usize) -> Isometry3<f64> {
        self.frames[j]
    }

    /// The twist-free tip frame.
    pub fn bishop_tip(&self) -> Isometry3<f64> {
        self.frames[self.arcs.len()]
    }

    /// The arc containing arc length `s` and the arc length into it. `s` is clamped
    /// to [0, total length]; at a boundary the later arc is chosen, except at the tip.
    /// `None` for an empty chain.
    pub fn locate(&self, s: f64) -> Option<(usize, f64)> {
        let n = self.arcs.len();
        if n == 0 {
            return None;
        }
        let s = s.clamp(0.0, self.total_length());
        // Last arc whose start is ≤ s.
        let j = self.starts[..n]
            .partition_point(|&start| start <= s)
            .saturating_sub(1);
        Some((j, s - self.starts[j]))
    }

    /// The twist-free frame at arc length `s` (clamped to the chain).
    pub fn bishop_frame_at(&self, s: f64) -> Isometry3<f64> {
        match self.locate(s) {
            None => Isometry3::identity(),
            Some((j, local)) => {
                let arc = &self.arcs[j];
                self.frames[j] * bishop_transform(arc.curvature, self.absolute[j], local)
            }
        }
    }

    /// The frame at arc length `s` in the chain's own convention.
    pub fn frame_at(&self, s: f64) -> Isometry3<f64> {
        match self.locate(s) {
            None => Isometry3::identity(),
            Some((j, _)) => self.convention_frame(self.bishop_frame_at(s), self.absolute[j]),
        }
    }

    /// The backbone point at arc length `s` (clamped to the chain).
    pub fn point_at(&self, s: f64) -> Point3<f64> {
        Point3::from(self.bishop_frame_at(s).translation.vector)
    }

    /// The unit tangent at arc length `s` (clamped to the chain).
    pub fn tangent_at(&self, s: f64) -> Vector3<f64> {
        self.bishop_frame_at(s).rotation * Vector3::z()
    }

    fn convention_frame(&self, bishop: Isometry3<f64>, phi: f64) -> Isometry3<f64> {
        match self.directions {
            Directions::Absolute => bishop,
            Directions::Relative => {
                bishop * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), phi)
            }
        }
    }
}
