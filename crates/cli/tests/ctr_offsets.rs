//! The actuations `ctr ik` and `ctr workspace --out` print for a robot file with actuator
//! offsets are the ones to command: `ctr shape` of the same file, which adds the offsets,
//! puts the tip where they said.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, f64_of as f, fixture};

/// The three-tube fixture with rotation and translation offsets.
fn with_offsets(env: &TestEnv) -> String {
    let base = std::fs::read_to_string(fixture("ctr-three-tube.ron")).unwrap();
    let body = base.trim_end().trim_end_matches(')');
    let path = env.write(
        "with.ron",
        format!(
            "{body}  rotation_offsets: [0.03, -0.05, 0.02],\n  \
             translation_offsets: [1.0e-3, -2.0e-3, 0.5e-3],\n)\n"
        ),
    );
    path.to_str().unwrap().to_owned()
}

/// The tips `ctr shape ROBOT --actuations` gives for `rows` (rotations, translations).
fn shape_tips(env: &TestEnv, robot: &str, model: &str, rows: &[Vec<f64>]) -> Vec<[f64; 3]> {
    let mut csv = String::from(
        "rotation_0,rotation_1,rotation_2,translation_0,translation_1,translation_2\n",
    );
    for r in rows {
        let cells: Vec<String> = r.iter().map(|v| format!("{v:e}")).collect();
        csv.push_str(&(cells.join(",") + "\n"));
    }
    let path = env.write("commanded.csv", csv);
    let json = env
        .run(&[
            "ctr",
            "shape",
            robot,
            "--model",
            model,
            "--actuations",
            path.to_str().unwrap(),
            "--json",
        ])
        .json();
    json["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| std::array::from_fn(|k| f(&r["tip"]["position"][k])))
        .collect()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

#[test]
fn ik_prints_the_actuation_to_command() {
    let env = TestEnv::new();
    let robot = with_offsets(&env);
    let target = [0.02, 0.01, 0.15];
    for model in ["bending", "torsion"] {
        let json = env
            .run(&[
                "ctr",
                "ik",
                &robot,
                "--model",
                model,
                "--target",
                "0.02,0.01,0.15",
                "--json",
            ])
            .json();
        assert_eq!(json["reached"], true);
        let commanded = [numbers(&json["rotations"]), numbers(&json["translations"])].concat();
        let tip = shape_tips(&env, &robot, model, &[commanded])[0];
        for k in 0..3 {
            assert!(
                (tip[k] - target[k]).abs() < 1e-6,
                "{model}: tip {tip:?} vs target {target:?}"
            );
        }
    }
}

#[test]
fn the_workspace_cloud_lists_the_actuations_to_command() {
    let env = TestEnv::new();
    let robot = with_offsets(&env);
    let cloud = env.path("cloud.csv");
    env.run(&[
        "ctr",
        "workspace",
        &robot,
        "--samples",
        "16",
        "--model",
        "bending",
        "--out",
        cloud.to_str().unwrap(),
        "--json",
    ])
    .json();
    let text = std::fs::read_to_string(&cloud).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut rows = Vec::new();
    let mut tips = Vec::new();
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let cell = |name: &str| -> f64 { cells[column(name)].parse().unwrap() };
        let names = [
            "rotation_0",
            "rotation_1",
            "rotation_2",
            "translation_0",
            "translation_1",
            "translation_2",
        ];
        rows.push(names.iter().map(|n| cell(n)).collect::<Vec<f64>>());
        tips.push([cell("x"), cell("y"), cell("z")]);
    }
    assert!(rows.len() >= 8, "{} samples kept", rows.len());
    for (a, b) in shape_tips(&env, &robot, "bending", &rows).iter().zip(&tips) {
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-9, "{a:?} vs {b:?}");
        }
    }
}
