//! The recorded `ctr ik` cases checked by what an answer promises rather than by its bits:
//! each case of [`super::CASES`] named `ctr-ik-*` is run, and the tip of every solution is
//! evaluated again by `ctr shape` at the actuation it reports (same robot, model and
//! load). A reachable target must be reached: the flag set and that tip within the
//! tolerance of the target position (and of the direction, where one is asked for). An
//! unreachable one is listed in [`UNREACHED`] with a bound: the flag clear and that tip no
//! farther from the target than the bound. A minimum clearance asked for must hold.

use serde_json::Value;

use super::common::TestEnv;
use super::{CASES, arguments};

/// Position (m) and direction (rad) tolerance: `ctr ik`'s defaults, which the cases use.
const TOLERANCE: f64 = 1e-6;

/// The cases whose target is out of reach, each with the distance (m) its closest point
/// must not exceed: the closest distance recorded for the case when the bound was set.
const UNREACHED: &[(&str, f64)] = &[
    ("ctr-ik-unreachable", 0.245_237_918_486_118),
    ("ctr-ik-obstacles", 0.004_292_642_384_101_14),
];

/// Options of `ctr ik` that `ctr shape` takes as they are (the model and its load).
const MODEL_OPTIONS: &[&str] = &["--model", "--gravity", "--tip-force", "--tip-moment"];

/// The three numbers of a JSON array.
fn vector(value: &Value) -> [f64; 3] {
    let v: Vec<f64> = value
        .as_array()
        .expect("a JSON array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect();
    [v[0], v[1], v[2]]
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

/// The angle (rad) between the tip z axis (third column of `rotation`) and `direction`.
fn direction_error(rotation: &Value, direction: [f64; 3]) -> f64 {
    let rows = rotation.as_array().expect("rotation rows");
    let z: Vec<f64> = rows
        .iter()
        .map(|r| r[2].as_f64().expect("a number"))
        .collect();
    let norm = distance(direction, [0.0; 3]);
    let d: Vec<f64> = direction.iter().map(|v| v / norm).collect();
    let dot = z[0] * d[0] + z[1] * d[1] + z[2] * d[2];
    let cross = [
        z[1] * d[2] - z[2] * d[1],
        z[2] * d[0] - z[0] * d[2],
        z[0] * d[1] - z[1] * d[0],
    ];
    distance(cross, [0.0; 3]).atan2(dot)
}

/// The tips `ctr shape` computes at the actuations of `solutions`, for the `ctr ik`
/// arguments `args` (robot file third).
fn shape_tips(env: &TestEnv, name: &str, args: &[String], solutions: &[&Value]) -> Vec<Value> {
    let tubes = solutions[0]["rotations"]
        .as_array()
        .expect("rotations")
        .len();
    let mut csv = (0..tubes)
        .map(|i| format!("rotation_{i}"))
        .chain((0..tubes).map(|i| format!("translation_{i}")))
        .collect::<Vec<_>>()
        .join(",");
    for s in solutions {
        let row: Vec<String> = ["rotations", "translations"]
            .iter()
            .flat_map(|key| s[*key].as_array().expect("actuation").clone())
            .map(|v| format!("{:e}", v.as_f64().expect("a number")))
            .collect();
        csv.push('\n');
        csv.push_str(&row.join(","));
    }
    let path = env.path(&format!("{name}-actuations.csv"));
    std::fs::write(&path, csv).expect("write the actuations");
    let mut shape = vec!["ctr".to_owned(), "shape".to_owned(), args[2].clone()];
    for pair in args.windows(2) {
        if MODEL_OPTIONS.contains(&pair[0].as_str()) {
            shape.extend(pair.iter().cloned());
        }
    }
    shape.extend([
        "--actuations".to_owned(),
        path.display().to_string(),
        "--json".to_owned(),
    ]);
    let json = env.run(&shape).json();
    let results = json["results"].as_array().expect("shape results").clone();
    assert_eq!(
        results.len(),
        solutions.len(),
        "{name}: one tip per solution"
    );
    results.iter().map(|r| r["tip"].clone()).collect()
}

#[test]
fn ik_cases_reach_their_targets_or_stay_within_their_bounds() {
    let env = TestEnv::new();
    let image = env.path("unused.png");
    let cases: Vec<_> = CASES
        .iter()
        .filter(|c| c.name.starts_with("ctr-ik-"))
        .collect();
    assert!(cases.len() >= 7, "the recorded ctr ik cases");
    for (name, _) in UNREACHED {
        assert!(cases.iter().any(|c| c.name == *name), "no case {name}");
    }
    for case in cases {
        let args = arguments(case, &env, &image);
        let outcome = env.run(&args);
        let json: Value = serde_json::from_str(&outcome.stdout)
            .unwrap_or_else(|err| panic!("{}: no JSON ({err}): {outcome:?}", case.name));
        let solutions: Vec<&Value> = match json.get("results") {
            Some(results) => results.as_array().expect("results").iter().collect(),
            None => vec![&json],
        };
        let bound = UNREACHED.iter().find(|(n, _)| *n == case.name).map(|b| b.1);
        let expected_status = if bound.is_some() { 1 } else { 0 };
        assert_eq!(
            outcome.status, expected_status,
            "{}: {outcome:?}",
            case.name
        );
        let tips = shape_tips(&env, case.name, &args, &solutions);
        for (k, (s, tip)) in solutions.iter().zip(&tips).enumerate() {
            let what = format!("{} solution {k}", case.name);
            let residual = distance(vector(&tip["position"]), vector(&s["target"]));
            let reached = s["reached"].as_bool().expect("reached");
            match bound {
                None => {
                    assert!(reached, "{what}: not reached");
                    assert!(residual <= TOLERANCE, "{what}: tip {residual:e} m away");
                    if let Some(d) = s.get("direction") {
                        let error = direction_error(&tip["rotation"], vector(d));
                        assert!(error <= TOLERANCE, "{what}: direction off by {error:e} rad");
                    }
                }
                Some(bound) => {
                    assert!(!reached, "{what}: an out-of-reach target reported reached");
                    assert!(
                        residual <= bound,
                        "{what}: tip {residual:e} m away, farther than the bound {bound:e} m"
                    );
                }
            }
            if let Some(pair) = args.windows(2).find(|p| p[0] == "--min-clearance") {
                let minimum: f64 = pair[1].parse().expect("a number");
                let clearance = s["clearance"]["distance"].as_f64().expect("clearance");
                assert!(
                    clearance >= minimum * (1.0 - 1e-9),
                    "{what}: clearance {clearance:e} m"
                );
            }
        }
    }
}
