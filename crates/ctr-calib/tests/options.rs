//! The calibration's options on seeded synthetic data: the torsion model under gravity,
//! the optional unknowns (`poisson_ratio`, `curved_length`) and the progress observer.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::cell::RefCell;

use ctr_calib::{
    CalibError, CalibrationOptions, FreeParameter, MeasurementRow, Model, ModelChoice, Progress,
    RobotState, calibrate, calibrate_observed, validate,
};
use nalgebra::Vector3;

const SIGMA: f64 = 1.5e-4;

/// Gravity along −y of the base frame (m/s²).
fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, -9.81, 0.0)
}

/// RMS 3-D error of `predict` on the tips of `rows`.
fn rms_of(rows: &[MeasurementRow], predict: impl Fn(&MeasurementRow) -> Vector3<f64>) -> f64 {
    let ss: f64 = rows
        .iter()
        .map(|r| (predict(r) - r.tip.unwrap()).norm_squared())
        .sum();
    (ss / rows.len() as f64).sqrt()
}

#[test]
fn gravity_loaded_data_are_calibrated_with_the_loaded_torsion_model() {
    let truth = common::with_density(&common::truth(21), 6450.0);
    let nominal = common::with_density(&common::nominal(), 6450.0);
    // An optical tracker's 20 µm: the sag of the tubes' weight is well above it.
    let sigma = 2e-5;
    let rows = common::loaded_tip_rows(&truth, gravity(), 60, sigma, 31);
    let test = common::loaded_tip_rows(&truth, gravity(), 30, sigma, 32);
    let options = CalibrationOptions {
        model: ModelChoice::Torsion,
        gravity: Some(gravity()),
        folds: 3,
        ..CalibrationOptions::default()
    };
    let cal = calibrate(&nominal, &rows, &options).unwrap();
    assert_eq!(cal.model, Model::Torsion);
    assert_eq!(cal.gravity, Some(gravity()));
    let floor = sigma * 3f64.sqrt();
    let loaded = |c: &RobotState, r: &MeasurementRow| {
        common::true_loaded_tip(c, gravity(), &r.rotations, &r.translations)
    };
    let predicted = rms_of(&test, |r| loaded(&cal.calibrated, r));
    assert!(
        predicted <= 1.25 * floor,
        "held-out RMS {predicted} vs floor {floor}"
    );
    common::assert_within_three_sigma(&truth, &cal, &["tubes", "offsets"]);
    // The same data in free space: the sag the model leaves out spoils the prediction.
    let free_space = CalibrationOptions {
        gravity: None,
        ..options.clone()
    };
    let unloaded = calibrate(&nominal, &rows, &free_space).unwrap();
    let without = rms_of(&test, |r| {
        common::true_tip(
            &unloaded.calibrated,
            Model::Torsion,
            &r.rotations,
            &r.translations,
        )
    });
    assert!(
        without > 1.5 * predicted,
        "free space {without}, loaded {predicted}"
    );
}

#[test]
fn gravity_needs_every_density() {
    let rows = common::tip_rows(&common::truth(22), Model::Bending, 20, SIGMA, 33);
    let options = CalibrationOptions {
        model: ModelChoice::Torsion,
        gravity: Some(gravity()),
        ..CalibrationOptions::default()
    };
    let err = calibrate(&common::nominal(), &rows, &options).unwrap_err();
    assert!(
        matches!(err, CalibError::Load { .. }) && err.is_bad_input(),
        "{err}"
    );
    assert!(err.to_string().contains("density"), "{err}");
}

#[test]
fn validation_under_gravity_needs_every_density_and_leaves_the_bending_model_unloaded() {
    let rows = common::tip_rows(&common::truth(22), Model::Bending, 10, SIGMA, 35);
    let nominal = common::nominal();
    let err = validate(&nominal, &rows, Model::Torsion, false, Some(gravity())).unwrap_err();
    assert!(
        matches!(err, CalibError::Load { .. }) && err.is_bad_input(),
        "{err}"
    );
    // The bending model has no load: the gravity changes nothing there.
    let free = validate(&nominal, &rows, Model::Bending, false, None).unwrap();
    let loaded = validate(&nominal, &rows, Model::Bending, false, Some(gravity())).unwrap();
    assert_eq!(free, loaded);
}

#[test]
fn free_curved_lengths_and_poisson_ratios_are_identified_within_three_sigma() {
    let mut truth = common::truth(23);
    let mut tubes = truth.robot.tubes().to_vec();
    for (t, d) in tubes.iter_mut().zip([2e-3, -1.5e-3, 1e-3]) {
        t.curved_length += d;
    }
    truth.robot = ctr_mechanics::Robot::new(tubes).unwrap();
    let rows = common::tip_rows(&truth, Model::Torsion, 100, SIGMA, 34);
    let options = CalibrationOptions {
        model: ModelChoice::Torsion,
        free: vec![FreeParameter::PoissonRatio, FreeParameter::CurvedLength],
        folds: 2,
        ..CalibrationOptions::default()
    };
    let cal = calibrate(&common::nominal(), &rows, &options).unwrap();
    assert_eq!(cal.parameters.len(), 24);
    // With torsion data each tube's Poisson's ratio (its torsional against its bending
    // stiffness) and curved length are seen: identified, with a σ; what is held is only
    // the common stiffness scale and the common rotation offset.
    for i in 0..3 {
        for field in ["curved_length", "poisson_ratio"] {
            let p = cal.parameter(&format!("tubes[{i}].{field}")).unwrap();
            assert!(p.std.is_some(), "{} held: {:?}", p.name, cal.unidentifiable);
        }
    }
    assert_eq!(cal.unidentifiable.len(), 2, "{:?}", cal.unidentifiable);
    common::assert_within_three_sigma(&truth, &cal, &["curved_length", "poisson_ratio"]);
    let floor = SIGMA * 3f64.sqrt();
    let test = common::tip_rows(&truth, Model::Torsion, 40, SIGMA, 35);
    let predicted = rms_of(&test, |r| {
        common::true_tip(
            &cal.calibrated,
            Model::Torsion,
            &r.rotations,
            &r.translations,
        )
    });
    assert!(
        predicted <= 1.25 * floor,
        "held-out RMS {predicted} vs floor {floor}"
    );
}

#[test]
fn the_observer_sees_every_fit_and_the_evaluations() {
    let rows = common::tip_rows(&common::truth(24), Model::Bending, 40, SIGMA, 36);
    let seen = RefCell::new(Vec::<Progress>::new());
    let options = CalibrationOptions {
        model: ModelChoice::Bending,
        folds: 4,
        ..CalibrationOptions::default()
    };
    let cal = calibrate_observed(&common::nominal(), &rows, &options, &|p| {
        seen.borrow_mut().push(*p)
    })
    .unwrap();
    let seen = seen.into_inner();
    assert!(
        seen.iter()
            .all(|p| p.fits_total == 5 && p.model == Model::Bending)
    );
    assert!(seen.windows(2).all(|w| w[0].fits_done <= w[1].fits_done));
    assert_eq!(seen.last().unwrap().fits_done, 5);
    // The full fit's evaluations are counted before its first fit is done.
    let first_fit = seen.iter().position(|p| p.fits_done == 1).unwrap();
    assert!(seen[first_fit - 1].evaluations >= cal.iterations);
    // Without an observer the result is the same.
    assert_eq!(calibrate(&common::nominal(), &rows, &options).unwrap(), cal);
}
