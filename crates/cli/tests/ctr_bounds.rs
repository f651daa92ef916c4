//! Hostile `ctr` runs, one per kind: every iteration capped, every size bounded by the
//! work it implies (refused up front with the estimate), magnitudes that the models or
//! the output formats cannot represent refused at their field, and each failure pointing
//! at the file, row and field it is about. Each case used to hang, exhaust memory, or
//! exit 0 with a meaningless answer.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, fixture};

fn path(name: &str) -> String {
    fixture(name).display().to_string()
}

/// fixtures/ctr-snapping.ron with both tubes' precurvature set to `kappa` (1/m).
fn snapping_pair(kappa: f64) -> String {
    std::fs::read_to_string(fixture("ctr-snapping.ron"))
        .unwrap()
        .replace("curvature: 13.0", &format!("curvature: {kappa:?}"))
}

/// A target behind the base drives every tube to full retraction, where the loaded
/// model's shooting Jacobian is the identity up to a 1e-12 skew part: its eigenvalue
/// iteration never stopped. It is capped (and not needed there): the target is reported
/// as not reached.
#[test]
fn a_loaded_target_behind_the_base_ends_as_not_reached() {
    let env = TestEnv::new();
    let out = env.run(&[
        "ctr",
        "ik",
        &path("ctr-loaded.ron"),
        "--model",
        "loaded",
        "--gravity",
        "0,-9.81,0",
        "--target",
        "0,0,-0.1",
        "--json",
    ]);
    let report = out.json_after_error(1, "target not reached");
    assert_eq!(report["reached"], false, "{out:?}");
}

/// A strongly snapping pair (κ = 300 1/m, λ ≈ 51) winds its base rotation through many
/// turns: its S-curve used to take 299 300 points for `--points 360`. It holds at most
/// 4× the points asked, and still shows the fold.
#[test]
fn a_strongly_snapping_sweep_is_bounded_by_the_points_asked() {
    let env = TestEnv::new();
    env.write("snap300.ron", snapping_pair(300.0));
    let out = env.run(&[
        "ctr",
        "stability",
        "snap300.ron",
        "--points",
        "360",
        "--sweep-csv",
        "s.csv",
        "--json",
    ]);
    let report = out.json();
    let points = report["sweep"]["points"].as_u64().unwrap();
    assert!((360..=4 * 360 + 2).contains(&points), "{points} points");
    assert_eq!(report["sweep"]["fold"], true);
    let csv = std::fs::read_to_string(env.path("s.csv")).unwrap();
    assert_eq!(csv.lines().count() as u64, points + 1);
}

/// `ctr shape --samples 100000 --mesh` aborted on an 8 GiB allocation: it is refused
/// before the solve by the mesh bound `ctr arcs` shares, with the estimate and the
/// largest `--samples` that fits; nothing is written.
#[test]
fn a_shape_mesh_beyond_the_mesh_bound_is_refused_with_its_estimate() {
    let env = TestEnv::new();
    let robot = path("ctr-three-tube.ron");
    let out = env.run(&[
        "ctr",
        "shape",
        &robot,
        "--samples",
        "100000",
        "--mesh",
        "m.stl",
    ]);
    out.assert_input_error(&[
        "--mesh: 500001 backbone points",
        "144000576 triangles",
        "more than the 5000000",
        "use --samples 3471 or fewer",
    ]);
    assert!(!env.path("m.stl").exists());
    // The suggested count is the largest within the bound.
    env.run(&[
        "ctr",
        "shape",
        &robot,
        "--samples",
        "3472",
        "--mesh",
        "m.stl",
    ])
    .assert_input_error(&["more than the 5000000"]);
    assert!(!env.path("m.stl").exists());
}

/// `ctr workspace --samples 10000000 --out` would hold the whole cloud (5.6 GB): refused
/// up front with the estimate. Without `--out` a run keeps only the tips and the plotted
/// samples, with the same summary.
#[test]
fn a_workspace_cloud_beyond_the_memory_bound_is_refused_up_front() {
    let env = TestEnv::new();
    let robot = path("ctr-two-tube.ron");
    env.run(&[
        "ctr",
        "workspace",
        &robot,
        "--samples",
        "10000000",
        "--out",
        "c.csv",
    ])
    .assert_input_error(&["--out", "10000000 samples", "GB", "use --samples"]);
    assert!(!env.path("c.csv").exists());
    let args = [
        "ctr",
        "workspace",
        robot.as_str(),
        "--samples",
        "9000",
        "--json",
    ];
    let plain = env.run(&args).json();
    let mut with_files = args.to_vec();
    with_files.extend(["--svg", "w.svg", "--out", "w.csv"]);
    assert_eq!(env.run(&with_files).json(), plain);
    let rows = std::fs::read_to_string(env.path("w.csv")).unwrap();
    assert_eq!(
        rows.lines().count() as u64 - 1,
        plain["stable"].as_u64().unwrap()
    );
}

/// A voxel edge of 1e-25 m counted 1 000 samples as 8 voxels (the voxel indices
/// saturated); one of 1e300 m has an infinite volume. Both are refused naming
/// `--resolution` and the smallest edge these tips allow.
#[test]
fn a_voxel_edge_the_count_cannot_represent_is_refused() {
    let env = TestEnv::new();
    let robot = path("ctr-two-tube.ron");
    for edge in ["1e-25", "1e300"] {
        env.run(&[
            "ctr",
            "workspace",
            &robot,
            "--samples",
            "1000",
            "--resolution",
            edge,
        ])
        .assert_input_error(&["--resolution", "voxel edge", "2^52"]);
    }
    // A fine edge within the range puts distinct tips in distinct voxels.
    let out = env.run(&[
        "ctr",
        "workspace",
        &robot,
        "--samples",
        "1000",
        "--resolution",
        "1e-12",
        "--json",
    ]);
    let voxels = out.json()["voxels"].as_u64().unwrap();
    assert!(voxels > 900, "{voxels} voxels for 1000 samples");
}

/// Sizes beyond what the output format holds: `--radius 1e300` (or a tube 1e100 m wide)
/// wrote STL meshes full of ±inf. Radii and diameters are bounded to a physical range,
/// and an STL coordinate beyond f32 is refused naming `--mesh`.
#[test]
fn sizes_that_do_not_fit_the_mesh_format_are_refused() {
    let env = TestEnv::new();
    env.write(
        "arc.ron",
        "( arcs: [ (curvature: 10.0, bending_direction: 0.0, length: 0.1) ] )",
    );
    env.run(&[
        "ctr", "arcs", "arc.ron", "--mesh", "r.stl", "--radius", "1e300",
    ])
    .assert_input_error(&["--radius", "5e-7 to 0.5 m"]);
    env.write(
        "far.ron",
        "( arcs: [ (curvature: 0.0, bending_direction: 0.0, length: 1e39) ] )",
    );
    env.run(&["ctr", "arcs", "far.ron", "--mesh", "r.stl"])
        .assert_input_error(&["--mesh", "does not fit binary STL", ".obj"]);
    assert!(!env.path("r.stl").exists());
    let wide = std::fs::read_to_string(fixture("ctr-snapping.ron"))
        .unwrap()
        .replace("outer_diameter: 2.0e-3", "outer_diameter: 1e100");
    env.write("wide.ron", wide);
    env.run(&["ctr", "shape", "wide.ron", "--mesh", "w.stl"])
        .assert_input_error(&["wide.ron:6:", "tubes[0].outer_diameter", "got 1e100"]);
    assert!(!env.path("w.stl").exists());
}

/// A tube 1e-150 m wide has a stiffness that underflows to 0: it bent as if straight, with
/// exit 0. Magnitudes outside the physical range are refused at their field.
#[test]
fn magnitudes_whose_stiffness_underflows_are_refused_at_their_field() {
    let env = TestEnv::new();
    let base = std::fs::read_to_string(fixture("ctr-snapping.ron")).unwrap();
    for (from, to, needles) in [
        (
            "outer_diameter: 1.5e-3, inner_diameter: 1.1e-3",
            "outer_diameter: 1e-150, inner_diameter: 0.0",
            ["thin.ron:8:", "tubes[1].outer_diameter", "1e-6 to 1 m"],
        ),
        (
            "youngs_modulus: 60e9",
            "youngs_modulus: 1e-300",
            ["thin.ron:6:", "tubes[0].youngs_modulus", "1 to 1e13 Pa"],
        ),
        (
            "curvature: 13.0",
            "curvature: 1e200",
            ["thin.ron:7:", "tubes[0].curvature", "0 to 1e6 1/m"],
        ),
    ] {
        env.write("thin.ron", base.replacen(from, to, 1));
        env.run(&["ctr", "shape", "thin.ron"])
            .assert_input_error(&needles);
    }
}

/// An overflowing target direction in `--targets` named the robot file: the CSV row and
/// its columns are named, as for a position beyond ±1e6 m.
#[test]
fn a_target_row_that_overflows_names_its_row() {
    let env = TestEnv::new();
    let robot = path("ctr-two-tube.ron");
    env.write(
        "t.csv",
        "x,y,z,dx,dy,dz\n0.01,0,0.1,0,0,1\n0.01,0,0.1,1e300,1e300,0\n",
    );
    env.run(&[
        "ctr",
        "ik",
        &robot,
        "--targets",
        "t.csv",
        "--model",
        "bending",
    ])
    .assert_input_error(&["t.csv:3:", "dx,dy,dz", "finite length"]);
    env.write("p.csv", "x,y,z\n0.01,0,0.1\n1e300,0,0.1\n");
    let out = env.run(&[
        "ctr",
        "ik",
        &robot,
        "--targets",
        "p.csv",
        "--model",
        "bending",
    ]);
    out.assert_input_error(&["p.csv:3:", "target position", "±1e6 m"]);
    assert!(!out.stderr.contains("ctr-two-tube.ron"), "{out:?}");
    env.run(&[
        "ctr",
        "ik",
        &robot,
        "--target",
        "0,0,1e300",
        "--model",
        "bending",
    ])
    .assert_input_error(&["--target", "±1e6 m"]);
}

/// A design bound of 1e300 m failed as a search error (exit 1): it is refused at
/// `bounds.straight_length`, like a tube file's length beyond 1000 m.
#[test]
fn a_design_bound_beyond_the_tube_limits_is_refused_at_its_field() {
    let env = TestEnv::new();
    let task = std::fs::read_to_string(fixture("ctr-design-two-tube.ron"))
        .unwrap()
        .replace(
            "straight_length: (0.05, 0.25)",
            "straight_length: (0.05, 1e300)",
        );
    env.write("task.ron", task);
    env.run(&["ctr", "design", "task.ron", "--out", "d.ron"])
        .assert_input_error(&[
            "task.ron:16:",
            "bounds.straight_length",
            "1e300",
            "0 to 1000 m",
        ]);
    assert!(!env.path("d.ron").exists());
}
