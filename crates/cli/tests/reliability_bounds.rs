//! Every hexapod run bounded and never a degenerate answer reported as success: an
//! undefined Jacobian stops (exit 1) instead of spinning in an SVD, a calibration with a
//! gross error fails naming the reading (or, with --robust, excludes it quickly), a reading
//! with a negative leg length, a pose design of identical poses and a reach from an invalid
//! start are refused, a long move is streamed, and `fk --all` finds the home pose of a
//! congruent geometry.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{TestEnv, f64_of, fixture_arg};

/// The H-811 pose where platform joint 1 sits on base joint 1 (leg 1 of length 0).
const ZERO_LEG: &str = "26.418622,-12.880674,-88.326097,0,0,0";

#[test]
fn a_leg_of_zero_length_stops_jacobian_and_statics_with_the_reason() {
    let env = TestEnv::new();
    for command in ["jacobian", "statics"] {
        env.run(&[
            "hexapod",
            command,
            &fixture_arg("hexapod-h811.ron"),
            "--pose",
            ZERO_LEG,
        ])
        .assert_error(1, &["leg 1 has zero length", "the inverse Jacobian"]);
    }
}

/// The bundled measurements with reading `leg` (1-based) of data row `row` replaced by
/// `value`.
fn measurements_with(row: usize, leg: usize, value: impl Fn(f64) -> f64) -> String {
    let text = std::fs::read_to_string(common::fixture("hexapod-calib-measurements.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut cells: Vec<String> = lines[row].split(',').map(str::to_owned).collect();
    let column = 6 + leg; // pose, tx…rz, then q1…q6
    cells[column] = format!("{}", value(cells[column].parse().unwrap()));
    lines[row] = cells.join(",");
    lines.join("\n") + "\n"
}

#[test]
fn a_typed_reading_fails_the_ordinary_calibration_naming_it_and_robust_excludes_it() {
    let env = TestEnv::new();
    // Pose 6, q1 = 108.201747 typed as 1122.10.
    env.write("typo.csv", measurements_with(6, 1, |_| 1122.10));
    let nominal = fixture_arg("hexapod-calib-nominal.ron");
    for model in ["auto", "classical", "twist"] {
        env.run(&[
            "hexapod",
            "calibrate",
            &nominal,
            "typo.csv",
            "--model",
            model,
            "--out",
            "cal.ron",
        ])
        .assert_error(1, &["leg 1", "pose 6", "--robust"]);
        assert!(!env.path("cal.ron").exists());
    }
    let json = env
        .run(&[
            "hexapod",
            "calibrate",
            &nominal,
            "typo.csv",
            "--robust",
            "--json",
        ])
        .json();
    assert!(
        json["legs"][0]["outliers"]
            .as_array()
            .unwrap()
            .iter()
            .any(|v| v == 6)
    );
    assert!(f64_of(&json["legs"][0]["rms_after"]) < 0.05, "{json}");
}

#[test]
fn a_reading_off_by_500_never_yields_a_geometry() {
    let env = TestEnv::new();
    let nominal = fixture_arg("hexapod-calib-nominal.ron");
    // Rows and legs where the ordinary fit used to move a joint by 0.2–300 m and succeed.
    for (row, leg) in [(1, 1), (3, 5), (4, 2), (9, 1), (14, 3)] {
        env.write("off.csv", measurements_with(row, leg, |q| q + 500.0));
        let out = env.run(&[
            "hexapod",
            "calibrate",
            &nominal,
            "off.csv",
            "--model",
            "classical",
            "--out",
            "cal.ron",
        ]);
        out.assert_error(1, &[&format!("leg {leg}"), "--robust"]);
        assert!(!env.path("cal.ron").exists());
    }
}

#[test]
fn a_reading_with_a_negative_leg_length_is_refused_with_its_row_and_field() {
    let env = TestEnv::new();
    // The nominal offsets are 38.3: q = -200 gives q + L < 0.
    env.write("neg.csv", measurements_with(3, 2, |_| -200.0));
    let nominal = fixture_arg("hexapod-calib-nominal.ron");
    for command in ["calibrate", "validate"] {
        env.run(&["hexapod", command, &nominal, "neg.csv"])
            .assert_input_error(&["pose 3", "q2 = -200", "negative"]);
    }
}

#[test]
fn a_pose_design_from_candidates_that_do_not_differ_is_refused() {
    let env = TestEnv::new();
    env.run(&[
        "hexapod",
        "plan-poses",
        &fixture_arg("hexapod-calib-nominal.ron"),
        "--count",
        "10",
        "--translation",
        "1e-300",
        "--rotation",
        "1e-300",
        "--out",
        "p.csv",
    ])
    .assert_input_error(&["cannot identify", "larger ranges"]);
    assert!(!env.path("p.csv").exists());
}

#[test]
fn a_reach_from_an_invalid_start_lists_what_the_start_violates() {
    let env = TestEnv::new();
    env.run(&[
        "hexapod",
        "reach",
        &fixture_arg("hexapod-h811.ron"),
        "--pose",
        "0,0,30,20,20,0",
        "--direction",
        "1,0,0,0,0,0",
    ])
    .assert_input_error(&[
        "start pose is not valid",
        "violates 4 limits",
        "leg 1 stroke_max",
    ]);
}

#[test]
fn fk_all_finds_the_home_pose_of_a_congruent_geometry() {
    let env = TestEnv::new();
    // Base and platform joints congruent: at every level pose the legs are parallel and the
    // Jacobian singular, so no spiral start converges.
    let joints = "[(50, 10, 0), (-16.34, 48.30, 0), (-33.66, 38.30, 0), (-33.66, -38.30, 0), \
                  (-16.34, -48.30, 0), (50, -10, 0)]";
    env.write(
        "congruent.ron",
        format!(
            "( base_joints: {joints}, platform_joints: {joints}, leg_offsets: [100, 100, 100, \
             100, 100, 100], home: (tx: 0, ty: 0, tz: 100, rx: 0, ry: 0, rz: 0) )"
        ),
    );
    let json = env
        .run(&[
            "hexapod",
            "fk",
            "congruent.ron",
            "--legs",
            "0,0,0,0,0,0",
            "--all",
            "--json",
        ])
        .json();
    let first = &json["solutions"][0]["pose"];
    let expected = [0.0, 0.0, 100.0, 0.0, 0.0, 0.0];
    for (k, e) in expected.iter().enumerate() {
        assert!((f64_of(&first[k]) - e).abs() < 1e-9, "{json}");
    }
}

#[test]
fn a_move_of_ten_million_samples_is_streamed_and_draws_only_what_was_asked() {
    let env = TestEnv::new();
    let bora = fixture_arg("hexapod-bora.ron");
    let args = [
        "hexapod",
        "move",
        &bora,
        "--from",
        "0,0,144,0,0,0",
        "--to",
        "5,0,144,0,0,0",
        "--speed",
        "2,1",
        "--dt",
        "2.5e-7",
    ];
    let json = env.run(&[&args[..], &["--json"]].concat()).json();
    assert_eq!(json["trajectory_samples"], 10_000_001, "{json}");
    assert!(f64_of(&json["peak_leg_velocity"]) > 0.0);
    assert_eq!(std::fs::read_dir(env.dir()).unwrap().count(), 0);
    // A CSV of ten million lines is refused before any work, with its size.
    env.run(&[&args[..], &["--out", "q.csv"]].concat())
        .assert_input_error(&["--out", "10000001 samples", "MB of CSV", "larger --dt"]);
    // The figure of a long move plots at most 2001 of its samples.
    env.run(&[&args[..], &["--svg", "q.svg"]].concat());
    let svg = std::fs::read_to_string(env.path("q.svg")).unwrap();
    assert!(svg.len() < 2_000_000, "{} bytes", svg.len());
    assert!(svg.contains("10000001 samples"));
}

#[test]
fn a_robust_calibration_of_100000_poses_finishes() {
    let env = TestEnv::new();
    let truth = fixture_arg("hexapod-calib-truth.ron");
    let nominal = fixture_arg("hexapod-calib-nominal.ron");
    let mut rng = microkin_rng::SplitMix64::new(7);
    let mut uniform = |a: f64| a * (2.0 * rng.next_f64() - 1.0);
    let poses: Vec<[f64; 6]> = (0..100_000)
        .map(|_| {
            [
                uniform(8.0),
                uniform(8.0),
                144.0 + uniform(5.0),
                uniform(6.0),
                uniform(6.0),
                uniform(10.0),
            ]
        })
        .collect();
    let mut text = String::from("tx,ty,tz,rx,ry,rz\n");
    for p in &poses {
        text.push_str(&format!(
            "{},{},{},{},{},{}\n",
            p[0], p[1], p[2], p[3], p[4], p[5]
        ));
    }
    env.write("poses.csv", text);
    let ik = env
        .run(&["hexapod", "ik", &truth, "--poses", "poses.csv", "--json"])
        .json();
    let mut text = String::from("tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5,q6\n");
    for (k, (p, r)) in poses
        .iter()
        .zip(ik["results"].as_array().unwrap())
        .enumerate()
    {
        let mut q: Vec<f64> = r["legs"].as_array().unwrap().iter().map(f64_of).collect();
        if k % 997 == 1 {
            q[k % 6] += 0.5; // a gross error now and then
        }
        let cells: Vec<String> = p.iter().chain(&q).map(|v| format!("{v:.6}")).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    env.write("many.csv", text);
    let json = env
        .run(&[
            "hexapod",
            "calibrate",
            &nominal,
            "many.csv",
            "--robust",
            "--json",
        ])
        .json();
    assert_eq!(json["poses"], 100_000);
    let flagged: usize = (0..6)
        .map(|i| json["legs"][i]["outliers"].as_array().unwrap().len())
        .sum();
    assert!((90..=150).contains(&flagged), "{flagged} outliers");
}
