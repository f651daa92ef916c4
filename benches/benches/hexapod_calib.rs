//! Benchmarks of hexapod calibration: 40 poses × 6 legs end to end (issue 6 target
//! ≤ 2 ms), plain and robust, and the pose-set design.
#![allow(missing_docs, clippy::expect_used)]

#[macro_use]
mod common;

use criterion::Criterion;
use criterion::measurement::Measurement as Clock;
use hexapod_calib::{CalibrationOptions, LegModel, Measurement, calibrate, design_poses};
use hexapod_model::{Geometry, ScrewTwist, SymmetricLayout};
use microkin_benches::SplitMix64;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use std::hint::black_box;

/// The nominal BORA-class geometry (mm): base radius 80, platform radius 50, home at 144.
fn geometry() -> Geometry {
    SymmetricLayout::bora_nominal()
        .build()
        .expect("valid layout")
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

/// `count` poses measured on the nominal geometry with 0.3 mm errors, 1 µm reading noise
/// and, with `lead`, a strut twist on tangential axes.
fn measurements(count: usize, lead: Option<f64>) -> (Vec<Measurement>, Geometry) {
    let mut rng = SplitMix64::new(6);
    let nominal = geometry();
    let legs = nominal.legs().map(|mut l| {
        l.offset += rng.uniform(-0.3, 0.3);
        l.base_joint.x += rng.uniform(-0.3, 0.3);
        l.platform_joint.y += rng.uniform(-0.3, 0.3);
        l.twist = lead.map(|p| ScrewTwist::tangential(p, &l.base_joint, &l.platform_joint));
        l
    });
    let truth = nominal.with_leg_models(&legs).expect("valid truth");
    let m = (0..count)
        .map(|_| {
            let pose = random_pose(&mut rng);
            let exact = truth.readings(&pose);
            let readings = std::array::from_fn(|i| exact[i] + rng.uniform(-1e-3, 1e-3));
            Measurement::new(pose, readings)
        })
        .collect();
    (m, nominal)
}

fn calibration<M: Clock + 'static>(c: &mut Criterion<M>) {
    let (m, nominal) = measurements(40, None);
    let classical = CalibrationOptions::default().model(LegModel::Classical);
    c.bench_function("hexapod_calib/calibrate_40_poses", |b| {
        b.iter(|| calibrate(black_box(&m), &nominal, &classical).expect("calibrates"))
    });
    c.bench_function("hexapod_calib/calibrate_40_poses_robust", |b| {
        b.iter(|| calibrate(black_box(&m), &nominal, &classical.robust(true)).expect("calibrates"))
    });
    let (twisted, _) = measurements(40, Some(1.0));
    let twist = CalibrationOptions::default().model(LegModel::Twist);
    c.bench_function("hexapod_calib/calibrate_40_poses_twist", |b| {
        b.iter(|| calibrate(black_box(&twisted), &nominal, &twist).expect("calibrates"))
    });
    let auto = CalibrationOptions::default().robust(true);
    c.bench_function("hexapod_calib/calibrate_40_poses_auto_robust", |b| {
        b.iter(|| calibrate(black_box(&twisted), &nominal, &auto).expect("calibrates"))
    });
    let mut rng = SplitMix64::new(9);
    let candidates: Vec<Isometry3<f64>> = (0..500).map(|_| random_pose(&mut rng)).collect();
    c.bench_function("hexapod_calib/design_40_of_500", |b| {
        b.iter(|| design_poses(&nominal, black_box(&candidates), 40, 1).expect("designs"))
    });
}

bench_main!(calibration);
