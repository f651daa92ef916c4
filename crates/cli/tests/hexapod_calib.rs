//! End-to-end tests of `microkin hexapod calibrate|validate|plan-poses`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, f64_of as f, fixture_arg, shared_data};

fn nominal() -> String {
    fixture_arg("hexapod-calib-nominal.ron")
}

fn measurements() -> String {
    fixture_arg("hexapod-calib-measurements.csv")
}

#[test]
fn robust_calibration_of_the_fixture_flags_the_typo_and_writes_a_loadable_geometry() {
    let env = TestEnv::new();
    let out = env.path("cal.ron");
    let svg = env.path("cal.svg");
    let json = env
        .run(&[
            "hexapod",
            "calibrate",
            &nominal(),
            &measurements(),
            "--robust",
            "--json",
            "--out",
            out.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ])
        .json();
    assert_eq!(json["poses"], 40);
    assert!(f(&json["rms_after"]) < 3e-3 && f(&json["rms_before"]) > 0.1);
    let legs = json["legs"].as_array().unwrap();
    assert_eq!(legs.len(), 6);
    for (i, leg) in legs.iter().enumerate() {
        assert_eq!(leg["leg"], i + 1);
        assert_eq!(leg["parameter_std"].as_array().unwrap().len(), 7);
        assert_eq!(leg["base_joint"].as_array().unwrap().len(), 3);
        assert_eq!(leg["platform_joint"].as_array().unwrap().len(), 3);
        for key in [
            "offset",
            "rms_before",
            "rms_after",
            "max_after",
            "condition_number",
        ] {
            assert!(leg[key].is_number(), "{key}");
        }
        let outliers: Vec<u64> = leg["outliers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert_eq!(
            outliers,
            if i == 3 { vec![7] } else { vec![] },
            "leg {}",
            i + 1
        );
    }
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // The calibrated geometry is loadable by the other hexapod commands, and validates
    // to the calibration's residuals.
    let ik = env
        .run(&[
            "hexapod",
            "ik",
            out.to_str().unwrap(),
            "--pose",
            "0,0,144,0,0,0",
            "--json",
        ])
        .json();
    assert_eq!(ik["legs"].as_array().unwrap().len(), 6);
    let v = env
        .run(&[
            "hexapod",
            "validate",
            out.to_str().unwrap(),
            &measurements(),
            "--json",
        ])
        .json();
    for (l, c) in v["legs"].as_array().unwrap().iter().zip(legs) {
        if c["outliers"].as_array().unwrap().is_empty() {
            assert!((f(&l["rms"]) - f(&c["rms_after"])).abs() < 1e-9);
        }
    }
    assert!(f(&v["max"]) > 0.09, "the typo (0.1 mm) shows in validation");
}

#[test]
fn implicit_residual_gives_the_same_geometry_to_the_noise() {
    let env = TestEnv::new();
    let e = env
        .run(&[
            "hexapod",
            "calibrate",
            &nominal(),
            &measurements(),
            "--robust",
            "--json",
        ])
        .json();
    let i = env
        .run(&[
            "hexapod",
            "calibrate",
            &nominal(),
            &measurements(),
            "--robust",
            "--residual",
            "implicit",
            "--json",
        ])
        .json();
    for (a, b) in e["legs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(i["legs"].as_array().unwrap())
    {
        assert!((f(&a["offset"]) - f(&b["offset"])).abs() < f(&a["parameter_std"][0]));
    }
}

#[test]
fn bad_measurement_files_name_the_line_and_column() {
    let env = TestEnv::new();
    let header = "pose,tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5,q6\n";
    let bad = env.write(
        "bad.csv",
        format!("{header}1,0,0,144,0,0,0,115,115,abc,115,115,115\n"),
    );
    env.run(&["hexapod", "calibrate", &nominal(), bad.to_str().unwrap()])
        .assert_input_error(&["bad.csv:2", "q3", "abc"]);
    let missing = env.write(
        "missing.csv",
        "tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5\n0,0,144,0,0,0,1,1,1,1,1\n",
    );
    env.run(&["hexapod", "validate", &nominal(), missing.to_str().unwrap()])
        .assert_input_error(&["missing.csv:1", "q6"]);
    let empty = env.write("empty.csv", header);
    env.run(&["hexapod", "calibrate", &nominal(), empty.to_str().unwrap()])
        .assert_input_error(&["empty.csv", "no data rows"]);
    let nan = env.write(
        "nan.csv",
        format!("{header}1,0,0,144,0,0,0,115,115,NaN,115,115,115\n"),
    );
    env.run(&["hexapod", "calibrate", &nominal(), nan.to_str().unwrap()])
        .assert_input_error(&["nan.csv:2", "q3"]);
    let garbage = env.write("garbage.csv", [0xffu8, 0xfe, 0x00, 0x13, 0x80]);
    let out = env.run(&[
        "hexapod",
        "calibrate",
        &nominal(),
        garbage.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 2, "{out:?}");
    assert!(!out.stderr.contains("panicked"));
}

#[test]
fn unidentifiable_pose_sets_exit_1_naming_the_direction() {
    let env = TestEnv::new();
    let mut csv = String::from("tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5,q6\n");
    // Translations only: readings from the nominal geometry via `hexapod ik`.
    for k in 0..12 {
        let pose = format!(
            "{},{},{},0,0,0",
            (k % 4) as f64 * 3.0 - 4.0,
            (k % 3) as f64 * 4.0 - 4.0,
            140.0 + k as f64
        );
        let ik = env
            .run(&["hexapod", "ik", &nominal(), "--pose", &pose, "--json"])
            .json();
        let q: Vec<String> = ik["legs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.to_string())
            .collect();
        csv.push_str(&format!("{pose},{}\n", q.join(",")));
    }
    let path = env.write("translations.csv", csv);
    let out = env.run(&[
        "hexapod",
        "calibrate",
        &nominal(),
        path.to_str().unwrap(),
        "--out",
        env.path("x.ron").to_str().unwrap(),
    ]);
    out.assert_error(
        1,
        &[
            "cannot identify",
            "base_joint",
            "platform_joint",
            "rotated about at least two",
        ],
    );
    assert!(!env.path("x.ron").exists(), "nothing written on failure");
    let few = env.write(
        "few.csv",
        "tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5,q6\n0,0,144,0,0,0,115,115,115,115,115,115\n",
    );
    // Issue 20: too few poses is bad input, refused before any computation (was exit 1).
    env.run(&["hexapod", "calibrate", &nominal(), few.to_str().unwrap()])
        .assert_error(2, &["1 poses", "add at least 6"]);
}

#[test]
fn bora_real_set_cli_twist_model_and_outputs() {
    // Issue 13 end to end on ../shared (skipped when absent).
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/bora-hexapod/measurements.csv");
    if !data.exists() {
        eprintln!("skipped: {} not found", data.display());
        return;
    }
    let env = TestEnv::new();
    let out = env.path("cal.ron");
    let svg = env.path("cal.svg");
    let run = env.run(&[
        "hexapod",
        "calibrate",
        &nominal(),
        data.to_str().unwrap(),
        "--robust",
        "--json",
        "--out",
        out.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    let legs = json["legs"].as_array().unwrap();
    let leads: Vec<f64> = legs.iter().map(|l| l["lead"].as_f64().unwrap()).collect();
    let mean = leads.iter().sum::<f64>() / 6.0;
    for (i, l) in legs.iter().enumerate() {
        assert_eq!(l["model"], "twist");
        assert!(l["rms_after"].as_f64().unwrap() <= 1e-3);
        assert!(l["cv_rms"]["twist"].as_f64().unwrap() <= 1.5e-3);
        assert!(l["cv_rms"]["classical"].as_f64().unwrap() > 1e-2);
        assert!(l["lead_std"].as_f64().unwrap() > 0.0);
        assert!((leads[i] - mean).abs() <= 0.05 * mean.abs());
        assert_eq!(l["residuals"].as_array().unwrap().len(), 40);
        let expected: Vec<u64> = if i == 5 { vec![2] } else { vec![] };
        let got: Vec<u64> = l["outliers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .collect();
        assert_eq!(got, expected, "leg {}", i + 1);
    }
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("screw_leads")
            && text.contains("base_axes")
            && text.contains("platform_axes")
    );
    assert!(std::fs::read_to_string(&svg).unwrap().contains("rz"));
    // Every hexapod command loads the calibrated file; validate reproduces the fit.
    let v = env.run(&[
        "hexapod",
        "validate",
        out.to_str().unwrap(),
        data.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v.status, 0, "{}", v.stderr);
    let vj: serde_json::Value = serde_json::from_str(&v.stdout).unwrap();
    assert!(vj["legs"][0]["rms"].as_f64().unwrap() <= 1e-3);
    assert!(vj["legs"][0]["max"].as_f64().unwrap() <= 1e-3);
    let ik = env.run(&[
        "hexapod",
        "ik",
        out.to_str().unwrap(),
        "--pose",
        "0,0,144,0,0,10",
        "--json",
    ]);
    assert_eq!(ik.status, 0, "{}", ik.stderr);
    let q: serde_json::Value = serde_json::from_str(&ik.stdout).unwrap();
    let legs_q: Vec<String> = q["legs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.to_string())
        .collect();
    let fk = env.run(&[
        "hexapod",
        "fk",
        out.to_str().unwrap(),
        "--legs",
        &legs_q.join(","),
        "--json",
    ]);
    assert_eq!(fk.status, 0, "{}", fk.stderr);
    let pose: serde_json::Value = serde_json::from_str(&fk.stdout).unwrap();
    assert!((pose["pose"][5].as_f64().unwrap() - 10.0).abs() < 1e-6);
}

#[test]
fn plan_poses_beats_random_sets_and_writes_the_poses() {
    let env = TestEnv::new();
    let out = env.path("plan.csv");
    let json = env
        .run(&[
            "hexapod",
            "plan-poses",
            &nominal(),
            "--count",
            "20",
            "--candidates",
            "300",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ])
        .json();
    assert_eq!(json["poses"].as_array().unwrap().len(), 20);
    assert!(f(&json["indices"]["o1"]) > f(&json["random_baseline"]["o1"]));
    for k in ["o1", "o2", "o3", "o4", "o5"] {
        assert!(json["indices"][k].is_number() && json["random_baseline"][k].is_number());
    }
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("pose,tx,ty,tz,rx,ry,rz\n") && text.lines().count() == 21);
    // The planned poses are feasible: `hexapod ik --poses` reads them and finds them within limits.
    let ik = env
        .run(&[
            "hexapod",
            "ik",
            &nominal(),
            "--poses",
            out.to_str().unwrap(),
            "--json",
        ])
        .json();
    assert!(
        ik["results"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["within_limits"] == true)
    );
}

#[test]
fn plan_poses_refuses_too_few_poses_and_too_many_candidates_before_computing() {
    // Issue 20: --count 0 and 6 used to exit 1 after computing; --candidates 1e7 ran for hours.
    let env = TestEnv::new();
    for count in ["0", "5", "6"] {
        let out = env.path("plan.csv");
        env.run(&[
            "hexapod",
            "plan-poses",
            &nominal(),
            "--count",
            count,
            "--out",
            out.to_str().unwrap(),
        ])
        .assert_input_error(&["--count", count, "at least 7"]);
        assert!(!out.exists());
    }
    // Refused before the geometry is even read: the limit and why.
    env.run(&[
        "hexapod",
        "plan-poses",
        "missing.ron",
        "--count",
        "20",
        "--candidates",
        "1e7",
    ])
    .assert_input_error(&[
        "--candidates",
        "10000000",
        "limit of 100000",
        "exchange sweep",
    ]);
    env.run(&["hexapod", "plan-poses", &nominal(), "--count", "2.5"])
        .assert_input_error(&["--count", "whole number"]);
}

#[test]
fn bora_real_measurements_calibrate_to_the_noise_floor() {
    let Some(path) = shared_data("bora-hexapod/measurements.csv") else {
        eprintln!("skipped: no BORA data");
        return;
    };
    let env = TestEnv::new();
    let json = env
        .run(&[
            "hexapod",
            "calibrate",
            &nominal(),
            path.to_str().unwrap(),
            "--robust",
            "--json",
        ])
        .json();
    for leg in json["legs"].as_array().unwrap() {
        assert!(f(&leg["rms_after"]) <= 12.5e-3, "{leg}");
    }
    assert!(
        json["legs"][5]["outliers"]
            .as_array()
            .unwrap()
            .iter()
            .any(|v| v == 2)
    );
}
