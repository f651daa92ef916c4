//! End-to-end tests of `microkin fit circle`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]
// Straight lines report a curvature of exactly 0.
#![allow(clippy::float_cmp)]

mod common;

use common::{TestEnv, f64_of as f, fixture};

const GANDER: &str = "x,y\n1,7\n2,6\n5,8\n7,7\n9,5\n3,7\n";

#[test]
fn gander_golub_strebel_geometric_and_kasa() {
    let env = TestEnv::new();
    let file = env.write("points.csv", GANDER);
    let json = env
        .run(&["fit", "circle", file.to_str().unwrap(), "--json"])
        .json();
    assert_eq!(json["method"], "geometric");
    assert_eq!(json["points"], 6);
    assert!((f(&json["center"][0]) - 4.7398).abs() < 5e-5);
    assert!((f(&json["center"][1]) - 2.9835).abs() < 5e-5);
    assert!((f(&json["radius"]) - 4.7142).abs() < 5e-5);
    assert!((f(&json["curvature"]) - 1.0 / 4.7142).abs() < 1e-5);
    for key in [
        "radius_std",
        "curvature_std",
        "rms_residual",
        "max_residual",
        "angular_span",
    ] {
        assert!(f(&json[key]) > 0.0, "{key}");
    }
    assert_eq!(json["center_std"].as_array().unwrap().len(), 2);
    let kasa = env
        .run(&[
            "fit",
            "circle",
            file.to_str().unwrap(),
            "--method",
            "kasa",
            "--json",
        ])
        .json();
    assert!((f(&kasa["center"][0]) - 4.7423).abs() < 5e-5);
    assert!((f(&kasa["center"][1]) - 3.8351).abs() < 5e-5);
    assert!((f(&kasa["radius"]) - 4.1088).abs() < 5e-5);
}

#[test]
fn scaling_reference_and_flip() {
    let env = TestEnv::new();
    let file = env.write("points.csv", GANDER);
    let path = file.to_str().unwrap();
    let scaled = env
        .run(&["fit", "circle", path, "--scale", "0.5", "--json"])
        .json();
    assert!((f(&scaled["radius"]) - 0.5 * 4.7142).abs() < 5e-5);
    // Reference points 20 px apart are 10 mm: the same scale of 0.5.
    let reference = env
        .run(&[
            "fit",
            "circle",
            path,
            "--reference",
            "0,0,12,16,10",
            "--flip-y",
            "--json",
        ])
        .json();
    assert!((f(&reference["scale"]) - 0.5).abs() < 1e-12);
    assert!((f(&reference["radius"]) - 0.5 * 4.7142).abs() < 5e-5);
    assert!((f(&reference["center"][1]) + 0.5 * 2.9835).abs() < 5e-5);
    env.run(&["fit", "circle", path, "--scale", "-1"])
        .assert_input_error(&["--scale"]);
    env.run(&["fit", "circle", path, "--reference", "1,1,1,1,5"])
        .assert_input_error(&["--reference", "same point"]);
    env.run(&["fit", "circle", path, "--reference", "1,1,3"])
        .assert_input_error(&["--reference", "5"]);
}

#[test]
fn robust_fixture_flags_the_two_bad_clicks() {
    let env = TestEnv::new();
    let file = fixture("arc-points.csv");
    let args = [
        "fit",
        "circle",
        file.to_str().unwrap(),
        "--scale",
        "0.1",
        "--flip-y",
    ];
    let robust = env
        .run(&[&args[..], &["--robust", "--json"]].concat())
        .json();
    assert_eq!(robust["outliers"], serde_json::json!([6, 13]));
    assert_eq!(robust["points"], 20);
    // The fixture's clicks are on a radius of 800 px = 80 mm.
    let r = f(&robust["radius"]);
    assert!((r - 80.0).abs() < 3.0 * f(&robust["radius_std"]), "{r}");
    let plain = env.run(&[&args[..], &["--json"]].concat()).json();
    assert!(plain.get("outliers").is_none());
    assert!((f(&plain["radius"]) - 80.0).abs() > (r - 80.0).abs());
}

#[test]
fn three_d_points_report_the_normal() {
    let env = TestEnv::new();
    let mut text = String::from("x,y,z,label\n");
    for i in 0..12 {
        let a = 0.2 * i as f64;
        text.push_str(&format!(
            "{},{},{},p{i}\n",
            2.0 * a.cos(),
            7.0,
            1.0 + 2.0 * a.sin()
        ));
    }
    let file = env.write("space.csv", text);
    let out = env.run(&["fit", "circle", file.to_str().unwrap(), "--json"]);
    let json = out.json();
    assert!((f(&json["radius"]) - 2.0).abs() < 1e-9);
    assert!((f(&json["normal"][1]).abs() - 1.0).abs() < 1e-9);
    let c: Vec<f64> = json["center"].as_array().unwrap().iter().map(f).collect();
    assert!((c[0]).abs() < 1e-9 && (c[1] - 7.0).abs() < 1e-9 && (c[2] - 1.0).abs() < 1e-9);
    assert!(out.stderr.is_empty(), "{}", out.stderr);
    let straight = env.write(
        "straight.csv",
        "x,y,z\n0,0,0\n1,1,1\n2,2,2\n3,3,3.0000001\n",
    );
    let out = env.run(&["fit", "circle", straight.to_str().unwrap(), "--json"]);
    assert!(
        out.stderr.contains("warning:") && out.stderr.contains("ill-defined"),
        "{out:?}"
    );
}

#[test]
fn collinear_points_give_curvature_zero_and_no_nan() {
    let env = TestEnv::new();
    let file = env.write("line.csv", "x,y\n0,1\n1,3\n2,5\n3,7\n4,9\n");
    let out = env.run(&["fit", "circle", file.to_str().unwrap(), "--json"]);
    assert!(!out.stdout.contains("NaN") && !out.stdout.contains("inf"));
    let json = out.json();
    assert_eq!(f(&json["curvature"]), 0.0);
    assert!(json["center"].is_null() && json["radius"].is_null());
    let d = &json["line"]["direction"];
    assert!((f(&d[1]) / f(&d[0]) - 2.0).abs() < 1e-9);
    let human = env.run(&["fit", "circle", file.to_str().unwrap()]);
    assert!(human.stdout.contains("straight line"), "{human:?}");
    env.run(&["fit", "circle", file.to_str().unwrap(), "--method", "kasa"])
        .assert_error(1, &["collinear", "geometric"]);
}

#[test]
fn bad_inputs_exit_2_and_name_the_problem() {
    let env = TestEnv::new();
    let cases: [(&str, &str, &[&str]); 7] = [
        (
            "few.csv",
            "x,y\n1,2\n3,4\n",
            &["few.csv", "2 data rows", "at least 3"],
        ),
        (
            "cell.csv",
            "x,y\n1,2\n3,abc\n5,6\n",
            &["cell.csv:3", "`y`", "abc"],
        ),
        (
            "nan.csv",
            "x,y\n1,2\n3,4\nNaN,6\n",
            &["nan.csv:4", "`x`", "NaN"],
        ),
        ("inf.csv", "x,y\n1,2\n3,inf\n4,6\n", &["inf.csv:3", "`y`"]),
        (
            "cols.csv",
            "x,z2\n1,2\n3,4\n5,6\n",
            &["cols.csv:1", "missing column `y`"],
        ),
        ("empty.csv", "", &["empty.csv", "empty"]),
        ("same.csv", "x,y\n1,1\n1,1\n1,1\n", &["same.csv", "equal"]),
    ];
    for (name, text, needles) in cases {
        let file = env.write(name, text);
        env.run(&["fit", "circle", file.to_str().unwrap(), "--json"])
            .assert_input_error(needles);
    }
    let garbage = env.write("garbage.csv", [0u8, 159, 146, 150, 255, 0, 12, 200]);
    env.run(&["fit", "circle", garbage.to_str().unwrap()])
        .assert_input_error(&["garbage.csv"]);
    let ragged = env.write("ragged.csv", "x,y\n1,2\n3\n4,5\n");
    env.run(&["fit", "circle", ragged.to_str().unwrap()])
        .assert_input_error(&["ragged.csv:3"]);
}

#[test]
fn svg_is_written_only_on_success() {
    let env = TestEnv::new();
    let good = env.write("points.csv", GANDER);
    let svg = env.path("fit.svg");
    let ok = env.run(&[
        "fit",
        "circle",
        good.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(ok.status, 0, "{ok:?}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("radius 4.71423"));
    let bad = env.write("bad.csv", "x,y\n1,2\n");
    let fresh = env.path("fresh.svg");
    env.run(&[
        "fit",
        "circle",
        bad.to_str().unwrap(),
        "--svg",
        fresh.to_str().unwrap(),
    ])
    .assert_input_error(&["bad.csv"]);
    assert!(!fresh.exists());
}

#[test]
fn extreme_magnitudes_fit_without_overflow() {
    let env = TestEnv::new();
    for (name, text) in [
        ("big.csv", "x,y\n1e200,1\n2e200,2\n0,1e200\n4e199,3e199\n"),
        (
            "tiny.csv",
            "x,y\n1e-300,1e-300\n-1e-300,2e-300\n0,1e-300\n5e-300,5e-300\n",
        ),
    ] {
        let file = env.write(name, text);
        let out = env.run(&["fit", "circle", file.to_str().unwrap(), "--json"]);
        assert!(
            !out.stdout.contains("NaN") && !out.stdout.contains("inf"),
            "{out:?}"
        );
        assert!(out.json()["radius"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn robust_with_an_algebraic_method_is_refused() {
    let env = TestEnv::new();
    let file = env.write("points.csv", GANDER);
    env.run(&[
        "fit",
        "circle",
        file.to_str().unwrap(),
        "--robust",
        "--method",
        "kasa",
    ])
    .assert_input_error(&["--robust", "kasa"]);
}

/// Regression: 20 identical 2-D points gave radius 3e-16 (exit 0), and Kåsa on identical
/// points said "collinear"; both must be exit 2 "all points are equal", for every method.
#[test]
fn twenty_identical_points_are_all_equal_for_every_method() {
    let env = TestEnv::new();
    let text = format!("x,y\n{}", "1.1,2.2\n".repeat(20));
    let same = env.write("same20.csv", text);
    for method in ["kasa", "pratt", "taubin", "hyper", "geometric"] {
        let out = env.run(&["fit", "circle", same.to_str().unwrap(), "--method", method]);
        out.assert_input_error(&["same20.csv", "all points are equal"]);
        assert!(!out.stderr.contains("collinear"), "{method}: {out:?}");
    }
    env.run(&["fit", "circle", same.to_str().unwrap(), "--robust"])
        .assert_input_error(&["all points are equal"]);
    env.run(&["fit", "arcs", same.to_str().unwrap()])
        .assert_input_error(&["all points are equal"]);
}
