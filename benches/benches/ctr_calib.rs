//! Benchmarks of tube-set calibration: the 120 tracked tips of
//! `fixtures/ctr-calib-measurements.csv` on the three-tube robot of
//! `fixtures/ctr-three-tube.ron` (target ≤ 10 s with the torsion model), calibrated with
//! each model on its own (fit, identifiability, 5-fold cross-validation); and the first 30
//! of them with the torsion model under gravity (`fixtures/ctr-loaded.ron`, every column
//! differenced).
#![allow(missing_docs, clippy::expect_used)]

#[macro_use]
mod common;

use std::path::PathBuf;

use criterion::Criterion;
use criterion::measurement::Measurement as Clock;
use ctr_calib::{CalibrationOptions, ModelChoice};
use microkin_app::Files;
use microkin_app::ctr::RobotInput;
use microkin_app::ctr::calibrate::{MEASUREMENTS, calibrate_table, load_measurements, robot_state};
use microkin_app::load::CsvTable;
use nalgebra::Vector3;
use std::hint::black_box;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../fixtures")
        .join(name)
}

fn calibration<M: Clock + 'static>(c: &mut Criterion<M>) {
    let input =
        RobotInput::read(&Files::new(), &fixture("ctr-three-tube.ron")).expect("robot fixture");
    let table = CsvTable::read(
        &Files::new(),
        &fixture("ctr-calib-measurements.csv"),
        MEASUREMENTS,
    )
    .expect("fixture");
    let mut group = c.benchmark_group("ctr_calib");
    group.sample_size(10);
    for (name, model) in [
        ("bending", ModelChoice::Bending),
        ("torsion", ModelChoice::Torsion),
    ] {
        let options = CalibrationOptions {
            model,
            ..CalibrationOptions::default()
        };
        group.bench_function(format!("calibrate_120_rows_{name}"), |b| {
            b.iter(|| {
                calibrate_table(black_box(&input), &table, &options, &|_| {}).expect("calibrates")
            })
        });
    }
    let loaded =
        RobotInput::read(&Files::new(), &fixture("ctr-loaded.ron")).expect("loaded fixture");
    let mut rows = load_measurements(
        &Files::new(),
        &fixture("ctr-calib-measurements.csv"),
        loaded.robot.len(),
    )
    .expect("fixture");
    rows.truncate(30);
    let start = robot_state(&loaded);
    let options = CalibrationOptions {
        model: ModelChoice::Torsion,
        gravity: Some(Vector3::new(0.0, -9.81, 0.0)),
        ..CalibrationOptions::default()
    };
    group.bench_function("calibrate_30_rows_torsion_gravity", |b| {
        b.iter(|| ctr_calib::calibrate(black_box(&start), &rows, &options).expect("calibrates"))
    });
    group.finish();
}

bench_main!(calibration);
