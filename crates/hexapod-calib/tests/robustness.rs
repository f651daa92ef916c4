//! Gross errors, foreign measurement frames and unidentifiable pose sets (issue 6).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{measure, pose, random_poses, symmetric_geometry, true_geometry};
use hexapod_calib::{CalibError, CalibrationOptions, calibrate};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

const SEED: u64 = 77;

#[test]
fn three_gross_errors_in_different_legs_are_flagged_and_nothing_else() {
    let truth = true_geometry(SEED);
    let mut m = measure(
        &truth,
        &random_poses(60, SEED + 1),
        2e-3,
        20e-6,
        0.5e-3,
        SEED + 2,
    );
    // (leg, pose index, error in mm): a glitch, a slip and a digit typed wrong.
    let injected = [(0, 4, 0.05), (2, 19, -0.03), (5, 40, 1.0)];
    for &(leg, k, e) in &injected {
        m[k].readings[leg] += e;
    }
    let nominal = symmetric_geometry(80.0, 50.0);
    let cal = calibrate(&m, &nominal, &CalibrationOptions::default().robust(true)).unwrap();
    for (i, leg) in cal.legs.iter().enumerate() {
        let expected: Vec<usize> = injected
            .iter()
            .filter(|(l, _, _)| *l == i)
            .map(|(_, k, _)| k + 1)
            .collect();
        assert_eq!(leg.outlier_poses(), expected, "leg {}", i + 1);
        assert!(leg.rms_after < 4e-3, "leg {}: {}", i + 1, leg.rms_after);
    }
    // Without robustness the 1 mm error drags leg 6 off the noise floor.
    let plain = calibrate(&m, &nominal, &CalibrationOptions::default()).unwrap();
    assert!(plain.legs[5].rms_after > 0.05);
}

#[test]
fn robust_mode_flags_nothing_on_clean_data() {
    for seed in 0..5 {
        let truth = true_geometry(seed);
        let m = measure(
            &truth,
            &random_poses(40, seed + 100),
            2e-3,
            20e-6,
            0.5e-3,
            seed + 200,
        );
        let cal = calibrate(
            &m,
            &symmetric_geometry(80.0, 50.0),
            &CalibrationOptions::default().robust(true),
        )
        .unwrap();
        let flagged: usize = cal.legs.iter().map(|l| l.outliers.len()).sum();
        assert!(
            flagged <= 1,
            "seed {seed}: {flagged} clean readings flagged"
        );
    }
}

#[test]
fn rejection_is_capped_so_the_leg_stays_identifiable() {
    let truth = true_geometry(SEED + 5);
    let mut m = measure(
        &truth,
        &random_poses(20, SEED + 6),
        2e-3,
        20e-6,
        0.5e-3,
        SEED + 7,
    );
    // Half of leg 2's readings wrecked: at most N − 14 = 6 may go.
    for (k, mk) in m.iter_mut().enumerate().filter(|(k, _)| k % 2 == 0) {
        mk.readings[1] += 0.5 + k as f64 * 0.1;
    }
    let cal = calibrate(
        &m,
        &symmetric_geometry(80.0, 50.0),
        &CalibrationOptions::default().robust(true),
    )
    .unwrap();
    assert!(
        cal.legs[1].outliers.len() <= 4,
        "{:?}",
        cal.legs[1].outliers
    ); // 20 % of 20
    assert!(cal.legs[1].identifiability.is_identifiable());
}

#[test]
fn poses_in_a_camera_frame_converge_as_from_a_perfect_start() {
    let truth = true_geometry(SEED + 10);
    let poses = random_poses(40, SEED + 11);
    // Camera frame: rotated 120° about an oblique axis, 300 mm away.
    let camera = Isometry3::from_parts(
        Translation3::from(Vector3::new(0.6, -0.5, 0.62).normalize() * 300.0),
        UnitQuaternion::from_axis_angle(
            &nalgebra::Unit::new_normalize(Vector3::new(1.0, 1.0, 0.3)),
            120f64.to_radians(),
        ),
    );
    let mut cam_m = measure(&truth, &poses, 2e-3, 20e-6, 0.5e-3, SEED + 12);
    for o in &mut cam_m {
        o.pose = camera * o.pose;
    }
    // Perfect start: the truth expressed in the camera frame (A_i ↦ C·A_i).
    let perfect = truth
        .with_leg_models(&truth.legs().map(|mut l| {
            l.base_joint = (camera * nalgebra::Point3::from(l.base_joint)).coords;
            l
        }))
        .unwrap();
    let options = CalibrationOptions::default();
    let from_nominal = calibrate(&cam_m, &symmetric_geometry(80.0, 50.0), &options).unwrap();
    let from_perfect = calibrate(&cam_m, &perfect, &options).unwrap();
    for (a, b) in from_nominal.legs.iter().zip(&from_perfect.legs) {
        assert!(
            (a.rms_after - b.rms_after).abs() <= 1e-9 * b.rms_after,
            "{} vs {}",
            a.rms_after,
            b.rms_after
        );
        // The identified base joints live in the camera frame.
        assert!((a.leg.base_joint - b.leg.base_joint).norm() < 1e-6);
        assert!(
            a.rms_before > 10.0,
            "nominal is far off in the camera frame"
        );
    }
}

fn unidentifiable(err: CalibError) -> (Vec<String>, String) {
    match err {
        CalibError::Unidentifiable {
            directions, advice, ..
        } => (directions, advice),
        other => panic!("expected Unidentifiable, got {other}"),
    }
}

#[test]
fn translations_only_leave_three_directions_unobservable() {
    let truth = true_geometry(SEED + 20);
    let poses: Vec<Isometry3<f64>> = random_poses(30, SEED + 21)
        .iter()
        .map(|p| Isometry3::from_parts(p.translation, UnitQuaternion::identity()))
        .collect();
    let m = measure(&truth, &poses, 0.0, 0.0, 1e-4, SEED + 22);
    let err = calibrate(&m, &truth, &CalibrationOptions::default()).unwrap_err();
    let text = err.to_string();
    let (directions, advice) = unidentifiable(err);
    assert_eq!(directions.len(), 3, "{text}");
    assert!(advice.contains("only by translations"), "{text}");
    assert!(text.starts_with("leg 1:") && text.contains("two"), "{text}");
    // Each direction moves the two joints together (A + δ, B + δ) and not the offset.
    for d in &directions {
        assert!(
            d.contains("base_joint") && d.contains("platform_joint"),
            "{d}"
        );
        println!("{d}");
        assert!(!d.contains("offset"), "{d}");
    }
}

#[test]
fn rotations_about_one_axis_leave_the_joints_shift_along_it_free() {
    let truth = true_geometry(SEED + 30);
    let mut rng = common::Rng::new(SEED + 31);
    let poses: Vec<Isometry3<f64>> = (0..30)
        .map(|_| {
            pose(
                [
                    rng.uniform(-10.0, 10.0),
                    rng.uniform(-10.0, 10.0),
                    144.0 + rng.uniform(-5.0, 5.0),
                ],
                [0.0, 0.0, rng.uniform(-12.0, 12.0)],
            )
        })
        .collect();
    let m = measure(&truth, &poses, 0.0, 0.0, 1e-4, SEED + 32);
    let err = calibrate(&m, &truth, &CalibrationOptions::default()).unwrap_err();
    let text = err.to_string();
    let (directions, advice) = unidentifiable(err);
    assert_eq!(directions.len(), 1, "{text}");
    assert!(
        directions[0].contains("base_joint.z") && directions[0].contains("platform_joint.z"),
        "{text}"
    );
    assert!(
        !directions[0].contains(".x") && !directions[0].contains(".y"),
        "{text}"
    );
    assert!(
        advice.contains("about one axis") && advice.contains("1.000)"),
        "{text}"
    );
    println!("{text}");
}

#[test]
fn fewer_than_seven_poses_is_an_error() {
    let truth = true_geometry(SEED + 40);
    let m = measure(&truth, &random_poses(6, SEED + 41), 0.0, 0.0, 0.0, 0);
    let err = calibrate(&m, &truth, &CalibrationOptions::default()).unwrap_err();
    assert!(
        matches!(
            err,
            CalibError::TooFewPoses {
                poses: 6,
                required: 7,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("add at least 1"), "{err}");
}
