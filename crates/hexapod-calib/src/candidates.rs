//! Candidate poses for pose-set design ([`crate::design_poses`]): seeded uniform random
//! poses in a box around the geometry's home that respect its limits
//! ([`Geometry::within_limits`]: stroke, joint cones, travel, clearance).
//!
//! The box is `tx, ty ∈ home ± s`, `tz ∈ home ± s/2` (length units) and `rx, ry ∈ home ± a`,
//! `rz ∈ home ± 1.5·a` (degrees), with a default `s` of 0.4 × the platform radius and
//! `a` = 10°: a hexapod's vertical stroke and rotation about z are about half and 1.5 ×
//! its lateral ones. Draws stop after [`ATTEMPTS_PER_CANDIDATE`] tries per candidate asked
//! for, so a box mostly outside the limits returns fewer candidates instead of looping.

use hexapod_model::{Geometry, Pose};
use microkin_rng::SplitMix64;
use nalgebra::Isometry3;

/// Tries per candidate asked for before [`candidate_poses`] gives up.
pub const ATTEMPTS_PER_CANDIDATE: usize = 200;

/// Most candidates worth designing from: each keeps six identification rows and every
/// exchange sweep of [`crate::design_poses`] visits all of them (100 000 candidates take
/// 5–10 s on 2 cores).
pub const MAX_CANDIDATES: usize = 100_000;

/// The box around home the candidates are drawn from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CandidateBox {
    /// Largest translation from home along x and y (length units; z uses half of it).
    pub translation: f64,
    /// Largest rotation about x and y from home (degrees; z uses 1.5 ×).
    pub rotation: f64,
}

impl CandidateBox {
    /// The default box of `geometry`: 0.4 × its platform radius and 10°.
    pub fn around(geometry: &Geometry) -> Self {
        Self {
            translation: 0.4 * geometry.platform_radius(),
            rotation: 10.0,
        }
    }
}

/// Feasible candidate poses and the draws it took.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidates {
    /// Platform poses (base frame) within the geometry's limits, in draw order.
    pub poses: Vec<Isometry3<f64>>,
    /// Draws allowed: [`ATTEMPTS_PER_CANDIDATE`] × the count asked for.
    pub attempts: usize,
}

/// Up to `count` feasible poses drawn uniformly from `bounds` around `geometry`'s home
/// with the generator seeded by `seed` (the same seed gives the same poses).
///
/// ```
/// use hexapod_calib::{CandidateBox, candidate_poses};
/// use hexapod_model::SymmetricLayout;
/// let g = SymmetricLayout::bora_like().build()?;
/// let c = candidate_poses(&g, &CandidateBox::around(&g), 50, 1);
/// assert_eq!(c.poses.len(), 50);
/// assert!(c.poses.iter().all(|p| g.within_limits(p)));
/// # Ok::<(), hexapod_model::ModelError>(())
/// ```
pub fn candidate_poses(
    geometry: &Geometry,
    bounds: &CandidateBox,
    count: usize,
    seed: u64,
) -> Candidates {
    let home = geometry.home().to_array();
    let (s, a) = (bounds.translation, bounds.rotation);
    let mut rng = SplitMix64::new(seed);
    let mut poses = Vec::with_capacity(count);
    let attempts = ATTEMPTS_PER_CANDIDATE * count;
    for _ in 0..attempts {
        if poses.len() == count {
            break;
        }
        let pose = Pose::new(
            home[0] + rng.uniform(-s, s),
            home[1] + rng.uniform(-s, s),
            home[2] + rng.uniform(-0.5 * s, 0.5 * s),
            home[3] + rng.uniform(-a, a),
            home[4] + rng.uniform(-a, a),
            home[5] + rng.uniform(-1.5 * a, 1.5 * a),
        )
        .to_isometry();
        if geometry.within_limits(&pose) {
            poses.push(pose);
        }
    }
    Candidates { poses, attempts }
}
