//! End-to-end tests of `microkin ctr shape --model loaded`: JSON keys, the load echoed and
//! the compliance, zero load against the torsion model, `--actuations`, the SVG, and the
//! errors (bad loads and missing densities exit 2 naming the field; an unreachable load
//! exits 1 saying how far it got, within the continuation's budget).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{TestEnv, fixture};

fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn loaded(env: &TestEnv, file: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["ctr", "shape", file, "--model", "loaded", "--json"];
    args.extend_from_slice(extra);
    env.run(&args).json()
}

#[test]
fn loaded_json_has_the_torsion_keys_the_load_and_the_compliance() {
    let env = TestEnv::new();
    let file = fixture("ctr-loaded.ron");
    let json = loaded(
        &env,
        file.to_str().unwrap(),
        &[
            "--tip-force",
            "0.05,-0.02,0",
            "--tip-moment",
            "0,0,1e-3",
            "--gravity",
            "0,-9.81,0",
        ],
    );
    assert_eq!(json["model"], "loaded");
    for key in [
        "tip",
        "sections",
        "backbone",
        "twist",
        "tip_angles",
        "stability",
        "equilibria",
        "energy",
        "compliance",
        "load",
        "base_force",
    ] {
        assert!(json.get(key).is_some(), "{key}");
    }
    assert_eq!(f64s(&json["load"]["tip_force"]), vec![0.05, -0.02, 0.0]);
    assert_eq!(f64s(&json["load"]["tip_moment"]), vec![0.0, 0.0, 1e-3]);
    assert_eq!(f64s(&json["load"]["gravity"]), vec![0.0, -9.81, 0.0]);
    let compliance = json["compliance"].as_array().unwrap();
    assert_eq!(compliance.len(), 6);
    for row in compliance {
        assert_eq!(f64s(row).len(), 6);
    }
    // Positive definite diagonal; the last backbone point is the tip.
    for (k, row) in compliance.iter().enumerate() {
        assert!(f64s(row)[k] > 0.0);
    }
    let last = f64s(json["backbone"].as_array().unwrap().last().unwrap());
    let tip = f64s(&json["tip"]["position"]);
    for k in 0..3 {
        assert!((last[k] - tip[k]).abs() < 1e-9);
    }
    // The plate holds the tip force plus the weight: n(0)_x = F_x, n(0)_y < F_y.
    let n0 = f64s(&json["base_force"]);
    assert!((n0[0] - 0.05).abs() < 1e-12 && n0[1] < -0.02 && n0[2].abs() < 1e-12);
}

#[test]
fn zero_load_matches_the_torsion_model() {
    let env = TestEnv::new();
    let file = fixture("ctr-three-tube.ron");
    let file = file.to_str().unwrap();
    let torsion = env
        .run(&["ctr", "shape", file, "--model", "torsion", "--json"])
        .json();
    let json = loaded(&env, file, &[]);
    let (a, b) = (
        f64s(&json["tip"]["position"]),
        f64s(&torsion["tip"]["position"]),
    );
    for k in 0..3 {
        assert!((a[k] - b[k]).abs() < 1e-9, "{a:?} vs {b:?}");
    }
    assert!(
        (json["stability"].as_f64().unwrap() - torsion["stability"].as_f64().unwrap()).abs() < 1e-6
    );
    assert_eq!(json["equilibria"], torsion["equilibria"]);
}

#[test]
fn a_tip_force_moves_the_tip_along_it() {
    let env = TestEnv::new();
    let file = fixture("ctr-loaded.ron");
    let file = file.to_str().unwrap();
    let free = loaded(&env, file, &[]);
    // Negative components pass with or without `=`.
    let pushed = loaded(&env, file, &["--tip-force", "-0.05,0,0"]);
    let (a, b) = (
        f64s(&free["tip"]["position"]),
        f64s(&pushed["tip"]["position"]),
    );
    // δ ≈ C·F to first order: the x compliance is positive, so the tip moves toward −x.
    let cxx = f64s(&free["compliance"][0])[0];
    let dx = b[0] - a[0];
    assert!(
        dx < 0.0 && (dx + 0.05 * cxx).abs() < 0.2 * 0.05 * cxx,
        "{dx} vs {}",
        -0.05 * cxx
    );
}

#[test]
fn actuations_batch_matches_single_loaded_evaluations() {
    let env = TestEnv::new();
    let file = fixture("ctr-loaded.ron");
    let csv = fixture("ctr-three-tube-actuations.csv");
    let json = env
        .run(&[
            "ctr",
            "shape",
            file.to_str().unwrap(),
            "--model",
            "loaded",
            "--tip-force",
            "0.05,0,0",
            "--gravity",
            "0,-9.81,0",
            "--actuations",
            csv.to_str().unwrap(),
            "--json",
        ])
        .json();
    assert_eq!(json["model"], "loaded");
    let results = json["results"].as_array().unwrap();
    assert_eq!(results.len(), 40);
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
        let single = loaded(
            &env,
            row.to_str().unwrap(),
            &["--tip-force", "0.05,0,0", "--gravity", "0,-9.81,0"],
        );
        let (a, b) = (
            f64s(&results[k]["tip"]["position"]),
            f64s(&single["tip"]["position"]),
        );
        for c in 0..3 {
            assert!((a[c] - b[c]).abs() < 1e-9, "row {k}: {a:?} vs {b:?}");
        }
        assert!(results[k]["stability"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn svg_overlays_the_unloaded_shape_and_the_load() {
    let env = TestEnv::new();
    let file = fixture("ctr-loaded.ron");
    let svg = env.path("loaded.svg");
    let out = env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--model",
        "loaded",
        "--tip-force",
        "0.05,0,0",
        "--gravity",
        "0,-9.81,0",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 0, "{out:?}");
    assert!(out.stdout.contains("compliance"));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("unloaded") && text.contains("stroke-dasharray"));
    assert!(text.contains("tip force (0.05000, 0, 0) N"));
}

#[test]
fn bad_loads_exit_2_naming_the_flag() {
    let env = TestEnv::new();
    let file = fixture("ctr-loaded.ron");
    let file = file.to_str().unwrap();
    for (flag, value, needle) in [
        ("--tip-force", "nan,0,0", "expected a finite number"),
        ("--tip-force", "1e400,0,0", "expected a finite number"),
        ("--tip-moment", "1,2", "expected 3 comma-separated numbers"),
        ("--gravity", "0,0,x", "expected a finite number"),
        ("--gravity", "", "expected a finite number"),
    ] {
        env.run(&["ctr", "shape", file, "--model", "loaded", flag, value])
            .assert_input_error(&[flag, needle]);
    }
    // Load flags without the loaded model.
    env.run(&["ctr", "shape", file, "--tip-force", "1,0,0"])
        .assert_input_error(&["--tip-force", "--model loaded"]);
}

#[test]
fn gravity_without_a_density_names_the_tube_and_line() {
    let env = TestEnv::new();
    // ctr-three-tube.ron gives a density for tube 0 only.
    let file = fixture("ctr-three-tube.ron");
    env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--model",
        "loaded",
        "--gravity",
        "0,0,-9.81",
    ])
    .assert_input_error(&["ctr-three-tube.ron:7:", "tubes[1].density"]);
    // Without gravity the densities are not needed.
    let json = loaded(&env, file.to_str().unwrap(), &["--tip-force", "0.01,0,0"]);
    assert_eq!(json["model"], "loaded");
}

#[test]
fn an_unreachable_load_exits_1_saying_how_far_it_got() {
    let env = TestEnv::new();
    let file = fixture("ctr-loaded.ron");
    env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--model",
        "loaded",
        "--tip-force",
        "50,0,0",
    ])
    .assert_error(1, &["% of the load", "try a smaller load"]);
}

/// Issue 20: gravity 10¹² m/s² ran 562 s before failing; the integration-step budget of
/// load continuation stops it after about a second (release), saying how far it got.
#[test]
fn an_absurd_load_spends_its_budget_and_exits_1() {
    let env = TestEnv::new();
    let file = fixture("ctr-loaded.ron");
    let started = std::time::Instant::now();
    env.run(&[
        "ctr",
        "shape",
        file.to_str().unwrap(),
        "--model",
        "loaded",
        "--gravity",
        "0,-1e12,0",
    ])
    .assert_error(
        1,
        &[
            "% of the load",
            "budget of",
            "integration steps",
            "try a smaller load",
        ],
    );
    // Not a timing assertion: the message names the budget; the time is for the reader.
    eprintln!(
        "gravity 1e12 failed after {:.2} s",
        started.elapsed().as_secs_f64()
    );
}
