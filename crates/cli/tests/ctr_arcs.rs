//! End-to-end tests of `microkin ctr arcs` and of the input errors every command shares.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::TestEnv;

const TWO_ARCS: &str = "( arcs: [ (curvature: 10.0, bending_direction: 0.0, length: 0.1),
          (curvature: 0.0,  bending_direction: 1.0, length: 0.01) ] )";

#[test]
fn tip_matches_webster_jones_test_value() {
    let env = TestEnv::new();
    let file = env.write("arcs.ron", TWO_ARCS);
    let json = env
        .run(&["ctr", "arcs", file.to_str().unwrap(), "--json"])
        .json();
    let p = &json["tip"]["position"];
    // T(10, 0, 0.1): p = (0.0459698, 0, 0.0841471), R = Ry(1 rad); then 0.01 m straight.
    assert!((p[0].as_f64().unwrap() - (0.045_969_769_413_186 + 0.01 * 1f64.sin())).abs() < 1e-12);
    assert!(
        (p[2].as_f64().unwrap() - (0.084_147_098_480_789_65 + 0.01 * 1f64.cos())).abs() < 1e-12
    );
    assert_eq!(json["frames"].as_array().unwrap().len(), 2);
}

#[test]
fn ron_syntax_error_gives_line_and_column() {
    let env = TestEnv::new();
    let file = env.write("bad.ron", "(\n  arcs: [ (curvature: 1.0 \n");
    let out = env.run(&["ctr", "arcs", file.to_str().unwrap()]);
    out.assert_input_error(&["bad.ron:2:"]);
}

#[test]
fn unknown_field_is_named() {
    let env = TestEnv::new();
    let file = env.write(
        "bad.ron",
        "( arcs: [ (curvature: 1.0, bending_direction: 0.0, length: 0.1, colour: 3) ] )",
    );
    env.run(&["ctr", "arcs", file.to_str().unwrap()])
        .assert_input_error(&["bad.ron:1:", "colour"]);
}

#[test]
fn missing_field_is_named() {
    let env = TestEnv::new();
    let file = env.write(
        "bad.ron",
        "( arcs: [ (curvature: 1.0, bending_direction: 0.0) ] )",
    );
    env.run(&["ctr", "arcs", file.to_str().unwrap()])
        .assert_input_error(&["bad.ron:1:", "length"]);
}

#[test]
fn negative_and_non_finite_lengths_are_named() {
    let env = TestEnv::new();
    for (value, shown) in [("-0.1", "-0.1"), ("NaN", "NaN"), ("inf", "inf")] {
        let file = env.write(
            "bad.ron",
            format!("( arcs: [ (curvature: 1.0, bending_direction: 0.0, length: 0.1), (curvature: 1.0, bending_direction: 0.0, length: {value}) ] )"),
        );
        env.run(&["ctr", "arcs", file.to_str().unwrap()])
            .assert_input_error(&["bad.ron", "arcs[1].length", shown]);
    }
}

#[test]
fn empty_file_binary_garbage_and_missing_file() {
    let env = TestEnv::new();
    let empty = env.write("empty.ron", "");
    env.run(&["ctr", "arcs", empty.to_str().unwrap()])
        .assert_input_error(&["empty.ron", "empty"]);
    let garbage = env.write("garbage.ron", [0u8, 159, 146, 150, 255, 0, 12, 200]);
    env.run(&["ctr", "arcs", garbage.to_str().unwrap()])
        .assert_input_error(&["garbage.ron"]);
    env.run(&["ctr", "arcs", "does-not-exist.ron"])
        .assert_input_error(&["does-not-exist.ron"]);
}

#[test]
fn svg_is_written_only_on_success() {
    let env = TestEnv::new();
    let good = env.write("arcs.ron", TWO_ARCS);
    let svg = env.path("out.svg");
    let ok = env.run(&[
        "ctr",
        "arcs",
        good.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(ok.status, 0, "{ok:?}");
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let bad = env.write("bad.ron", "( arcs: [ (curvature: 1.0 ");
    let fresh = env.path("fresh.svg");
    env.run(&[
        "ctr",
        "arcs",
        bad.to_str().unwrap(),
        "--svg",
        fresh.to_str().unwrap(),
    ])
    .assert_input_error(&["bad.ron"]);
    assert!(!fresh.exists());
}

fn run_json(env: &TestEnv, args: &[&str]) -> serde_json::Value {
    env.run(args).json()
}

/// Vertices and triangles of an OBJ file (1-based `f` indices).
fn read_obj(path: &std::path::Path) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let text = std::fs::read_to_string(path).unwrap();
    let (mut v, mut f) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let p: Vec<f64> = words.map(|w| w.parse().unwrap()).collect();
                v.push([p[0], p[1], p[2]]);
            }
            Some("f") => {
                let i: Vec<usize> = words.map(|w| w.parse::<usize>().unwrap() - 1).collect();
                f.push([i[0], i[1], i[2]]);
            }
            _ => {}
        }
    }
    (v, f)
}

/// Triangles of a binary STL file, as corner coordinates.
fn read_stl(path: &std::path::Path) -> Vec<[[f32; 3]; 3]> {
    let bytes = std::fs::read(path).unwrap();
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(bytes.len(), 84 + 50 * n);
    let f = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
    (0..n)
        .map(|t| {
            let at = 84 + 50 * t + 12;
            [0, 1, 2].map(|c| [0, 1, 2].map(|k| f(at + 12 * c + 4 * k)))
        })
        .collect()
}

/// Every undirected edge in exactly two triangles, once in each direction.
fn assert_closed<K: std::hash::Hash + Eq + Copy + std::fmt::Debug>(triangles: &[[K; 3]]) {
    let mut directed = std::collections::HashMap::new();
    for t in triangles {
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(n, 1, "edge {a:?}–{b:?} used {n} times in one direction");
        assert_eq!(
            directed.get(&(b, a)),
            Some(&1),
            "edge {a:?}–{b:?} has no twin"
        );
    }
}

#[test]
fn obj_mesh_is_written_and_closed() {
    let env = TestEnv::new();
    let fixture = common::fixture("arcs-three.ron");
    let mesh = env.path("tube.obj");
    let json = run_json(
        &env,
        &[
            "ctr",
            "arcs",
            fixture.to_str().unwrap(),
            "--samples",
            "12",
            "--mesh",
            mesh.to_str().unwrap(),
            "--inner-radius",
            "0.2e-3",
            "--json",
        ],
    );
    let (vertices, triangles) = read_obj(&mesh);
    assert_eq!(json["mesh"]["vertices"], vertices.len());
    assert_eq!(json["mesh"]["triangles"], triangles.len());
    // Hollow: outer and inner rings of 24 at 1 + 3·12 stations.
    assert_eq!(vertices.len(), 2 * 24 * 37);
    assert_closed(&triangles);
    // Outer ring vertices lie 0.5 mm from the backbone point they surround.
    let backbone = json["backbone"].as_array().unwrap();
    for (i, point) in backbone.iter().enumerate() {
        let p: Vec<f64> = point
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_f64().unwrap())
            .collect();
        for v in &vertices[24 * i..24 * (i + 1)] {
            let d = ((v[0] - p[0]).powi(2) + (v[1] - p[1]).powi(2) + (v[2] - p[2]).powi(2)).sqrt();
            assert!((d - 0.5e-3).abs() < 1e-12, "ring {i}: {d}");
        }
    }
}

#[test]
fn stl_mesh_is_written_and_closed() {
    let env = TestEnv::new();
    let file = env.write("arcs.ron", TWO_ARCS);
    let mesh = env.path("TUBE.STL");
    let out = env.run(&[
        "ctr",
        "arcs",
        file.to_str().unwrap(),
        "--mesh",
        mesh.to_str().unwrap(),
        "--radius",
        "1e-3",
    ]);
    assert_eq!(out.status, 0, "{out:?}");
    assert!(out.stdout.contains("triangles"), "{out:?}");
    let triangles = read_stl(&mesh);
    // Solid rod: 2·24 triangles per segment over 2·20 segments, plus two 24-triangle caps.
    assert_eq!(triangles.len(), 2 * 24 * 40 + 2 * 24);
    // Weld corners by their exact f32 bits.
    let keyed: Vec<[[u32; 3]; 3]> = triangles
        .iter()
        .map(|t| t.map(|c| c.map(f32::to_bits)))
        .collect();
    assert_closed(&keyed);
}

#[test]
fn bad_mesh_options_are_input_errors_and_write_nothing() {
    let env = TestEnv::new();
    let file = env.write("arcs.ron", TWO_ARCS);
    let file = file.to_str().unwrap();
    let ply = env.path("tube.ply");
    env.run(&["ctr", "arcs", file, "--mesh", ply.to_str().unwrap()])
        .assert_input_error(&["--mesh", "tube.ply", ".obj", ".stl"]);
    assert!(!ply.exists());
    env.run(&["ctr", "arcs", file, "--mesh", "tube"])
        .assert_input_error(&["--mesh", ".obj"]);
    let obj = env.path("tube.obj");
    let obj = obj.to_str().unwrap();
    for (args, needles) in [
        (vec!["--radius", "-1e-3"], vec!["--radius", "-0.001"]),
        (vec!["--radius", "NaN"], vec!["--radius", "NaN"]),
        (vec!["--radius", "0"], vec!["--radius"]),
        (
            vec!["--inner-radius", "0.5e-3"],
            vec!["--inner-radius", "below"],
        ),
        (vec!["--inner-radius", "-1"], vec!["--inner-radius"]),
        (vec!["--radius", "abc"], vec!["--radius", "abc"]),
    ] {
        let mut all = vec!["ctr", "arcs", file, "--mesh", obj];
        all.extend(args);
        env.run(&all).assert_input_error(&needles);
        assert!(!env.path("tube.obj").exists());
    }
    // A bad arc list with a good mesh path writes no mesh either.
    let bad = env.write(
        "bad.ron",
        "( arcs: [ (curvature: 1.0, bending_direction: 0.0, length: -1.0) ] )",
    );
    env.run(&["ctr", "arcs", bad.to_str().unwrap(), "--mesh", obj])
        .assert_input_error(&["bad.ron", "arcs[0].length"]);
    assert!(!env.path("tube.obj").exists());
}

#[test]
fn samples_bounds() {
    let env = TestEnv::new();
    let file = env.write("arcs.ron", TWO_ARCS);
    let file = file.to_str().unwrap();
    for bad in ["0", "10001", "-3", "many", "2.5"] {
        env.run(&["ctr", "arcs", file, "--samples", bad])
            .assert_input_error(&["--samples", bad]);
    }
    for (n, points) in [("1", 3), ("10000", 20_001)] {
        let json = run_json(&env, &["ctr", "arcs", file, "--samples", n, "--json"]);
        let backbone = json["backbone"].as_array().unwrap();
        assert_eq!(backbone.len(), points);
        // The last backbone point is the tip.
        let last = backbone.last().unwrap();
        for k in 0..3 {
            let d = last[k].as_f64().unwrap() - json["tip"]["position"][k].as_f64().unwrap();
            assert!(d.abs() < 1e-14);
        }
    }
}

#[test]
fn svg_has_three_views_and_names_the_file() {
    let env = TestEnv::new();
    let file = env.write("three.ron", TWO_ARCS);
    let svg = env.path("out.svg");
    let out = env.run(&[
        "ctr",
        "arcs",
        file.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 0, "{out:?}");
    let text = std::fs::read_to_string(&svg).unwrap();
    for needle in [
        "three.ron",
        "x–z view",
        "y–z view",
        "x–y view",
        "x (mm)",
        "z (mm)",
        "arc ends",
    ] {
        assert!(text.contains(needle), "SVG lacks {needle}");
    }
}

/// docs/models.md §1 with plain 4×4 arrays, independent of the library.
fn reference_tip(arcs: &[(f64, f64, f64)]) -> [[f64; 4]; 4] {
    let mul = |a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]| {
        let mut c = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        c
    };
    let mut t = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    for &(kappa, phi, l) in arcs {
        let th = kappa * l;
        let (px, pz) = if kappa == 0.0 {
            (0.0, l)
        } else if th.abs() < 1e-3 {
            (
                kappa * l * l / 2.0 * (1.0 - th * th / 12.0),
                l * (1.0 - th * th / 6.0),
            )
        } else {
            ((1.0 - th.cos()) / kappa, th.sin() / kappa)
        };
        let (c, s) = (phi.cos(), phi.sin());
        let rz = [
            [c, -s, 0.0, 0.0],
            [s, c, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let a = [
            [th.cos(), 0.0, th.sin(), px],
            [0.0, 1.0, 0.0, 0.0],
            [-th.sin(), 0.0, th.cos(), pz],
            [0.0, 0.0, 0.0, 1.0],
        ];
        t = mul(&t, &mul(&rz, &a));
    }
    t
}

#[test]
fn cli_matches_independent_evaluation_on_random_chains() {
    let env = TestEnv::new();
    let mut rng = microkin_rng::SplitMix64::new(42);
    let mut next = || rng.next_f64();
    for case in 0..20 {
        let n = 1 + (next() * 6.0) as usize;
        let arcs: Vec<(f64, f64, f64)> = (0..n)
            .map(|j| {
                let kappa = match (j + case) % 3 {
                    0 => 0.0,
                    1 => (next() - 0.5) * 2e-8,
                    _ => (next() - 0.5) * 80.0,
                };
                (kappa, (next() - 0.5) * 10.0, next() * 0.1)
            })
            .collect();
        let text = format!(
            "( arcs: [ {} ] )",
            arcs.iter()
                .map(|(k, p, l)| format!(
                    "(curvature: {k:?}, bending_direction: {p:?}, length: {l:?})"
                ))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let file = env.write("random.ron", text);
        let json = run_json(&env, &["ctr", "arcs", file.to_str().unwrap(), "--json"]);
        let t = reference_tip(&arcs);
        for i in 0..3 {
            let p = json["tip"]["position"][i].as_f64().unwrap();
            assert!(
                (p - t[i][3]).abs() < 1e-12,
                "case {case}: position {i}: {p} vs {}",
                t[i][3]
            );
            for j in 0..3 {
                let r = json["tip"]["rotation"][i][j].as_f64().unwrap();
                assert!(
                    (r - t[i][j]).abs() < 1e-12,
                    "case {case}: rotation ({i},{j})"
                );
            }
        }
    }
}

#[test]
fn demo_writes_the_arcs_plot_and_a_closed_mesh() {
    let env = TestEnv::new();
    let out = env.run(&["demo", "--out", "demo-out"]);
    assert_eq!(out.status, 0, "{out:?}");
    assert!(out.stdout.contains("ctr arcs"), "{out:?}");
    let svg = std::fs::read_to_string(env.path("demo-out/ctr-arcs.svg")).unwrap();
    assert!(svg.contains("arcs-three.ron"));
    let (vertices, triangles) = read_obj(&env.path("demo-out/ctr-arcs.obj"));
    assert!(!vertices.is_empty());
    assert_closed(&triangles);
}

#[test]
fn empty_list_and_overflowing_arcs_are_rejected() {
    let env = TestEnv::new();
    let empty = env.write("empty-list.ron", "( arcs: [] )");
    env.run(&["ctr", "arcs", empty.to_str().unwrap()])
        .assert_input_error(&["empty-list.ron", "at least one arc"]);
    let huge = env.write(
        "huge.ron",
        "( arcs: [ (curvature: 1e308, bending_direction: 0.0, length: 1e300) ] )",
    );
    env.run(&["ctr", "arcs", huge.to_str().unwrap()])
        .assert_input_error(&["huge.ron", "arcs[0].curvature", "bending angle"]);
    let long = env.write(
        "long.ron",
        "( arcs: [ (curvature: 0.0, bending_direction: 0.0, length: 1e308), (curvature: 0.0, bending_direction: 0.0, length: 1e308) ] )",
    );
    env.run(&["ctr", "arcs", long.to_str().unwrap()])
        .assert_error(1, &["long.ron", "overflowed"]);
}
