//! Shared helpers of the integration tests: a BORA-like test geometry, seeded poses and
//! noise. Units mm and rad.
#![allow(dead_code, unreachable_pub, missing_docs)]

use hexapod_calib::{LEGS, LegParameters, Measurement};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// The workspace's one seeded generator (SplitMix64, Box–Muller normals).
pub use microkin_rng::SplitMix64 as Rng;

/// Pose from mm and degrees with R = Rz(rz)·Ry(ry)·Rx(rx).
pub fn pose(t: [f64; 3], r_deg: [f64; 3]) -> Isometry3<f64> {
    let [rx, ry, rz] = r_deg.map(f64::to_radians);
    Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_euler_angles(rx, ry, rz),
    )
}

pub const HEIGHT: f64 = 144.0;

/// A symmetric BORA-like geometry: base joints on a circle of radius 80 mm at
/// 120°·k ± 10°, platform joints on a circle of radius 50 mm at 120°·k + 60° ∓ 50°
/// (z = 0 in both frames), offsets such that the readings at home (tz = 144) are 115 mm.
pub fn symmetric_geometry(base_radius: f64, platform_radius: f64) -> [LegParameters; LEGS] {
    std::array::from_fn(|i| {
        let k = (i / 2) as f64;
        let side = if i % 2 == 0 { -1.0 } else { 1.0 };
        let ab = (120.0 * k + side * 10.0).to_radians();
        let ap = (120.0 * k + side * 50.0).to_radians();
        let a = Point3::new(base_radius * ab.cos(), base_radius * ab.sin(), 0.0);
        let b = Point3::new(platform_radius * ap.cos(), platform_radius * ap.sin(), 0.0);
        let home = pose([0.0, 0.0, HEIGHT], [0.0; 3]);
        let mut leg = LegParameters::new(0.0, a, b);
        leg.offset = leg.length(&home) - 115.0;
        leg
    })
}

/// The "true" test geometry: the symmetric one with seeded manufacturing errors of
/// about 0.3 mm on joints and offsets.
pub fn true_geometry(seed: u64) -> [LegParameters; LEGS] {
    let mut rng = Rng::new(seed);
    symmetric_geometry(80.0, 50.0).map(|mut leg| {
        leg.offset += rng.uniform(-0.3, 0.3);
        leg.base_joint += Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3));
        leg.platform_joint += Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3));
        leg
    })
}

/// `count` seeded poses: x, y ±15 mm, z 144 ± 8 mm, rx, ry ±8°, rz ±12°.
pub fn random_poses(count: usize, seed: u64) -> Vec<Isometry3<f64>> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| {
            pose(
                [
                    rng.uniform(-15.0, 15.0),
                    rng.uniform(-15.0, 15.0),
                    HEIGHT + rng.uniform(-8.0, 8.0),
                ],
                [
                    rng.uniform(-8.0, 8.0),
                    rng.uniform(-8.0, 8.0),
                    rng.uniform(-12.0, 12.0),
                ],
            )
        })
        .collect()
}

/// Measurements of `truth` at `poses`: readings with normal noise of `leg_sigma` (mm),
/// reported poses with normal noise of `translation_sigma` (mm) per axis and
/// `rotation_sigma` (rad) per axis.
pub fn measure(
    truth: &[LegParameters; LEGS],
    poses: &[Isometry3<f64>],
    translation_sigma: f64,
    rotation_sigma: f64,
    leg_sigma: f64,
    seed: u64,
) -> Vec<Measurement> {
    let mut rng = Rng::new(seed);
    poses
        .iter()
        .map(|p| {
            let readings = std::array::from_fn(|i| {
                truth[i].length(p) - truth[i].offset + leg_sigma * rng.normal()
            });
            let dt = Vector3::from_fn(|_, _| translation_sigma * rng.normal());
            let dr = Vector3::from_fn(|_, _| rotation_sigma * rng.normal());
            let reported = Isometry3::from_parts(
                Translation3::from(p.translation.vector + dt),
                UnitQuaternion::from_scaled_axis(dr) * p.rotation,
            );
            Measurement::new(reported, readings)
        })
        .collect()
}
