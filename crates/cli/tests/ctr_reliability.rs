//! The CTR cases of issue 20, each reproducing a failure the CLI used to have: outputs
//! that said nothing, resource bombs, garbage reported as success, misnamed causes.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, fixture};

fn path(name: &str) -> String {
    fixture(name).display().to_string()
}

/// `--model torsion --samples 1e7` used to be accepted without a word (about 38 h); the
/// run is estimated from its first samples and refused beyond `--max-minutes` (here 1 min,
/// so that neither the load nor a faster solver changes the outcome).
#[test]
fn a_workspace_run_of_hours_is_refused_with_its_estimate() {
    let env = TestEnv::new();
    let robot = path("ctr-two-tube.ron");
    let args = [
        "ctr",
        "workspace",
        &robot,
        "--model",
        "torsion",
        "--samples",
        "10000000",
        "--max-minutes",
        "1",
    ];
    // Far beyond a minute on any machine (≥ 10 µs a torsion sample), whatever the load: the
    // assertion does not depend on how long the estimate says.
    env.run(&args).assert_input_error(&[
        "--samples 10000000",
        "about",
        "for the torsion model",
        "--max-minutes 1",
    ]);
    // A short run under a small budget goes through.
    let out = env.run(&[
        "ctr",
        "workspace",
        &robot,
        "--model",
        "torsion",
        "--samples",
        "64",
        "--max-minutes",
        "5",
        "--json",
    ]);
    assert_eq!(out.json()["samples"], 64);
    env.run(&[
        "ctr",
        "workspace",
        &robot,
        "--samples",
        "8",
        "--max-minutes",
        "0",
    ])
    .assert_input_error(&["--max-minutes"]);
}

/// A straight length of 1e308 m used to write NaN into the SVG and the STL with exit 0:
/// lengths beyond 1000 m are refused, naming the field's line.
#[test]
fn a_length_that_overflows_the_outputs_is_refused_and_writes_nothing() {
    let env = TestEnv::new();
    let robot = "(\n  tubes: [\n    (outer_diameter: 1e-3, inner_diameter: 0.5e-3, youngs_modulus: 60e9, \
                 poisson_ratio: 0.3, straight_length: 1e308, curved_length: 0.05, curvature: 10.0),\n  \
                 ],\n  rotations: [0.0],\n  translations: [-0.01],\n)\n";
    env.write("huge.ron", robot);
    let (svg, stl) = (env.path("huge.svg"), env.path("huge.stl"));
    env.run(&[
        "ctr",
        "shape",
        "huge.ron",
        "--model",
        "bending",
        "--svg",
        svg.to_str().unwrap(),
        "--mesh",
        stl.to_str().unwrap(),
    ])
    .assert_input_error(&["huge.ron:3:", "tubes[0].straight_length", "0 to 1000 m"]);
    assert!(!svg.exists() && !stl.exists());
}

/// An obstacle vertex at 1e308 used to drop the clearance silently (NaN distances), and a
/// triangle at 1e200 was called degenerate: both are out-of-range coordinates, named by line.
#[test]
fn obstacle_coordinates_out_of_range_are_named_by_line() {
    let env = TestEnv::new();
    let robot = path("ctr-two-tube.ron");
    env.write("far.obj", "v 0 0 0\nv 1 0 0\nv 0 1e308 0\nf 1 2 3\n");
    env.run(&["ctr", "shape", &robot, "--obstacles", "far.obj"])
        .assert_input_error(&["far.obj:3:", "finite y coordinate within ±1e6 m"]);
    env.write(
        "huge.obj",
        "v 1e200 0 0\nv 0 1e200 0\nv 0 0 1e200\nf 1 2 3\n",
    );
    let out = env.run(&[
        "ctr",
        "workspace",
        &robot,
        "--samples",
        "8",
        "--obstacles",
        "huge.obj",
    ]);
    out.assert_input_error(&["huge.obj:1:", "finite x coordinate"]);
    assert!(!out.stderr.contains("degenerate"), "{out:?}");
}

/// `--actuations … --svg F` used to write nothing and say nothing: it is refused.
#[test]
fn actuations_with_a_plot_are_refused() {
    let env = TestEnv::new();
    let svg = env.path("rows.svg");
    let out = env.run(&[
        "ctr",
        "shape",
        &path("ctr-three-tube.ron"),
        "--actuations",
        &path("ctr-three-tube-actuations.csv"),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 2, "{out:?}");
    assert!(
        out.stderr.contains("--actuations") && out.stderr.contains("--svg"),
        "{out:?}"
    );
    assert!(!svg.exists());
}
