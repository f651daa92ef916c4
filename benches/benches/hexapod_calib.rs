//! Benchmarks of hexapod calibration: 40 poses × 6 legs end to end (issue 6 target
//! ≤ 2 ms), plain and robust, and the pose-set design.
#![allow(missing_docs, clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use hexapod_calib::{CalibrationOptions, LegParameters, Measurement, calibrate, design_poses};
use microkin_benches::SplitMix64;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use std::hint::black_box;

/// Symmetric BORA-like geometry (mm): base radius 80, platform radius 50, home at 144.
fn geometry() -> [LegParameters; 6] {
    std::array::from_fn(|i| {
        let k = (i / 2) as f64;
        let side = if i % 2 == 0 { -1.0 } else { 1.0 };
        let ab = (120.0 * k + side * 10.0_f64).to_radians();
        let ap = (120.0 * k + side * 50.0_f64).to_radians();
        LegParameters::new(
            30.0,
            Point3::new(80.0 * ab.cos(), 80.0 * ab.sin(), 0.0),
            Point3::new(50.0 * ap.cos(), 50.0 * ap.sin(), 0.0),
        )
    })
}

fn random_pose(rng: &mut SplitMix64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(
            rng.uniform(-15.0, 15.0),
            rng.uniform(-15.0, 15.0),
            144.0 + rng.uniform(-8.0, 8.0),
        ),
        UnitQuaternion::from_euler_angles(
            rng.uniform(-8.0, 8.0).to_radians(),
            rng.uniform(-8.0, 8.0).to_radians(),
            rng.uniform(-12.0, 12.0).to_radians(),
        ),
    )
}

fn measurements(count: usize) -> (Vec<Measurement>, [LegParameters; 6]) {
    let mut rng = SplitMix64::new(6);
    let nominal = geometry();
    let truth = nominal.map(|mut l| {
        l.offset += rng.uniform(-0.3, 0.3);
        l.base_joint.x += rng.uniform(-0.3, 0.3);
        l.platform_joint.y += rng.uniform(-0.3, 0.3);
        l
    });
    let m = (0..count)
        .map(|_| {
            let pose = random_pose(&mut rng);
            let readings = std::array::from_fn(|i| {
                truth[i].length(&pose) - truth[i].offset + rng.uniform(-1e-3, 1e-3)
            });
            Measurement::new(pose, readings)
        })
        .collect();
    (m, nominal)
}

fn calibration(c: &mut Criterion) {
    let (m, nominal) = measurements(40);
    c.bench_function("hexapod_calib/calibrate_40_poses", |b| {
        b.iter(|| {
            calibrate(black_box(&m), &nominal, &CalibrationOptions::default()).expect("calibrates")
        })
    });
    c.bench_function("hexapod_calib/calibrate_40_poses_robust", |b| {
        b.iter(|| {
            calibrate(
                black_box(&m),
                &nominal,
                &CalibrationOptions::default().robust(true),
            )
            .expect("calibrates")
        })
    });
    let mut rng = SplitMix64::new(9);
    let candidates: Vec<Isometry3<f64>> = (0..500).map(|_| random_pose(&mut rng)).collect();
    c.bench_function("hexapod_calib/design_40_of_500", |b| {
        b.iter(|| design_poses(&nominal, black_box(&candidates), 40, 1).expect("designs"))
    });
}

criterion_group!(benches, calibration);
criterion_main!(benches);
