//! The extent of a tip cloud and its volume by voxel count (module docs of [`super`],
//! **Volume**).

use nalgebra::Point3;

use crate::MechanicsError;

/// The axis-aligned extent of a point cloud, [min, max] per axis (m); serialized with −0
/// written as 0.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Extent {
    /// x range.
    #[serde(serialize_with = "without_negative_zero")]
    pub x: [f64; 2],
    /// y range.
    #[serde(serialize_with = "without_negative_zero")]
    pub y: [f64; 2],
    /// z range.
    #[serde(serialize_with = "without_negative_zero")]
    pub z: [f64; 2],
}

/// A range with −0 written as 0 (the −0 of tips on an axis), for [`Extent`]'s JSON.
fn without_negative_zero<S: serde::Serializer>(
    range: &[f64; 2],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&range.map(|v| v + 0.0), serializer)
}

impl Extent {
    /// The extent of `points`, `None` when there are none.
    pub fn of(points: &[Point3<f64>]) -> Option<Self> {
        let first = points.first()?;
        let mut lo = *first;
        let mut hi = *first;
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        Some(Self {
            x: [lo.x, hi.x],
            y: [lo.y, hi.y],
            z: [lo.z, hi.z],
        })
    }

    /// The longest side (m).
    pub fn longest_side(&self) -> f64 {
        (self.x[1] - self.x[0])
            .max(self.y[1] - self.y[0])
            .max(self.z[1] - self.z[0])
    }
}

/// Voxel edges per longest side of the extent that [`default_voxel_size`] aims for, at
/// least and at most.
const VOXELS_PER_SIDE: (f64, f64) = (8.0, 100.0);

/// The default voxel edge for `samples` points spanning `extent`: the longest side divided
/// by ∛(samples)/2, clamped to 8…100 voxels per side, so that a box filled uniformly would
/// hold about 8 samples per voxel (m). 0 when the extent is a point.
pub fn default_voxel_size(extent: &Extent, samples: usize) -> f64 {
    let per_side = (0.5 * (samples as f64).cbrt()).clamp(VOXELS_PER_SIDE.0, VOXELS_PER_SIDE.1);
    extent.longest_side() / per_side
}

/// The volume of a point cloud by voxel count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoxelVolume {
    /// Voxel edge h (m).
    pub voxel_size: f64,
    /// Occupied voxels.
    pub voxels: usize,
    /// voxels · h³ (m³).
    pub volume: f64,
}

/// The most voxel edges a tip may lie from the base origin: beyond 2⁵², ⌊x/h⌋ is no
/// longer an exact integer and distinct voxels merge (an edge of 1e-25 m counted 1 000
/// samples as 8 voxels).
const MAX_CELLS: f64 = 4_503_599_627_370_496.0;

/// The largest voxel edge accepted (m): its cube must be a finite volume.
const MAX_VOXEL_SIZE: f64 = 1e100;

impl VoxelVolume {
    /// `voxel_size` if it is a valid edge for the tips of `extent`: finite, positive, at
    /// most `MAX_VOXEL_SIZE`, and large enough that every tip's voxel index is exact
    /// (the farthest coordinate at most 2⁵² edges from the origin).
    pub fn check_size(extent: &Extent, voxel_size: f64) -> Result<f64, MechanicsError> {
        let reach = [extent.x, extent.y, extent.z]
            .iter()
            .flatten()
            .fold(0.0_f64, |m, x| m.max(x.abs()));
        let smallest = reach / MAX_CELLS;
        if voxel_size.is_finite()
            && voxel_size >= smallest
            && voxel_size > 0.0
            && voxel_size <= MAX_VOXEL_SIZE
        {
            Ok(voxel_size)
        } else {
            Err(MechanicsError::InvalidVoxelSize {
                value: voxel_size,
                smallest,
            })
        }
    }

    /// Bins `points` into voxels of edge `voxel_size` (> 0 and finite; otherwise the
    /// volume is 0 with 0 voxels).
    pub fn of(points: &[Point3<f64>], voxel_size: f64) -> Self {
        if !(voxel_size.is_finite() && voxel_size > 0.0) {
            return Self {
                voxel_size,
                voxels: 0,
                volume: 0.0,
            };
        }
        let mut keys: Vec<[i64; 3]> = points
            .iter()
            .map(|p| {
                let cell = |x: f64| (x / voxel_size).floor() as i64;
                [cell(p.x), cell(p.y), cell(p.z)]
            })
            .collect();
        keys.sort_unstable();
        keys.dedup();
        Self {
            voxel_size,
            voxels: keys.len(),
            volume: keys.len() as f64 * voxel_size.powi(3),
        }
    }
}
