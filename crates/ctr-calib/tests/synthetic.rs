//! Calibration of seeded synthetic data against the truth that made it: a true robot with
//! precurvatures off by up to 8 %, moduli by up to 10 %, offsets of a few degrees and
//! millimetres, an unknown tracker frame, and 0.15 mm of isotropic tip noise.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use ctr_calib::{
    CalibError, CalibrationOptions, CtrCalibration, MeasurementRow, Model, ModelChoice, calibrate,
};
use nalgebra::Vector3;

const SIGMA: f64 = 1.5e-4;

fn options(model: ModelChoice) -> CalibrationOptions {
    CalibrationOptions {
        model,
        ..CalibrationOptions::default()
    }
}

/// RMS 3-D error of predicting `rows` with the calibrated robot.
fn held_out_rms(cal: &CtrCalibration, rows: &[MeasurementRow]) -> f64 {
    let ss: f64 = rows
        .iter()
        .map(|r| {
            let p = common::true_tip(&cal.calibrated, cal.model, &r.rotations, &r.translations);
            (p - r.tip.unwrap()).norm_squared()
        })
        .sum();
    (ss / rows.len() as f64).sqrt()
}

fn unidentifiable_mentions(cal: &CtrCalibration, names: &[&str]) -> bool {
    cal.unidentifiable
        .iter()
        .any(|d| names.iter().all(|n| d.contains(n)))
}

#[test]
fn torsion_data_are_calibrated_to_the_noise_floor() {
    let truth = common::truth(11);
    let rows = common::tip_rows(&truth, Model::Torsion, 100, SIGMA, 3);
    let cal = calibrate(&common::nominal(), &rows, &options(ModelChoice::Auto)).unwrap();
    assert_eq!(cal.model, Model::Torsion, "{:?}", cal.scores);
    let floor = SIGMA * 3f64.sqrt();
    let test = common::tip_rows(&truth, Model::Torsion, 40, SIGMA, 4);
    let predicted = held_out_rms(&cal, &test);
    assert!(
        predicted <= 1.25 * floor,
        "held-out RMS {predicted} vs floor {floor}"
    );
    assert!(
        cal.rms_before.unwrap() > 5.0 * floor,
        "{:?}",
        cal.rms_before
    );
    common::assert_within_three_sigma(&truth, &cal, &["tubes", "offsets"]);
    // The common scale of the moduli and a common rotation offset against the
    // registration's rotation about the insertion axis: held, without a σ.
    assert!(
        unidentifiable_mentions(
            &cal,
            &[
                "tubes[0].youngs_modulus",
                "tubes[1].youngs_modulus",
                "tubes[2].youngs_modulus"
            ]
        ),
        "{:?}",
        cal.unidentifiable
    );
    assert!(
        unidentifiable_mentions(
            &cal,
            &[
                "rotation_offsets[0]",
                "rotation_offsets[1]",
                "rotation_offsets[2]",
                "measurement_frame.rotation.z"
            ]
        ),
        "{:?}",
        cal.unidentifiable
    );
    let held: Vec<&str> = cal
        .parameters
        .iter()
        .filter(|p| p.is_held())
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(held.len(), cal.unidentifiable.len());
    assert!(cal.outliers.is_empty());
}

#[test]
fn bending_only_data_keep_the_bending_model() {
    let truth = common::truth(12);
    let rows = common::tip_rows(&truth, Model::Bending, 80, SIGMA, 5);
    let cal = calibrate(&common::nominal(), &rows, &options(ModelChoice::Auto)).unwrap();
    assert_eq!(cal.model, Model::Bending, "{:?}", cal.scores);
    let (b, t) = (
        cal.cv_rms(Model::Bending).unwrap(),
        cal.cv_rms(Model::Torsion).unwrap(),
    );
    assert!(b < t, "cv bending {b}, torsion {t}");
    let floor = SIGMA * 3f64.sqrt();
    let test = common::tip_rows(&truth, Model::Bending, 40, SIGMA, 6);
    assert!(held_out_rms(&cal, &test) <= 1.25 * floor);
    common::assert_within_three_sigma(&truth, &cal, &["tubes", "offsets"]);
}

#[test]
fn two_glitch_rows_are_flagged_and_only_they() {
    let truth = common::truth(13);
    let mut rows = common::tip_rows(&truth, Model::Bending, 80, SIGMA, 7);
    for (k, shift) in [
        (9, Vector3::new(3e-3, 0.0, -1e-3)),
        (41, Vector3::new(0.0, -2.5e-3, 2e-3)),
    ] {
        rows[k].tip = rows[k].tip.map(|p| p + shift);
    }
    let robust = CalibrationOptions {
        robust: true,
        ..options(ModelChoice::Bending)
    };
    let cal = calibrate(&common::nominal(), &rows, &robust).unwrap();
    assert_eq!(cal.outliers, vec![9, 41]);
    assert!(
        cal.rms.unwrap() < 1.25 * SIGMA * 3f64.sqrt(),
        "{:?}",
        cal.rms
    );
    common::assert_within_three_sigma(&truth, &cal, &["tubes", "offsets"]);
    // Without the robust mode the glitches stay in and spoil the fit.
    let plain = calibrate(&common::nominal(), &rows, &options(ModelChoice::Bending)).unwrap();
    assert!(plain.outliers.is_empty() && plain.rms.unwrap() > 2.0 * cal.rms.unwrap());
}

#[test]
fn curvatures_alone_recover_precurvatures_and_stiffness_ratios() {
    let truth = common::truth(14);
    let rows = common::curvature_rows(&truth, 12, 0.02, 8);
    assert!(rows.len() >= 24);
    let cal = calibrate(&common::nominal(), &rows, &options(ModelChoice::Bending)).unwrap();
    assert!(cal.rms.is_none() && cal.curvature_rms.is_some());
    for i in 0..3 {
        let p = cal.parameter(&format!("tubes[{i}].curvature")).unwrap();
        assert!(p.std.is_some(), "{} held", p.name);
    }
    common::assert_within_three_sigma(&truth, &cal, &["curvature", "youngs_modulus"]);
    // Only ratios of the moduli are seen: one of them is held.
    let held_moduli = (0..3)
        .filter(|i| {
            cal.parameter(&format!("tubes[{i}].youngs_modulus"))
                .unwrap()
                .is_held()
        })
        .count();
    assert_eq!(held_moduli, 1);
}

#[test]
fn bad_rows_are_refused_with_their_row() {
    let truth = common::truth(15);
    let mut rows = common::tip_rows(&truth, Model::Bending, 30, SIGMA, 9);
    let nominal = common::nominal();
    let mut wrong = rows.clone();
    wrong[4].rotations.pop();
    let err = calibrate(&nominal, &wrong, &options(ModelChoice::Bending)).unwrap_err();
    assert!(
        matches!(err, CalibError::TubeCount { row: 4, .. }) && err.is_bad_input(),
        "{err}"
    );
    let mut nan = rows.clone();
    nan[7].tip = Some(Vector3::new(0.0, f64::NAN, 0.0));
    let err = calibrate(&nominal, &nan, &options(ModelChoice::Bending)).unwrap_err();
    assert!(
        matches!(err, CalibError::InvalidValue { row: 7, .. }) && err.is_bad_input(),
        "{err}"
    );
    rows.truncate(5);
    let err = calibrate(&nominal, &rows, &options(ModelChoice::Bending)).unwrap_err();
    assert!(
        matches!(err, CalibError::TooFewRows { .. }) && err.is_bad_input(),
        "{err}"
    );
}

#[test]
fn a_fit_that_does_not_converge_says_so() {
    let truth = common::truth(16);
    let rows = common::tip_rows(&truth, Model::Bending, 40, SIGMA, 10);
    let starved = CalibrationOptions {
        max_iterations: 1,
        ..options(ModelChoice::Bending)
    };
    let err = calibrate(&common::nominal(), &rows, &starved).unwrap_err();
    assert!(
        matches!(err, CalibError::NotConverged { .. }) && !err.is_bad_input(),
        "{err}"
    );
}
