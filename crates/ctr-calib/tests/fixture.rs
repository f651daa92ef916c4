//! The calibration fixtures in `fixtures/` are generated here, deterministically (seed
//! 2026): `ctr-calib-measurements.csv` holds 120 snap-free actuations of the true robot
//! (the tubes of `ctr-three-tube.ron` with precurvatures, moduli and actuator offsets
//! changed as [`common::truth`] does, seen by a tracker in an unknown frame) in the torsion
//! model, with 0.15 mm of isotropic tip noise and one glitch (row 17, +3 mm in x);
//! `ctr-calib-truth.ron` is that true robot. `MICROKIN_REGENERATE=1 cargo test -p ctr-calib
//! --test fixture` rewrites them; otherwise the test checks that the committed files are
//! what this code produces.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::fmt::Write as _;
use std::path::PathBuf;

use ctr_calib::{MeasurementRow, Model, RobotState};

const SEED: u64 = 2026;
const ROWS: usize = 120;
const SIGMA: f64 = 1.5e-4;
/// The glitch row (0-based) and its error (m, x).
const GLITCH: (usize, f64) = (17, 3e-3);

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn csv(rows: &[MeasurementRow]) -> String {
    let mut out = String::from(
        "rotation_0,rotation_1,rotation_2,translation_0,translation_1,translation_2,x,y,z\n",
    );
    for r in rows {
        let tip = r.tip.unwrap();
        let cells: Vec<String> = r
            .rotations
            .iter()
            .map(|v| format!("{v:.6}"))
            .chain(r.translations.iter().map(|v| format!("{v:.6}")))
            .chain(tip.iter().map(|v| format!("{v:.7}")))
            .collect();
        writeln!(out, "{}", cells.join(",")).unwrap();
    }
    out
}

fn truth_ron(truth: &RobotState) -> String {
    let list = |v: &[f64], digits: usize| {
        v.iter()
            .map(|x| format!("{x:.digits$}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = String::from(
        "// The true robot of ctr-calib-measurements.csv (crates/ctr-calib/tests/fixture.rs):\n\
         // the tubes of ctr-three-tube.ron with other precurvatures and moduli, actuator\n\
         // offsets and the tracker frame the tips were measured in.\n(\n  tubes: [\n",
    );
    for t in truth.robot.tubes() {
        writeln!(
            out,
            "    (outer_diameter: {:e}, inner_diameter: {:e}, youngs_modulus: {:.6e}, \
             poisson_ratio: {}, straight_length: {}, curved_length: {}, curvature: {:.6}),",
            t.outer_diameter,
            t.inner_diameter,
            t.youngs_modulus,
            t.poisson_ratio,
            t.straight_length,
            t.curved_length,
            t.curvature
        )
        .unwrap();
    }
    let r = truth.registration.rotation.to_rotation_matrix();
    let t = truth.registration.translation.vector;
    let rows: Vec<String> = (0..3)
        .map(|i| format!("[{}]", list(&[r[(i, 0)], r[(i, 1)], r[(i, 2)]], 9)))
        .collect();
    write!(
        out,
        "  ],\n  rotations: [0.0, 2.0, 4.0],\n  translations: [-0.05, -0.07, -0.09],\n  \
         rotation_offsets: [{}],\n  translation_offsets: [{}],\n  \
         measurement_frame: (translation: [{}], rotation: [{}]),\n)\n",
        list(&truth.rotation_offsets, 6),
        list(&truth.translation_offsets, 7),
        list(&[t.x, t.y, t.z], 6),
        rows.join(", ")
    )
    .unwrap();
    out
}

#[test]
fn the_committed_fixtures_are_what_the_generator_writes() {
    let truth = common::truth(SEED);
    let mut rows = common::tip_rows(&truth, Model::Torsion, ROWS, SIGMA, SEED);
    rows[GLITCH.0].tip = rows[GLITCH.0]
        .tip
        .map(|p| p + nalgebra::Vector3::x() * GLITCH.1);
    let files = [
        ("ctr-calib-measurements.csv", csv(&rows)),
        ("ctr-calib-truth.ron", truth_ron(&truth)),
    ];
    for (name, text) in files {
        let path = fixtures().join(name);
        if std::env::var_os("MICROKIN_REGENERATE").is_some() {
            std::fs::write(&path, &text).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == text,
            "{name} differs from the generator's output; regenerate"
        );
    }
}
