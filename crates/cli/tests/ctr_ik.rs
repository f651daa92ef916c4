//! End-to-end tests of `microkin ctr jacobian` and `microkin ctr ik`: JSON keys, the
//! Jacobian against central differences of `ctr shape --actuations`, FK ∘ IK round trips
//! through the CLI, unreachable targets, paths, and every bad target (exit 2).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::TestEnv;

/// The fixture's three tubes with translations that keep every breakpoint apart (no kink).
const ROBOT: &str = "(
  tubes: [
    (outer_diameter: 2.2e-3, inner_diameter: 1.9e-3, youngs_modulus: 60e9, poisson_ratio: 0.33,
     straight_length: 0.10, curved_length: 0.06, curvature: 8.0),
    (outer_diameter: 1.7e-3, inner_diameter: 1.4e-3, youngs_modulus: 60e9, poisson_ratio: 0.33,
     straight_length: 0.15, curved_length: 0.05, curvature: 12.0),
    (outer_diameter: 1.2e-3, inner_diameter: 0.9e-3, youngs_modulus: 60e9, poisson_ratio: 0.33,
     straight_length: 0.20, curved_length: 0.06, curvature: 16.0),
  ],
  rotations: [0.3, 2.0, -1.5],
  translations: [-0.05, -0.075, -0.095],
)
";

const ROTATIONS: [f64; 3] = [0.3, 2.0, -1.5];
const TRANSLATIONS: [f64; 3] = [-0.05, -0.075, -0.095];

fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(f64s).collect()
}

/// Central differences of the tip position through `ctr shape --actuations`.
fn position_differences(env: &TestEnv, robot: &str, model: &str, h: f64) -> Vec<Vec<f64>> {
    let mut csv = String::from(
        "rotation_0,rotation_1,rotation_2,translation_0,translation_1,translation_2\n",
    );
    for k in 0..6 {
        for sign in [1.0, -1.0] {
            let mut v: Vec<f64> = ROTATIONS.iter().chain(&TRANSLATIONS).copied().collect();
            v[k] += sign * h;
            let row: Vec<String> = v.iter().map(|x| format!("{x:.17e}")).collect();
            csv.push_str(&row.join(","));
            csv.push('\n');
        }
    }
    env.write("fd.csv", csv);
    let json = env
        .run(&[
            "ctr",
            "shape",
            robot,
            "--model",
            model,
            "--actuations",
            "fd.csv",
            "--json",
        ])
        .json();
    let results = json["results"].as_array().unwrap();
    let mut rows = vec![vec![0.0; 6]; 3];
    for k in 0..6 {
        let plus = f64s(&results[2 * k]["tip"]["position"]);
        let minus = f64s(&results[2 * k + 1]["tip"]["position"]);
        for r in 0..3 {
            rows[r][k] = (plus[r] - minus[r]) / (2.0 * h);
        }
    }
    rows
}

fn relative_error(j: &[Vec<f64>], fd: &[Vec<f64>]) -> f64 {
    let (mut diff, mut norm) = (0.0, 0.0);
    for (a, b) in j.iter().zip(fd) {
        for (x, y) in a.iter().zip(b) {
            diff += (x - y) * (x - y);
            norm += x * x;
        }
    }
    (diff / norm).sqrt()
}

/// `ctr jacobian robot.ron --model MODEL EXTRA… --json`.
fn jacobian_json(env: &TestEnv, model: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["ctr", "jacobian", "robot.ron", "--model", model, "--json"];
    args.extend_from_slice(extra);
    env.run(&args).json()
}

#[test]
fn bending_jacobian_matches_differences_of_ctr_shape() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    let json = jacobian_json(&env, "bending", &[]);
    assert_eq!(json["model"], "bending");
    let j = matrix(&json["jacobian"]);
    assert_eq!(j.len(), 6);
    assert!(j.iter().all(|row| row.len() == 6));
    let k = matrix(&json["precurvature_jacobian"]);
    assert_eq!(k.len(), 6);
    assert!(k.iter().all(|row| row.len() == 3));
    let sv = f64s(&json["singular_values"]);
    assert_eq!(sv.len(), 6);
    assert!(sv.windows(2).all(|w| w[0] >= w[1]));
    assert!(json["condition_number"].as_f64().unwrap() >= 1.0);
    assert_eq!(f64s(&json["tip"]["position"]).len(), 3);
    let fd = position_differences(&env, "robot.ron", "bending", 1e-6);
    let e = relative_error(&j[..3], &fd);
    assert!(e < 1e-6, "relative error {e:e}");
}

#[test]
fn torsion_jacobian_matches_differences_of_ctr_shape() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    let json = jacobian_json(&env, "torsion", &[]);
    assert_eq!(json["model"], "torsion");
    assert!(json["stability"].as_f64().unwrap() > 0.0);
    let j = matrix(&json["jacobian"]);
    // `ctr shape` integrates to 1e-8, so its differences are good to ~1e-4 at this step;
    // the library tests check 1e-6 against tightly integrated differences.
    let fd = position_differences(&env, "robot.ron", "torsion", 1e-4);
    let e = relative_error(&j[..3], &fd);
    assert!(e < 1e-3, "relative error {e:e}");
}

fn shape_tip(
    env: &TestEnv,
    (model, load): (&str, &[&str]),
    rotations: &[f64],
    translations: &[f64],
) -> Vec<f64> {
    let fmt = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.17e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let text = ROBOT
        .replace("[0.3, 2.0, -1.5]", &format!("[{}]", fmt(rotations)))
        .replace(
            "[-0.05, -0.075, -0.095]",
            &format!("[{}]", fmt(translations)),
        );
    env.write("check.ron", text);
    let mut args = vec!["ctr", "shape", "check.ron", "--model", model, "--json"];
    args.extend_from_slice(load);
    let json = env.run(&args).json();
    f64s(&json["tip"]["position"])
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn ik_round_trips_through_ctr_shape() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    let tip_force: &[&str] = &["--tip-force", "0.03,0,-0.02"];
    for (model, load) in [
        ("bending", &[][..]),
        ("torsion", &[]),
        ("loaded", tip_force),
    ] {
        // (At these rotations the torsion solver's polish used to stall on the
        // integrator's noise and `ctr shape` failed: a regression check.)
        let goal = shape_tip(
            &env,
            (model, load),
            &[1.0, -0.5, 2.5],
            &[-0.04, -0.06, -0.1],
        );
        let target = format!("{},{},{}", goal[0], goal[1], goal[2]);
        let mut args = vec![
            "ctr",
            "ik",
            "robot.ron",
            "--target",
            &target,
            "--model",
            model,
            "--json",
        ];
        args.extend_from_slice(load);
        let json = env.run(&args).json();
        assert_eq!(json["reached"], true, "{json}");
        assert!(json["residual"].as_f64().unwrap() <= 1e-6);
        let rotations = f64s(&json["rotations"]);
        let translations = f64s(&json["translations"]);
        assert_eq!(rotations.len(), 3);
        let tip = f64s(&json["tip"]["position"]);
        assert_eq!(matrix(&json["tip"]["rotation"]).len(), 3);
        // `ctr shape` at the returned actuation puts the tip on the target.
        let again = shape_tip(&env, (model, load), &rotations, &translations);
        assert!(
            distance(&again, &goal) <= 1e-6,
            "{model}: {again:?} vs {goal:?}"
        );
        assert!(distance(&again, &tip) <= 1e-8);
    }
}

/// The bending-only tip (position, rotation rows) of ROBOT at rotations [1.0, -0.5, 2.5]:
/// a reachable goal with a known tangent.
fn goal_tip(env: &TestEnv) -> (Vec<f64>, Vec<Vec<f64>>) {
    env.write(
        "goal.ron",
        ROBOT.replace("[0.3, 2.0, -1.5]", "[1.0, -0.5, 2.5]"),
    );
    let shape = env
        .run(&["ctr", "shape", "goal.ron", "--model", "bending", "--json"])
        .json();
    (
        f64s(&shape["tip"]["position"]),
        matrix(&shape["tip"]["rotation"]),
    )
}

#[test]
fn ik_with_direction_reaches_position_and_tangent() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    let (p, r) = goal_tip(&env);
    let t = [r[0][2], r[1][2], r[2][2]];
    let json = env
        .run(&[
            "ctr",
            "ik",
            "robot.ron",
            "--model",
            "bending",
            "--target",
            &format!("{},{},{}", p[0], p[1], p[2]),
            "--direction",
            &format!("{},{},{}", 2.0 * t[0], 2.0 * t[1], 2.0 * t[2]),
            "--json",
        ])
        .json();
    assert_eq!(json["reached"], true, "{json}");
    assert!(json["direction_error"].as_f64().unwrap() <= 1e-6);
}

#[test]
/// An unreachable target used to exit 0 (issue 20): the closest point is still printed,
/// with `reached: false`, and the command exits 1 saying how close it got.
fn an_unreachable_target_exits_1_reporting_the_closest_point() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    let out = env.run(&[
        "ctr",
        "ik",
        "robot.ron",
        "--model",
        "bending",
        "--target",
        "0,0.25,0.3",
        "--json",
    ]);
    let json = out.json_after_error(1, "target not reached: the closest point found is");
    assert_eq!(json["reached"], false);
    let residual = json["residual"].as_f64().unwrap();
    let tip = f64s(&json["tip"]["position"]);
    assert!((distance(&tip, &[0.0, 0.25, 0.3]) - residual).abs() < 1e-12);
    assert!(residual > 0.01);
    // The human table says so too.
    let human = env.run(&[
        "ctr",
        "ik",
        "robot.ron",
        "--model",
        "bending",
        "--target",
        "0,0.25,0.3",
    ]);
    assert_eq!(human.status, 1);
    assert!(human.stdout.contains("NOT reached"));
    assert!(human.stderr.contains("try more --restarts"), "{human:?}");
}

#[test]
fn targets_csv_follows_a_path_row_by_row() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    let goal = shape_tip(
        &env,
        ("bending", &[]),
        &[1.0, -0.5, 2.5],
        &[-0.04, -0.06, -0.1],
    );
    let mut csv = String::from("x,y,z,label\n");
    for k in 0..4 {
        let dx = 0.001 * f64::from(k);
        csv.push_str(&format!("{},{},{},p{k}\n", goal[0] + dx, goal[1], goal[2]));
    }
    csv.push_str("0,0.25,0.3,far\n");
    env.write("path.csv", csv);
    let json = env
        .run(&[
            "ctr",
            "ik",
            "robot.ron",
            "--model",
            "bending",
            "--targets",
            "path.csv",
            "--json",
        ])
        .json_after_error(1, "1 of 5 targets not reached (rows 5)");
    let results = json["results"].as_array().unwrap();
    assert_eq!(results.len(), 5);
    for r in &results[..4] {
        assert_eq!(r["reached"], true, "{r}");
        for key in ["rotations", "translations", "tip", "residual"] {
            assert!(!r[key].is_null(), "missing {key}");
        }
    }
    assert_eq!(results[4]["reached"], false);
    assert_eq!(json["reached"], 4);
}

#[test]
fn targets_csv_with_directions() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    let (p, r) = goal_tip(&env);
    env.write(
        "path.csv",
        format!(
            "x,y,z,dx,dy,dz\n{},{},{},{},{},{}\n",
            p[0], p[1], p[2], r[0][2], r[1][2], r[2][2]
        ),
    );
    let json = env
        .run(&[
            "ctr",
            "ik",
            "robot.ron",
            "--model",
            "bending",
            "--targets",
            "path.csv",
            "--json",
        ])
        .json();
    let results = json["results"].as_array().unwrap();
    assert_eq!(results[0]["reached"], true);
    assert!(results[0]["direction_error"].as_f64().unwrap() <= 1e-6);
}

#[test]
fn bad_targets_are_input_errors() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    let run = |args: &[&str]| {
        let mut all = vec!["ctr", "ik", "robot.ron", "--model", "bending"];
        all.extend_from_slice(args);
        env.run(&all)
    };
    run(&["--target", "0.01,0.02"]).assert_input_error(&["--target", "3"]);
    run(&["--target", "0.01,NaN,0.1"]).assert_input_error(&["--target", "finite", "NaN"]);
    run(&["--target", "0.01,inf,0.1"]).assert_input_error(&["--target", "finite"]);
    run(&["--target", "0.01,x,0.1"]).assert_input_error(&["--target", "`x`"]);
    run(&["--target", "0,0,0.1", "--direction", "0,0,0"])
        .assert_input_error(&["--direction", "non-zero"]);
    run(&["--target", "0,0,0.1", "--direction", "1,2"]).assert_input_error(&["--direction", "3"]);
    run(&["--target", "0,0,0.1", "--tolerance", "-1"]).assert_input_error(&["--tolerance"]);
    env.write("nan.csv", "x,y,z\n0,0,0.1\n0,nan,0.1\n");
    run(&["--targets", "nan.csv"]).assert_input_error(&["nan.csv:3", "`y`", "finite"]);
    env.write("missing.csv", "x,z\n0,0.1\n");
    run(&["--targets", "missing.csv"]).assert_input_error(&["missing.csv:1", "`y`"]);
    env.write("empty.csv", "x,y,z\n");
    run(&["--targets", "empty.csv"]).assert_input_error(&["empty.csv", "no data rows"]);
    env.write("short.csv", "x,y,z\n0,0\n");
    run(&["--targets", "short.csv"]).assert_input_error(&["short.csv:2"]);
    env.write("partdir.csv", "x,y,z,dx\n0,0,0.1,1\n");
    run(&["--targets", "partdir.csv"]).assert_input_error(&["partdir.csv:1", "`dy`"]);
    env.write("zerodir.csv", "x,y,z,dx,dy,dz\n0,0,0.1,0,0,0\n");
    run(&["--targets", "zerodir.csv"]).assert_input_error(&[
        "zerodir.csv:2",
        "dx,dy,dz",
        "non-zero",
    ]);
    env.write("garbage.csv", [0xff_u8, 0xfe, 0x00, 0x12, b'\n', 0x80]);
    let out = run(&["--targets", "garbage.csv"]);
    out.assert_input_error(&["garbage.csv"]);
    run(&["--targets", "absent.csv"]).assert_input_error(&["absent.csv"]);
    // Neither or both of --target and --targets.
    let out = run(&[]);
    assert_eq!(out.status, 2);
    let out = run(&["--target", "0,0,0.1", "--targets", "nan.csv"]);
    assert_eq!(out.status, 2);
}

#[test]
fn jacobian_rejects_bad_files() {
    let env = TestEnv::new();
    env.write("bad.ron", ROBOT.replace("[0.3, 2.0, -1.5]", "[0.3, 2.0]"));
    env.run(&["ctr", "jacobian", "bad.ron"])
        .assert_input_error(&["bad.ron", "rotations", "3"]);
    env.write("garbage.ron", [0xff_u8, 0x00, 0x13]);
    env.run(&["ctr", "jacobian", "garbage.ron"])
        .assert_input_error(&["garbage.ron"]);
}

/// The plane y = −0.03 m as two triangles over the robot's reach.
const WALL: &str = "v -1 -0.03 -1\nv 1 -0.03 -1\nv 1 -0.03 1\nv -1 -0.03 1\nf 1 2 3\nf 1 3 4\n";

#[test]
fn ik_keeps_the_minimum_clearance_to_obstacles() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    env.write("wall.obj", WALL);
    let goal = shape_tip(
        &env,
        ("bending", &[]),
        &[0.8, -0.3, 2.0],
        &[-0.04, -0.06, -0.1],
    );
    let target = format!("{},{},{}", goal[0], goal[1], goal[2]);
    let json = env
        .run(&[
            "ctr",
            "ik",
            "robot.ron",
            "--model",
            "bending",
            "--target",
            &target,
            "--obstacles",
            "wall.obj",
            "--min-clearance",
            "0.005",
            "--json",
        ])
        .json();
    assert_eq!(json["reached"], true, "{json}");
    let clearance = &json["clearance"];
    assert!(
        clearance["distance"].as_f64().unwrap() >= 0.005,
        "{clearance}"
    );
    // The closest robot point is on the wall's side; the mesh point on the wall.
    assert!((clearance["obstacle_point"][1].as_f64().unwrap() + 0.03).abs() < 1e-12);
    // A target 1 mm from the wall is out of reach with 5 mm clearance: closest point.
    let json = env
        .run(&[
            "ctr",
            "ik",
            "robot.ron",
            "--model",
            "bending",
            "--target",
            "0,-0.029,0.12",
            "--obstacles",
            "wall.obj",
            "--min-clearance",
            "0.005",
            "--json",
        ])
        .json_after_error(1, "target not reached");
    assert_eq!(json["reached"], false);
    assert!(json["clearance"]["distance"].as_f64().unwrap() >= 0.005);
}

#[test]
fn bad_obstacles_are_input_errors() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    env.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 nope\nf 1 2 3\n");
    env.run(&[
        "ctr",
        "ik",
        "robot.ron",
        "--model",
        "bending",
        "--target",
        "0,0,0.1",
        "--obstacles",
        "bad.obj",
    ])
    .assert_input_error(&["bad.obj:3"]);
    let out = env.run(&[
        "ctr",
        "ik",
        "robot.ron",
        "--model",
        "bending",
        "--target",
        "0,0,0.1",
        "--min-clearance",
        "0.001",
    ]);
    assert_eq!(out.status, 2);
    env.write("wall.obj", WALL);
    env.run(&[
        "ctr",
        "ik",
        "robot.ron",
        "--model",
        "bending",
        "--target",
        "0,0,0.1",
        "--obstacles",
        "wall.obj",
        "--min-clearance",
        "inf",
    ])
    .assert_input_error(&["--min-clearance"]);
}

#[test]
fn loaded_jacobian_at_zero_load_matches_the_torsion_jacobian() {
    // Two independent methods: differences of the loaded model's solves against the
    // torsion model's variational equations.
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    let torsion = jacobian_json(&env, "torsion", &[]);
    let loaded = jacobian_json(&env, "loaded", &[]);
    assert_eq!(loaded["model"], "loaded");
    let estimate = loaded["error_estimate"].as_f64().unwrap();
    assert!(estimate < 1e-6, "estimate {estimate:e}");
    for key in ["jacobian", "precurvature_jacobian"] {
        let e = relative_error(&matrix(&torsion[key]), &matrix(&loaded[key]));
        assert!(e < 1e-6, "{key}: relative difference {e:e}");
    }
    // Under a tip force the Jacobian changes, and stays well estimated.
    let pushed = jacobian_json(&env, "loaded", &["--tip-force", "0.05,0,0"]);
    assert!(pushed["error_estimate"].as_f64().unwrap() < 1e-5);
    let e = relative_error(&matrix(&torsion["jacobian"]), &matrix(&pushed["jacobian"]));
    assert!(
        e > 1e-3,
        "a 0.05 N tip force should change the Jacobian ({e:e})"
    );
}

#[test]
fn load_flags_need_the_loaded_model_and_densities_for_gravity() {
    let env = TestEnv::new();
    env.write("robot.ron", ROBOT);
    env.run(&["ctr", "jacobian", "robot.ron", "--tip-force", "0.1,0,0"])
        .assert_input_error(&["--model loaded"]);
    env.run(&[
        "ctr",
        "jacobian",
        "robot.ron",
        "--model",
        "loaded",
        "--tip-force",
        "0.1,nan,0",
    ])
    .assert_input_error(&["--tip-force"]);
    env.run(&[
        "ctr",
        "ik",
        "robot.ron",
        "--target",
        "0,0,0.1",
        "--tip-force",
        "0.1,0,0",
    ])
    .assert_input_error(&["--model loaded"]);
    // ROBOT's tubes have no density: gravity is refused before solving, naming the line.
    env.run(&[
        "ctr",
        "ik",
        "robot.ron",
        "--model",
        "loaded",
        "--gravity",
        "0,0,-9.81",
        "--target",
        "0,0,0.1",
    ])
    .assert_input_error(&["robot.ron:3", "density"]);
}
