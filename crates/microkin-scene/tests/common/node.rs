//! Running the Node checks of `tests/js` (the Khronos glTF-Validator, headless Chromium).
//! Their packages are installed by `npm ci` in `tests/js` (`.ci/run` does it): without
//! them a check is skipped with a notice, except under CI (`CI` set), where it fails.
#![allow(
    dead_code,
    unreachable_pub,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic
)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// `tests/js`, if its packages are installed.
pub fn js_dir() -> Option<PathBuf> {
    // From this crate or another of the workspace (the CLI's tests use this file too).
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../microkin-scene/tests/js"
    ));
    let dir = dir.canonicalize().unwrap_or_else(|_| dir.to_owned());
    if dir.join("node_modules/gltf-validator").is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{}: node_modules missing: run `npm ci` there (.ci/run does)",
        dir.display()
    );
    eprintln!(
        "skipped: {} has no node_modules (run `npm ci` there to check scenes with Node)",
        dir.display()
    );
    None
}

/// Runs `node SCRIPT ARGS…` in `tests/js`; returns its stdout, panicking with its output
/// when it fails.
pub fn run(dir: &Path, script: &str, args: &[PathBuf]) -> String {
    let output = Command::new("node")
        .arg(script)
        .args(args)
        .current_dir(dir)
        .output()
        .expect("node runs");
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "node {script} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    stdout
}
