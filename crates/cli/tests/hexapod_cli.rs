//! End-to-end tests of `microkin hexapod ik|fk|jacobian|workspace`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, f64_of as f, fixture, fixture_arg};

fn h811() -> String {
    fixture_arg("hexapod-h811.ron")
}

fn bora() -> String {
    fixture_arg("hexapod-bora.ron")
}

#[test]
fn h811_home_gives_the_published_leg_length() {
    let env = TestEnv::new();
    let json = env
        .run(&["hexapod", "ik", &h811(), "--pose", "0,0,0,0,0,0", "--json"])
        .json();
    for r in json["lengths"].as_array().unwrap() {
        assert!((f(r) - 93.0878873).abs() < 1e-6);
    }
    assert_eq!(json["within_limits"], true);
}

#[test]
fn ik_reports_which_leg_and_limit_fail() {
    let env = TestEnv::new();
    let json = env
        .run(&["hexapod", "ik", &h811(), "--pose", "0,0,20,0,0,0", "--json"])
        .json();
    assert_eq!(json["within_limits"], false);
    let v = json["violations"].as_array().unwrap();
    assert_eq!(v.len(), 6);
    assert_eq!(v[0]["kind"], "stroke_max");
    assert!((f(&v[0]["limit"]) - 15.0).abs() < 1e-12);
    assert_eq!(v[0]["leg"], 1);
    let text = env.run(&["hexapod", "ik", &h811(), "--pose", "0,0,-20,0,0,0"]);
    assert!(text.stdout.contains("leg 1 stroke_min"), "{}", text.stdout);
}

#[test]
fn ik_fk_round_trip_through_the_cli_and_batches() {
    let env = TestEnv::new();
    let poses = env.write(
        "p.csv",
        "pose,tx,ty,tz,rx,ry,rz\n1,1,2,145,1,-2,3\n2,-5,3,140,0,4,-8\n",
    );
    let ik = env
        .run(&[
            "hexapod",
            "ik",
            &bora(),
            "--poses",
            poses.to_str().unwrap(),
            "--json",
        ])
        .json();
    let results = ik["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    let mut csv = String::from("q1,q2,q3,q4,q5,q6\n");
    for r in results {
        let q: Vec<String> = r["legs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| format!("{:.15}", f(v)))
            .collect();
        csv.push_str(&q.join(","));
        csv.push('\n');
    }
    let legs = env.write("q.csv", &csv);
    let fk = env
        .run(&[
            "hexapod",
            "fk",
            &bora(),
            "--legs-file",
            legs.to_str().unwrap(),
            "--json",
        ])
        .json();
    let back = fk["results"].as_array().unwrap();
    let expected = [
        [1.0, 2.0, 145.0, 1.0, -2.0, 3.0],
        [-5.0, 3.0, 140.0, 0.0, 4.0, -8.0],
    ];
    for (r, e) in back.iter().zip(expected) {
        let p: Vec<f64> = r["pose"].as_array().unwrap().iter().map(f).collect();
        for k in 0..6 {
            assert!((p[k] - e[k]).abs() < 1e-9, "{p:?} vs {e:?}");
        }
        assert!(f(&r["residual"]) < 1e-9);
    }
    // Single solve with a guess.
    let q: Vec<String> = results[1]["legs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| format!("{:.15}", f(v)))
        .collect();
    let single = env
        .run(&[
            "hexapod",
            "fk",
            &bora(),
            "--legs",
            &q.join(","),
            "--guess",
            "-4,2,141,0,3,-7",
            "--json",
        ])
        .json();
    assert!((f(&single["pose"][5]) + 8.0).abs() < 1e-9);
    assert!(single["iterations"].as_u64().unwrap() <= 6);
}

#[test]
fn fk_all_on_planar_h811_gives_mirror_pairs() {
    let env = TestEnv::new();
    let json = env
        .run(&[
            "hexapod",
            "fk",
            &h811(),
            "--legs",
            "2,1,0.5,-1,0,1",
            "--all",
            "--json",
        ])
        .json();
    let s = json["solutions"].as_array().unwrap();
    assert!(s.len() >= 2 && s.len() % 2 == 0, "{} modes", s.len());
    for m in s {
        assert!(f(&m["residual"]) < 1e-9);
        // Mirror about the base plane z = c: same x, y, tz' = 2c − tz (platform joints in z = 0).
        let c = -88.326097;
        let tz = f(&m["pose"][2]);
        assert!(
            s.iter()
                .any(|o| (f(&o["pose"][2]) - (2.0 * c - tz)).abs() < 1e-6
                    && (f(&o["pose"][0]) - f(&m["pose"][0])).abs() < 1e-6)
        );
    }
}

#[test]
fn jacobian_reports_conditioning() {
    let env = TestEnv::new();
    let json = env
        .run(&[
            "hexapod",
            "jacobian",
            &h811(),
            "--pose",
            "1,2,3,4,5,6",
            "--json",
        ])
        .json();
    assert_eq!(json["jacobian"].as_array().unwrap().len(), 6);
    let c = f(&json["condition_number"]);
    assert!(c > 1.0 && c < 100.0);
    assert!(f(&json["determinant"]).abs() > 0.0);
}

#[test]
fn workspace_is_bounded_by_the_stroke_and_writes_slices() {
    let env = TestEnv::new();
    let svg = env.path("ws.svg");
    let json = env
        .run(&[
            "hexapod",
            "workspace",
            &h811(),
            "--svg",
            svg.to_str().unwrap(),
            "--json",
        ])
        .json();
    let tz = &json["axis_limits"]["tz"];
    // Pure z motion: the stroke ±15 is reached by every leg together.
    assert!(f(&tz[0]) < -14.0 && f(&tz[1]) > 14.0 && f(&tz[1]) < 16.0);
    assert!(f(&json["volume"]) > 0.0);
    let x = &json["extent"]["x"];
    assert!(f(&x[0]) < f(&json["axis_limits"]["tx"][0]) + 1e-6);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("x–y slice") && text.contains("x–z slice"));
}

#[test]
fn workspace_with_legs_needs_clearance() {
    let env = TestEnv::new();
    let free = env
        .run(&[
            "hexapod",
            "workspace",
            &bora(),
            "--json",
            "--resolution",
            "10",
        ])
        .json();
    let thick = env
        .run(&[
            "hexapod",
            "workspace",
            &bora(),
            "--json",
            "--resolution",
            "10",
            "--leg-diameter",
            "20",
        ])
        .json();
    assert!(f(&thick["volume"]) <= f(&free["volume"]));
}

#[test]
fn bad_geometries_are_named() {
    let env = TestEnv::new();
    let text = std::fs::read_to_string(fixture("hexapod-h811.ron")).unwrap();
    let five = env.write(
        "five.ron",
        text.replacen("(55.773843, 12.801635, -88.326097), ", "", 1),
    );
    env.run(&[
        "hexapod",
        "ik",
        five.to_str().unwrap(),
        "--pose",
        "0,0,0,0,0,0",
    ])
    .assert_input_error(&["five.ron", "base_joints", "6", "found 5"]);
    let unknown = env.write(
        "unknown.ron",
        text.replacen("stroke:", "colour: 3, stroke:", 1),
    );
    env.run(&[
        "hexapod",
        "ik",
        unknown.to_str().unwrap(),
        "--pose",
        "0,0,0,0,0,0",
    ])
    .assert_input_error(&["unknown.ron:", "colour"]);
    let nan = env.write(
        "nan.ron",
        text.replacen("(7.563921, 38.263522, 0.0)", "(7.563921, NaN, 0.0)", 1),
    );
    env.run(&[
        "hexapod",
        "fk",
        nan.to_str().unwrap(),
        "--legs",
        "0,0,0,0,0,0",
    ])
    .assert_input_error(&["nan.ron", "platform_joints[1].y", "NaN"]);
    let stroke = env.write(
        "stroke.ron",
        text.replacen("(min: -15.0, max: 15.0)", "(min: 15.0, max: -15.0)", 1),
    );
    env.run(&[
        "hexapod",
        "jacobian",
        stroke.to_str().unwrap(),
        "--pose",
        "0,0,0,0,0,0",
    ])
    .assert_input_error(&["stroke.ron", "stroke", "min < max"]);
    let same = env.write(
        "same.ron",
        text.replacen(
            "(-16.800381, 54.702383, -88.326097)",
            "(55.773843, 12.801635, -88.326097)",
            1,
        ),
    );
    env.run(&["hexapod", "workspace", same.to_str().unwrap()])
        .assert_input_error(&["same.ron", "base_joints[0]", "base_joints[1]", "distinct"]);
    let offsets = env.write(
        "offsets.ron",
        text.replacen("93.0878873, 93.0878873, 93.0878873, ", "", 1),
    );
    env.run(&[
        "hexapod",
        "ik",
        offsets.to_str().unwrap(),
        "--pose",
        "0,0,0,0,0,0",
    ])
    .assert_input_error(&["offsets.ron", "leg_offsets", "found 3"]);
    let empty = env.write("empty.ron", "");
    env.run(&[
        "hexapod",
        "ik",
        empty.to_str().unwrap(),
        "--pose",
        "0,0,0,0,0,0",
    ])
    .assert_input_error(&["empty.ron", "empty"]);
    let garbage = env.write("garbage.ron", [0u8, 159, 146, 150, 255, 0, 12, 200]);
    env.run(&[
        "hexapod",
        "ik",
        garbage.to_str().unwrap(),
        "--pose",
        "0,0,0,0,0,0",
    ])
    .assert_input_error(&["garbage.ron"]);
}

#[test]
fn bad_options_and_csv_are_named() {
    let env = TestEnv::new();
    env.run(&["hexapod", "ik", &h811(), "--pose", "0,0,0,0,0"])
        .assert_input_error(&["--pose", "6", "got 5"]);
    env.run(&["hexapod", "jacobian", &h811(), "--pose", "0,0,0,0,0,0,1"])
        .assert_input_error(&["--pose", "got 7"]);
    env.run(&["hexapod", "fk", &h811(), "--legs", "0,0,abc,0,0,0"])
        .assert_input_error(&["--legs", "abc"]);
    env.run(&[
        "hexapod",
        "fk",
        &h811(),
        "--legs",
        "0,0,0,0,0,0",
        "--guess",
        "0,0,nan,0,0,0",
    ])
    .assert_input_error(&["--guess"]);
    let q = env.write("q.csv", "q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0\n0,0,x,0,0,0\n");
    env.run(&["hexapod", "fk", &h811(), "--legs-file", q.to_str().unwrap()])
        .assert_input_error(&["q.csv:3", "q3", "x"]);
    let missing = env.write("m.csv", "tx,ty,tz,rx,ry\n0,0,0,0,0\n");
    env.run(&[
        "hexapod",
        "ik",
        &h811(),
        "--poses",
        missing.to_str().unwrap(),
    ])
    .assert_input_error(&["m.csv:1", "rz"]);
    env.run(&["hexapod", "workspace", &h811(), "--orientation", "1,2"])
        .assert_input_error(&["--orientation", "3"]);
    env.run(&["hexapod", "workspace", &h811(), "--resolution", "0"])
        .assert_input_error(&["--resolution"]);
    env.run(&["hexapod", "workspace", &h811(), "--resolution", "0.1"])
        .assert_input_error(&["--resolution"]);
    env.run(&["hexapod", "workspace", &h811(), "--resolution", "nan"])
        .assert_input_error(&["--resolution"]);
    env.run(&["hexapod", "fk", &h811(), "--legs", "-200,0,0,0,0,0"])
        .assert_input_error(&["--legs", "leg 1"]);
}

#[test]
fn unreachable_lengths_exit_1_with_the_residual() {
    let env = TestEnv::new();
    let out = env.run(&["hexapod", "fk", &h811(), "--legs", "80,80,-50,0,0,0"]);
    out.assert_error(1, &["no assembly mode", "residual"]);
    let all = env.run(&[
        "hexapod",
        "fk",
        &h811(),
        "--legs",
        "80,80,-50,0,0,0",
        "--all",
    ]);
    all.assert_error(1, &["no assembly mode"]);
    let q = env.write("q.csv", "q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0\n80,80,-50,0,0,0\n");
    env.run(&["hexapod", "fk", &h811(), "--legs-file", q.to_str().unwrap()])
        .assert_error(1, &["q.csv:3", "residual"]);
    // Nothing is written when the command fails.
    let svg = env.path("none.svg");
    let bad = env.write("nolimits.ron", "( base_joints: [(80,0,0),(0,80,0),(-80,0,0),(0,-80,0),(50,50,0),(-50,-50,0)],\n platform_joints: [(40,0,0),(0,40,0),(-40,0,0),(0,-40,0),(25,25,0),(-25,-25,0)],\n home: (tx: 0, ty: 0, tz: 100, rx: 0, ry: 0, rz: 0) )");
    env.run(&[
        "hexapod",
        "workspace",
        bad.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ])
    .assert_error(1, &["unbounded", "stroke"]);
    assert!(!svg.exists());
}

#[test]
fn bora_fixture_is_plausible_for_the_lab_data() {
    // The nominal BORA-like geometry explains the real readings to a few tenths of a mm
    // (the lab set contains a few gross errors; a calibration does better).
    let Some(path) = common::shared_data("bora-hexapod/measurements.csv") else {
        return;
    };
    let env = TestEnv::new();
    let json = env
        .run(&[
            "hexapod",
            "ik",
            &bora(),
            "--poses",
            path.to_str().unwrap(),
            "--json",
        ])
        .json();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut errors = Vec::new();
    for (line, r) in text
        .lines()
        .skip(1)
        .zip(json["results"].as_array().unwrap())
    {
        let cells: Vec<f64> = line.split(',').map(|c| c.trim().parse().unwrap()).collect();
        for k in 0..6 {
            errors.push(f(&r["legs"][k]) - cells[7 + k]);
        }
    }
    errors.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    let median = errors[errors.len() / 2].abs();
    assert!(median < 0.5, "median |error| {median}");
}
