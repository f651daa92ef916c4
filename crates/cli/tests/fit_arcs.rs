//! End-to-end tests of `microkin fit arcs`.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{TestEnv, fixture};

#[test]
fn tube_fixture_is_two_sections() {
    let env = TestEnv::new();
    let file = fixture("tube-points.csv");
    let json = env
        .run(&["fit", "arcs", file.to_str().unwrap(), "--json"])
        .json();
    let sections = json["sections"].as_array().unwrap();
    assert_eq!(sections.len(), 2, "{json}");
    // The fixture: 20 mm straight, then 35 mm at 0.025 /mm, σ = 0.03 mm.
    let k = |j: usize, key: &str| sections[j][key].as_f64().unwrap();
    assert!(k(0, "curvature").abs() < 4.0 * k(0, "curvature_std"));
    assert!((k(1, "curvature") - 0.025).abs() < 4.0 * k(1, "curvature_std"));
    assert!((k(0, "length") + k(1, "length") - 55.0).abs() < 0.2);
    assert_eq!(sections[0]["first"], 0);
    assert_eq!(sections[1]["last"], 44);
    assert!(json["rms_residual"].as_f64().unwrap() < 0.04);
    let fixed = env
        .run(&[
            "fit",
            "arcs",
            file.to_str().unwrap(),
            "--sections",
            "3",
            "--json",
        ])
        .json();
    assert_eq!(fixed["sections"].as_array().unwrap().len(), 3);
}

#[test]
fn bad_inputs() {
    let env = TestEnv::new();
    let few = env.write("few.csv", "x,y\n0,0\n1,0\n2,0\n3,0\n4,1\n");
    env.run(&["fit", "arcs", few.to_str().unwrap(), "--sections", "2"])
        .assert_input_error(&["few.csv", "at least 6"]);
    let file = fixture("tube-points.csv");
    let out = env.run(&["fit", "arcs", file.to_str().unwrap(), "--sections", "zero"]);
    assert_eq!(out.status, 2, "{out:?}");
    assert!(out.stderr.contains("auto"), "{out:?}");
    let cell = env.write("cell.csv", "x,y\n0,0\n1,0\n2,x\n3,0\n4,1\n");
    env.run(&["fit", "arcs", cell.to_str().unwrap()])
        .assert_input_error(&["cell.csv:4", "`y`"]);
}

#[test]
fn svg_is_written() {
    let env = TestEnv::new();
    let file = fixture("tube-points.csv");
    let svg = env.path("arcs.svg");
    let out = env.run(&[
        "fit",
        "arcs",
        file.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status, 0, "{out:?}");
    assert!(
        std::fs::read_to_string(&svg)
            .unwrap()
            .contains("breakpoints")
    );
}

/// Runs microkin with `args`, sampling the child's peak resident set (`VmHWM`, Linux)
/// until it exits: (exit status, stdout, the last peak read in bytes, `None` without /proc).
fn run_with_peak(args: &[&str]) -> (i32, String, Option<u64>) {
    use std::io::Read;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_microkin"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let status_file = format!("/proc/{}/status", child.id());
    let mut peak = None;
    let status = loop {
        if let Ok(text) = std::fs::read_to_string(&status_file) {
            let kb = text
                .lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok());
            if let Some(kb) = kb {
                peak = Some(kb * 1024);
            }
        }
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    };
    let mut stdout = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut stdout)
        .unwrap();
    (status.code().unwrap_or(-1), stdout, peak)
}

/// Regression: `fit arcs` on 100 000 points allocated n² (80 GB) and aborted (and 1 000
/// points took 32 s). Now within 100 MB; the time is in docs/benchmarks.md.
#[test]
fn a_hundred_thousand_points_fit_within_100_mb() {
    let env = TestEnv::new();
    let mut csv = String::from("x,y\n");
    let n = 100_000;
    for i in 0..n {
        let s = 60.0 * f64::from(i) / f64::from(n - 1);
        let wiggle = 0.01 * (0.37 * f64::from(i)).sin();
        let (x, y) = if s <= 20.0 {
            (s, wiggle)
        } else {
            let u = 0.04 * (s - 20.0);
            (20.0 + u.sin() / 0.04, (1.0 - u.cos()) / 0.04 + wiggle)
        };
        csv.push_str(&format!("{x},{y}\n"));
    }
    let file = env.write("big.csv", csv);
    let (status, stdout, peak) = run_with_peak(&["fit", "arcs", file.to_str().unwrap(), "--json"]);
    assert_eq!(status, 0);
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let sections = json["sections"].as_array().unwrap();
    assert_eq!(sections.len(), 2, "{json}");
    assert!((sections[1]["curvature"].as_f64().unwrap() - 0.04).abs() < 1e-4);
    if let Some(peak) = peak {
        assert!(peak < 100 << 20, "peak resident {} MB", peak >> 20);
    }
}
