//! End-to-end tests of `microkin ctr design`: the bundled task designed, its outputs
//! verified independently by `ctr shape --actuations` and `ctr stability`; an impossible
//! task (exit 1, the best design printed, nothing written); determinism; bad task files
//! (exit 2 naming the field and line).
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

/// `ctr shape design.ron --actuations a.csv --model MODEL` puts every tip within 0.5 mm
/// of its target.
fn assert_tips_on_targets(env: &TestEnv, model: &str, targets: &[Vec<f64>]) {
    let args = [
        "ctr",
        "shape",
        "design.ron",
        "--actuations",
        "a.csv",
        "--model",
        model,
        "--json",
    ];
    let shapes = env.run(&args).json();
    let results = shapes["results"].as_array().unwrap();
    assert_eq!(results.len(), targets.len());
    for (want, r) in targets.iter().zip(results) {
        let tip = f64s(&r["tip"]["position"]);
        let error = (0..3)
            .map(|k| (tip[k] - want[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(error <= 5e-4, "tip {tip:?} target {want:?}: {error}");
    }
}

const FAST: [&str; 4] = ["--population", "12", "--generations", "15"];

#[test]
fn the_bundled_task_is_designed_and_its_outputs_verify_independently() {
    let env = TestEnv::new();
    let task = fixture("ctr-design-two-tube.ron");
    let mut args = vec![
        "ctr".to_owned(),
        "design".to_owned(),
        task.display().to_string(),
        "--out".to_owned(),
        "design.ron".to_owned(),
        "--actuations".to_owned(),
        "a.csv".to_owned(),
        "--svg".to_owned(),
        "design.svg".to_owned(),
        "--json".to_owned(),
    ];
    args.extend(FAST.iter().map(|s| (*s).to_owned()));
    let report = env.run(&args).json();
    for key in ["feasible", "design", "targets", "margins", "evaluations"] {
        assert!(report.get(key).is_some(), "missing {key}");
    }
    for key in ["strain", "snap", "clearance", "nesting"] {
        assert!(
            report["margins"].get(key).is_some(),
            "missing margins.{key}"
        );
    }
    assert_eq!(report["feasible"], true);
    assert!(report["margins"]["snap"].as_f64().unwrap() > 0.0);
    assert!(report["margins"]["strain"].as_f64().unwrap() >= 0.0);
    let targets = report["targets"].as_array().unwrap();
    for t in targets {
        for key in [
            "target",
            "reached",
            "error",
            "rotations",
            "translations",
            "clearance",
            "stability",
        ] {
            assert!(t.get(key).is_some(), "missing targets[].{key}");
        }
    }
    // Reload the design and its actuations with `ctr shape` (bending, the task's model).
    let wanted: Vec<Vec<f64>> = targets.iter().map(|t| f64s(&t["target"])).collect();
    assert_tips_on_targets(&env, "bending", &wanted);
    // Snap-free at the design file's translations, by `ctr stability`.
    let stability = env
        .run(&["ctr", "stability", "design.ron", "--json"])
        .json();
    assert_eq!(stability["snap_free"], true);
    assert!(stability["stability"].as_f64().unwrap() > 0.0);
    let svg = std::fs::read_to_string(env.path("design.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("target 3"));
    // Every other command loads the design.
    env.run(&["ctr", "shape", "design.ron", "--model", "torsion", "--json"])
        .json();
    env.run(&["ctr", "jacobian", "design.ron", "--json"]).json();
}

#[test]
fn the_same_seed_prints_the_same_design() {
    let env = TestEnv::new();
    let task = fixture("ctr-design-two-tube.ron").display().to_string();
    let run = |seed: &str| {
        let mut args = vec!["ctr", "design", &task, "--json", "--seed", seed];
        args.extend(["--population", "8", "--generations", "4"]);
        env.run(&args)
    };
    let (a, b) = (run("3"), run("3"));
    assert!(a.status == 0 || a.status == 1, "{a:?}");
    assert_eq!(a.stdout, b.stdout);
}

const IMPOSSIBLE: &str = r#"(
  tubes: 2,
  stock: [
    (outer_diameter: 2.3e-3, inner_diameter: 1.9e-3),
    (outer_diameter: 1.2e-3, inner_diameter: 0.8e-3),
  ],
  material: (youngs_modulus: 50e9, poisson_ratio: 0.3),
  bounds: (
    curvature: (0.0, 20.0),
    curved_length: (0.02, 0.08),
    straight_length: (0.05, 0.25),
    translation: (-0.2, 0.0),
  ),
  model: "bending",
  targets: [
    (position: (0.0, 0.0, 0.12), tolerance: 5e-4),
    (position: (0.0, 0.0, 2.0), tolerance: 5e-4),
  ],
)
"#;

/// Runs `ctr design` on `task` with a small budget, JSON out; the outcome.
fn design_small(env: &TestEnv, task: &std::path::Path, extra: &[&str]) -> common::Outcome {
    let mut args = vec!["ctr", "design", task.to_str().unwrap(), "--json"];
    args.extend(["--population", "6", "--generations", "2"]);
    args.extend(extra);
    env.run(&args)
}

#[test]
fn an_impossible_task_exits_1_with_the_best_design_and_the_targets_it_misses() {
    let env = TestEnv::new();
    // A target 2 m ahead: no tube of the task is longer than 0.33 m.
    let task = env.write("task.ron", IMPOSSIBLE);
    let out = design_small(&env, &task, &["--out", "design.ron", "--svg", "design.svg"]);
    let report = out.json_after_error(1, "no feasible design");
    assert!(out.stderr.contains("targets missed (targets") && out.stderr.contains('1'));
    assert_eq!(report["feasible"], false);
    let missed = report["missed"].as_array().unwrap();
    assert!(missed.contains(&serde_json::json!(1)), "{report}");
    assert_eq!(report["targets"][1]["reached"], false);
    assert!(report["targets"][1]["error"].as_f64().unwrap() > 1.5);
    assert_eq!(report["design"]["tubes"].as_array().unwrap().len(), 2);
    assert!(!env.path("design.ron").exists() && !env.path("design.svg").exists());
    // A target inside the 20 mm cube of ctr-obstacle.obj (centred at (35, 0, 130) mm).
    let obstacle = std::fs::read_to_string(fixture("ctr-obstacle.obj")).unwrap();
    env.write("cube.obj", obstacle);
    let inside = IMPOSSIBLE
        .replacen("(0.0, 0.0, 2.0)", "(0.035, 0.0, 0.13)", 1)
        .replacen(
            "model:",
            "obstacles: [\"cube.obj\"], min_clearance: 1e-4, model:",
            1,
        );
    let task = env.write("inside.ron", inside);
    let out = design_small(&env, &task, &["--actuations", "a.csv"]);
    let report = out.json_after_error(1, "no feasible design");
    let missed = report["missed"].as_array().unwrap();
    assert!(missed.contains(&serde_json::json!(1)), "{report}");
    assert_eq!(report["targets"][1]["reached"], false);
    assert!(!env.path("a.csv").exists());
}

#[test]
fn bad_task_files_exit_2_naming_the_field_and_line() {
    let env = TestEnv::new();
    let valid = std::fs::read_to_string(fixture("ctr-design-two-tube.ron")).unwrap();
    // The fixture with `from` replaced by `to`, written to `name`: its path and the line of
    // `to` (1-based).
    let edited = |name: &str, from: &str, to: &str| {
        let text = valid.replacen(from, to, 1);
        assert_ne!(text, valid, "{from} not in the fixture");
        let line = 1 + text.lines().position(|l| l.contains(to)).unwrap();
        (env.write(name, &text), line)
    };
    let design = |path: &std::path::Path| env.run(&["ctr", "design", path.to_str().unwrap()]);
    // Semantic errors, each at its field's line: the second target's tolerance, bounds out
    // of order, a stock size with its bore wider than itself, an unsupported model.
    let target = "(position: (-0.00283, 0.01645, 0.13722), tolerance: ";
    for (name, from, to, field) in [
        (
            "tolerance.ron",
            format!("{target}5e-4)"),
            format!("{target}-5e-4)"),
            "targets[1].tolerance",
        ),
        (
            "bounds.ron",
            "curvature: (0.0, 20.0)".into(),
            "curvature: (20.0, 0.0)".into(),
            "bounds.curvature",
        ),
        (
            "stock.ron",
            "inner_diameter: 1.4e-3".into(),
            "inner_diameter: 1.8e-3".into(),
            "stock[1].inner_diameter",
        ),
        (
            "model.ron",
            "model: \"bending\"".into(),
            "model: \"loaded\"".into(),
            "model",
        ),
    ] {
        let (path, line) = edited(name, &from, &to);
        design(&path).assert_input_error(&[&format!("{name}:{line}:"), field]);
    }
    // An unknown field, a syntax error, a missing obstacle mesh (named relative to the
    // task's folder), garbage, an empty file, a missing file.
    let (path, _) = edited(
        "unknown.ron",
        "strain_limit: 0.06,",
        "strain_limit: 0.06, colour: 3,",
    );
    design(&path).assert_input_error(&["unknown.ron:", "colour"]);
    let (path, _) = edited("syntax.ron", "tubes: 2,", "tubes: 2");
    design(&path).assert_input_error(&["syntax.ron:"]);
    let (path, _) = edited(
        "mesh.ron",
        "strain_limit: 0.06,",
        "strain_limit: 0.06, obstacles: [\"nowhere.obj\"],",
    );
    design(&path).assert_input_error(&["nowhere.obj"]);
    design(&env.write("garbage.ron", "\u{1}\u{2}garbage")).assert_input_error(&["garbage.ron:"]);
    design(&env.write("empty.ron", "")).assert_input_error(&["empty.ron", "empty"]);
    design(std::path::Path::new("missing.ron")).assert_input_error(&["missing.ron"]);
}

#[test]
fn obstacles_are_read_relative_to_the_task_and_the_clearance_is_reported() {
    let env = TestEnv::new();
    let valid = std::fs::read_to_string(fixture("ctr-design-two-tube.ron")).unwrap();
    std::fs::create_dir_all(env.path("task")).unwrap();
    let obstacle = std::fs::read_to_string(fixture("ctr-obstacle.obj")).unwrap();
    env.write("task/wall.obj", obstacle);
    let text = valid.replacen(
        "strain_limit: 0.06,",
        "strain_limit: 0.06, obstacles: [\"wall.obj\"], min_clearance: 1e-4,",
        1,
    );
    let path = env.write("task/task.ron", &text);
    let out = env.run(&[
        "ctr",
        "design",
        path.to_str().unwrap(),
        "--json",
        "--population",
        "8",
        "--generations",
        "3",
    ]);
    assert!(out.status == 0 || out.status == 1, "{out:?}");
    let report: serde_json::Value = serde_json::from_str(&out.stdout).unwrap();
    assert!(report["margins"]["clearance"].is_number(), "{report}");
    for t in report["targets"].as_array().unwrap() {
        if t["reached"] == true {
            assert!(t["clearance"].as_f64().unwrap() >= 1e-4);
        }
    }
}

/// Stock of the recovery tasks (OD, ID in m).
const STOCK: [(f64, f64); 3] = [(2.3e-3, 1.9e-3), (1.7e-3, 1.4e-3), (1.2e-3, 0.8e-3)];
const STROKE: (f64, f64) = (-0.2, 0.0);

/// The robot file of the stock `sizes` with (κ, curved, straight) per tube, at rest.
fn known_robot(sizes: &[usize], shape: &[(f64, f64, f64)]) -> String {
    let tubes: Vec<String> = sizes
        .iter()
        .zip(shape)
        .map(|(&s, &(curvature, curved, straight))| {
            format!(
                "    (outer_diameter: {}, inner_diameter: {}, youngs_modulus: 50e9, poisson_ratio: 0.3, \
                 straight_length: {straight}, curved_length: {curved}, curvature: {curvature}),\n",
                STOCK[s].0, STOCK[s].1
            )
        })
        .collect();
    let zeros = vec!["0.0"; sizes.len()].join(", ");
    format!(
        "(\n  tubes: [\n{}  ],\n  rotations: [{zeros}],\n  translations: [{zeros}],\n)\n",
        tubes.concat()
    )
}

/// `count` seeded random actuations of the robot in `text` within the stroke, as the CSV
/// `ctr shape --actuations` reads.
fn random_actuations(text: &str, count: usize, seed: u64) -> String {
    let robot =
        ctr_mechanics::Robot::new(ron::from_str::<RobotTubes>(text).unwrap().tubes).unwrap();
    let n = robot.len();
    let b = ctr_mechanics::TranslationBox::new(&robot)
        .unwrap()
        .with_stroke(STROKE.0, STROKE.1);
    let mut rng = microkin_rng::SplitMix64::new(seed);
    let mut csv = (0..n)
        .map(|i| format!("rotation_{i}"))
        .chain((0..n).map(|i| format!("translation_{i}")))
        .collect::<Vec<_>>()
        .join(",");
    for _ in 0..count {
        let rotations: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let mut t = [0.0; ctr_mechanics::MAX_TUBES];
        for slot in t.iter_mut().take(n) {
            *slot = rng.uniform(0.1, 0.9);
        }
        let beta = b.translations(&b.at_fractions(&t));
        let row: Vec<String> = rotations
            .iter()
            .chain(&beta[..n])
            .map(f64::to_string)
            .collect();
        csv.push('\n');
        csv.push_str(&row.join(","));
    }
    csv.push('\n');
    csv
}

#[derive(serde::Deserialize)]
struct RobotTubes {
    tubes: Vec<ctr_mechanics::Tube>,
    #[allow(dead_code)]
    rotations: Vec<f64>,
    #[allow(dead_code)]
    translations: Vec<f64>,
}

/// The design task of `tubes` tubes from the stock for `targets`, with `model`.
fn task_text(tubes: usize, model: &str, targets: &[Vec<f64>]) -> String {
    let stock: Vec<String> = STOCK
        .iter()
        .map(|(o, i)| format!("(outer_diameter: {o}, inner_diameter: {i})"))
        .collect();
    let targets: Vec<String> = targets
        .iter()
        .map(|p| {
            format!(
                "    (position: ({}, {}, {}), tolerance: 5e-4),\n",
                p[0], p[1], p[2]
            )
        })
        .collect();
    format!(
        "(\n  tubes: {tubes},\n  stock: [{}],\n  material: (youngs_modulus: 50e9, poisson_ratio: 0.3),\n  \
         nesting_gap: 1e-4,\n  bounds: (curvature: (0.0, 20.0), curved_length: (0.02, 0.08), \
         straight_length: (0.05, 0.25), translation: ({}, {})),\n  strain_limit: 0.06,\n  \
         model: \"{model}\",\n  targets: [\n{}  ],\n)\n",
        stock.join(", "),
        STROKE.0,
        STROKE.1,
        targets.concat()
    )
}

/// Recovery through the CLI: targets by `ctr shape --actuations` of a known design at
/// seeded random actuations (each a unique stable equilibrium), designed by `ctr design`,
/// then verified by reloading the outputs: `ctr shape --actuations` puts every tip within
/// 0.5 mm, `ctr stability` calls the design snap-free at every target's translations, and
/// every precurvature is within the strain limit.
fn recover(
    sizes: &[usize],
    shape: &[(f64, f64, f64)],
    model: &str,
    count: usize,
    budget: [&str; 4],
) {
    let env = TestEnv::new();
    let known = known_robot(sizes, shape);
    env.write("known.ron", &known);
    env.write("fk.csv", random_actuations(&known, count, 7));
    let fk = env
        .run(&[
            "ctr",
            "shape",
            "known.ron",
            "--actuations",
            "fk.csv",
            "--model",
            model,
            "--json",
        ])
        .json();
    let targets: Vec<Vec<f64>> = fk["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            if model == "torsion" {
                assert_eq!(r["equilibria"], 1, "{r}");
                assert!(r["stability"].as_f64().unwrap() > 0.0);
            }
            f64s(&r["tip"]["position"])
        })
        .collect();
    let task = env.write("task.ron", task_text(sizes.len(), model, &targets));
    let mut args = vec!["ctr", "design", task.to_str().unwrap(), "--json"];
    args.extend(["--out", "design.ron", "--actuations", "a.csv"]);
    args.extend(budget);
    let report = env.run(&args).json();
    assert_eq!(report["feasible"], true, "{report}");
    // Tips re-solved from the written files alone.
    assert_tips_on_targets(&env, model, &targets);
    // Snap-free by `ctr stability` at every target's actuation.
    let design = std::fs::read_to_string(env.path("design.ron")).unwrap();
    let tubes_part = &design[..design.find("rotations:").unwrap()];
    let csv = std::fs::read_to_string(env.path("a.csv")).unwrap();
    let n = sizes.len();
    for (k, line) in csv.lines().skip(1).enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        let file = format!(
            "{tubes_part}rotations: [{}],\n    translations: [{}],\n)\n",
            cells[1..=n].join(", "),
            cells[n + 1..=2 * n].join(", ")
        );
        let name = format!("target-{k}.ron");
        env.write(&name, file);
        let stability = env.run(&["ctr", "stability", &name, "--json"]).json();
        assert_eq!(stability["snap_free"], true, "target {k}: {stability}");
        assert_eq!(stability["equilibria"], 1, "target {k}: {stability}");
    }
    // Within the strain limit: κ ≤ 2ε/(OD(1−ε)) with ε = 6 %.
    for tube in report["design"]["tubes"].as_array().unwrap() {
        let od = tube["outer_diameter"].as_f64().unwrap();
        let limit = 2.0 * 0.06 / (od * (1.0 - 0.06));
        assert!(tube["curvature"].as_f64().unwrap() <= limit * (1.0 + 1e-12));
    }
    assert!(report["margins"]["strain"].as_f64().unwrap() >= 0.0);
    assert!(report["margins"]["snap"].as_f64().unwrap() > 0.0);
}

#[test]
fn recovers_a_known_two_tube_design_with_the_torsion_model() {
    recover(
        &[0, 2],
        &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)],
        "torsion",
        3,
        ["--population", "12", "--generations", "10"],
    );
}

#[test]
fn recovers_a_known_three_tube_design_with_the_bending_model() {
    recover(
        &[0, 1, 2],
        &[(4.0, 0.05, 0.08), (6.0, 0.05, 0.13), (8.0, 0.04, 0.19)],
        "bending",
        4,
        ["--population", "12", "--generations", "15"],
    );
}

/// The largest search the options allow (10⁴ designs per generation for 10⁴ generations)
/// would run for days: refused up front with its estimate, before any evaluation.
#[test]
fn a_search_of_days_is_refused_with_its_estimate() {
    let env = TestEnv::new();
    let task = fixture("ctr-design-two-tube.ron").display().to_string();
    env.run(&[
        "ctr",
        "design",
        &task,
        "--population",
        "10000",
        "--generations",
        "10000",
    ])
    .assert_input_error(&["--population 10000", "target solves", "lower --population"]);
}
