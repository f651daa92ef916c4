//! The input layer, for every loader: line numbers count `\r`, `\n` and `\r\n`; a
//! byte-order mark is not a syntax error; a look-alike minus sign is named with its field;
//! control characters echoed from a file are escaped; a duplicated CSV header is refused; a
//! device, FIFO or folder is never read and a file is read only up to the limit; and an
//! output is written only where the caller may write it.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{TestEnv, fixture_arg};

const GEOMETRY: &str = "(\n  base_joints: [(1, 2, 3)],\n  colour: 1,\n)\n";

#[test]
fn lone_carriage_returns_count_as_line_ends_in_ron() {
    let env = TestEnv::new();
    env.write("cr.ron", GEOMETRY.replace('\n', "\r"));
    env.run(&["hexapod", "ik", "cr.ron", "--pose", "0,0,0,0,0,0"])
        .assert_input_error(&["cr.ron:3:3: colour"]);
    env.write(
        "mixed.ron",
        "(\r\n  base_joints: [(1, 2, 3)],\r  colour: 1,\n)\n",
    );
    env.run(&["hexapod", "ik", "mixed.ron", "--pose", "0,0,0,0,0,0"])
        .assert_input_error(&["mixed.ron:3:3: colour"]);
}

#[test]
fn a_byte_order_mark_does_not_hide_the_real_error() {
    let env = TestEnv::new();
    env.write("bom.ron", format!("\u{feff}{GEOMETRY}"));
    env.run(&["hexapod", "ik", "bom.ron", "--pose", "0,0,0,0,0,0"])
        .assert_input_error(&["bom.ron:3:3: colour"]);
    env.write("bom.csv", "\u{feff}x,y\n1,2\n3,oops\n");
    env.run(&["fit", "circle", "bom.csv"])
        .assert_input_error(&["bom.csv:3: column `y`"]);
}

#[test]
fn a_unicode_minus_is_named_with_its_field() {
    let env = TestEnv::new();
    let text = std::fs::read_to_string(common::fixture("hexapod-h811.ron")).unwrap();
    env.write(
        "minus.ron",
        text.replacen("-88.326097", "\u{2212}88.326097", 1),
    );
    env.run(&["hexapod", "ik", "minus.ron", "--pose", "0,0,0,0,0,0"])
        .assert_input_error(&["minus.ron:6:28: base_joints[0][2]", "use an ASCII '-'"]);
    env.write("minus.csv", "x,y\n1,2\n\u{2212}3,4\n");
    env.run(&["fit", "circle", "minus.csv"])
        .assert_input_error(&["minus.csv:3: column `x`", "use an ASCII '-'"]);
    env.run(&[
        "hexapod",
        "ik",
        &fixture_arg("hexapod-h811.ron"),
        "--pose",
        "\u{2212}1,0,0,0,0,0",
    ])
    .assert_input_error(&["--pose", "use an ASCII '-'"]);
}

#[test]
fn control_characters_from_a_file_are_escaped_in_messages() {
    let env = TestEnv::new();
    env.write("esc.csv", "x,y\n1,2\n\u{1b}[2J\u{1b}]0;owned\u{7},3\n");
    let out = env.run(&["fit", "circle", "esc.csv"]);
    out.assert_input_error(&["esc.csv:3: column `x`", "\\u{1b}[2J"]);
    assert!(
        !out.stderr.contains('\u{1b}') && !out.stderr.contains('\u{7}'),
        "{out:?}"
    );
    env.write("esc.ron", "( base_joints: [(1, 2, 3)], \"\u{1b}[31m\": 1 )");
    let out = env.run(&["hexapod", "ik", "esc.ron", "--pose", "0,0,0,0,0,0"]);
    assert_eq!(out.status, 2, "{out:?}");
    assert!(!out.stderr.trim_end().contains(['\u{1b}', '\r']), "{out:?}");
}

#[test]
fn a_duplicated_csv_header_is_refused_naming_the_column_and_line() {
    let env = TestEnv::new();
    env.write("dup.csv", "x,y,x\n1,2,3\n4,5,6\n7,8,9\n");
    env.run(&["fit", "circle", "dup.csv"])
        .assert_input_error(&["dup.csv:1: column `x` appears twice", "columns 1 and 3"]);
    env.write("dupq.csv", "tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5,q6,q1\n");
    env.run(&[
        "hexapod",
        "calibrate",
        &fixture_arg("hexapod-calib-nominal.ron"),
        "dupq.csv",
    ])
    .assert_input_error(&["dupq.csv:1: column `q1` appears twice"]);
}

#[test]
fn devices_fifos_and_folders_are_never_read() {
    let env = TestEnv::new();
    for device in ["/dev/zero", "/dev/urandom"] {
        if std::path::Path::new(device).exists() {
            env.run(&["hexapod", "ik", device, "--pose", "0,0,0,0,0,0"])
                .assert_input_error(&[device, "is a device, not a regular file"]);
            env.run(&["fit", "circle", device])
                .assert_input_error(&["is a device, not a regular file"]);
        }
    }
    env.run(&["fit", "circle", "."])
        .assert_input_error(&["is a folder, not a regular file"]);
    let fifo = env.path("pipe.csv");
    if std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        env.run(&["fit", "circle", "pipe.csv"])
            .assert_input_error(&["is a FIFO, not a regular file"]);
    }
}

#[test]
fn a_file_beyond_the_input_limit_is_refused_with_its_size() {
    let env = TestEnv::new();
    let path = env.write("huge.csv", "x,y\n");
    // Sparse: 65 MiB of zeros cost no disk.
    std::fs::OpenOptions::new()
        .write(true)
        .open(&path)
        .unwrap()
        .set_len(65 << 20)
        .unwrap();
    env.run(&["fit", "circle", "huge.csv"])
        .assert_input_error(&["huge.csv: the file is 68157440 bytes", "limit of 64 MiB"]);
}

/// Runs `microkin` as user `nobody` (when this test runs as root and `setpriv` exists).
fn as_nobody(env: &TestEnv, args: &[&str]) -> Option<common::Outcome> {
    let root = std::process::Command::new("id").arg("-u").output().ok()?;
    if String::from_utf8_lossy(&root.stdout).trim() != "0" {
        return None;
    }
    let output = std::process::Command::new("setpriv")
        .args(["--reuid=65534", "--regid=65534", "--clear-groups", "--"])
        .arg(env!("CARGO_BIN_EXE_microkin"))
        .args(args)
        .current_dir(env.dir())
        .output()
        .ok()?;
    Some(common::Outcome {
        status: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    })
}

#[test]
fn outputs_the_caller_may_not_write_are_refused() {
    use std::os::unix::fs::PermissionsExt;
    let env = TestEnv::new();
    // A world-writable sticky folder (as /tmp) holding a read-only file of root's, and a
    // writable one.
    let folder = env.path("shared");
    std::fs::create_dir(&folder).unwrap();
    std::fs::set_permissions(&folder, std::fs::Permissions::from_mode(0o1777)).unwrap();
    std::fs::set_permissions(env.dir(), std::fs::Permissions::from_mode(0o755)).unwrap();
    let locked = folder.join("locked.svg");
    std::fs::write(&locked, "root's").unwrap();
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o444)).unwrap();
    let open = folder.join("open.svg");
    std::fs::write(&open, "root's too").unwrap();
    std::fs::set_permissions(&open, std::fs::Permissions::from_mode(0o666)).unwrap();
    let points = fixture_arg("tube-points.csv");
    let Some(out) = as_nobody(
        &env,
        &["fit", "circle", &points, "--svg", "shared/locked.svg"],
    ) else {
        eprintln!("skipped: not root, or no setpriv");
        return;
    };
    out.assert_input_error(&["shared/locked.svg: you may not write this file"]);
    assert_eq!(std::fs::read_to_string(&locked).unwrap(), "root's");
    let out = as_nobody(
        &env,
        &["fit", "circle", &points, "--svg", "shared/open.svg"],
    )
    .unwrap();
    out.assert_input_error(&["shared/open.svg: the file belongs to another user"]);
    assert_eq!(std::fs::read_to_string(&open).unwrap(), "root's too");
    // Nothing left behind, and a new file there is written.
    assert_eq!(std::fs::read_dir(&folder).unwrap().count(), 2);
    let out = as_nobody(&env, &["fit", "circle", &points, "--svg", "shared/new.svg"]).unwrap();
    assert_eq!(out.status, 0, "{out:?}");
    assert!(folder.join("new.svg").exists());
}
