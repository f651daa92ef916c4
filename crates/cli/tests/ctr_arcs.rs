//! End-to-end tests of `microkin ctr arcs` and of the input errors every command shares.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::TestEnv;

const TWO_ARCS: &str = "( arcs: [ (curvature: 10.0, bending_direction: 0.0, length: 0.1),
          (curvature: 0.0,  bending_direction: 1.0, length: 0.01) ] )";

#[test]
fn tip_matches_webster_jones_test_value() {
    let env = TestEnv::new();
    let file = env.write("arcs.ron", TWO_ARCS);
    let json = env
        .run(&["ctr", "arcs", file.to_str().unwrap(), "--json"])
        .json();
    let p = &json["tip"]["position"];
    // T(10, 0, 0.1): p = (0.0459698, 0, 0.0841471), R = Ry(1 rad); then 0.01 m straight.
    assert!((p[0].as_f64().unwrap() - (0.045_969_769_413_186 + 0.01 * 1f64.sin())).abs() < 1e-12);
    assert!(
        (p[2].as_f64().unwrap() - (0.084_147_098_480_789_65 + 0.01 * 1f64.cos())).abs() < 1e-12
    );
    assert_eq!(json["frames"].as_array().unwrap().len(), 2);
}

#[test]
fn ron_syntax_error_gives_line_and_column() {
    let env = TestEnv::new();
    let file = env.write("bad.ron", "(\n  arcs: [ (curvature: 1.0 \n");
    let out = env.run(&["ctr", "arcs", file.to_str().unwrap()]);
    out.assert_input_error(&["bad.ron:2:"]);
}

#[test]
fn unknown_field_is_named() {
    let env = TestEnv::new();
    let file = env.write(
        "bad.ron",
        "( arcs: [ (curvature: 1.0, bending_direction: 0.0, length: 0.1, colour: 3) ] )",
    );
    env.run(&["ctr", "arcs", file.to_str().unwrap()])
        .assert_input_error(&["bad.ron:1:", "colour"]);
}

#[test]
fn missing_field_is_named() {
    let env = TestEnv::new();
    let file = env.write(
        "bad.ron",
        "( arcs: [ (curvature: 1.0, bending_direction: 0.0) ] )",
    );
    env.run(&["ctr", "arcs", file.to_str().unwrap()])
        .assert_input_error(&["bad.ron:1:", "length"]);
}

#[test]
fn negative_and_non_finite_lengths_are_named() {
    let env = TestEnv::new();
    for (value, shown) in [("-0.1", "-0.1"), ("NaN", "NaN"), ("inf", "inf")] {
        let file = env.write(
            "bad.ron",
            format!("( arcs: [ (curvature: 1.0, bending_direction: 0.0, length: 0.1), (curvature: 1.0, bending_direction: 0.0, length: {value}) ] )"),
        );
        env.run(&["ctr", "arcs", file.to_str().unwrap()])
            .assert_input_error(&["bad.ron", "arcs[1].length", shown]);
    }
}

#[test]
fn empty_file_binary_garbage_and_missing_file() {
    let env = TestEnv::new();
    let empty = env.write("empty.ron", "");
    env.run(&["ctr", "arcs", empty.to_str().unwrap()])
        .assert_input_error(&["empty.ron", "empty"]);
    let garbage = env.write("garbage.ron", [0u8, 159, 146, 150, 255, 0, 12, 200]);
    env.run(&["ctr", "arcs", garbage.to_str().unwrap()])
        .assert_input_error(&["garbage.ron"]);
    env.run(&["ctr", "arcs", "does-not-exist.ron"])
        .assert_input_error(&["does-not-exist.ron"]);
}

#[test]
fn svg_is_written_only_on_success() {
    let env = TestEnv::new();
    let good = env.write("arcs.ron", TWO_ARCS);
    let svg = env.path("out.svg");
    let ok = env.run(&[
        "ctr",
        "arcs",
        good.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(ok.status, 0, "{ok:?}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let bad = env.write("bad.ron", "( arcs: [ (curvature: 1.0 ");
    let fresh = env.path("fresh.svg");
    env.run(&[
        "ctr",
        "arcs",
        bad.to_str().unwrap(),
        "--svg",
        fresh.to_str().unwrap(),
    ])
    .assert_input_error(&["bad.ron"]);
    assert!(!fresh.exists());
}
