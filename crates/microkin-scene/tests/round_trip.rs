//! Scenes read back with the `gltf` crate: the tip and platform frames where the models put
//! them (under the z-up to y-up convention, to 1e-9 m), tube surfaces at their tubes' outer
//! radii from the backbone, the sweep's keyframes and snap, the move's animation.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{Doc, base_frame, distance_to_polyline, hexapod, robot};
use ctr_mechanics::{ModelKind, Obstacles, Options, analyse_stability, solve_shape};
use hexapod_model::Pose;
use microkin_scene::{LengthUnit, SceneFormat, fold_and_landing, pose_scene, shape_scene};
use nalgebra::{Matrix3, Point3, Vector3};

fn three_tube_shape() -> (ctr_mechanics::Robot, ctr_mechanics::Shape) {
    let (robot, actuation) = robot(common::THREE_TUBE);
    let shape = solve_shape(&robot, &actuation, &ModelKind::Torsion, &Options::default()).unwrap();
    (robot, shape)
}

#[test]
fn the_root_turns_z_up_into_y_up() {
    let (robot, shape) = three_tube_shape();
    let doc = Doc::read(&shape_scene(&robot, &shape, None).unwrap().to_glb().unwrap());
    let root = doc.world_of("microkin");
    let mapped = root.transform_point(&Point3::new(1.0, 2.0, 3.0));
    assert_eq!(mapped, Point3::new(1.0, 3.0, -2.0));
}

#[test]
fn the_tip_node_is_the_shapes_tip_within_a_nanometre() {
    let (robot, shape) = three_tube_shape();
    let doc = Doc::read(&shape_scene(&robot, &shape, None).unwrap().to_glb().unwrap());
    let world = doc.world_of("tip");
    let t = shape.tip.translation.vector;
    let expected = Vector3::new(t.x, t.z, -t.y);
    let got = world.fixed_view::<3, 1>(0, 3).into_owned();
    assert!((got - expected).norm() < 1e-9, "{got} vs {expected}");
    // The tip frame's axes too (f32 rotation: 1e-6).
    let rotation: Matrix3<f64> = world.fixed_view::<3, 3>(0, 0).into_owned();
    let root = doc
        .world_of("microkin")
        .fixed_view::<3, 3>(0, 0)
        .into_owned();
    let in_base = root.transpose() * rotation;
    let truth = shape.tip.rotation.to_rotation_matrix().into_inner();
    assert!((in_base - truth).abs().max() < 1e-6);
}

#[test]
fn every_tube_vertex_is_at_its_tubes_outer_radius_from_the_backbone() {
    let (robot, shape) = three_tube_shape();
    let doc = Doc::read(&shape_scene(&robot, &shape, None).unwrap().to_glb().unwrap());
    let backbone: Vec<Point3<f64>> = shape.backbone.iter().map(|p| p.position()).collect();
    for (i, tube) in robot.tubes().iter().enumerate() {
        let name = format!("tube {i}");
        let world = doc.world_of(&name);
        let radius = 0.5 * tube.outer_diameter;
        let positions = doc.positions(&name);
        assert!(positions.len() > 100);
        for p in positions {
            let w = world.transform_point(&p);
            let q = Point3::new(w.x, -w.z, w.y);
            let d = distance_to_polyline(&q, &backbone);
            assert!(
                (d - radius).abs() <= 0.01 * radius,
                "{name}: {d} vs {radius}"
            );
        }
    }
}

#[test]
fn tubes_cover_their_own_extent_outermost_first() {
    let (robot, shape) = three_tube_shape();
    let doc = Doc::read(&shape_scene(&robot, &shape, None).unwrap().to_glb().unwrap());
    let names = doc.names();
    let order: Vec<usize> = (0..robot.len())
        .map(|i| {
            names
                .iter()
                .position(|n| *n == format!("tube {i}"))
                .unwrap()
        })
        .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]));
    // Each tube's farthest vertex along the backbone is near its tip.
    for (i, tube) in robot.tubes().iter().enumerate() {
        let tip_s = shape.actuation.translations()[i] + tube.length();
        let end = shape
            .backbone
            .iter()
            .rfind(|p| p.s <= tip_s + 1e-9)
            .unwrap()
            .position();
        let name = format!("tube {i}");
        let world = doc.world_of(&name);
        let nearest = doc
            .positions(&name)
            .iter()
            .map(|p| {
                let w = world.transform_point(p);
                (Point3::new(w.x, -w.z, w.y) - end).norm()
            })
            .fold(f64::INFINITY, f64::min);
        assert!((nearest - 0.5 * tube.outer_diameter).abs() < 1e-6, "{name}");
    }
}

/// The positions of every mesh named `name` (animations' robots are unnamed nodes).
fn mesh_positions(doc: &Doc, name: &str) -> Vec<Vec<Point3<f64>>> {
    doc.gltf
        .meshes()
        .filter(|m| m.name() == Some(name))
        .map(|m| {
            let primitive = m.primitives().next().unwrap();
            let reader = primitive.reader(|_| Some(&doc.blob));
            let positions = reader.read_positions().unwrap();
            positions.map(|p| Point3::from(p.map(f64::from))).collect()
        })
        .collect()
}

#[test]
fn animated_robots_draw_each_tube_where_it_is_exposed() {
    // Three tubes, each beyond the one around it: tube i from tube i−1's tip to its own.
    let (robot, shape) = three_tube_shape();
    let target = shape.tip.translation.vector.into();
    let scene = microkin_scene::targets_scene(&robot, &[(target, &shape)]).unwrap();
    let doc = Doc::read(&scene.to_glb().unwrap());
    let backbone: Vec<Point3<f64>> = shape.backbone.iter().map(|p| p.position()).collect();
    let tips: Vec<f64> = (0..3)
        .map(|i| shape.actuation.translations()[i] + robot.tubes()[i].length())
        .collect();
    for i in 1..3 {
        let meshes = mesh_positions(&doc, &format!("tube {i}"));
        assert_eq!(meshes.len(), 1);
        let radius = 0.5 * robot.tubes()[i].outer_diameter;
        for v in &meshes[0] {
            // The nearest backbone stretch is beyond the outer tube's tip.
            let exposed: Vec<Point3<f64>> = shape
                .backbone
                .iter()
                .filter(|p| p.s >= tips[i - 1] - 1e-9 && p.s <= tips[i] + 1e-9)
                .map(|p| p.position())
                .collect();
            let d = distance_to_polyline(v, &exposed);
            assert!(
                (d - radius).abs() < 0.01 * radius,
                "tube {i}: {d} vs {radius}"
            );
            assert!(distance_to_polyline(v, &backbone) > 0.99 * radius);
        }
    }
    // The snapping pair's tubes end together: the inner one is never seen, never drawn.
    let (pair, snap) = common::robot(common::SNAPPING);
    let curve = analyse_stability(&pair, &snap, &Options::default(), Some(360))
        .unwrap()
        .curve
        .unwrap();
    let sweep = microkin_scene::stability_scene(&pair, &snap, &curve, &Options::default());
    let doc = Doc::read(&sweep.unwrap().to_glb().unwrap());
    assert!(mesh_positions(&doc, "tube 1").is_empty());
    assert!(mesh_positions(&doc, "tube 0").len() >= 16);
}

#[test]
fn obstacles_and_their_closest_point_are_drawn() {
    let (robot, shape) = three_tube_shape();
    let obstacles = Obstacles::from_obj(common::OBSTACLE.as_bytes()).unwrap();
    let clearance = shape.clearance(&robot, &obstacles).unwrap();
    let scene = shape_scene(&robot, &shape, Some((&obstacles, Some(&clearance)))).unwrap();
    let doc = Doc::read(&scene.to_glb().unwrap());
    assert_eq!(doc.positions("obstacles").len(), obstacles.vertices().len());
    let marker = base_frame(&doc.world_of("closest obstacle point"), 1.0);
    assert!((marker - clearance.obstacle_point.coords).norm() < 1e-7);
}

#[test]
fn the_hexapod_platform_node_is_the_fk_pose() {
    let geometry = hexapod(common::H811);
    let truth = Pose::new(5.0, -3.0, 2.0, 4.0, -2.0, 10.0).to_isometry();
    let q = geometry.readings(&truth);
    let fk = geometry
        .forward(&q, &geometry.home().to_isometry())
        .unwrap();
    let legs = geometry.inverse(&fk.pose);
    let scene = pose_scene(
        &geometry,
        &fk.pose,
        &legs.violations,
        None,
        LengthUnit::Millimetre,
    );
    let doc = Doc::read(&scene.unwrap().to_glb().unwrap());
    let world = doc.world_of("platform");
    let position = base_frame(&world, 1e-3);
    assert!((position - fk.pose.translation.vector).norm() < 1e-9 * 1e3);
    let root = doc
        .world_of("microkin")
        .fixed_view::<3, 3>(0, 0)
        .into_owned()
        * 1e3;
    let rotation = root.transpose() * world.fixed_view::<3, 3>(0, 0).into_owned() * 1e3;
    let expected = fk.pose.rotation.to_rotation_matrix().into_inner();
    assert!((rotation - expected).abs().max() < 1e-6);
    // Leg i runs from A_i to the platform joint R·B_i + t.
    for i in 0..6 {
        let leg = doc.world_of(&format!("leg {}", i + 1));
        let from = base_frame(&leg, 1e-3);
        let to_world = leg.transform_point(&Point3::new(0.0, 0.0, 1.0));
        let to = Vector3::new(to_world.x, -to_world.z, to_world.y) / 1e-3;
        let joint = fk.pose * Point3::from(geometry.platform_joints()[i]);
        assert!((from - geometry.base_joints()[i]).norm() < 1e-4);
        assert!((to - joint.coords).norm() < 1e-4, "leg {}", i + 1);
    }
}

/// The base-frame ends of leg `i` as drawn in `world` (the unit cylinder's axis), in the
/// geometry's millimetres.
fn leg_ends(world: &nalgebra::Matrix4<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let top = world.transform_point(&Point3::new(0.0, 0.0, 1.0));
    let top = Vector3::new(top.x, -top.z, top.y) / 1e-3;
    (base_frame(world, 1e-3), top)
}

#[test]
fn the_move_animation_follows_the_path_between_its_keyframes() {
    let bora = hexapod(common::BORA);
    let from = bora.from_home([-5.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    // A long move with a large turn about an off-centre pivot, and a refused one.
    let cases = [
        bora.from_home([3.0, 6.0, 2.0, 0.0, 4.0, 5.0]),
        bora.from_home([12.0, -9.0, 4.0, 6.0, -5.0, 14.0]),
        bora.from_home([0.0, 0.0, 0.0, 0.0, 0.0, 40.0]),
    ];
    for to in cases {
        let path = bora.straight_move(hexapod_model::Frame::Base, &from, &to);
        let check = bora.validate_move(&path).unwrap();
        let end = check.first_violation.as_ref().map_or(1.0, |v| v.fraction);
        let scene = microkin_scene::move_scene(&bora, &path, &check, None, LengthUnit::Millimetre);
        let doc = Doc::read(&scene.unwrap().to_glb().unwrap());
        let size = bora.size();
        // 6 s; sampled off the keyframes too.
        for k in 0..=97 {
            let t = 6.0 * f64::from(k) / 97.0;
            let expected = path.platform_at(end * t / 6.0);
            let world = doc.world_at("platform", "move", t);
            let position = base_frame(&world, 1e-3);
            assert!(
                (position - expected.translation.vector).norm() < 1e-6 * size,
                "t = {t}: {position} vs {}",
                expected.translation.vector
            );
            for i in 0..6 {
                let (foot, top) = leg_ends(&doc.world_at(&format!("leg {}", i + 1), "move", t));
                let joint = expected * Point3::from(bora.platform_joints()[i]);
                assert!((foot - bora.base_joints()[i]).norm() < 1e-6 * size);
                assert!(
                    (top - joint.coords).norm() < 1.05e-4 * size,
                    "t = {t}, leg {}: {}",
                    i + 1,
                    (top - joint.coords).norm()
                );
            }
        }
        // A refused move stops at its first violation.
        let last = base_frame(&doc.world_at("platform", "move", 6.0), 1e-3);
        assert!((last - path.platform_at(end).translation.vector).norm() < 1e-6 * size);
        assert_eq!(check.first_violation.is_some(), end < 1.0);
    }
}

#[test]
fn the_sweep_has_one_keyframe_per_step_and_its_snap_at_the_fold() {
    let (robot, actuation) = robot(common::SNAPPING);
    let analysis = analyse_stability(&robot, &actuation, &Options::default(), Some(360)).unwrap();
    let curve = analysis.curve.as_deref().unwrap();
    assert_eq!(analysis.fold(), Some(true));
    let scene = microkin_scene::stability_scene(&robot, &actuation, curve, &Options::default());
    let doc = Doc::read(&scene.unwrap().to_glb().unwrap());
    let tracks = doc.keyframes("sweep", "tip");
    assert_eq!(tracks.len(), 2);
    for (_, times) in &tracks {
        assert_eq!(times.len(), curve.len());
    }
    // The fold: the last point before S first turns negative (the S-curve's own numbers).
    let fold = (0..curve.len() - 1)
        .find(|&k| curve[k].stability > 0.0 && curve[k + 1].stability <= 0.0)
        .unwrap();
    assert_eq!(fold_and_landing(curve).map(|f| f.0), Some(fold));
    let alpha0 = actuation.rotations()[0];
    let turn = nalgebra::Rotation3::from_axis_angle(
        &Vector3::z_axis(),
        alpha0 - curve[fold].outer_rotation,
    );
    let expected = turn * curve[fold].tip_frame.translation.vector;
    let snap = base_frame(&doc.world_of("snap"), 1.0);
    assert!((snap - expected).norm() < 1e-7, "{snap} vs {expected}");
    // The snap marker appears at the fold's keyframe.
    let shown = doc
        .gltf
        .nodes()
        .find(|n| n.name() == Some("snap"))
        .and_then(|n| n.children().next())
        .unwrap();
    let (_, times) = &doc.keyframes("sweep", "tip")[0];
    let animation = doc.gltf.animations().next().unwrap();
    let channel = animation
        .channels()
        .find(|c| c.target().node().index() == shown.index())
        .unwrap();
    let inputs: Vec<f32> = channel
        .reader(|_| Some(&doc.blob))
        .read_inputs()
        .unwrap()
        .collect();
    assert_eq!(
        inputs.last().map(|t| t.to_bits()),
        Some(times[fold].to_bits())
    );
}

#[test]
fn formats_follow_the_extension() {
    use std::path::Path;
    assert_eq!(
        SceneFormat::from_path(Path::new("a.GLB")),
        Ok(SceneFormat::Glb)
    );
    assert_eq!(
        SceneFormat::from_path(Path::new("a.gltf")),
        Ok(SceneFormat::Gltf)
    );
    assert!(SceneFormat::from_path(Path::new("a.obj")).is_err());
    let (robot, shape) = three_tube_shape();
    let text = shape_scene(&robot, &shape, None)
        .unwrap()
        .to_gltf()
        .unwrap();
    let gltf = gltf::Gltf::from_slice(&text).unwrap();
    let uri = gltf.buffers().next().map(|b| matches!(b.source(), gltf::buffer::Source::Uri(u) if u.starts_with("data:application/octet-stream;base64,")));
    assert_eq!(uri, Some(true));
}
