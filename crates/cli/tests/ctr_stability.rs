//! End-to-end tests of `microkin ctr stability`: the design test on the fixtures, the
//! sweep outputs and their fold, and errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{TestEnv, fixture};

#[test]
fn spec_example_is_snap_free() {
    let env = TestEnv::new();
    let file = fixture("ctr-two-tube.ron");
    let json = env
        .run(&["ctr", "stability", file.to_str().unwrap(), "--json"])
        .json();
    assert_eq!(json["snap_free"], true);
    let pairs = json["pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 1);
    assert_eq!(pairs[0]["tubes"], serde_json::json!([0, 1]));
    // Curved parts overlap on [0.125, 0.144].
    assert!((pairs[0]["overlap"].as_f64().unwrap() - 0.019).abs() < 1e-12);
    let c = pairs[0]["coupling"].as_f64().unwrap();
    assert!((c - 1.3 * 14.4 * 11.02).abs() < 1e-9 * c);
    assert!(json["stability"].as_f64().unwrap() > 0.0);
}

#[test]
fn snapping_design_sweep_folds_and_files_are_written() {
    let env = TestEnv::new();
    let file = fixture("ctr-snapping.ron");
    let (svg, csv) = (env.path("s.svg"), env.path("s.csv"));
    let json = env
        .run(&[
            "ctr",
            "stability",
            file.to_str().unwrap(),
            "--sweep",
            svg.to_str().unwrap(),
            "--sweep-csv",
            csv.to_str().unwrap(),
            "--json",
        ])
        .json();
    assert_eq!(json["snap_free"], false);
    assert_eq!(json["sweep"]["fold"], true);
    assert!(json["sweep"]["min_stability"].as_f64().unwrap() < 0.0);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("unstable"));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("tip_angle,base_rotation,stability"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // The base rotation goes back on the unstable branch: a fold.
    assert!(rows.windows(2).any(|w| w[1][1] < w[0][1]));
    assert!(rows.iter().any(|r| r[2] < 0.0));
}

#[test]
fn snap_free_design_sweep_has_no_fold() {
    let env = TestEnv::new();
    let file = fixture("ctr-two-tube.ron");
    let json = env
        .run(&[
            "ctr",
            "stability",
            file.to_str().unwrap(),
            "--sweep-csv",
            env.path("s.csv").to_str().unwrap(),
            "--json",
        ])
        .json();
    assert_eq!(json["sweep"]["fold"], false);
}

#[test]
fn sweep_needs_two_tubes() {
    let env = TestEnv::new();
    let file = fixture("ctr-three-tube.ron");
    let svg = env.path("s.svg");
    env.run(&[
        "ctr",
        "stability",
        file.to_str().unwrap(),
        "--sweep",
        svg.to_str().unwrap(),
    ])
    .assert_input_error(&["two-tube", "3 tubes"]);
    assert!(!svg.exists());
    // Without a sweep, three tubes are fine: three pairs overlap.
    let json = env
        .run(&["ctr", "stability", file.to_str().unwrap(), "--json"])
        .json();
    assert!(json["pairs"].as_array().unwrap().len() >= 2);
}
