//! `TestEnv`: a temporary folder with input files, and a runner for the `microkin` binary
//! that captures stdout, stderr and the exit status (after fd's test helper).
#![allow(dead_code, unreachable_pub, clippy::panic)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh temporary folder, removed when dropped.
pub struct TestEnv {
    dir: PathBuf,
}

/// The outcome of one run of the binary.
#[derive(Debug)]
pub struct Outcome {
    pub status: i32,
    pub stdout: String,
    pub stderr: String,
}

impl Outcome {
    /// The stdout parsed as one JSON object; panics with the outcome if it is not.
    pub fn json(&self) -> serde_json::Value {
        assert_eq!(self.status, 0, "command failed: {self:?}");
        serde_json::from_str(&self.stdout)
            .unwrap_or_else(|err| panic!("not JSON ({err}): {self:?}"))
    }

    /// The stdout parsed as one JSON object of a command that printed its result and then
    /// failed with exit status `status` and an `error:` message containing `needle` (as
    /// `ctr ik` does for a target it does not reach).
    pub fn json_after_error(&self, status: i32, needle: &str) -> serde_json::Value {
        self.assert_error(status, &[needle]);
        serde_json::from_str(&self.stdout)
            .unwrap_or_else(|err| panic!("not JSON ({err}): {self:?}"))
    }

    /// Asserts a bad-input failure (exit 2, `error:` message, no panic) whose message
    /// contains every one of `needles`.
    pub fn assert_input_error(&self, needles: &[&str]) {
        self.assert_error(2, needles);
    }

    /// Asserts a failure with `status` whose message contains every one of `needles`.
    pub fn assert_error(&self, status: i32, needles: &[&str]) {
        assert_eq!(self.status, status, "wrong exit status: {self:?}");
        assert!(
            self.stderr.starts_with("error:"),
            "stderr must begin with error: {self:?}"
        );
        assert!(!self.stderr.contains("panicked"), "panicked: {self:?}");
        for needle in needles {
            assert!(
                self.stderr.contains(needle),
                "stderr lacks {needle:?}: {self:?}"
            );
        }
    }
}

impl TestEnv {
    /// A new empty folder.
    pub fn new() -> Self {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("microkin-test-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create temp dir");
        Self { dir }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Writes `contents` to `name` in the folder and returns its path.
    pub fn write(&self, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
        let path = self.dir.join(name);
        std::fs::write(&path, contents).expect("write test input");
        path
    }

    /// A path in the folder (not created).
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Runs `microkin` with `args` in the folder (the binary named by `MICROKIN_BIN` when
    /// set, to reproduce a failure with an older build).
    pub fn run<S: AsRef<std::ffi::OsStr>>(&self, args: &[S]) -> Outcome {
        let binary = std::env::var_os("MICROKIN_BIN").map_or_else(
            || PathBuf::from(env!("CARGO_BIN_EXE_microkin")),
            PathBuf::from,
        );
        let output = Command::new(binary)
            .args(args)
            .current_dir(&self.dir)
            .output()
            .expect("run microkin");
        Outcome {
            status: output.status.code().unwrap_or(-1),
            stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
        }
    }
}

impl Drop for TestEnv {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The project's `fixtures/` folder.
pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(name)
}

/// `fixtures/<name>` as a command-line argument.
pub fn fixture_arg(name: &str) -> String {
    fixture(name)
        .to_str()
        .expect("fixture paths are UTF-8")
        .to_owned()
}

/// A JSON number of a report (panics, failing the test, on anything else).
pub fn f64_of(v: &serde_json::Value) -> f64 {
    v.as_f64().expect("a JSON number")
}

/// `../shared/data/<name>` next to the project (or `data/<name>` in the folder
/// `MICROKIN_SHARED` names, as for the course guide), when present (tests on real data
/// skip when it is absent).
pub fn shared_data(name: &str) -> Option<PathBuf> {
    let shared = std::env::var_os("MICROKIN_SHARED").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared"),
        PathBuf::from,
    );
    let path = shared.join("data").join(name);
    path.exists().then_some(path)
}
