//! `--gltf` and `--html` through the command line: the scene's `tip` and `platform` are the
//! JSON's, the sweep has one keyframe per S-curve point and shows its snap at the fold of
//! the `--sweep-csv`, failures write nothing (a refused move writes its scene, up to the
//! violation, and no trajectory); the demo's GLBs pass the Khronos
//! glTF-Validator and its HTML views draw in headless Chromium (screenshots into
//! `$MICROKIN_SCREENSHOTS`, else the demo folder).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;
#[path = "../../microkin-scene/tests/common/node.rs"]
mod node;
#[path = "../../microkin-scene/tests/common/mod.rs"]
mod scene;

use common::{TestEnv, f64_of, fixture_arg};
use nalgebra::Vector3;
use scene::{Doc, base_frame};

fn vector(v: &serde_json::Value) -> Vector3<f64> {
    Vector3::new(f64_of(&v[0]), f64_of(&v[1]), f64_of(&v[2]))
}

#[test]
fn the_shape_scenes_tip_is_the_json_tip() {
    let env = TestEnv::new();
    let glb = env.path("shape.glb");
    let html = env.path("shape.html");
    let out = env.run(&[
        "ctr",
        "shape",
        &fixture_arg("ctr-three-tube.ron"),
        "--json",
        "--gltf",
        glb.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
    ]);
    let json = out.json();
    let tip = vector(&json["tip"]["position"]);
    let doc = Doc::read(&std::fs::read(&glb).unwrap());
    let got = base_frame(&doc.world_of("tip"), 1.0);
    assert!((got - tip).norm() < 1e-9, "{got} vs {tip}");
    for i in 0..3 {
        doc.node(&format!("tube {i}"));
    }
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("<canvas") && page.contains("ctr shape: "));
    assert!(!page.contains("http://") && !page.contains("https://"));
}

#[test]
fn the_sweep_has_a_keyframe_per_point_and_snaps_at_the_csv_fold() {
    let env = TestEnv::new();
    let glb = env.path("sweep.glb");
    let csv = env.path("sweep.csv");
    let out = env.run(&[
        "ctr",
        "stability",
        &fixture_arg("ctr-snapping.ron"),
        "--json",
        "--gltf",
        glb.to_str().unwrap(),
        "--sweep-csv",
        csv.to_str().unwrap(),
    ]);
    let json = out.json();
    assert_eq!(json["sweep"]["fold"], true);
    let points = json["sweep"]["points"].as_u64().unwrap() as usize;
    let doc = Doc::read(&std::fs::read(&glb).unwrap());
    let tracks = doc.keyframes("sweep", "tip");
    assert!(tracks.iter().all(|(_, t)| t.len() == points));
    let text = std::fs::read_to_string(&csv).unwrap();
    let stability: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(stability.len(), points);
    let fold = stability
        .windows(2)
        .position(|w| w[0] > 0.0 && w[1] <= 0.0)
        .unwrap();
    let marker = doc.node("snap").children().next().unwrap();
    let animation = doc.gltf.animations().next().unwrap();
    let channel = animation
        .channels()
        .find(|c| c.target().node().index() == marker.index())
        .unwrap();
    let appears = channel
        .reader(|_| Some(&doc.blob))
        .read_inputs()
        .unwrap()
        .last()
        .unwrap();
    assert_eq!(appears.to_bits(), tracks[0].1[fold].to_bits());
}

#[test]
fn the_fk_scenes_platform_is_the_json_pose() {
    let env = TestEnv::new();
    let glb = env.path("fk.glb");
    let out = env.run(&[
        "hexapod",
        "fk",
        &fixture_arg("hexapod-h811.ron"),
        "--legs",
        "2,1,0.5,-1,0,1",
        "--json",
        "--gltf",
        glb.to_str().unwrap(),
    ]);
    let json = out.json();
    let pose = &json["pose"];
    let t = Vector3::new(f64_of(&pose[0]), f64_of(&pose[1]), f64_of(&pose[2]));
    let doc = Doc::read(&std::fs::read(&glb).unwrap());
    let got = base_frame(&doc.world_of("platform"), 1e-3);
    assert!((got - t).norm() < 1e-6, "{got} vs {t}"); // mm: 1e-9 m
    let metres = env.path("fk-m.glb");
    env.run(&[
        "hexapod",
        "fk",
        &fixture_arg("hexapod-h811.ron"),
        "--legs",
        "2,1,0.5,-1,0,1",
        "--gltf",
        metres.to_str().unwrap(),
        "--length-unit",
        "m",
    ]);
    let doc = Doc::read(&std::fs::read(&metres).unwrap());
    assert!((base_frame(&doc.world_of("platform"), 1.0) - t).norm() < 1e-6);
}

#[test]
fn failed_commands_and_unknown_formats_write_no_scene() {
    let env = TestEnv::new();
    let glb = env.path("x.glb");
    let html = env.path("x.html");
    // Three tubes have no S-curve: bad input.
    env.run(&[
        "ctr",
        "stability",
        &fixture_arg("ctr-three-tube.ron"),
        "--gltf",
        glb.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
    ])
    .assert_input_error(&["two"]);
    let obj = env.path("x.obj");
    env.run(&[
        "ctr",
        "shape",
        &fixture_arg("ctr-two-tube.ron"),
        "--gltf",
        obj.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
    ])
    .assert_input_error(&["x.obj", ".glb or .gltf"]);
    // A scene shows one pose.
    let poses = env.write("poses.csv", "tx,ty,tz,rx,ry,rz\n0,0,0,0,0,0\n1,0,0,0,0,0\n");
    env.run(&[
        "hexapod",
        "ik",
        &fixture_arg("hexapod-h811.ron"),
        "--poses",
        poses.to_str().unwrap(),
        "--gltf",
        glb.to_str().unwrap(),
    ])
    .assert_input_error(&["--poses"]);
    for path in [&glb, &html, &obj] {
        assert!(!path.exists(), "{} was written", path.display());
    }
}

#[test]
fn a_refused_move_writes_its_scene_to_the_violation_and_no_trajectory() {
    let env = TestEnv::new();
    let glb = env.path("refused.glb");
    let csv = env.path("q.csv");
    // From −10° to 20° about z in the user frame: rz leaves its travel at 15°.
    let out = env.run(&[
        "hexapod",
        "move",
        &fixture_arg("hexapod-bora-controller.ron"),
        "--frame",
        "user",
        "--from",
        "0,0,0,0,0,-10",
        "--to",
        "0,0,0,0,0,20",
        "--speed",
        "5,2",
        "--out",
        csv.to_str().unwrap(),
        "--gltf",
        glb.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status, 1, "{}", out.stderr);
    assert!(
        out.stderr.contains("refused") && out.stderr.contains("the scene shows"),
        "{}",
        out.stderr
    );
    assert!(!csv.exists(), "a refused move wrote its trajectory");
    let json: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    assert!((f64_of(&json["first_violation"]["fraction"]) - 25.0 / 30.0).abs() < 1e-6);
    let doc = Doc::read(&std::fs::read(&glb).unwrap());
    assert!(doc.names().iter().any(|n| n == "first violation"));
    // The animation ends at the first violation: the platform turned by 15° from home
    // (the user frame's z is the base's), where it started at −10°.
    let turn = |t: f64| {
        let world = doc.world_at("platform", "move", t);
        let x = world.fixed_view::<3, 1>(0, 0);
        // Base-frame x axis of the platform: (x, z, −y) in the scene.
        -x[2].atan2(x[0]).to_degrees()
    };
    assert!((turn(0.0) + 10.0).abs() < 1e-3, "{}", turn(0.0));
    assert!((turn(6.0) - 15.0).abs() < 1e-3, "{}", turn(6.0));
}

#[test]
fn the_demos_scenes_validate_and_draw_in_a_browser() {
    let env = TestEnv::new();
    let dir = env.path("demo");
    let out = env.run(&["demo", "--out", dir.to_str().unwrap()]);
    assert!(out.status == 0, "{}", out.stderr);
    let mut glbs = Vec::new();
    let mut pages = Vec::new();
    for stem in ["ctr-shape-torsion", "ctr-stability-sweep", "hexapod-move"] {
        let glb = dir.join(format!("{stem}.glb"));
        let html = dir.join(format!("{stem}.html"));
        let size = std::fs::metadata(&html).unwrap().len();
        assert!(size < 1_500_000, "{}: {size} bytes", html.display());
        println!(
            "{}: {} bytes, {}: {size} bytes",
            glb.display(),
            std::fs::metadata(&glb).unwrap().len(),
            html.display()
        );
        glbs.push(glb);
        pages.push(html);
    }
    let Some(js) = node::js_dir() else { return };
    println!("{}", node::run(&js, "validate.mjs", &glbs));
    let shots =
        std::env::var_os("MICROKIN_SCREENSHOTS").map_or(dir.clone(), std::path::PathBuf::from);
    let mut args = vec![shots];
    args.extend(pages);
    println!("{}", node::run(&js, "browser.mjs", &args));
}
