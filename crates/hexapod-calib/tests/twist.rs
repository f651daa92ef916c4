//! The twist model on synthetic data (issue 13) and the robust refit's checks (issue 20).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{measure, params, random_poses, symmetric_geometry, true_geometry, with_twist};
use hexapod_calib::{CalibError, CalibrationOptions, LegModel, calibrate};

const SEED: u64 = 4242;

#[test]
fn known_leads_and_axes_are_recovered_within_four_sigma() {
    // Lead 1 mm, axes 25° and −35° away from the tangential start.
    let truth = with_twist(&true_geometry(SEED), 1.0, 25.0, -35.0);
    let m = measure(
        &truth,
        &random_poses(60, SEED + 1),
        0.0,
        0.0,
        0.5e-3,
        SEED + 2,
    );
    let options = CalibrationOptions::default().model(LegModel::Twist);
    let cal = calibrate(&m, &symmetric_geometry(80.0, 50.0), &options).unwrap();
    for (i, leg) in cal.legs.iter().enumerate() {
        assert_eq!(leg.model, LegModel::Twist);
        let t = leg.twist.unwrap();
        assert!(t.axes_identified, "leg {}", i + 1);
        let want = truth.leg(i);
        let (lead, lead_std) = leg.lead().unwrap();
        let z = (lead - 1.0) / lead_std;
        assert!(z.abs() <= 4.0, "leg {}: lead {lead} ± {lead_std}", i + 1);
        for ((g, w), s) in params(&leg.leg)
            .iter()
            .zip(params(&want))
            .zip(leg.parameter_std())
        {
            assert!(
                (g - w).abs() <= 4.0 * s,
                "leg {}: {g} vs {w} (σ {s})",
                i + 1
            );
        }
        // Axis angles: the identified axes against the true ones.
        let std = t.axis_angle_std.unwrap();
        let got = leg.leg.twist.unwrap();
        let truth_twist = want.twist.unwrap();
        let angle = |a: nalgebra::Vector3<f64>, b: nalgebra::Vector3<f64>| a.angle(&b);
        assert!(angle(got.base_axis, truth_twist.base_axis) <= 4.0 * std[0] + 1e-9);
        assert!(angle(got.platform_axis, truth_twist.platform_axis) <= 4.0 * std[1] + 1e-9);
        assert!(leg.rms_after < 0.7e-3, "{}", leg.rms_after);
        assert!(leg.cv_rms.twist.unwrap() < 1e-3);
    }
    // auto keeps the twist model on every leg.
    let auto = calibrate(
        &m,
        &symmetric_geometry(80.0, 50.0),
        &CalibrationOptions::default(),
    )
    .unwrap();
    assert!(auto.legs.iter().all(|l| l.model == LegModel::Twist));
}

#[test]
fn classical_data_give_a_zero_lead_and_auto_keeps_the_classical_model() {
    let truth = true_geometry(SEED + 3);
    let m = measure(
        &truth,
        &random_poses(50, SEED + 4),
        2e-3,
        20e-6,
        0.5e-3,
        SEED + 5,
    );
    let cal = calibrate(
        &m,
        &symmetric_geometry(80.0, 50.0),
        &CalibrationOptions::default(),
    )
    .unwrap();
    for (i, leg) in cal.legs.iter().enumerate() {
        let t = leg.twist.unwrap();
        let lead = t.leg.twist.unwrap().lead;
        assert!(
            lead.abs() <= 3.0 * t.lead_std,
            "leg {}: lead {lead} ± {}",
            i + 1,
            t.lead_std
        );
        assert_eq!(leg.model, LegModel::Classical, "leg {}", i + 1);
        assert!(leg.lead().is_none());
        assert!(leg.note.is_some());
        assert!(leg.cv_rms.classical.is_some() && leg.cv_rms.twist.is_some());
    }
}

#[test]
fn a_typo_is_flagged_and_the_refit_without_it_is_right() {
    // Issue 20: 1122.10 typed for 112.210 was flagged, yet leg 1 came back with offset 1484.
    let truth = true_geometry(SEED + 6);
    let mut m = measure(
        &truth,
        &random_poses(40, SEED + 7),
        2e-3,
        20e-6,
        0.5e-3,
        SEED + 8,
    );
    m[9].readings[0] *= 10.0;
    let options = CalibrationOptions::default().robust(true);
    let cal = calibrate(&m, &symmetric_geometry(80.0, 50.0), &options).unwrap();
    assert_eq!(cal.legs[0].outlier_poses(), vec![10]);
    let clean: Vec<_> = m
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != 9)
        .map(|(_, x)| *x)
        .collect();
    let refit = calibrate(
        &clean,
        &symmetric_geometry(80.0, 50.0),
        &CalibrationOptions::default(),
    )
    .unwrap();
    let (a, b) = (params(&cal.legs[0].leg), params(&refit.legs[0].leg));
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() < 1e-6, "{a:?} vs {b:?}");
    }
    let sigma = cal.legs[0].parameter_std()[0];
    assert!((cal.legs[0].leg.offset - truth.leg(0).offset).abs() < 4.0 * sigma);
}

#[test]
fn a_reading_of_1e308_is_bad_input() {
    let truth = true_geometry(SEED + 9);
    let mut m = measure(&truth, &random_poses(30, SEED + 10), 0.0, 0.0, 0.0, 0);
    m[4].readings[2] = 1e308;
    let err = calibrate(
        &m,
        &symmetric_geometry(80.0, 50.0),
        &CalibrationOptions::default(),
    )
    .unwrap_err();
    assert!(err.is_bad_input());
    let msg = err.to_string();
    assert!(
        msg.contains("pose 5") && msg.contains("q3") && msg.contains("1e308"),
        "{msg}"
    );
}

#[test]
fn one_gross_outlier_is_not_called_unobservable() {
    let truth = true_geometry(SEED + 11);
    let mut m = measure(
        &truth,
        &random_poses(30, SEED + 12),
        0.0,
        0.0,
        0.5e-3,
        SEED + 13,
    );
    m[3].readings[1] += 5000.0;
    match calibrate(
        &m,
        &symmetric_geometry(80.0, 50.0),
        &CalibrationOptions::default(),
    ) {
        Ok(cal) => assert!(cal.legs[1].rms_after > 1.0, "the error shows in the fit"),
        Err(err) => {
            let msg = err.to_string();
            assert!(!msg.contains("unobservable"), "{msg}");
            assert!(
                matches!(err, CalibError::Implausible { leg: 1, .. }),
                "{msg}"
            );
            assert!(msg.contains("pose 4") && msg.contains("--robust"), "{msg}");
        }
    }
}

/// The symmetric geometry with a screw of lead `lead` on joint axes that make the strut
/// never spin under rotations about the home position c₀: each base axis points from
/// its joint at c₀ and each platform axis is radial (along B). Then
/// u ∝ (c₀ − A) + R·B = |c₀ − A|·a + |B|·R·c lies in the plane of a and R·c at every
/// rotation about c₀, so n̂_b ⟂ n̂_p and the spin is 0: the lead's column vanishes.
fn spin_free(lead: f64) -> hexapod_model::Geometry {
    let g = symmetric_geometry(80.0, 50.0);
    let centre = g.home().translation();
    let twist = std::array::from_fn(|i| hexapod_model::ScrewTwist {
        lead,
        base_axis: (centre - g.base_joints()[i]).normalize(),
        platform_axis: g.platform_joints()[i].normalize(),
    });
    g.with_twist(Some(twist)).unwrap()
}

#[test]
fn poses_that_never_spin_the_struts_cannot_identify_the_lead() {
    // Pure rotations about the home position (about x, y and z together, up to 8°, 8°,
    // 12°): rich enough for the 7 classical parameters of every leg (rotations about
    // several axes through one centre), but the struts never spin on these joint axes, so
    // a true lead of 1 mm leaves no trace in the readings.
    let truth = spin_free(1.0);
    let home = truth.home().translation();
    let mut rng = common::Rng::new(SEED);
    let poses: Vec<_> = (0..40)
        .map(|_| {
            common::pose(
                [home.x, home.y, home.z],
                [
                    rng.uniform(-8.0, 8.0),
                    rng.uniform(-8.0, 8.0),
                    rng.uniform(-12.0, 12.0),
                ],
            )
        })
        .collect();
    for (k, p) in poses.iter().enumerate() {
        for i in 0..6 {
            let spin = truth
                .leg(i)
                .state(
                    &p.rotation.to_rotation_matrix().into_inner(),
                    &p.translation.vector,
                )
                .spin;
            assert!(spin.abs() < 1e-12, "pose {k} leg {i}: spin {spin}");
        }
    }
    let m = measure(&truth, &poses, 0.0, 0.0, 0.5e-3, SEED + 3);
    let mut options = CalibrationOptions::default().model(LegModel::Twist);
    options.identify_axes = false;
    let cal = calibrate(&m, &spin_free(0.0), &options).unwrap();
    for (i, leg) in cal.legs.iter().enumerate() {
        assert_eq!(leg.model, LegModel::Classical, "leg {}", i + 1);
        assert!(leg.lead().is_none());
        let note = leg.note.as_deref().unwrap_or_default();
        assert!(
            note.contains("cannot identify the screw lead"),
            "leg {}: {note}",
            i + 1
        );
        // The classical model explains the readings to their noise.
        assert!(leg.rms_after < 0.8e-3, "leg {}: {}", i + 1, leg.rms_after);
    }
    // With the axes free as well, `auto` keeps the classical model on every leg.
    let auto = calibrate(&m, &spin_free(0.0), &CalibrationOptions::default()).unwrap();
    for leg in &auto.legs {
        assert_eq!(leg.model, LegModel::Classical, "{:?}", leg.note);
    }
}
