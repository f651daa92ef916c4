//! The calibration fixtures in `fixtures/` are generated here, deterministically (seed
//! 2026): `hexapod-calib-nominal.ron` is the symmetric BORA-like nominal geometry,
//! `hexapod-calib-truth.ron` the "manufactured" one, and `hexapod-calib-measurements.csv`
//! 40 poses measured on the truth with 2 µm / 20 µrad pose noise and 0.5 µm leg noise, one
//! reading (pose 7, leg 4) mistyped by +0.1 mm. `MICROKIN_REGENERATE=1 cargo test -p
//! hexapod-calib --test fixture` rewrites them; otherwise the test checks that the committed
//! files are what this code produces and that the robust calibration finds the error.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{Rng, params, pose, symmetric_geometry, true_geometry};
use hexapod_calib::{CalibrationOptions, Measurement, calibrate};
use hexapod_model::{Geometry, Leg};
use std::fmt::Write;
use std::path::PathBuf;

const SEED: u64 = 2026;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn geometry_ron(geometry: &Geometry, comment: &str) -> String {
    let legs = geometry.legs();
    let point = |p: nalgebra::Vector3<f64>| format!("({:.4}, {:.4}, {:.4})", p.x, p.y, p.z);
    let join = |f: &dyn Fn(&Leg) -> String| legs.iter().map(f).collect::<Vec<_>>().join(",\n    ");
    format!(
        "// {comment}\n(\n  base_joints: [\n    {}\n  ],\n  platform_joints: [\n    {}\n  ],\n  \
         leg_offsets: [{}],\n  stroke: (min: 100.0, max: 130.0),\n  \
         home: (tx: 0, ty: 0, tz: 144, rx: 0, ry: 0, rz: 0),\n)\n",
        join(&|l| point(l.base_joint)),
        join(&|l| point(l.platform_joint)),
        legs.iter()
            .map(|l| format!("{:.4}", l.offset))
            .collect::<Vec<_>>()
            .join(", "),
    )
}

/// The rounded geometry a RON file with 4 decimals describes.
fn rounded(geometry: &Geometry) -> Geometry {
    let r = |v: f64| (v * 1e4).round() / 1e4;
    let legs = geometry
        .legs()
        .map(|l| Leg::new(r(l.offset), l.base_joint.map(r), l.platform_joint.map(r)));
    geometry.with_leg_models(&legs).unwrap()
}

/// Rows `(pose angles in degrees, readings)` and the CSV text.
fn measurements(truth: &Geometry) -> (Vec<Measurement>, String) {
    let mut rng = Rng::new(SEED);
    let mut csv = String::from("pose,tx,ty,tz,rx,ry,rz,q1,q2,q3,q4,q5,q6\n");
    let mut out = Vec::new();
    let noise_deg = 20e-6_f64.to_degrees();
    for k in 0..40 {
        let t = [
            rng.uniform(-15.0, 15.0),
            rng.uniform(-15.0, 15.0),
            144.0 + rng.uniform(-8.0, 8.0),
        ];
        let r = [
            rng.uniform(-8.0, 8.0),
            rng.uniform(-8.0, 8.0),
            rng.uniform(-12.0, 12.0),
        ];
        let actual = pose(t, r);
        let exact = truth.readings(&actual);
        let mut q: [f64; 6] = std::array::from_fn(|i| exact[i] + 0.5e-3 * rng.normal());
        if k == 6 {
            q[3] += 0.1;
        }
        let tm = t.map(|v| v + 2e-3 * rng.normal());
        let rm = r.map(|v| v + noise_deg * rng.normal());
        let fields: Vec<String> = tm
            .iter()
            .map(|v| format!("{v:.6}"))
            .chain(rm.iter().map(|v| format!("{v:.7}")))
            .chain(q.iter().map(|v| format!("{v:.6}")))
            .collect();
        writeln!(csv, "{},{}", k + 1, fields.join(",")).unwrap();
        let parsed: Vec<f64> = fields.iter().map(|f| f.parse().unwrap()).collect();
        out.push(Measurement::new(
            pose(
                [parsed[0], parsed[1], parsed[2]],
                [parsed[3], parsed[4], parsed[5]],
            ),
            std::array::from_fn(|i| parsed[6 + i]),
        ));
    }
    (out, csv)
}

#[test]
fn calibration_fixtures_are_reproducible_and_calibrate() {
    let nominal = rounded(&symmetric_geometry(80.0, 50.0));
    let truth = rounded(&true_geometry(SEED));
    let (m, csv) = measurements(&truth);
    let files = [
        (
            "hexapod-calib-nominal.ron",
            geometry_ron(
                &nominal,
                "BORA-like symmetric nominal geometry (mm): base radius 80, platform radius 50",
            ),
        ),
        (
            "hexapod-calib-truth.ron",
            geometry_ron(
                &truth,
                "the geometry hexapod-calib-measurements.csv was simulated on",
            ),
        ),
        ("hexapod-calib-measurements.csv", csv),
    ];
    for (name, text) in &files {
        let path = fixtures().join(name);
        if std::env::var_os("MICROKIN_REGENERATE").is_some() {
            std::fs::write(&path, text).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap();
        assert!(
            committed == *text,
            "{name} differs from its generator: rerun with MICROKIN_REGENERATE=1"
        );
    }
    let cal = calibrate(&m, &nominal, &CalibrationOptions::default().robust(true)).unwrap();
    for (i, leg) in cal.legs.iter().enumerate() {
        let expected: Vec<usize> = if i == 3 { vec![7] } else { vec![] };
        assert_eq!(leg.outlier_poses(), expected, "leg {}", i + 1);
        assert!(leg.rms_after < 4e-3);
        for ((g, w), s) in params(&leg.leg)
            .iter()
            .zip(params(&truth.leg(i)))
            .zip(leg.parameter_std())
        {
            assert!(
                (g - w).abs() < 4.0 * s + 1e-4,
                "leg {}: {g} vs {w} (σ {s})",
                i + 1
            );
        }
    }
}
