//! End-to-end tests of `microkin ctr workspace` and of `--obstacles` (on `ctr shape` and
//! `ctr workspace`): clouds against tips computed here from the arc formulas, volume
//! convergence, clearance against closed forms, outputs, and every input error (exit 2).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{TestEnv, fixture};

/// Outer: straight 0.05, curved 0.03 at κ = 10 (L = 0.08); inner: straight 0.07, curved
/// 0.05 at κ = 15 (L = 0.12). Same material, so k_i ∝ OD⁴ − ID⁴.
const OUTER: (f64, f64, f64, f64, f64) = (1.2e-3, 1.0e-3, 0.05, 0.03, 10.0);
const INNER: (f64, f64, f64, f64, f64) = (0.8e-3, 0.6e-3, 0.07, 0.05, 15.0);

fn tube_ron(t: (f64, f64, f64, f64, f64)) -> String {
    format!(
        "(outer_diameter: {:e}, inner_diameter: {:e}, youngs_modulus: 60e9, poisson_ratio: 0.3, \
         straight_length: {}, curved_length: {}, curvature: {})",
        t.0, t.1, t.2, t.3, t.4
    )
}

fn two_tube(rotations: [f64; 2], translations: [f64; 2]) -> String {
    format!(
        "(\n  tubes: [\n    {},\n    {},\n  ],\n  rotations: [{}, {}],\n  translations: [{}, {}],\n)\n",
        tube_ron(OUTER),
        tube_ron(INNER),
        rotations[0],
        rotations[1],
        translations[0],
        translations[1]
    )
}

/// The planar tip (x, z) of the two-tube robot with the inner tube at rotation 0
/// (sign +1) or π (sign −1), outer at 0, from the breakpoints and the arc formulas.
fn analytic_tip(sign: f64, beta: [f64; 2]) -> [f64; 3] {
    let tubes = [OUTER, INNER];
    let k = tubes.map(|t| t.0.powi(4) - t.1.powi(4));
    let signs = [1.0, sign];
    let mut points = vec![0.0];
    for (i, t) in tubes.iter().enumerate() {
        points.push(beta[i] + t.2);
        points.push(beta[i] + t.2 + t.3);
    }
    let mut points: Vec<f64> = points.into_iter().filter(|&s| s >= 0.0).collect();
    points.sort_by(f64::total_cmp);
    points.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let (mut x, mut z, mut theta) = (0.0, 0.0, 0.0f64);
    for w in points.windows(2) {
        let (mid, len) = (0.5 * (w[0] + w[1]), w[1] - w[0]);
        let (mut num, mut den) = (0.0, 0.0);
        for (i, t) in tubes.iter().enumerate() {
            if mid < beta[i] + t.2 + t.3 {
                den += k[i];
                if mid > beta[i] + t.2 {
                    num += signs[i] * k[i] * t.4;
                }
            }
        }
        if den == 0.0 {
            continue;
        }
        let kappa = num / den;
        let (dx, dz) = if kappa == 0.0 {
            (0.0, len)
        } else {
            (
                (1.0 - (kappa * len).cos()) / kappa,
                (kappa * len).sin() / kappa,
            )
        };
        x += dx * theta.cos() + dz * theta.sin();
        z += -dx * theta.sin() + dz * theta.cos();
        theta += kappa * len;
    }
    [x, 0.0, z]
}

/// Rows of a cloud CSV as maps from column name to value.
fn read_cloud(path: &std::path::Path) -> Vec<std::collections::HashMap<String, f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    lines
        .map(|line| {
            header
                .iter()
                .cloned()
                .zip(
                    line.split(',')
                        .map(|v| v.parse::<f64>().unwrap_or(f64::NAN)),
                )
                .collect()
        })
        .collect()
}

fn run_json(env: &TestEnv, args: &[&str]) -> serde_json::Value {
    let mut all = vec!["ctr", "workspace"];
    all.extend_from_slice(args);
    all.push("--json");
    env.run(&all).json()
}

#[test]
fn fully_retracted_and_fully_extended_match_the_arc_endpoints() {
    let env = TestEnv::new();
    for (alpha, sign) in [(0.0, 1.0), (std::f64::consts::PI, -1.0)] {
        // Fully extended (β = 0), inner tube retracted flush with the outer tip
        // (β_1 = L_0 − L_1), and fully retracted (β_i = −L_i: nothing in front).
        for beta in [[0.0, 0.0], [0.0, -0.04], [-0.08, -0.12]] {
            let file = env.write("robot.ron", two_tube([0.0, alpha], beta));
            let out = env.path("cloud.csv");
            let json = run_json(
                &env,
                &[
                    file.to_str().unwrap(),
                    "--samples",
                    "3",
                    "--fixed-rotations",
                    "--fixed-translations",
                    "--out",
                    out.to_str().unwrap(),
                ],
            );
            assert_eq!(json["dimension"], 0);
            let expected = analytic_tip(sign, beta);
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                let range = &json["extent"][axis];
                for end in 0..2 {
                    let got = range[end].as_f64().unwrap();
                    assert!((got - expected[k]).abs() < 1e-12, "{beta:?} {axis}: {got}");
                }
            }
            let rows = read_cloud(&out);
            assert_eq!(rows.len(), 3);
        }
    }
}

#[test]
fn cloud_at_fixed_rotations_lies_on_the_arc_formulas() {
    let env = TestEnv::new();
    let file = env.write(
        "robot.ron",
        two_tube([0.0, std::f64::consts::PI], [0.0, 0.0]),
    );
    let out = env.path("cloud.csv");
    let json = run_json(
        &env,
        &[
            file.to_str().unwrap(),
            "--samples",
            "500",
            "--sampler",
            "halton",
            "--fixed-rotations",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(json["dimension"], 2);
    assert_eq!(json["samples"], 500);
    assert_eq!(json["stable"], 500);
    let rows = read_cloud(&out);
    assert_eq!(rows.len(), 500);
    let mut deepest: f64 = 0.0;
    for row in &rows {
        let beta = [row["translation_0"], row["translation_1"]];
        let expected = analytic_tip(-1.0, beta);
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            assert!((row[*axis] - expected[k]).abs() < 1e-12, "{row:?}");
        }
        assert!((row["rotation_1"] - std::f64::consts::PI).abs() < 1e-15);
        deepest = deepest.max(row["depth"]);
    }
    // The samples reach close to full extension (depth L_1 = 0.12).
    assert!(deepest > 0.115 && deepest <= 0.12 + 1e-15, "{deepest}");
}

fn volume(env: &TestEnv, file: &str, samples: u32) -> f64 {
    let json = run_json(
        env,
        &[
            file,
            "--samples",
            &samples.to_string(),
            "--resolution",
            "0.008",
        ],
    );
    assert!((json["voxel_size"].as_f64().unwrap() - 0.008).abs() < 1e-18);
    json["volume"].as_f64().unwrap()
}

#[test]
fn volume_estimate_converges_as_samples_grow() {
    let env = TestEnv::new();
    let file = env.write("robot.ron", two_tube([0.0, 0.0], [0.0, 0.0]));
    let file = file.to_str().unwrap();
    let reference = volume(&env, file, 1 << 18);
    let errors: Vec<f64> = [1 << 12, 1 << 16]
        .iter()
        .map(|&n| (volume(&env, file, n) - reference).abs() / reference)
        .collect();
    assert!(errors[1] < 0.5 * errors[0], "{errors:?}");
    assert!(errors[1] < 0.12, "{errors:?}");
}

#[test]
fn json_report_has_the_contract_keys_and_default_resolution() {
    let env = TestEnv::new();
    let file = fixture("ctr-two-tube.ron");
    let svg = env.path("cloud.svg");
    let ply = env.path("cloud.ply");
    let outcome = env.run(&[
        "ctr",
        "workspace",
        file.to_str().unwrap(),
        "--samples",
        "2000",
        "--sampler",
        "random",
        "--seed",
        "7",
        "--svg",
        svg.to_str().unwrap(),
        "--out",
        ply.to_str().unwrap(),
        "--json",
    ]);
    assert!(outcome.stderr.is_empty(), "{outcome:?}");
    let json = outcome.json();
    for key in [
        "samples",
        "stable",
        "volume",
        "voxel_size",
        "extent",
        "excluded",
    ] {
        assert!(json.get(key).is_some(), "{key}");
    }
    assert_eq!(json["seed"], 7);
    // Default voxel: longest side / (∛2000 / 2) = longest side / 6.3 → clamped to 8.
    let e = &json["extent"];
    let side = ["x", "y", "z"]
        .iter()
        .map(|a| e[a][1].as_f64().unwrap() - e[a][0].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!((json["voxel_size"].as_f64().unwrap() - side / 8.0).abs() < 1e-15);
    let v = json["volume"].as_f64().unwrap();
    let n = json["voxels"].as_f64().unwrap();
    assert!((v - n * json["voxel_size"].as_f64().unwrap().powi(3)).abs() < 1e-15);
    let text = std::fs::read_to_string(&ply).unwrap();
    assert!(text.starts_with("ply\nformat ascii 1.0\n"));
    assert!(text.contains("element vertex 2000\n"));
    assert_eq!(text.lines().count(), 9 + 2000); // 9 header lines
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(svg.contains("colour: insertion depth") && svg.contains("x–y view"));
    // Same seed, same cloud; the tip z never exceeds the inner tube's length.
    let again = run_json(
        &env,
        &[
            file.to_str().unwrap(),
            "--samples",
            "2000",
            "--sampler",
            "random",
            "--seed",
            "7",
        ],
    );
    assert_eq!(again["extent"], json["extent"]);
    assert!(e["z"][1].as_f64().unwrap() <= 0.2);
}

#[test]
fn torsion_model_counts_every_sample() {
    let env = TestEnv::new();
    let file = fixture("ctr-two-tube.ron");
    let json = run_json(
        &env,
        &[
            file.to_str().unwrap(),
            "--samples",
            "40",
            "--model",
            "torsion",
        ],
    );
    assert_eq!(json["model"], "torsion");
    let stable = json["stable"].as_u64().unwrap();
    let excluded = json["excluded"]["unstable"].as_u64().unwrap()
        + json["excluded"]["not_converged"].as_u64().unwrap();
    assert_eq!(stable + excluded, 40);
    assert!(stable >= 38, "{json}");
}

/// A 2 m × 2 m plane x = d made of two triangles (a quad face, fan-triangulated).
fn wall_obj(d: f64) -> String {
    format!(
        "# the plane x = {d}\nv {d} -1 -1\nv {d} 1 -1\nv {d} 1 1\nv {d} -1 1\nvn -1 0 0\nf 1//1 2//1 3//1 4//1\n"
    )
}

/// A straight two-tube robot on the z axis: tube 0 (r = 0.6 mm) on [0, 0.04], tube 1
/// (r = 0.4 mm) on [0.04, 0.1].
fn straight_robot(env: &TestEnv) -> std::path::PathBuf {
    let t0 = tube_ron((1.2e-3, 1.0e-3, 0.1, 0.0, 0.0));
    let t1 = tube_ron((0.8e-3, 0.6e-3, 0.2, 0.0, 0.0));
    env.write(
        "straight.ron",
        format!("(tubes: [{t0}, {t1}], rotations: [0, 0], translations: [-0.06, -0.1])"),
    )
}

#[test]
fn shape_clearance_to_a_wall_matches_the_closed_form() {
    let env = TestEnv::new();
    let robot = straight_robot(&env);
    for (model, d) in [("bending", 0.01), ("torsion", 0.0123), ("bending", 0.0005)] {
        let obj = env.write("wall.obj", wall_obj(d));
        let svg = env.path("shape.svg");
        let json = env
            .run(&[
                "ctr",
                "shape",
                robot.to_str().unwrap(),
                "--model",
                model,
                "--obstacles",
                obj.to_str().unwrap(),
                "--svg",
                svg.to_str().unwrap(),
                "--json",
            ])
            .json();
        let c = &json["clearance"];
        let distance = c["distance"].as_f64().unwrap();
        assert!((distance - (d - 0.6e-3)).abs() < 1e-9, "{model} {d}: {c}");
        assert_eq!(c["tube"], 0);
        assert_eq!(c["colliding"], d < 0.6e-3);
        assert!((c["obstacle_point"][0].as_f64().unwrap() - d).abs() < 1e-9);
        assert!((c["point"][0].as_f64().unwrap() - 0.6e-3).abs() < 1e-9);
        let s = c["s"].as_f64().unwrap();
        assert!((0.0..=0.04).contains(&s), "{s}");
        assert!(
            std::fs::read_to_string(&svg)
                .unwrap()
                .contains("closest obstacle point")
        );
    }
}

#[test]
fn shape_clearance_to_a_vertex_in_front_of_the_tip() {
    let env = TestEnv::new();
    let robot = straight_robot(&env);
    // The closest feature is the vertex (0, 0, 0.105), 5 mm in front of the tip: the gap
    // to the rounded end of tube 1 is 5 mm − 0.4 mm.
    let obj = env.write(
        "point.obj",
        "v 0 0 0.105\nv 1 0 1.105\nv 0 1 1.105\nf 1 2 3\n",
    );
    let json = env
        .run(&[
            "ctr",
            "shape",
            robot.to_str().unwrap(),
            "--model",
            "bending",
            "--obstacles",
            obj.to_str().unwrap(),
            "--json",
        ])
        .json();
    let c = &json["clearance"];
    assert!(
        (c["distance"].as_f64().unwrap() - (0.005 - 0.4e-3)).abs() < 1e-9,
        "{c}"
    );
    assert_eq!(c["tube"], 1);
    assert!((c["s"].as_f64().unwrap() - 0.1).abs() < 1e-12);
}

#[test]
fn workspace_counts_colliding_samples() {
    let env = TestEnv::new();
    let robot = straight_robot(&env);
    // Straight tubes: every tip is on the z axis, and the wall x = 0.5 mm cuts tube 0
    // (r = 0.6 mm) whenever it is in front of the plate.
    let obj = env.write("wall.obj", wall_obj(0.5e-3));
    let out = env.path("cloud.csv");
    let json = run_json(
        &env,
        &[
            robot.to_str().unwrap(),
            "--samples",
            "64",
            "--obstacles",
            obj.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let c = &json["clearance"];
    let rows = read_cloud(&out);
    let colliding = rows.iter().filter(|r| r["clearance"] <= 0.0).count();
    assert_eq!(c["colliding"].as_u64().unwrap() as usize, colliding);
    assert!(colliding > 0 && colliding < 64);
    assert!((c["min"]["distance"].as_f64().unwrap() - (0.5e-3 - 0.6e-3)).abs() < 1e-9);
    // Exactly the samples whose outer tube is exposed collide (tip of tube 0 = 0.1 + β_0 > 0).
    for r in &rows {
        let exposed0 = r["translation_0"] + 0.1 > 1e-12;
        let gap = r["clearance"];
        if exposed0 {
            assert!((gap + 0.1e-3).abs() < 1e-9, "{r:?}");
        } else if !gap.is_nan() {
            assert!((gap - (0.5e-3 - 0.4e-3)).abs() < 1e-9, "{r:?}");
        }
    }
}

#[test]
fn bad_meshes_are_input_errors_naming_the_line() {
    let env = TestEnv::new();
    let robot = straight_robot(&env);
    let cases: [(&str, &[u8], &[&str]); 8] = [
        (
            "syntax.obj",
            b"v 0 0 0\nv 1 zero 0\n",
            &["syntax.obj:2", "vertex", "three numbers"],
        ),
        (
            "nan.obj",
            b"v 0 0 0\nv 1 0 NaN\nv 0 1 0\nf 1 2 3\n",
            &["nan.obj:2", "finite z"],
        ),
        (
            "range.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\n# c\nf 1 2 4\n",
            &["range.obj:5", "vertex 4 does not exist"],
        ),
        (
            "short.obj",
            b"v 0 0 0\nv 1 0 0\nf 1 2\n",
            &["short.obj:3", "at least 3 vertices"],
        ),
        ("empty.obj", b"", &["empty.obj", "no faces"]),
        (
            "lines.obj",
            b"v 0 0 0\nv 1 0 0\nl 1 2\n",
            &["lines.obj", "no faces"],
        ),
        (
            "binary.obj",
            b"\x00\x01\x02\x03solid\xff\xfe",
            &["binary.obj"],
        ),
        (
            "flat.obj",
            b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
            &["flat.obj:4", "degenerate"],
        ),
    ];
    for (name, contents, needles) in cases {
        let obj = env.write(name, contents);
        let svg = env.path("never.svg");
        for command in ["shape", "workspace"] {
            let mut args = vec![
                "ctr",
                command,
                robot.to_str().unwrap(),
                "--obstacles",
                obj.to_str().unwrap(),
                "--svg",
                svg.to_str().unwrap(),
            ];
            if command == "workspace" {
                args.extend(["--samples", "10"]);
            }
            env.run(&args).assert_input_error(needles);
            assert!(!svg.exists(), "{name}: wrote the SVG after an error");
        }
    }
    // A missing mesh is refused alike by the three commands that take one.
    let missing = env.path("missing.obj");
    let r = robot.to_str().unwrap();
    for args in [
        &["workspace", r, "--samples", "4"][..],
        &["shape", r],
        &["ik", r, "--target", "0,0,0.1"],
    ] {
        let mut args = [&["ctr"][..], args].concat();
        args.extend(["--obstacles", missing.to_str().unwrap()]);
        env.run(&args)
            .assert_input_error(&["missing.obj", "cannot read"]);
    }
}

#[test]
fn bad_arguments_are_input_errors() {
    let env = TestEnv::new();
    let robot = straight_robot(&env);
    let r = robot.to_str().unwrap();
    for samples in ["0", "-5", "abc", "1e3", "20000000"] {
        env.run(&["ctr", "workspace", r, "--samples", samples])
            .assert_input_error(&["--samples"]);
    }
    env.run(&["ctr", "workspace", r])
        .assert_input_error(&["--samples"]);
    for resolution in ["nan", "inf", "-0.001", "0", "x"] {
        env.run(&[
            "ctr",
            "workspace",
            r,
            "--samples",
            "4",
            "--resolution",
            resolution,
        ])
        .assert_input_error(&["--resolution"]);
    }
    env.run(&["ctr", "workspace", r, "--samples", "4", "--sampler", "grid"])
        .assert_input_error(&["--sampler"]);
    let out = env.path("cloud.txt");
    env.run(&[
        "ctr",
        "workspace",
        r,
        "--samples",
        "4",
        "--out",
        out.to_str().unwrap(),
    ])
    .assert_input_error(&["cloud.txt", ".csv or .ply"]);
    // An inner tube shorter than its outer tube has no feasible translation.
    let t0 = tube_ron((1.2e-3, 1.0e-3, 0.1, 0.0, 0.0));
    let t1 = tube_ron((0.8e-3, 0.6e-3, 0.05, 0.0, 0.0));
    let short = env.write(
        "short.ron",
        format!("(tubes: [{t0}, {t1}], rotations: [0, 0], translations: [-0.06, -0.06])"),
    );
    env.run(&[
        "ctr",
        "workspace",
        short.to_str().unwrap(),
        "--samples",
        "4",
    ])
    .assert_input_error(&["short.ron"]);
}

#[test]
fn loaded_workspace_under_gravity_sags_and_needs_densities() {
    let env = TestEnv::new();
    let robot = fixture("ctr-loaded.ron");
    let robot = robot.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["ctr", "workspace", robot, "--samples", "24", "--json"];
        args.extend_from_slice(extra);
        env.run(&args).json()
    };
    let torsion = run(&["--model", "torsion"]);
    let loaded = run(&["--model", "loaded", "--gravity", "0,-9.81,0"]);
    assert_eq!(loaded["model"], "loaded");
    assert!(loaded["stable"].as_u64().unwrap() >= 20, "{loaded}");
    // Gravity along −y pulls the cloud's lower y bound further down.
    let y_min = |j: &serde_json::Value| j["extent"]["y"][0].as_f64().unwrap();
    assert!(
        y_min(&loaded) < y_min(&torsion),
        "{} vs {}",
        y_min(&loaded),
        y_min(&torsion)
    );
    // Gravity on tubes without a density is an input error naming the tube's field.
    env.run(&[
        "ctr",
        "workspace",
        fixture("ctr-two-tube.ron").to_str().unwrap(),
        "--samples",
        "8",
        "--model",
        "loaded",
        "--gravity",
        "0,0,-9.81",
    ])
    .assert_input_error(&["ctr-two-tube.ron", "density"]);
    env.run(&[
        "ctr",
        "workspace",
        robot,
        "--samples",
        "8",
        "--tip-force",
        "0,0,1",
    ])
    .assert_input_error(&["--model loaded"]);
}
