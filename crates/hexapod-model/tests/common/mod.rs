//! Geometries shared by the integration tests.
#![allow(dead_code, unreachable_pub, clippy::unwrap_used, clippy::expect_used)]

use hexapod_model::{Geometry, Pose, Stroke};
use nalgebra::Vector3;

/// PI H-811.I2 of docs/models.md §7 with home at tz = 0 (base joints at z = −88.326097).
pub fn h811() -> Geometry {
    let a = [
        (55.773843, 12.801635),
        (-16.800381, 54.702383),
        (-38.973463, 41.900747),
        (-38.973463, -41.900748),
        (-16.800381, -54.702383),
        (55.773843, -12.801635),
    ];
    let b = [
        (29.355221, 25.682309),
        (7.563921, 38.263522),
        (-36.919143, 12.581213),
        (-36.919143, -12.581213),
        (7.563922, -38.263522),
        (29.355222, -25.682309),
    ];
    Geometry::new(
        a.map(|(x, y)| Vector3::new(x, y, -88.326097)),
        b.map(|(x, y)| Vector3::new(x, y, 0.0)),
        [93.0878873; 6],
    )
    .unwrap()
    .with_stroke(Stroke {
        min: -15.0,
        max: 15.0,
    })
    .unwrap()
    .with_home(Pose::default())
    .unwrap()
}

/// A generic 6-6 geometry: H-811 with every joint moved by a few mm in x, y and z
/// (seeded), so neither base nor platform is planar and no symmetry is left.
pub fn generic() -> Geometry {
    let g = h811();
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut jitter = |v: &Vector3<f64>| v + Vector3::new(6.0 * next(), 6.0 * next(), 8.0 * next());
    let a = g.base_joints().map(|v| jitter(&v));
    let b = g.platform_joints().map(|v| jitter(&v));
    Geometry::new(a, b, [0.0; 6])
        .unwrap()
        .with_home(Pose::default())
        .unwrap()
}

/// `g` with a screw twist on every leg: lead `lead` (alternating sign with `alternate`)
/// and tangential joint axes turned by a few degrees per leg, so the axes are generic.
pub fn twisted(g: &Geometry, lead: f64) -> Geometry {
    use hexapod_model::ScrewTwist;
    use nalgebra::UnitQuaternion;
    let twist = std::array::from_fn(|i| {
        let t = ScrewTwist::tangential(lead, &g.base_joints()[i], &g.platform_joints()[i]);
        let turn = |deg: f64| UnitQuaternion::from_scaled_axis(Vector3::z() * deg.to_radians());
        ScrewTwist {
            lead: lead * (1.0 + 0.03 * i as f64),
            base_axis: turn(7.0 * i as f64 - 15.0) * t.base_axis,
            platform_axis: turn(20.0 - 5.0 * i as f64) * t.platform_axis,
        }
    });
    g.clone().with_twist(Some(twist)).unwrap()
}
