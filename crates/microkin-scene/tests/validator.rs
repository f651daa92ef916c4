//! Every kind of scene passes the Khronos glTF-Validator with no error and no warning
//! (`tests/js/validate.mjs`), as GLB and as glTF.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;
#[path = "common/node.rs"]
mod node;

use common::{hexapod, robot};
use ctr_mechanics::{
    ActuationSpace, ModelKind, Obstacles, Options, PointSequence, Sequence, Workspace,
    analyse_stability, solve_shape,
};
use hexapod_model::{Frame, Pose, WorkspaceOptions};
use microkin_scene::{LengthUnit, Scene, SceneFormat};

/// Every kind of scene, named.
fn scenes() -> Vec<(&'static str, Scene)> {
    let (three, actuation) = robot(common::THREE_TUBE);
    let options = Options::default();
    let shape = solve_shape(&three, &actuation, &ModelKind::Torsion, &options).unwrap();
    let obstacles = Obstacles::from_obj(common::OBSTACLE.as_bytes()).unwrap();
    let clearance = shape.clearance(&three, &obstacles);
    let (snapping, snap_actuation) = robot(common::SNAPPING);
    let analysis = analyse_stability(&snapping, &snap_actuation, &options, Some(360)).unwrap();
    let curve = analysis.curve.unwrap();
    let space = ActuationSpace::new(&three).unwrap();
    let sequence = PointSequence::new(Sequence::Sobol, space.dimension());
    let workspace = Workspace::new(&three, space, sequence, &ModelKind::Bending, &options);
    let summary = workspace.compute(256, None, &|| {}).unwrap();
    let mut moved = actuation;
    moved.translations_mut()[2] -= 0.005;
    let second = solve_shape(&three, &moved, &ModelKind::Torsion, &options).unwrap();
    let targets = [
        (shape.tip.translation.vector.into(), &shape),
        (second.tip.translation.vector.into(), &second),
    ];
    let h811 = hexapod(common::H811);
    let far = Pose::new(40.0, 0.0, 0.0, 0.0, 0.0, 0.0).to_isometry();
    let violations = h811.inverse(&far).violations;
    assert!(!violations.is_empty());
    let bora = hexapod(common::BORA);
    let path = bora.straight_move(
        Frame::Base,
        &bora.home().to_isometry(),
        &Pose::new(0.0, 0.0, 200.0, 0.0, 0.0, 0.0).to_isometry(),
    );
    let check = bora.validate_move(&path).unwrap();
    assert!(check.first_violation.is_some());
    let ws_options = WorkspaceOptions {
        orientation: bora.home().to_isometry().rotation,
        angular_step: 12.0,
        leg_diameter: None,
        load: None,
    };
    let ws = bora.workspace(&ws_options).unwrap();
    let chain = ctr_kinematics::ArcChain::new(
        &[ctr_kinematics::Arc {
            curvature: 10.0,
            bending_direction: 0.0,
            length: 0.05,
        }],
        ctr_kinematics::Directions::Relative,
    )
    .unwrap();
    let samples = chain.sample(20);
    vec![
        (
            "shape",
            microkin_scene::shape_scene(&three, &shape, Some((&obstacles, clearance.as_ref())))
                .unwrap(),
        ),
        (
            "arcs",
            microkin_scene::arcs_scene(&samples, &chain.tip(), 0.5e-3).unwrap(),
        ),
        (
            "stability",
            microkin_scene::stability_scene(&snapping, &snap_actuation, &curve, &options).unwrap(),
        ),
        (
            "workspace",
            microkin_scene::ctr_workspace_scene(&summary, Some(&obstacles)).unwrap(),
        ),
        (
            "targets",
            microkin_scene::targets_scene(&three, &targets).unwrap(),
        ),
        (
            "hexapod-pose",
            microkin_scene::pose_scene(&h811, &far, &violations, Some(8.0), LengthUnit::Millimetre)
                .unwrap(),
        ),
        (
            "hexapod-move",
            microkin_scene::move_scene(&bora, &path, &check, None, LengthUnit::Millimetre).unwrap(),
        ),
        (
            "hexapod-workspace",
            microkin_scene::hexapod_workspace_scene(
                &bora,
                &ws_options,
                &ws,
                LengthUnit::Millimetre,
            )
            .unwrap(),
        ),
    ]
}

#[test]
fn every_scene_passes_the_gltf_validator() {
    let Some(js) = node::js_dir() else { return };
    let dir = std::env::temp_dir().join(format!("microkin-scene-validator-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut files = Vec::new();
    for (name, scene) in scenes() {
        let glb = dir.join(format!("{name}.glb"));
        std::fs::write(&glb, scene.encode(SceneFormat::Glb).unwrap()).unwrap();
        files.push(glb);
    }
    let (three, actuation) = robot(common::THREE_TUBE);
    let shape = solve_shape(&three, &actuation, &ModelKind::Bending, &Options::default()).unwrap();
    let gltf = dir.join("shape.gltf");
    let scene = microkin_scene::shape_scene(&three, &shape, None).unwrap();
    std::fs::write(&gltf, scene.encode(SceneFormat::Gltf).unwrap()).unwrap();
    files.push(gltf);
    let report = node::run(&js, "validate.mjs", &files);
    println!("{report}");
    assert_eq!(report.lines().count(), files.len());
    std::fs::remove_dir_all(&dir).unwrap();
}
