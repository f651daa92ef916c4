//! No circle among the top-level modules of the workspace's crates (a top-level module
//! counting with its whole subtree), and no crate left out of the check unnoticed.

#![allow(clippy::panic, missing_docs)]

use std::path::{Path, PathBuf};

use module_graph::Graph;

/// The crates whose top-level modules must import each other in no circle (directories
/// relative to the repository root).
const CHECKED: &[&str] = &[
    "benches",
    "crates/alloc-count",
    "crates/cli",
    "crates/ctr-calib",
    "crates/ctr-kinematics",
    "crates/ctr-mechanics",
    "crates/geometry-fit",
    "crates/hexapod-calib",
    "crates/hexapod-model",
    "crates/microkin-app",
    "crates/microkin-io",
    "crates/microkin-lstsq",
    "crates/microkin-report",
    "crates/microkin-rng",
    "crates/microkin-scene",
    "crates/module-graph",
    "crates/python",
];

/// Crates not yet held to it, each with its circles printed by `pending_crates_have_no_circle`
/// (`cargo test -p module-graph -- --ignored`); a crate moves to [`CHECKED`] once acyclic.
const PENDING: &[&str] = &[];

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The circles of every crate root of `crates`, as text (empty when there are none).
fn circles(crates: &[&str]) -> String {
    let mut report = String::new();
    for dir in crates {
        let graphs = Graph::of_crate(&repository().join(dir))
            .unwrap_or_else(|err| panic!("{dir}: the module graph could not be read: {err}"));
        for graph in graphs {
            for circle in graph.circles() {
                report.push_str(
                    &circle
                        .to_string()
                        .replace(&*repository().to_string_lossy(), "."),
                );
            }
        }
    }
    report
}

#[test]
fn checked_crates_have_no_circle() {
    let report = circles(CHECKED);
    assert!(report.is_empty(), "module-import circles:\n{report}");
}

#[test]
#[ignore = "the crates of PENDING still have circles; run with --ignored to list them"]
fn pending_crates_have_no_circle() {
    let report = circles(PENDING);
    assert!(report.is_empty(), "module-import circles:\n{report}");
}

/// Every crate directory (a `Cargo.toml` beside a `src/`) under `crates/` or at the
/// repository root is in exactly one of the lists (the fuzz targets, each a crate root
/// without modules, have no `src/`).
#[test]
fn every_crate_is_checked_or_pending() {
    let root = repository();
    let mut crates = Vec::new();
    for parent in ["", "crates"] {
        let dir = root.join(parent);
        let entries =
            std::fs::read_dir(&dir).unwrap_or_else(|err| panic!("{}: {err}", dir.display()));
        for entry in entries.flatten() {
            let path = entry.path();
            if path.join("Cargo.toml").is_file() && path.join("src").is_dir() {
                let name = entry.file_name().to_string_lossy().into_owned();
                crates.push(if parent.is_empty() {
                    name
                } else {
                    format!("{parent}/{name}")
                });
            }
        }
    }
    crates.sort();
    let unlisted: Vec<&String> = crates
        .iter()
        .filter(|c| !CHECKED.contains(&c.as_str()) && !PENDING.contains(&c.as_str()))
        .collect();
    assert!(
        unlisted.is_empty(),
        "crates in neither CHECKED nor PENDING of {}: {unlisted:?}",
        file!()
    );
    for listed in CHECKED.iter().chain(PENDING) {
        assert!(
            crates.iter().any(|c| c == listed),
            "{listed} is listed but is not a crate"
        );
        assert!(
            !(CHECKED.contains(listed) && PENDING.contains(listed)),
            "{listed} is in both lists"
        );
    }
}
