//! Issue 20, outputs: the one output writer never damages a file. Symlinks are written
//! through, devices, FIFOs and inputs are refused, all outputs of a command are committed
//! together (a failing second output leaves no first one), temporary names stay short.
//! `MICROKIN_BIN=<older build>` reproduces the failures (the device and size cases are
//! skipped then: the old build would replace `/dev/full`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use std::path::Path;

use common::{Outcome, TestEnv, fixture, shared_data};

fn fx(name: &str) -> String {
    fixture(name).display().to_string()
}

fn older_build() -> bool {
    std::env::var_os("MICROKIN_BIN").is_some()
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("list the folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Asserts a refused output: exit 2 naming `path`, and nothing but `before` in the folder.
fn assert_refused(env: &TestEnv, out: &Outcome, path: &str, needles: &[&str], before: &[&str]) {
    let mut needles = needles.to_vec();
    needles.push(path);
    out.assert_input_error(&needles);
    assert_eq!(listing(env.dir()), before, "{out:?}");
}

#[test]
fn svg_to_a_device_is_refused_and_the_device_kept() {
    use std::os::unix::fs::FileTypeExt;
    let is_device = |p: &str| std::fs::metadata(p).is_ok_and(|m| m.file_type().is_char_device());
    if older_build() || !is_device("/dev/full") {
        return;
    }
    let env = TestEnv::new();
    let out = env.run(&["ctr", "arcs", &fx("arcs-three.ron"), "--svg", "/dev/full"]);
    out.assert_input_error(&["/dev/full", "a device, not a regular file"]);
    assert!(is_device("/dev/full"), "the device was replaced");
}

#[test]
fn output_to_a_fifo_is_refused() {
    let env = TestEnv::new();
    let fifo = env.path("pipe.svg");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        return; // no mkfifo on this machine
    }
    let out = env.run(&["ctr", "arcs", &fx("arcs-three.ron"), "--svg", "pipe.svg"]);
    out.assert_input_error(&["pipe.svg", "a FIFO, not a regular file"]);
    use std::os::unix::fs::FileTypeExt;
    let kind = std::fs::symlink_metadata(&fifo)
        .expect("still there")
        .file_type();
    assert!(kind.is_fifo(), "the FIFO was replaced");
}

#[test]
fn output_through_a_symlink_replaces_the_target_and_keeps_the_link() {
    let env = TestEnv::new();
    std::fs::create_dir(env.path("plots")).expect("mkdir");
    env.write("plots/real.svg", "old");
    std::os::unix::fs::symlink("plots/real.svg", env.path("link.svg")).expect("symlink");
    let out = env.run(&["ctr", "arcs", &fx("arcs-three.ron"), "--svg", "link.svg"]);
    assert_eq!(out.status, 0, "{out:?}");
    let link = std::fs::symlink_metadata(env.path("link.svg")).expect("link");
    assert!(
        link.file_type().is_symlink(),
        "the link was replaced by a file"
    );
    let svg = std::fs::read_to_string(env.path("plots/real.svg")).expect("target");
    assert!(svg.starts_with("<svg"), "the target was not written: {svg}");
    assert_eq!(listing(&env.path("plots")), ["real.svg"]);
}

#[test]
fn output_equal_to_an_input_is_refused() {
    let env = TestEnv::new();
    let points = std::fs::read(fixture("arc-points.csv")).expect("fixture");
    env.write("a.csv", &points);
    let out = env.run(&["fit", "arcs", "a.csv", "--svg", "a.csv"]);
    assert_refused(
        &env,
        &out,
        "a.csv",
        &["is an input of the command"],
        &["a.csv"],
    );
    assert_eq!(std::fs::read(env.path("a.csv")).expect("input"), points);
    // Through another name: a symlink and a hard link to the input.
    std::os::unix::fs::symlink("a.csv", env.path("alias.svg")).expect("symlink");
    std::fs::hard_link(env.path("a.csv"), env.path("hard.svg")).expect("hard link");
    for alias in ["alias.svg", "hard.svg"] {
        let out = env.run(&["fit", "arcs", "a.csv", "--svg", alias]);
        out.assert_input_error(&[alias, "is an input of the command"]);
        assert_eq!(std::fs::read(env.path("a.csv")).expect("input"), points);
    }
    // A geometry given to calibrate as input and as --out.
    let geometry = std::fs::read(fixture("hexapod-calib-nominal.ron")).expect("fixture");
    env.write("g.ron", &geometry);
    let measurements = fx("hexapod-calib-measurements.csv");
    let out = env.run(&[
        "hexapod",
        "calibrate",
        "g.ron",
        &measurements,
        "--out",
        "g.ron",
    ]);
    out.assert_input_error(&["g.ron", "is an input of the command"]);
    assert_eq!(std::fs::read(env.path("g.ron")).expect("input"), geometry);
}

#[test]
fn two_outputs_to_one_file_are_refused() {
    let env = TestEnv::new();
    let robot = fx("ctr-two-tube.ron");
    let args = [
        "ctr",
        "workspace",
        &robot,
        "--samples",
        "64",
        "--out",
        "w.csv",
        "--svg",
        "w.csv",
    ];
    let out = env.run(&args);
    assert_refused(&env, &out, "w.csv", &["the same file as the output"], &[]);
}

/// Runs `args` (whose last output is `missing/…`, a folder that does not exist) and checks
/// that the command fails naming it and writes none of its other outputs.
fn assert_second_output_failure_writes_nothing(args: &[&str]) {
    let env = TestEnv::new();
    let out = env.run(args);
    let missing = args
        .iter()
        .find(|a| a.starts_with("missing/"))
        .expect("a missing output");
    out.assert_input_error(&[missing, "cannot write the output file"]);
    assert_eq!(listing(env.dir()), Vec::<String>::new(), "{args:?}");
}

#[test]
fn a_failing_second_output_leaves_no_first_output() {
    let arcs = fx("arcs-three.ron");
    assert_second_output_failure_writes_nothing(&[
        "ctr",
        "arcs",
        &arcs,
        "--svg",
        "ok.svg",
        "--mesh",
        "missing/tube.obj",
    ]);
    let robot = fx("ctr-two-tube.ron");
    assert_second_output_failure_writes_nothing(&[
        "ctr",
        "shape",
        &robot,
        "--svg",
        "ok.svg",
        "--mesh",
        "missing/tube.stl",
    ]);
    assert_second_output_failure_writes_nothing(&[
        "ctr",
        "workspace",
        &robot,
        "--samples",
        "64",
        "--out",
        "ok.csv",
        "--svg",
        "missing/w.svg",
    ]);
    let (geometry, measurements) = (
        fx("hexapod-calib-nominal.ron"),
        fx("hexapod-calib-measurements.csv"),
    );
    assert_second_output_failure_writes_nothing(&[
        "hexapod",
        "calibrate",
        &geometry,
        &measurements,
        "--out",
        "ok.ron",
        "--svg",
        "missing/c.svg",
    ]);
    if let Some(image) = shared_data("tube-images/tube1.png") {
        let image = image.display().to_string();
        assert_second_output_failure_writes_nothing(&[
            "fit",
            "image",
            &image,
            "--svg",
            "ok.svg",
            "--points-out",
            "missing/p.csv",
        ]);
    }
}

#[test]
fn demo_writes_all_its_files_or_none() {
    let env = TestEnv::new();
    // One of the demo's file names is taken by a folder: the demo fails before writing.
    std::fs::create_dir_all(env.path("out/fit-arcs.svg")).expect("mkdir");
    let out = env.run(&["demo", "--out", "out"]);
    out.assert_input_error(&["out/fit-arcs.svg", "a folder, not a regular file"]);
    assert_eq!(listing(&env.path("out")), ["fit-arcs.svg"]);
}

#[test]
fn long_output_names_get_short_temporary_files() {
    let env = TestEnv::new();
    // 250 bytes: a temporary name built from it would pass the 255-byte limit.
    let name = format!("{}.svg", "a".repeat(246));
    let out = env.run(&["ctr", "arcs", &fx("arcs-three.ron"), "--svg", &name]);
    assert_eq!(out.status, 0, "{out:?}");
    assert_eq!(listing(env.dir()), [name]);
}

#[test]
fn a_replaced_output_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let env = TestEnv::new();
    let path = env.write("plot.svg", "old");
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).expect("chmod");
    let out = env.run(&["ctr", "arcs", &fx("arcs-three.ron"), "--svg", "plot.svg"]);
    assert_eq!(out.status, 0, "{out:?}");
    let mode = std::fs::metadata(&path)
        .expect("written")
        .permissions()
        .mode();
    assert_eq!(mode & 0o777, 0o600);
}

#[test]
fn non_finite_results_are_neither_written_nor_reported() {
    // A 1e308 straight length: the bending model's backbone overflows; the SVG used to
    // receive `inf`/`NaN` coordinates with exit 0.
    let env = TestEnv::new();
    let robot = std::fs::read_to_string(fixture("ctr-two-tube.ron")).expect("fixture");
    env.write(
        "r.ron",
        robot.replace("straight_length: 0.15", "straight_length: 1e308"),
    );
    let out = env.run(&[
        "ctr", "shape", "r.ron", "--model", "bending", "--svg", "s.svg", "--mesh", "s.stl",
    ]);
    assert!(matches!(out.status, 1 | 2), "{out:?}");
    assert!(out.stderr.starts_with("error:"), "{out:?}");
    assert_eq!(listing(env.dir()), ["r.ron"]);
}
