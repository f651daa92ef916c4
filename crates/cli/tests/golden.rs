//! The golden check (issue 15): every command's `--json` on every fixture and on the demo's
//! inputs, compared with the outputs recorded in `tests/golden/<case>.json`. Numbers are
//! compared numerically, within 1e-12 relative to the larger of the two values and of the
//! largest magnitude in the same JSON array (so that rounding noise beside a large
//! coordinate is not a difference); keys, strings, booleans, nulls and the structure must
//! match exactly. A failure lists every differing JSON path of every case.
//!
//! Re-recording (after an intended change of an output):
//!
//! ```sh
//! MICROKIN_BLESS=1 cargo test -p microkin --release --test golden          # every case
//! MICROKIN_BLESS='hexapod-calibrate*,fit-image*,fit-arcs-auto*' cargo test -p microkin --release --test golden
//! ```
//!
//! `MICROKIN_BLESS` takes `1`/`all`, or comma-separated case names where a trailing `*`
//! matches any suffix; only the cases named are re-recorded, every other case is still
//! compared. Inputs: `fixtures/` (`@name`), small inputs beside the goldens
//! (`tests/golden/inputs/`, `%name`), and a synthetic tube image drawn here (`&tube.png`);
//! files that commands write go to a temporary folder (`^name`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;
mod ik_reach;

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use common::{TestEnv, fixture};
use serde_json::Value;

/// Relative tolerance of the numeric comparison.
const RELATIVE: f64 = 1e-12;

/// Most differing paths listed per case.
const MOST_LISTED: usize = 40;

/// Keys whose values are wall-clock measurements, not results: never compared.
const TIMINGS: &[&str] = &["seconds"];

/// One command line (without `--json`) and the name of its golden file.
struct Case {
    name: &'static str,
    args: &'static [&'static str],
}

macro_rules! cases {
    ($($name:literal => [$($arg:literal),* $(,)?]),* $(,)?) => {
        &[$(Case { name: $name, args: &[$($arg),*] }),*]
    };
}

/// Every case. The demo's inputs are the docs' commands on the fixtures, the loaded
/// model's demo load (tip force 0.05 N along x, gravity along −y), the IK demo targets and
/// the workspace demo (8192 Sobol samples with the obstacle mesh).
const CASES: &[Case] = cases![
    // ctr arcs
    "ctr-arcs" => ["ctr", "arcs", "@arcs-three.ron", "--samples", "50"],
    "ctr-arcs-mesh" => ["ctr", "arcs", "@arcs-three.ron", "--mesh", "^arcs.obj", "--radius", "5e-4", "--inner-radius", "3e-4"],
    // ctr shape
    "ctr-shape-two-tube-bending" => ["ctr", "shape", "@ctr-two-tube.ron", "--model", "bending"],
    "ctr-shape-two-tube-torsion" => ["ctr", "shape", "@ctr-two-tube.ron", "--model", "torsion"],
    "ctr-shape-three-tube-bending" => ["ctr", "shape", "@ctr-three-tube.ron", "--model", "bending", "--samples", "7"],
    "ctr-shape-three-tube-torsion" => ["ctr", "shape", "@ctr-three-tube.ron"],
    "ctr-shape-snapping-torsion" => ["ctr", "shape", "@ctr-snapping.ron", "--samples", "5"],
    "ctr-shape-loaded-torsion" => ["ctr", "shape", "@ctr-loaded.ron", "--samples", "30"],
    "ctr-shape-loaded-demo" => ["ctr", "shape", "@ctr-loaded.ron", "--model", "loaded", "--tip-force", "0.05,0,0", "--gravity", "0,-9.81,0", "--samples", "30"],
    "ctr-shape-loaded-moment" => ["ctr", "shape", "@ctr-loaded.ron", "--model", "loaded", "--tip-moment", "0,0,1e-3"],
    "ctr-shape-loaded-zero" => ["ctr", "shape", "@ctr-loaded.ron", "--model", "loaded"],
    "ctr-shape-obstacles-bending" => ["ctr", "shape", "@ctr-two-tube.ron", "--model", "bending", "--obstacles", "@ctr-obstacle.obj"],
    "ctr-shape-obstacles-torsion" => ["ctr", "shape", "@ctr-two-tube.ron", "--obstacles", "@ctr-obstacle.obj", "--mesh", "^shape.stl"],
    "ctr-shape-actuations-torsion" => ["ctr", "shape", "@ctr-three-tube.ron", "--actuations", "@ctr-three-tube-actuations.csv"],
    "ctr-shape-actuations-bending" => ["ctr", "shape", "@ctr-three-tube.ron", "--model", "bending", "--actuations", "@ctr-three-tube-actuations.csv"],
    "ctr-shape-actuations-loaded" => ["ctr", "shape", "@ctr-loaded.ron", "--model", "loaded", "--tip-force", "0,0.02,0", "--actuations", "@ctr-three-tube-actuations.csv"],
    // ctr stability
    "ctr-stability-snapping-sweep" => ["ctr", "stability", "@ctr-snapping.ron", "--sweep-csv", "^sweep.csv"],
    "ctr-stability-two-tube" => ["ctr", "stability", "@ctr-two-tube.ron"],
    "ctr-stability-three-tube" => ["ctr", "stability", "@ctr-three-tube.ron"],
    // ctr jacobian
    "ctr-jacobian-bending" => ["ctr", "jacobian", "@ctr-three-tube.ron", "--model", "bending"],
    "ctr-jacobian-torsion" => ["ctr", "jacobian", "@ctr-three-tube.ron"],
    "ctr-jacobian-two-tube-torsion" => ["ctr", "jacobian", "@ctr-two-tube.ron"],
    "ctr-jacobian-loaded" => ["ctr", "jacobian", "@ctr-loaded.ron", "--model", "loaded", "--tip-force", "0.05,0,0", "--gravity", "0,-9.81,0"],
    // ctr ik
    "ctr-ik-bending" => ["ctr", "ik", "@ctr-three-tube.ron", "--model", "bending", "--target", "0.02,0.01,0.15"],
    "ctr-ik-torsion" => ["ctr", "ik", "@ctr-three-tube.ron", "--target", "0.02,0.01,0.15"],
    "ctr-ik-direction" => ["ctr", "ik", "@ctr-three-tube.ron", "--model", "bending", "--target", "0.02,0.01,0.15", "--direction", "0,0,1"],
    "ctr-ik-path" => ["ctr", "ik", "@ctr-three-tube.ron", "--model", "bending", "--targets", "%ik-path.csv"],
    "ctr-ik-unreachable" => ["ctr", "ik", "@ctr-two-tube.ron", "--model", "bending", "--target", "0.3,0,0.1", "--restarts", "2"],
    "ctr-ik-loaded" => ["ctr", "ik", "@ctr-loaded.ron", "--model", "loaded", "--gravity", "0,-9.81,0", "--target", "0.02,0.01,0.15"],
    "ctr-ik-obstacles" => ["ctr", "ik", "@ctr-two-tube.ron", "--model", "bending", "--target", "0.03,0.0,0.12", "--obstacles", "@ctr-obstacle.obj", "--min-clearance", "0.002"],
    // ctr workspace
    "ctr-workspace-bending" => ["ctr", "workspace", "@ctr-two-tube.ron", "--samples", "20000", "--out", "^cloud.ply"],
    "ctr-workspace-torsion" => ["ctr", "workspace", "@ctr-two-tube.ron", "--samples", "200", "--model", "torsion", "--out", "^cloud.csv"],
    "ctr-workspace-loaded" => ["ctr", "workspace", "@ctr-loaded.ron", "--samples", "100", "--model", "loaded", "--gravity", "0,-9.81,0"],
    "ctr-workspace-obstacles-demo" => ["ctr", "workspace", "@ctr-two-tube.ron", "--samples", "8192", "--obstacles", "@ctr-obstacle.obj"],
    "ctr-workspace-halton-fixed-rotations" => ["ctr", "workspace", "@ctr-three-tube.ron", "--samples", "3000", "--sampler", "halton", "--fixed-rotations", "--resolution", "0.004"],
    "ctr-workspace-random-fixed-translations" => ["ctr", "workspace", "@ctr-three-tube.ron", "--samples", "3000", "--sampler", "random", "--seed", "7", "--fixed-translations"],
    // fit circle
    "fit-circle-geometric" => ["fit", "circle", "@arc-points.csv"],
    "fit-circle-kasa" => ["fit", "circle", "@arc-points.csv", "--method", "kasa"],
    "fit-circle-pratt" => ["fit", "circle", "@arc-points.csv", "--method", "pratt"],
    "fit-circle-taubin" => ["fit", "circle", "@arc-points.csv", "--method", "taubin"],
    "fit-circle-hyper" => ["fit", "circle", "@arc-points.csv", "--method", "hyper"],
    "fit-circle-demo" => ["fit", "circle", "@arc-points.csv", "--scale", "0.1", "--flip-y", "--robust"],
    "fit-circle-reference" => ["fit", "circle", "@arc-points.csv", "--reference", "0,0,300,0,30", "--flip-y", "--robust", "--svg", "^circle.svg"],
    "fit-circle-tube-points" => ["fit", "circle", "@tube-points.csv"],
    "fit-circle-3d" => ["fit", "circle", "%points-3d.csv"],
    // fit arcs
    "fit-arcs-two" => ["fit", "arcs", "@tube-points.csv", "--sections", "2"],
    "fit-arcs-one" => ["fit", "arcs", "@tube-points.csv", "--sections", "1"],
    "fit-arcs-auto" => ["fit", "arcs", "@tube-points.csv", "--sections", "auto"],
    // fit image (a synthetic tube drawn by this test)
    "fit-image-two" => ["fit", "image", "&tube.png", "--from", "40,180", "--to", "337,124", "--sections", "2"],
    "fit-image-auto" => ["fit", "image", "&tube.png", "--sections", "auto"],
    // hexapod
    "hexapod-ik-home" => ["hexapod", "ik", "@hexapod-h811.ron", "--pose", "0,0,0,0,0,0"],
    "hexapod-ik-pose" => ["hexapod", "ik", "@hexapod-bora.ron", "--pose", "5,-3,146,4,-2,10"],
    "hexapod-ik-poses" => ["hexapod", "ik", "@hexapod-h811.ron", "--poses", "%poses.csv"],
    "hexapod-fk" => ["hexapod", "fk", "@hexapod-h811.ron", "--legs", "2,1,0.5,-1,0,1"],
    "hexapod-fk-all" => ["hexapod", "fk", "@hexapod-h811.ron", "--legs", "2,1,0.5,-1,0,1", "--all"],
    "hexapod-fk-legs-file" => ["hexapod", "fk", "@hexapod-h811.ron", "--legs-file", "%legs.csv"],
    "hexapod-jacobian" => ["hexapod", "jacobian", "@hexapod-h811.ron", "--pose", "1,2,3,4,5,6"],
    "hexapod-workspace-h811" => ["hexapod", "workspace", "@hexapod-h811.ron"],
    "hexapod-workspace-bora-legs" => ["hexapod", "workspace", "@hexapod-bora.ron", "--resolution", "10", "--leg-diameter", "8"],
    "hexapod-calibrate" => ["hexapod", "calibrate", "@hexapod-calib-nominal.ron", "@hexapod-calib-measurements.csv"],
    "hexapod-calibrate-robust" => ["hexapod", "calibrate", "@hexapod-calib-nominal.ron", "@hexapod-calib-measurements.csv", "--robust", "--out", "^calibrated.ron"],
    "hexapod-validate-nominal" => ["hexapod", "validate", "@hexapod-calib-nominal.ron", "@hexapod-calib-measurements.csv"],
    "hexapod-validate-truth" => ["hexapod", "validate", "@hexapod-calib-truth.ron", "@hexapod-calib-measurements.csv"],
    "hexapod-plan-poses" => ["hexapod", "plan-poses", "@hexapod-bora.ron", "--count", "20", "--candidates", "300"],
];

/// The folder of the recorded outputs.
fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// Which cases `MICROKIN_BLESS` asks to re-record.
fn blessed(name: &str) -> bool {
    let Ok(spec) = std::env::var("MICROKIN_BLESS") else {
        return false;
    };
    spec.split(',').map(str::trim).any(|pattern| match pattern {
        "1" | "all" | "*" => true,
        _ => match pattern.strip_suffix('*') {
            Some(prefix) => name.starts_with(prefix),
            None => name == pattern,
        },
    })
}

/// A synthetic camera image of a bright tube on a dark, slightly textured background: a
/// weakly curved first section (150 px at 1/600 px⁻¹) and a more curved second one (170 px
/// at 1/200 px⁻¹), drawn with anti-aliased edges, from (40, 180) to about (337.5, 124.2).
fn tube_image(path: &Path) {
    let (w, h) = (380_u32, 240_u32);
    let mut points = Vec::new();
    let (mut p, mut heading) = ([40.0_f64, 180.0_f64], -0.6_f64);
    for (curvature, length) in [(1.0 / 600.0, 150.0), (1.0 / 200.0, 170.0)] {
        let steps = (length / 0.5) as usize;
        for _ in 0..steps {
            points.push(p);
            heading += curvature * 0.5;
            p = [p[0] + 0.5 * heading.cos(), p[1] + 0.5 * heading.sin()];
        }
    }
    let radius = 3.5;
    let img = image::RgbImage::from_fn(w, h, |x, y| {
        let q = [f64::from(x), f64::from(y)];
        let d = points
            .iter()
            .map(|c| (c[0] - q[0]).hypot(c[1] - q[1]))
            .fold(f64::INFINITY, f64::min);
        let coverage = (radius + 0.5 - d).clamp(0.0, 1.0);
        let texture = 8.0 * ((0.37 * q[0]).sin() * (0.23 * q[1]).cos());
        let v = (50.0 + texture) * (1.0 - coverage) + 210.0 * coverage;
        let v = v.round().clamp(0.0, 255.0) as u8;
        image::Rgb([v, v, v])
    });
    img.save(path).expect("write the synthetic tube image");
}

/// The arguments of `case` with its placeholders resolved.
fn arguments(case: &Case, env: &TestEnv, image: &Path) -> Vec<String> {
    let mut args: Vec<String> = case
        .args
        .iter()
        .map(|arg| {
            let (tag, rest) = arg.split_at(arg.chars().next().map_or(0, char::len_utf8));
            let path = match tag {
                "@" => fixture(rest),
                "%" => golden_dir().join("inputs").join(rest),
                "^" => env.path(&format!("{}-{rest}", case.name)),
                "&" => image.to_owned(),
                _ => return (*arg).to_owned(),
            };
            path.display().to_string()
        })
        .collect();
    args.push("--json".to_owned());
    args
}

/// Magnitude of the largest number among `values` (the scale of an array's entries).
fn array_scale(values: &[Value]) -> f64 {
    values
        .iter()
        .filter_map(Value::as_f64)
        .map(f64::abs)
        .fold(0.0, f64::max)
}

/// Appends to `out` every path where `got` differs from `want`.
fn compare(path: &str, want: &Value, got: &Value, scale: f64, out: &mut Vec<String>) {
    match (want, got) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (
                a.as_f64().unwrap_or(f64::NAN),
                b.as_f64().unwrap_or(f64::NAN),
            );
            let size = a.abs().max(b.abs()).max(scale);
            let difference = (a - b).abs();
            // NaN differences (a NaN on either side) count as differences.
            if difference.is_nan() || difference > RELATIVE * size {
                out.push(format!(
                    "{path}: recorded {a:e}, now {b:e} (relative difference {:.2e})",
                    difference / size.max(f64::MIN_POSITIVE)
                ));
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            for (key, value) in a.iter().filter(|(k, _)| !TIMINGS.contains(&k.as_str())) {
                match b.get(key) {
                    Some(other) => compare(&format!("{path}.{key}"), value, other, 0.0, out),
                    None => out.push(format!("{path}.{key}: recorded, now missing")),
                }
            }
            for key in b.keys().filter(|k| !a.contains_key(*k)) {
                out.push(format!("{path}.{key}: new, not recorded"));
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                out.push(format!(
                    "{path}: recorded {} entries, now {}",
                    a.len(),
                    b.len()
                ));
                return;
            }
            let scale = array_scale(a).max(array_scale(b));
            for (k, (x, y)) in a.iter().zip(b).enumerate() {
                compare(&format!("{path}[{k}]"), x, y, scale, out);
            }
        }
        _ if want == got => {}
        _ => out.push(format!("{path}: recorded {want}, now {got}")),
    }
}

/// Runs one case and compares (or re-records) it; returns its differences.
fn check(case: &Case, env: &TestEnv, image: &Path) -> Vec<String> {
    let args = arguments(case, env, image);
    let outcome = env.run(&args);
    let golden = golden_dir().join(format!("{}.json", case.name));
    // Paths echoed in the JSON name the machine's folders: written as placeholders.
    let stdout = outcome
        .stdout
        .replace(&image.display().to_string(), "$IMAGE")
        .replace(&env.dir().display().to_string(), "$TMP")
        .replace(&fixture("").display().to_string(), "$FIXTURES/")
        .replace(&golden_dir().display().to_string(), "$GOLDEN");
    let got: Value = match serde_json::from_str(&stdout) {
        Ok(value) => value,
        Err(err) => {
            return vec![format!(
                "no JSON on stdout ({err}); exit {}, stderr: {}",
                outcome.status,
                outcome.stderr.trim()
            )];
        }
    };
    if blessed(case.name) {
        let mut text = serde_json::to_string_pretty(&got).expect("encode JSON");
        text.push('\n');
        std::fs::write(&golden, text).expect("write the golden file");
        return Vec::new();
    }
    let Ok(text) = std::fs::read_to_string(&golden) else {
        return vec![format!(
            "no recorded output {}: record it with MICROKIN_BLESS={}",
            golden.display(),
            case.name
        )];
    };
    let want: Value = serde_json::from_str(&text).expect("recorded golden JSON");
    let mut differences = Vec::new();
    compare("$", &want, &got, 0.0, &mut differences);
    differences
}

#[test]
fn every_command_reproduces_its_recorded_json() {
    let env = TestEnv::new();
    let image = env.path("tube.png");
    tube_image(&image);
    let next = Mutex::new(0_usize);
    let failures = Mutex::new(Vec::new());
    let workers = std::thread::available_parallelism().map_or(2, usize::from);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                loop {
                    let index = {
                        let mut next = next.lock().expect("case counter");
                        let index = *next;
                        *next += 1;
                        index
                    };
                    let Some(case) = CASES.get(index) else {
                        break;
                    };
                    let differences = check(case, &env, &image);
                    if !differences.is_empty() {
                        failures
                            .lock()
                            .expect("failure list")
                            .push((case.name, differences));
                    }
                }
            });
        }
    });
    let mut failures = failures.into_inner().expect("failure list");
    failures.sort();
    if !failures.is_empty() {
        let mut message = format!(
            "{} of {} cases differ from their recorded JSON (re-record intended changes with \
             MICROKIN_BLESS=<case,…>):\n",
            failures.len(),
            CASES.len()
        );
        for (name, differences) in &failures {
            message.push_str(&format!("\n{name} ({} differences):\n", differences.len()));
            for line in differences.iter().take(MOST_LISTED) {
                message.push_str(&format!("  {line}\n"));
            }
            if differences.len() > MOST_LISTED {
                message.push_str(&format!("  … {} more\n", differences.len() - MOST_LISTED));
            }
        }
        panic!("{message}");
    }
}

#[test]
fn case_names_are_unique_and_their_inputs_exist() {
    let mut names: Vec<&str> = CASES.iter().map(|c| c.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), CASES.len(), "duplicate case names");
    for case in CASES {
        for arg in case.args {
            if let Some(name) = arg.strip_prefix('@') {
                assert!(fixture(name).exists(), "{}: no fixture {name}", case.name);
            }
            if let Some(name) = arg.strip_prefix('%') {
                let path = golden_dir().join("inputs").join(name);
                assert!(path.exists(), "{}: no input {}", case.name, path.display());
            }
        }
    }
}

#[test]
fn the_comparison_sees_differences_and_tolerates_rounding() {
    let want: Value = serde_json::json!({"a": [1.0, 1e-18, 3.0], "b": {"c": 0.5, "d": "x"}});
    let mut out = Vec::new();
    let noise: Value =
        serde_json::json!({"a": [1.0 + 1e-15, -2e-18, 3.0], "b": {"c": 0.5, "d": "x"}});
    compare("$", &want, &noise, 0.0, &mut out);
    assert!(out.is_empty(), "{out:?}");
    let changed: Value =
        serde_json::json!({"a": [1.0, 1e-18, 3.0001], "b": {"c": 0.5, "e": "x"}, "f": 1});
    compare("$", &want, &changed, 0.0, &mut out);
    assert_eq!(out.len(), 4, "{out:?}");
    assert!(out[0].starts_with("$.a[2]: recorded 3e0, now 3.0001e0"));
    assert!(out.iter().any(|l| l == "$.b.d: recorded, now missing"));
    assert!(out.iter().any(|l| l == "$.b.e: new, not recorded"));
    assert!(out.iter().any(|l| l == "$.f: new, not recorded"));
}
