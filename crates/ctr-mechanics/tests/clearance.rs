//! Clearance against meshes whose distance to the robot is known in closed form: walls
//! and tilted planes beside a straight two-tube robot, a vertex as the closest feature,
//! penetration, and a circular arc against a plane tangent-parallel to its apex.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use common::{Rng, tube};
use ctr_mechanics::{
    Actuation, BendingShape, Clearance, MechanicsError, Obstacles, Robot, outer_tube_at,
};
use nalgebra::{Point3, Vector3};
use parry3d::query::PointQuery;
use parry3d::shape::TriMesh;

const TOL: f64 = 1e-9;

/// Straight robot on the z axis: tube 0 (r = 1 mm) exposed on [0, 0.04], tube 1
/// (r = 0.5 mm) on [0.04, 0.1].
fn straight_two() -> (Robot, Actuation) {
    let robot = Robot::new(vec![
        tube(2e-3, 1.5e-3, 0.1, 0.0, 0.0),
        tube(1e-3, 0.5e-3, 0.2, 0.0, 0.0),
    ])
    .unwrap();
    let actuation = Actuation::new(&[0.0, 0.0], &[-0.06, -0.1]).unwrap();
    (robot, actuation)
}

/// A square of half-size 1 m centred on `centre` spanned by the unit vectors `u`, `v`.
fn square(centre: Point3<f64>, u: Vector3<f64>, v: Vector3<f64>) -> Obstacles {
    Obstacles::new(
        vec![
            centre - u - v,
            centre + u - v,
            centre + u + v,
            centre - u + v,
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap()
}

fn clearance_of(robot: &Robot, act: &Actuation, obstacles: &Obstacles) -> Clearance {
    let backbone = BendingShape::new(robot, act).unwrap().backbone(10);
    obstacles.clearance(robot, act, &backbone).unwrap()
}

#[test]
fn wall_parallel_to_a_straight_robot() {
    let (robot, act) = straight_two();
    let d = 0.01;
    let wall = square(Point3::new(d, 0.0, 0.0), Vector3::y(), Vector3::z());
    let c = clearance_of(&robot, &act, &wall);
    assert!((c.distance - (d - 1e-3)).abs() < TOL, "{c:?}");
    assert_eq!(c.tube, 0);
    assert!((c.radius - 1e-3).abs() < 1e-15);
    assert!((c.obstacle_point.x - d).abs() < TOL);
    assert!((0.0..=0.04).contains(&c.s));
    assert!((c.robot_point.x - 1e-3).abs() < TOL);
    assert!((c.backbone_point.z - c.s).abs() < TOL);
}

#[test]
fn tilted_plane_closest_at_the_inner_tube_tip() {
    let (robot, act) = straight_two();
    // Plane through (0.02, 0, 0) with normal n ∝ (1, 0, 0.1): the gap to the axis point
    // (0, 0, z) is (0.02 − 0.1 z)/‖(1, 0, 0.1)‖, smallest at each capsule's distal end.
    let norm = 1.01f64.sqrt();
    let n = Vector3::new(1.0, 0.0, 0.1) / norm;
    let u = Vector3::y();
    let v = n.cross(&u);
    let plane = square(Point3::new(0.02, 0.0, 0.0), u, v);
    let gap = |z: f64| (0.02 - 0.1 * z) / norm;
    let tube0 = gap(0.04) - 1e-3;
    let tube1 = gap(0.1) - 0.5e-3;
    let c = clearance_of(&robot, &act, &plane);
    assert!((c.distance - tube0.min(tube1)).abs() < TOL, "{c:?}");
    assert_eq!(c.tube, 1);
    assert!((c.s - 0.1).abs() < TOL);
    let expected_robot = Point3::new(0.0, 0.0, 0.1) + n * 0.5e-3;
    assert!((c.robot_point - expected_robot).norm() < TOL);
    let expected_obstacle = Point3::new(0.0, 0.0, 0.1) + n * gap(0.1);
    assert!((c.obstacle_point - expected_obstacle).norm() < TOL);
}

#[test]
fn a_vertex_is_the_closest_feature() {
    let (robot, act) = straight_two();
    // Vertex at radial distance 0.005 beside tube 0 (z = 0.02); both edges lead away
    // from the axis, so the vertex is the mesh's closest point.
    let vertex = Point3::new(0.003, 0.004, 0.02);
    let mesh = Obstacles::new(
        vec![
            vertex,
            vertex + Vector3::new(0.6, 0.8, 0.3),
            vertex + Vector3::new(0.8, 0.6, -0.3),
        ],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let c = clearance_of(&robot, &act, &mesh);
    assert!((c.distance - (0.005 - 1e-3)).abs() < TOL, "{c:?}");
    assert_eq!((c.tube, c.triangle), (0, 0));
    assert!((c.s - 0.02).abs() < TOL);
    assert!((c.obstacle_point - vertex).norm() < TOL);
    assert!((c.robot_point - Point3::new(0.6e-3, 0.8e-3, 0.02)).norm() < TOL);
}

#[test]
fn a_vertex_in_front_of_the_tip_meets_the_rounded_cap() {
    let (robot, act) = straight_two();
    let vertex = Point3::new(0.0, 0.0, 0.103);
    let mesh = Obstacles::new(
        vec![
            vertex,
            vertex + Vector3::new(1.0, 0.0, 1.0),
            vertex + Vector3::new(0.0, 1.0, 1.0),
        ],
        vec![[0, 1, 2]],
    )
    .unwrap();
    let c = clearance_of(&robot, &act, &mesh);
    assert!((c.distance - (0.003 - 0.5e-3)).abs() < TOL, "{c:?}");
    assert_eq!(c.tube, 1);
    assert!((c.s - 0.1).abs() < TOL);
}

#[test]
fn penetration_is_negative_down_to_the_radius() {
    let (robot, act) = straight_two();
    // The wall x = 0.4 mm cuts 0.6 mm into tube 0 (r = 1 mm) and 0.1 mm into tube 1.
    let wall = square(Point3::new(0.4e-3, 0.0, 0.0), Vector3::y(), Vector3::z());
    let c = clearance_of(&robot, &act, &wall);
    assert!((c.distance - (0.4e-3 - 1e-3)).abs() < TOL, "{c:?}");
    assert_eq!(c.tube, 0);
    // The plane z = 0.07 crosses the backbone inside tube 1: depth saturates at −r.
    let cut = square(Point3::new(0.0, 0.0, 0.07), Vector3::x(), Vector3::y());
    let c = clearance_of(&robot, &act, &cut);
    assert!((c.distance + 0.5e-3).abs() < TOL, "{c:?}");
    assert_eq!(c.tube, 1);
    assert!((c.s - 0.07).abs() < TOL);
    assert!((c.obstacle_point - Point3::new(0.0, 0.0, 0.07)).norm() < TOL);
    assert_eq!(c.robot_point, c.backbone_point);
}

#[test]
fn curved_robot_against_a_plane_over_its_apex() {
    // One tube bent over a half circle of radius 1/κ = 0.1 m toward +x (α = 0) or +y
    // (α = π/2); its apex z = 1/κ is at s = π/(2κ), a backbone sample.
    let kappa = 10.0;
    let robot = Robot::new(vec![tube(
        1e-3,
        0.5e-3,
        0.05,
        std::f64::consts::PI / kappa,
        kappa,
    )])
    .unwrap();
    let r = 0.5e-3;
    for (alpha, side) in [
        (0.0, Vector3::x()),
        (std::f64::consts::FRAC_PI_2, Vector3::y()),
    ] {
        let act = Actuation::new(&[alpha], &[-0.05]).unwrap();
        let h = 0.15;
        let plane = square(Point3::new(0.0, 0.0, h), Vector3::x(), Vector3::y());
        let c = clearance_of(&robot, &act, &plane);
        assert!((c.distance - (h - 1.0 / kappa - r)).abs() < TOL, "{c:?}");
        assert!((c.s - std::f64::consts::PI / (2.0 * kappa)).abs() < TOL);
        let apex = Point3::from(side * (1.0 / kappa)) + Vector3::z() * (1.0 / kappa);
        assert!((c.backbone_point - apex).norm() < TOL);
        assert!((c.robot_point - (apex + Vector3::z() * r)).norm() < TOL);
        // A wall beside the arc: x (or y) = 0.15 is closest at the tip, (2/κ, 0, 0).
        let wall = square(
            Point3::from(side * 0.25),
            side.cross(&Vector3::z()),
            Vector3::z(),
        );
        let c = clearance_of(&robot, &act, &wall);
        assert!((c.distance - (0.25 - 2.0 / kappa - r)).abs() < TOL, "{c:?}");
        assert!((c.s - std::f64::consts::PI / kappa).abs() < TOL);
    }
}

#[test]
fn matches_dense_point_sampling_on_random_meshes() {
    // Independent of the segment query: project densely sampled backbone points onto
    // the mesh; with M samples per capsule the two agree within the sample spacing.
    let mut rng = Rng::new(7);
    let robot = Robot::new(vec![
        tube(2e-3, 1.5e-3, 0.1, 0.05, 8.0),
        tube(1e-3, 0.5e-3, 0.15, 0.06, 12.0),
    ])
    .unwrap();
    let mut positive = 0;
    for _ in 0..20 {
        let act = Actuation::new(
            &[rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)],
            &[-rng.uniform(0.02, 0.08), -rng.uniform(0.08, 0.1)],
        )
        .unwrap();
        if robot.check(&act).is_err() {
            continue;
        }
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        // Small triangles scattered around the robot (most of them clear of it).
        for t in 0..30u32 {
            let centre = Point3::new(
                rng.uniform(-0.15, 0.15),
                rng.uniform(-0.15, 0.15),
                rng.uniform(0.0, 0.25),
            );
            for _ in 0..3 {
                let offset = Vector3::new(
                    rng.uniform(-0.01, 0.01),
                    rng.uniform(-0.01, 0.01),
                    rng.uniform(-0.01, 0.01),
                );
                vertices.push(centre + offset);
            }
            triangles.push([3 * t, 3 * t + 1, 3 * t + 2]);
        }
        let reference = TriMesh::new(vertices.clone(), triangles.clone()).unwrap();
        let obstacles = Obstacles::new(vertices, triangles).unwrap();
        let backbone = BendingShape::new(&robot, &act).unwrap().backbone(8);
        let c = obstacles.clearance(&robot, &act, &backbone).unwrap();
        let m = 200;
        let mut best = f64::MAX;
        let mut spacing: f64 = 0.0;
        for pair in backbone.windows(2) {
            let (a, b) = (pair[0].position(), pair[1].position());
            let (_, radius) = outer_tube_at(&robot, &act, 0.5 * (pair[0].s + pair[1].s)).unwrap();
            spacing = spacing.max((b - a).norm() / m as f64);
            for k in 0..=m {
                let p = a + (b - a) * (k as f64 / m as f64);
                let proj = reference.project_local_point(&p, false);
                let d = (proj.point - p).norm();
                // Sampled points crossing the surface count as touching (gap 0).
                best = best.min(d - radius);
            }
        }
        positive += usize::from(c.distance > 0.0);
        assert!(c.distance <= best + 1e-12, "{} > {best}", c.distance);
        assert!(
            c.distance >= best - spacing - 1e-12,
            "{} ≪ {best}",
            c.distance
        );
    }
    assert!(positive >= 10, "only {positive} clear cases");
}

#[test]
fn nothing_in_front_of_the_plate_has_no_clearance() {
    let (robot, _) = straight_two();
    let act = Actuation::new(&[0.0, 0.0], &[-0.1, -0.2]).unwrap();
    let wall = square(Point3::new(0.01, 0.0, 0.0), Vector3::y(), Vector3::z());
    let backbone = BendingShape::new(&robot, &act).unwrap().backbone(4);
    assert!(wall.clearance(&robot, &act, &backbone).is_none());
}

#[test]
fn invalid_meshes_are_rejected_with_the_numbers() {
    let p = |x: f64| Point3::new(x, 0.0, 0.0);
    let tri = vec![
        p(0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
    ];
    assert_eq!(
        Obstacles::new(tri.clone(), vec![]).unwrap_err(),
        MechanicsError::EmptyObstacles { vertices: 3 }
    );
    let mut bad = tri.clone();
    bad[1].y = f64::NAN;
    match Obstacles::new(bad, vec![[0, 1, 2]]).unwrap_err() {
        MechanicsError::InvalidVertex {
            vertex: 1,
            axis: 1,
            value,
        } => assert!(value.is_nan()),
        other => panic!("{other:?}"),
    }
    assert_eq!(
        Obstacles::new(tri.clone(), vec![[0, 1, 2], [0, 1, 3]]).unwrap_err(),
        MechanicsError::VertexIndexOutOfRange {
            triangle: 1,
            index: 3,
            vertices: 3
        }
    );
    let collinear = vec![p(0.0), p(1.0), p(2.0)];
    let err = Obstacles::new(collinear, vec![[0, 1, 2]]).unwrap_err();
    assert!(matches!(
        err,
        MechanicsError::DegenerateTriangle { triangle: 0, .. }
    ));
    assert!(
        err.to_string().contains("triangle 0 is degenerate"),
        "{err}"
    );
    let repeated = Obstacles::new(tri, vec![[0, 1, 1]]).unwrap_err();
    assert!(matches!(
        repeated,
        MechanicsError::DegenerateTriangle { .. }
    ));
}

mod invariance {
    use super::*;
    use nalgebra::{Rotation3, Translation3};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Adding c to every rotation turns the bending-only robot by Rz(c) about the
        /// insertion axis; turning the mesh with it leaves the clearance unchanged and turns
        /// the closest points. Shifting the whole robot is not possible (its base is the
        /// plate), so this is the symmetry the capsule chain must respect.
        #[test]
        fn turning_robot_and_mesh_together(
            seed in 0u64..10_000,
            c in -3.0f64..3.0,
        ) {
            let mut rng = common::Rng::new(seed);
            let robot = Robot::new(vec![
                tube(2e-3, 1.5e-3, 0.1, 0.05, rng.uniform(2.0, 15.0)),
                tube(1e-3, 0.5e-3, 0.15, 0.06, rng.uniform(2.0, 15.0)),
            ])
            .unwrap();
            let act = Actuation::new(&[rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)], &[-rng.uniform(0.0, 0.05), -0.1 + rng.uniform(0.0, 0.03)]).unwrap();
            prop_assume!(robot.check(&act).is_ok());
            let mut vertices = Vec::new();
            for _ in 0..12 {
                vertices.push(Point3::new(
                    rng.uniform(-0.08, 0.08),
                    rng.uniform(-0.08, 0.08),
                    rng.uniform(0.0, 0.2),
                ));
            }
            let triangles: Vec<[u32; 3]> = (0..4).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
            let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), c);
            let turned: Vec<Point3<f64>> = vertices.iter().map(|p| turn * p).collect();
            let (Ok(mesh), Ok(turned_mesh)) = (
                Obstacles::new(vertices, triangles.clone()),
                Obstacles::new(turned, triangles),
            ) else {
                return Err(TestCaseError::reject("degenerate random triangle"));
            };
            let turned: Vec<f64> = act.rotations().iter().map(|a| a + c).collect();
            let turned_act = Actuation::new(&turned, act.translations()).unwrap();
            let a = clearance_of(&robot, &act, &mesh);
            let b = clearance_of(&robot, &turned_act, &turned_mesh);
            prop_assert!((a.distance - b.distance).abs() < 1e-12, "{} vs {}", a.distance, b.distance);
            if a.distance > 1e-9 {
                prop_assert!((turn * a.robot_point - b.robot_point).norm() < 1e-9);
                prop_assert!((turn * a.obstacle_point - b.obstacle_point).norm() < 1e-9);
            }
            // A rigid motion of the mesh away from the robot along a wall-free direction
            // (far below the plate) leaves nothing to touch but the base capsule.
            let far = Translation3::new(0.0, 0.0, -10.0);
            let moved: Vec<Point3<f64>> = mesh.vertices().iter().map(|p| far * p).collect();
            let moved = Obstacles::new(moved, mesh.triangles().to_vec()).unwrap();
            let d = clearance_of(&robot, &act, &moved).distance;
            prop_assert!(d > 9.7, "{d}");
        }
    }
}
