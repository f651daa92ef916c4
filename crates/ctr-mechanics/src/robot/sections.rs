//! Sections of constant tube content (`f_specific`, Webster, Romano & Cowan 2009, and
//! docs/models.md §2).
//!
//! Tube i spans [β_i, ℓ_i] with ℓ_i = β_i + L_i and is curved on [β_i + Ls_i, ℓ_i]. The
//! section breakpoints along the exposed backbone are
//! {0} ∪ {β_i + Ls_i, ℓ_i that are > 0}, sorted and merged within [`MERGE_TOLERANCE`]:
//! a curved part starting behind the front plate simply starts the backbone curved, and a
//! tube retracted to ℓ_i ≤ 0 is present in no section. Between breakpoints the set of
//! tubes present and the set of them that are curved are constant. Per section, with
//! k_i = E_i I_i and κ_i the precurvature of the tubes curved there (0 where straight),
//! the torsionally rigid equilibrium curvature is
//!
//! ```text
//! κ_x = Σ k_i κ_i cos α_i / Σ k_i,   κ_y = Σ k_i κ_i sin α_i / Σ k_i,
//! κ = hypot(κ_x, κ_y),   φ = atan2(κ_y, κ_x)   (the previous φ where κ = 0)
//! ```
//!
//! φ is absolute: measured in the twist-free (Bishop) frame, so chaining the sections
//! with `Directions::Absolute` gives the bending-only shape.

use crate::{Actuation, MAX_TUBES, Robot};

/// Breakpoints closer than this (m) are one breakpoint.
pub const MERGE_TOLERANCE: f64 = 1e-10;

/// The most sections a robot of [`MAX_TUBES`] tubes can have.
pub const MAX_SECTIONS: usize = 2 * MAX_TUBES;

/// A set of tube indices (a bit mask; tube i is bit i). Serialized as the list of its
/// 0-based indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, serde::Serialize)]
#[serde(into = "Vec<usize>")]
pub struct TubeSet(u16);

impl TubeSet {
    /// The empty set.
    pub const EMPTY: Self = Self(0);

    /// Whether tube `i` is in the set.
    pub fn contains(self, i: usize) -> bool {
        i < 16 && self.0 & (1 << i) != 0
    }

    /// The set with tube `i` added.
    #[must_use]
    pub fn with(self, i: usize) -> Self {
        Self(self.0 | (1 << i))
    }

    /// Number of tubes in the set.
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The tube indices in increasing order.
    pub fn iter(self) -> impl Iterator<Item = usize> {
        (0..16).filter(move |&i| self.contains(i))
    }
}

/// One section: an interval of the exposed backbone with constant tube content.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Section {
    /// Arc length where the section starts (m).
    pub start: f64,
    /// Arc length where it ends (m).
    pub end: f64,
    /// Tubes present.
    pub tubes: TubeSet,
    /// Tubes present and curved here.
    pub curved: TubeSet,
    /// Combined bending stiffness K = Σ k_i over the tubes present (N·m²).
    pub stiffness: f64,
    /// Torsionally rigid equilibrium curvature vector (κ_x, κ_y) in the Bishop frame (1/m).
    pub curvature_xy: [f64; 2],
    /// Its magnitude κ (1/m).
    pub curvature: f64,
    /// Absolute bending direction φ in the Bishop frame (rad).
    pub bending_direction: f64,
}

impl Section {
    /// Length of the section (m).
    pub fn length(&self) -> f64 {
        self.end - self.start
    }

    /// Whether tube `i` is present and curved here.
    pub fn is_curved(&self, i: usize) -> bool {
        self.curved.contains(i)
    }

    /// The precurvature tube `i` has in this section: its curvature where curved, 0 where
    /// straight or absent.
    pub fn precurvature(&self, robot: &Robot, i: usize) -> f64 {
        match robot.tubes().get(i) {
            Some(tube) if self.curved.contains(i) => tube.curvature,
            _ => 0.0,
        }
    }
}

/// The sections of a robot at one actuation, in order from the front plate, held in a
/// fixed-size array (no allocation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sections {
    sections: [Section; MAX_SECTIONS],
    len: usize,
}

impl Sections {
    /// The sections of `robot` at `actuation`. The actuation must have passed
    /// [`Robot::check`]; extra values are ignored and missing ones count as 0.
    pub fn new(robot: &Robot, actuation: &Actuation) -> Self {
        let tubes = robot.tubes();
        let n = tubes.len();
        let beta = |i: usize| actuation.translations().get(i).copied().unwrap_or(0.0);
        let alpha = |i: usize| actuation.rotations().get(i).copied().unwrap_or(0.0);
        // Breakpoints: 0, curved-part starts and tips in front of the plate.
        let mut points = [0.0; MAX_SECTIONS + 1];
        let mut count = 1;
        for (i, tube) in tubes.iter().enumerate() {
            for s in [beta(i) + tube.straight_length, beta(i) + tube.length()] {
                if s > MERGE_TOLERANCE && count < points.len() {
                    points[count] = s;
                    count += 1;
                }
            }
        }
        let points = &mut points[..count];
        points.sort_unstable_by(f64::total_cmp);
        // Merge coincident breakpoints (keep the first of each cluster).
        let mut merged = 1;
        for k in 1..points.len() {
            if points[k] - points[merged - 1] > MERGE_TOLERANCE {
                points[merged] = points[k];
                merged += 1;
            }
        }
        let mut result = Self {
            sections: [Section::default(); MAX_SECTIONS],
            len: 0,
        };
        let mut phi = 0.0;
        for k in 0..merged.saturating_sub(1) {
            let (start, end) = (points[k], points[k + 1]);
            let mid = 0.5 * (start + end);
            let mut section = Section {
                start,
                end,
                ..Section::default()
            };
            let (mut kx, mut ky, mut scale) = (0.0, 0.0, 0.0);
            for (i, tube) in tubes.iter().enumerate().take(n) {
                if beta(i) + tube.length() <= mid {
                    continue;
                }
                let k_i = tube.bending_stiffness();
                section.tubes = section.tubes.with(i);
                section.stiffness += k_i;
                if beta(i) + tube.straight_length < mid {
                    section.curved = section.curved.with(i);
                    let (sin, cos) = alpha(i).sin_cos();
                    let m = k_i * tube.curvature;
                    kx += m * cos;
                    ky += m * sin;
                    scale += m;
                }
            }
            if section.stiffness > 0.0 {
                kx /= section.stiffness;
                ky /= section.stiffness;
                scale /= section.stiffness;
            }
            let kappa = kx.hypot(ky);
            // Curvatures that cancel to rounding are straight, and keep the previous φ.
            if kappa > 1e-13 * scale {
                phi = ky.atan2(kx);
                section.curvature_xy = [kx, ky];
                section.curvature = kappa;
            }
            section.bending_direction = phi;
            result.sections[k] = section;
            result.len = k + 1;
        }
        result
    }

    /// The sections in order.
    pub fn as_slice(&self) -> &[Section] {
        &self.sections[..self.len]
    }

    /// Number of sections (0 when every tube is retracted behind the plate).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no tube reaches in front of the plate.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Exposed backbone length: the end of the last section (m).
    pub fn total_length(&self) -> f64 {
        self.as_slice().last().map_or(0.0, |s| s.end)
    }
}
