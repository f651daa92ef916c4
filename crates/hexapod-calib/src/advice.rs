//! Which poses to add to an unidentifiable pose set.
//!
//! docs/models.md §6: pure translations identify only 4 of the 7 per-leg parameters; rotations
//! about one axis leave the joints' common shift along that axis free; rotations about at
//! least two non-parallel axes are needed. The rotation axes are read from the relative
//! rotations `R_k·R_1ᵀ` of the poses used.

use crate::measurement::Observation;
use nalgebra::{Rotation3, Vector3};

/// Smallest relative rotation (rad) that counts as a rotation.
const MIN_ANGLE: f64 = 1e-6;
/// Axes closer than this angle (rad) count as parallel.
const PARALLEL: f64 = 1e-3;

/// Advice on the poses to add, from the rotation content of the used observations.
pub(crate) fn pose_advice(observations: &[Observation], active: &[bool]) -> String {
    let used: Vec<&Observation> = observations
        .iter()
        .zip(active)
        .filter_map(|(o, &a)| a.then_some(o))
        .collect();
    let Some(first) = used.first() else {
        return "add poses".to_string();
    };
    let reference = first.rotation.transpose();
    let axes: Vec<Vector3<f64>> = used
        .iter()
        .filter_map(|o| {
            Rotation3::from_matrix_unchecked(o.rotation * reference)
                .axis_angle()
                .filter(|(_, angle)| angle.abs() > MIN_ANGLE)
                .map(|(axis, _)| axis.into_inner())
        })
        .collect();
    match axes.first() {
        None => "the poses differ only by translations: add poses rotated about at least two \
                 non-parallel axes (e.g. ±5° about x and about y)"
            .to_string(),
        Some(a0) if axes.iter().all(|a| a.cross(a0).norm() < PARALLEL) => format!(
            "all rotations are about one axis ({:.3}, {:.3}, {:.3}): add poses rotated about \
             a non-parallel axis",
            a0.x, a0.y, a0.z
        ),
        Some(_) => "add poses with larger and more varied rotations (about at least two \
                    axes) and translations"
            .to_string(),
    }
}
