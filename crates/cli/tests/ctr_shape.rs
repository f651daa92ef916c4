//! End-to-end tests of `microkin ctr shape`: JSON keys, both models on the fixtures,
//! `--actuations`, outputs, and every validation error (exit 2, naming tube and field).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{TestEnv, fixture};

const TUBE0: &str = "(outer_diameter: 1.07e-3, inner_diameter: 0.77e-3, youngs_modulus: 80e9, poisson_ratio: 0.3, straight_length: 0.10, curved_length: 0.064, curvature: 14.4)";
const TUBE1: &str = "(outer_diameter: 0.65e-3, inner_diameter: 0.42e-3, youngs_modulus: 80e9, poisson_ratio: 0.3, straight_length: 0.15, curved_length: 0.05, curvature: 11.02)";

fn config(tube0: &str, tube1: &str, rotations: &str, translations: &str) -> String {
    format!(
        "(\n  tubes: [\n    {tube0},\n    {tube1},\n  ],\n  rotations: {rotations},\n  translations: {translations},\n)\n"
    )
}

fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn bending_json_has_the_contract_keys_and_spec_sections() {
    let env = TestEnv::new();
    let file = fixture("ctr-two-tube.ron");
    let json = env
        .run(&[
            "ctr",
            "shape",
            file.to_str().unwrap(),
            "--model",
            "bending",
            "--json",
        ])
        .json();
    assert_eq!(json["model"], "bending");
    for key in ["tip", "sections", "backbone"] {
        assert!(json.get(key).is_some(), "{key}");
    }
    let sections = json["sections"].as_array().unwrap();
    let ends: Vec<f64> = sections
        .iter()
        .map(|s| s["end"].as_f64().unwrap())
        .collect();
    for (got, want) in ends.iter().zip([0.08, 0.125, 0.144, 0.175]) {
        assert!((got - want).abs() < 1e-12, "{ends:?}");
    }
    assert_eq!(sections[3]["tubes"], serde_json::json!([1]));
    // 20 samples per section + the base point; the last backbone point is the tip.
    let backbone = json["backbone"].as_array().unwrap();
    assert_eq!(backbone.len(), 1 + 20 * 4);
    let last = f64s(backbone.last().unwrap());
    let tip = f64s(&json["tip"]["position"]);
    for k in 0..3 {
        assert!((last[k] - tip[k]).abs() < 1e-12);
    }
}

#[test]
fn torsion_json_reports_twist_stability_and_equilibria() {
    let env = TestEnv::new();
    let file = fixture("ctr-three-tube.ron");
    let json = env
        .run(&[
            "ctr",
            "shape",
            file.to_str().unwrap(),
            "--model",
            "torsion",
            "--json",
        ])
        .json();
    assert_eq!(json["model"], "torsion");
    assert_eq!(json["twist"].as_array().unwrap().len(), 3);
    assert!(json["stability"].as_f64().unwrap() > 0.0);
    assert!(json["equilibria"].as_u64().unwrap() >= 1);
    // Twisting moves the tip away from the bending-only answer.
    let bending = env
        .run(&[
            "ctr",
            "shape",
            file.to_str().unwrap(),
            "--model",
            "bending",
            "--json",
        ])
        .json();
    let (a, b) = (
        f64s(&json["tip"]["position"]),
        f64s(&bending["tip"]["position"]),
    );
    assert!((a[1] - b[1]).abs() > 1e-3);
}

#[test]
fn snapping_fixture_reports_several_equilibria() {
    let env = TestEnv::new();
    let file = fixture("ctr-snapping.ron");
    let json = env
        .run(&["ctr", "shape", file.to_str().unwrap(), "--json"])
        .json();
    assert_eq!(json["equilibria"].as_u64().unwrap(), 3);
    assert!(json["stability"].as_f64().unwrap() > 0.0);
    let all = json["all_equilibria"].as_array().unwrap();
    let energy = json["energy"].as_f64().unwrap();
    for e in all {
        let stable = e["stability"].as_f64().unwrap() > 0.0;
        assert!(!stable || e["energy"].as_f64().unwrap() >= energy - 1e-15);
    }
}

#[test]
fn svg_is_written_only_on_success() {
    let env = TestEnv::new();
    let file = fixture("ctr-three-tube.ron");
    let svg = env.path("shape.svg");
    let out = env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 0, "{out:?}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("tubes 0,1,2"));
    let bad = env.write("bad.ron", config(TUBE0, TUBE1, "[0.0]", "[-0.02, -0.025]"));
    let svg2 = env.path("never.svg");
    env.run(&[
        "ctr",
        "shape",
        bad.to_str().unwrap(),
        "--svg",
        svg2.to_str().unwrap(),
    ])
    .assert_input_error(&["rotations"]);
    assert!(!svg2.exists());
}

#[test]
fn actuations_rows_match_single_evaluations() {
    let env = TestEnv::new();
    let file = fixture("ctr-three-tube.ron");
    let csv = fixture("ctr-three-tube-actuations.csv");
    for model in ["bending", "torsion"] {
        let json = env
            .run(&[
                "ctr",
                "shape",
                file.to_str().unwrap(),
                "--model",
                model,
                "--actuations",
                csv.to_str().unwrap(),
                "--json",
            ])
            .json();
        let results = json["results"].as_array().unwrap();
        assert_eq!(results.len(), 40);
        // Row 1 (rotations 0, 0, 0) and row 40 (translations -0.05, -0.06, -0.07) against
        // single evaluations of files with those actuations.
        let text = std::fs::read_to_string(&file).unwrap();
        for (k, edited) in [
            (
                0,
                text.replace("rotations: [0.0, 2.0, 4.0]", "rotations: [0.0, 0.0, 0.0]"),
            ),
            (
                39,
                text.replace(
                    "translations: [-0.05, -0.07, -0.09]",
                    "translations: [-0.05, -0.06, -0.07]",
                ),
            ),
        ] {
            let row = env.write("row.ron", edited);
            let single = env
                .run(&[
                    "ctr",
                    "shape",
                    row.to_str().unwrap(),
                    "--model",
                    model,
                    "--json",
                ])
                .json();
            let (a, b) = (
                f64s(&results[k]["tip"]["position"]),
                f64s(&single["tip"]["position"]),
            );
            for c in 0..3 {
                assert!(
                    (a[c] - b[c]).abs() < 1e-9,
                    "{model} row {k}: {a:?} vs {b:?}"
                );
            }
        }
    }
}

#[test]
fn actuations_errors_name_the_line_and_column() {
    let env = TestEnv::new();
    let file = fixture("ctr-two-tube.ron");
    let csv = env.write(
        "a.csv",
        "rotation_0,rotation_1,translation_0,translation_1\n0,0,-0.02,-0.025\n0,x,-0.02,-0.025\n",
    );
    env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--actuations",
        csv.to_str().unwrap(),
    ])
    .assert_input_error(&["a.csv:3", "rotation_1"]);
    let csv = env.write(
        "b.csv",
        "rotation_0,rotation_1,translation_0,translation_1\n0,0,-0.02,-0.025\n0,0,0.01,-0.025\n",
    );
    env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--actuations",
        csv.to_str().unwrap(),
    ])
    .assert_input_error(&["b.csv:3", "translations[0]"]);
    let csv = env.write("c.csv", "rotation_0,translation_0\n0,0\n");
    env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--actuations",
        csv.to_str().unwrap(),
    ])
    .assert_input_error(&["c.csv:1", "rotation_1"]);
}

#[test]
fn every_validation_error_exits_2_naming_tube_and_field() {
    let env = TestEnv::new();
    let rot = "[0.0, 0.0]";
    let tr = "[-0.02, -0.025]";
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            config(
                TUBE0,
                &TUBE1.replace("inner_diameter: 0.42e-3", "inner_diameter: 0.7e-3"),
                rot,
                tr,
            ),
            vec!["tubes[1].inner_diameter", "bad.ron:4:"],
        ),
        (
            config(
                &TUBE0.replace("inner_diameter: 0.77e-3", "inner_diameter: 0.6e-3"),
                TUBE1,
                rot,
                tr,
            ),
            vec!["tubes[1].outer_diameter", "tubes[0]", "bore"],
        ),
        (
            config(
                TUBE0,
                &TUBE1.replace("youngs_modulus: 80e9", "youngs_modulus: 0"),
                rot,
                tr,
            ),
            vec!["tubes[1].youngs_modulus"],
        ),
        (
            config(
                &TUBE0.replace("poisson_ratio: 0.3", "poisson_ratio: 0.5"),
                TUBE1,
                rot,
                tr,
            ),
            vec!["tubes[0].poisson_ratio", "bad.ron:3:"],
        ),
        (
            config(
                &TUBE0.replace("poisson_ratio: 0.3", "poisson_ratio: -1.0"),
                TUBE1,
                rot,
                tr,
            ),
            vec!["tubes[0].poisson_ratio"],
        ),
        (
            config(
                TUBE0,
                &TUBE1.replace("straight_length: 0.15", "straight_length: -0.15"),
                rot,
                tr,
            ),
            vec!["tubes[1].straight_length"],
        ),
        (
            config(
                TUBE0,
                &TUBE1.replace("curved_length: 0.05", "curved_length: NaN"),
                rot,
                tr,
            ),
            vec!["tubes[1].curved_length"],
        ),
        (
            config(
                &TUBE0.replace("curvature: 14.4", "curvature: -14.4"),
                TUBE1,
                rot,
                tr,
            ),
            vec!["tubes[0].curvature"],
        ),
        (
            config(
                &TUBE0.replace("curvature: 14.4", "curvature: inf"),
                TUBE1,
                rot,
                tr,
            ),
            vec!["tubes[0].curvature", "inf"],
        ),
        (
            config(
                &TUBE0.replace("outer_diameter: 1.07e-3", "outer_diameter: -1"),
                TUBE1,
                rot,
                tr,
            ),
            vec!["tubes[0].outer_diameter"],
        ),
        (
            config(TUBE0, TUBE1, "[0.0, NaN]", tr),
            vec!["rotations[1]", "tubes[1]", "bad.ron:6:"],
        ),
        (
            config(TUBE0, TUBE1, rot, "[0.01, -0.025]"),
            vec!["translations[0]", "β ≤ 0"],
        ),
        (
            config(TUBE0, TUBE1, rot, "[-0.03, -0.02]"),
            vec!["translations[1]", "tubes[1]", "in front of", "tubes[0]"],
        ),
        (
            config(TUBE0, TUBE1, rot, "[-0.02, -0.06]"),
            vec!["translations[1]", "tip of tubes[1]", "behind", "tubes[0]"],
        ),
        (
            config(TUBE0, TUBE1, "[0.0]", tr),
            vec!["rotations", "expected 2", "got 1"],
        ),
        (
            config(TUBE0, TUBE1, rot, "[-0.02, -0.025, 0.0]"),
            vec!["translations", "expected 2", "got 3"],
        ),
        (
            config(
                TUBE0,
                &TUBE1.replace("curvature: 11.02", "curvature: 11.02, colour: 3"),
                rot,
                tr,
            ),
            vec!["colour", "bad.ron:4:"],
        ),
        (
            config(TUBE0, &TUBE1.replace("curvature: 11.02", ""), rot, tr),
            vec!["curvature", "bad.ron:"],
        ),
        (
            "( tubes: [], rotations: [], translations: [] )".to_owned(),
            vec!["tubes", "at least one"],
        ),
    ];
    for (text, needles) in cases {
        let file = env.write("bad.ron", &text);
        for command in ["shape", "stability"] {
            let out = env.run(&["ctr", command, file.to_str().unwrap()]);
            let mut all = needles.clone();
            all.push("bad.ron");
            out.assert_input_error(&all);
        }
    }
}

#[test]
fn empty_garbage_and_missing_files() {
    let env = TestEnv::new();
    let empty = env.write("empty.ron", "");
    env.run(&["ctr", "shape", empty.to_str().unwrap()])
        .assert_input_error(&["empty.ron", "empty"]);
    let garbage = env.write("garbage.ron", [0u8, 159, 146, 150, 255, 0, 12, 200]);
    env.run(&["ctr", "shape", garbage.to_str().unwrap()])
        .assert_input_error(&["garbage.ron"]);
    env.run(&["ctr", "stability", "missing.ron"])
        .assert_input_error(&["missing.ron"]);
}

/// The enclosed volume of an OBJ mesh (divergence theorem), parsed here.
fn obj_volume(text: &str) -> f64 {
    let mut vertices = Vec::new();
    let mut volume = 0.0;
    for line in text.lines() {
        let mut parts = line.split_whitespace();
        match parts.next() {
            Some("v") => {
                let v: Vec<f64> = parts.map(|x| x.parse().unwrap()).collect();
                vertices.push([v[0], v[1], v[2]]);
            }
            Some("f") => {
                let idx: Vec<usize> = parts
                    .map(|x| x.split('/').next().unwrap().parse::<usize>().unwrap() - 1)
                    .collect();
                let (a, b, c) = (vertices[idx[0]], vertices[idx[1]], vertices[idx[2]]);
                volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                    + a[2] * (b[0] * c[1] - b[1] * c[0]))
                    / 6.0;
            }
            _ => {}
        }
    }
    volume
}

#[test]
fn mesh_sweeps_each_tube_over_its_exposed_extent() {
    let env = TestEnv::new();
    let file = fixture("ctr-three-tube.ron");
    let mesh = env.path("robot.obj");
    for model in ["bending", "torsion"] {
        let out = env.run(&[
            "ctr",
            "shape",
            file.to_str().unwrap(),
            "--model",
            model,
            "--mesh",
            mesh.to_str().unwrap(),
        ]);
        assert_eq!(out.status, 0, "{out:?}");
        let volume = obj_volume(&std::fs::read_to_string(&mesh).unwrap());
        // Tube i is exposed on [0, β_i + L_i]: 0.11, 0.13 and 0.17 m (the fixture).
        let annulus = |od: f64, id: f64| std::f64::consts::PI * (od * od - id * id) / 4.0;
        let want = annulus(2.2e-3, 1.9e-3) * 0.11
            + annulus(1.7e-3, 1.4e-3) * 0.13
            + annulus(1.2e-3, 0.9e-3) * 0.17;
        // A 24-gon has 1.1% less area than its circle.
        assert!(
            (volume / want - 0.989).abs() < 0.01,
            "{model}: {volume} vs {want}"
        );
    }
    let stl = env.path("robot.stl");
    env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--mesh",
        stl.to_str().unwrap(),
    ]);
    assert!(std::fs::metadata(&stl).unwrap().len() > 84);
    env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--mesh",
        "robot.ply",
    ])
    .assert_input_error(&["robot.ply", ".obj or .stl"]);
}

#[test]
fn actuations_on_a_snapping_design_search_every_row() {
    // The design can snap, so rows are not warm-started: each reports its own count, and
    // the rotations near anti-alignment have three equilibria.
    let env = TestEnv::new();
    let file = fixture("ctr-snapping.ron");
    let csv = env.write(
        "a.csv",
        "rotation_0,rotation_1,translation_0,translation_1\n0,0,-0.05,-0.05\n0,3.0,-0.05,-0.05\n0,3.1,-0.05,-0.05\n",
    );
    let json = env
        .run(&[
            "ctr",
            "shape",
            file.to_str().unwrap(),
            "--actuations",
            csv.to_str().unwrap(),
            "--json",
        ])
        .json();
    let counts: Vec<u64> = json["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["equilibria"].as_u64().unwrap())
        .collect();
    assert_eq!(counts, vec![1, 3, 3]);
    for r in json["results"].as_array().unwrap() {
        assert!(r["stability"].as_f64().unwrap() > 0.0);
    }
}
