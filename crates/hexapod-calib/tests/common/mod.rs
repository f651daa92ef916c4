//! Shared helpers of the integration tests: a BORA-like test geometry, seeded poses and
//! noise. Units mm and rad.
#![allow(dead_code, unreachable_pub, missing_docs, clippy::unwrap_used)]

use hexapod_calib::Measurement;
use hexapod_model::{Geometry, Leg, Pose, ScrewTwist, SymmetricLayout};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The workspace's one seeded generator (SplitMix64, Box–Muller normals).
pub use microkin_rng::SplitMix64 as Rng;

/// Pose from mm and degrees with R = Rz(rz)·Ry(ry)·Rx(rx) (hexapod-model's convention).
pub fn pose(t: [f64; 3], r_deg: [f64; 3]) -> Isometry3<f64> {
    Pose::new(t[0], t[1], t[2], r_deg[0], r_deg[1], r_deg[2]).to_isometry()
}

pub const HEIGHT: f64 = 144.0;

/// The nominal BORA-class geometry of hexapod-model (`SymmetricLayout::bora_nominal`) with
/// other circle radii: readings 115 mm at home (tz = 144).
pub fn symmetric_geometry(base_radius: f64, platform_radius: f64) -> Geometry {
    SymmetricLayout {
        base_radius,
        platform_radius,
        ..SymmetricLayout::bora_nominal()
    }
    .build()
    .unwrap()
}

/// `(L, A, B)` of a leg.
pub fn params(leg: &Leg) -> [f64; 7] {
    let (a, b) = (leg.base_joint, leg.platform_joint);
    [leg.offset, a.x, a.y, a.z, b.x, b.y, b.z]
}

/// The "true" test geometry: the symmetric one with seeded manufacturing errors of
/// about 0.3 mm on joints and offsets.
pub fn true_geometry(seed: u64) -> Geometry {
    let mut rng = Rng::new(seed);
    let nominal = symmetric_geometry(80.0, 50.0);
    let legs = nominal.legs().map(|mut leg| {
        leg.offset += rng.uniform(-0.3, 0.3);
        leg.base_joint += Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3));
        leg.platform_joint += Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3));
        leg
    });
    nominal.with_leg_models(&legs).unwrap()
}

/// `geometry` with a screw twist of lead `lead` (mm per turn) on every leg, on its
/// tangential joint axes turned by `base_turn` and `platform_turn` degrees about z.
pub fn with_twist(geometry: &Geometry, lead: f64, base_turn: f64, platform_turn: f64) -> Geometry {
    let turn =
        |deg: f64| nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), deg.to_radians());
    let legs = geometry.legs().map(|leg| {
        let t = ScrewTwist::tangential(lead, &leg.base_joint, &leg.platform_joint);
        leg.with_twist(Some(ScrewTwist {
            lead,
            base_axis: turn(base_turn) * t.base_axis,
            platform_axis: turn(platform_turn) * t.platform_axis,
        }))
    });
    geometry.with_leg_models(&legs).unwrap()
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
    truth: &Geometry,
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
            let exact = truth.readings(p);
            let readings = std::array::from_fn(|i| exact[i] + leg_sigma * rng.normal());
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

/// The real BORA measurements of `../shared` (`None` when absent: the tests skip).
pub fn bora_measurements() -> Option<Vec<Measurement>> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/bora-hexapod/measurements.csv");
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!("skipped: {} not found", path.display());
        return None;
    };
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').map(str::trim).collect();
    let names = [
        "tx", "ty", "tz", "rx", "ry", "rz", "q1", "q2", "q3", "q4", "q5", "q6",
    ];
    let idx: Vec<usize> = names
        .iter()
        .map(|n| header.iter().position(|h| h == n).unwrap())
        .collect();
    Some(
        lines
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                let fields: Vec<f64> = l.split(',').map(|f| f.trim().parse().unwrap()).collect();
                Measurement::from_row(&std::array::from_fn(|i| fields[idx[i]]))
            })
            .collect(),
    )
}
