//! Moving section breakpoints: which tubes a breakpoint belongs to, and the tube content
//! just in front of it and just behind it, for the translation columns of the Jacobians.
//!
//! Tube i has two features along s, the start of its curved part c_i = β_i + Ls_i and its
//! tip t_i = β_i + L_i; both move with β_i at unit rate. A feature behind the plate
//! (s < −[`MERGE_TOLERANCE`]) changes nothing to first order. A feature at a breakpoint
//! s_b moving forward by δ replaces, on [s_b, s_b + δ], the content *ahead* of s_b by the
//! content with tube i as it was *behind* s_b and every other tube as ahead. When the
//! features of several tubes coincide the pose is not differentiable in β there (a kink),
//! and this construction gives the one-sided derivative for extension (β_i increasing).

use crate::{MERGE_TOLERANCE, Robot, Sections, TubeSet};

/// The tubes present and the tubes curved in an interval of s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Content {
    /// Tubes present.
    pub(crate) present: TubeSet,
    /// Tubes present and curved.
    pub(crate) curved: TubeSet,
}

/// Where tube `i`'s two features are (curved start, tip), in m.
fn features(robot: &Robot, beta: &[f64], i: usize) -> [f64; 2] {
    let b = beta.get(i).copied().unwrap_or(0.0);
    robot.tubes().get(i).map_or([f64::NEG_INFINITY; 2], |t| {
        [b + t.straight_length, b + t.length()]
    })
}

/// Whether tube `i` is present and curved just ahead of (`ahead`) or just behind `s`.
fn tube_state(robot: &Robot, beta: &[f64], i: usize, s: f64, ahead: bool) -> (bool, bool) {
    let [curved_start, tip] = features(robot, beta, i);
    let probe = if ahead {
        s + MERGE_TOLERANCE
    } else {
        s - MERGE_TOLERANCE
    };
    let present = if ahead { tip > probe } else { tip >= probe };
    let curved = present
        && if ahead {
            curved_start <= probe
        } else {
            curved_start < probe
        };
    (present, curved)
}

/// The content just ahead of `s`, with the tubes `behind` taken just behind it.
pub(crate) fn content_at(robot: &Robot, beta: &[f64], s: f64, behind: TubeSet) -> Content {
    let mut content = Content::default();
    for i in 0..robot.len() {
        let (present, curved) = tube_state(robot, beta, i, s, !behind.contains(i));
        if present {
            content.present = content.present.with(i);
        }
        if curved {
            content.curved = content.curved.with(i);
        }
    }
    content
}

/// The breakpoint positions of `sections`: 0, every section's end (the last is the tip).
pub(crate) fn boundaries(sections: &Sections) -> impl Iterator<Item = f64> + '_ {
    std::iter::once(0.0).chain(sections.as_slice().iter().map(|s| s.end))
}

/// The tubes with a feature at boundary `s_b` (one of `sections`' boundaries): features
/// in front of the plate are matched to their nearest boundary.
pub(crate) fn owners(robot: &Robot, beta: &[f64], sections: &Sections, s_b: f64) -> TubeSet {
    let mut set = TubeSet::EMPTY;
    for i in 0..robot.len() {
        for f in features(robot, beta, i) {
            if f < -MERGE_TOLERANCE {
                continue;
            }
            let nearest = boundaries(sections).fold(f64::NAN, |best: f64, b| {
                if best.is_nan() || (b - f).abs() < (best - f).abs() {
                    b
                } else {
                    best
                }
            });
            if (nearest - s_b).abs() <= MERGE_TOLERANCE {
                set = set.with(i);
            }
        }
    }
    set
}
