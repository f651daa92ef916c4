//! End-to-end tests of `microkin fit arcs`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, fixture};

#[test]
fn tube_fixture_is_two_sections() {
    let env = TestEnv::new();
    let file = fixture("tube-points.csv");
    let json = env
        .run(&["fit", "arcs", file.to_str().unwrap(), "--json"])
        .json();
    let sections = json["sections"].as_array().unwrap();
    assert_eq!(sections.len(), 2, "{json}");
    // The fixture: 20 mm straight, then 35 mm at 0.025 /mm, σ = 0.03 mm.
    let k = |j: usize, key: &str| sections[j][key].as_f64().unwrap();
    assert!(k(0, "curvature").abs() < 4.0 * k(0, "curvature_std"));
    assert!((k(1, "curvature") - 0.025).abs() < 4.0 * k(1, "curvature_std"));
    assert!((k(0, "length") + k(1, "length") - 55.0).abs() < 0.2);
    assert_eq!(sections[0]["first"], 0);
    assert_eq!(sections[1]["last"], 44);
    assert!(json["rms_residual"].as_f64().unwrap() < 0.04);
    let fixed = env
        .run(&[
            "fit",
            "arcs",
            file.to_str().unwrap(),
            "--sections",
            "3",
            "--json",
        ])
        .json();
    assert_eq!(fixed["sections"].as_array().unwrap().len(), 3);
}

#[test]
fn bad_inputs() {
    let env = TestEnv::new();
    let few = env.write("few.csv", "x,y\n0,0\n1,0\n2,0\n3,0\n4,1\n");
    env.run(&["fit", "arcs", few.to_str().unwrap(), "--sections", "2"])
        .assert_input_error(&["few.csv", "at least 6"]);
    let file = fixture("tube-points.csv");
    let out = env.run(&["fit", "arcs", file.to_str().unwrap(), "--sections", "zero"]);
    assert_eq!(out.status, 2, "{out:?}");
    assert!(out.stderr.contains("auto"), "{out:?}");
    let cell = env.write("cell.csv", "x,y\n0,0\n1,0\n2,x\n3,0\n4,1\n");
    env.run(&["fit", "arcs", cell.to_str().unwrap()])
        .assert_input_error(&["cell.csv:4", "`y`"]);
}

#[test]
fn svg_is_written() {
    let env = TestEnv::new();
    let file = fixture("tube-points.csv");
    let svg = env.path("arcs.svg");
    let out = env.run(&[
        "fit",
        "arcs",
        file.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 0, "{out:?}");
    assert!(
        std::fs::read_to_string(&svg)
            .unwrap()
            .contains("breakpoints")
    );
}
