//! Synthetic recovery of injected parameters (issue 6 acceptance).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{measure, params, random_poses, symmetric_geometry, true_geometry};
use hexapod_calib::{
    CalibrationOptions, PARAMETER_NAMES, ResidualKind, Start, calibrate, validate,
};

const SEED: u64 = 20_261_212;

#[test]
fn noisy_recovery_is_within_four_sigma_for_all_42_parameters() {
    let truth = true_geometry(SEED);
    let poses = random_poses(60, SEED + 1);
    // 2 µm / 20 µrad pose noise, 0.5 µm leg noise.
    let m = measure(&truth, &poses, 2e-3, 20e-6, 0.5e-3, SEED + 2);
    let cal = calibrate(
        &m,
        &symmetric_geometry(80.0, 50.0),
        &CalibrationOptions::default(),
    )
    .unwrap();
    let mut worst: f64 = 0.0;
    let mut sum_z2 = 0.0;
    for (i, leg) in cal.legs.iter().enumerate() {
        let got = params(&leg.leg);
        let want = params(&truth.leg(i));
        let std = leg.parameter_std();
        for j in 0..7 {
            let z = (got[j] - want[j]) / std[j];
            worst = worst.max(z.abs());
            sum_z2 += z * z;
            assert!(
                z.abs() <= 4.0,
                "leg {} {}: error {:.2e} is {z:.2}σ (σ = {:.2e})",
                i + 1,
                PARAMETER_NAMES[j],
                got[j] - want[j],
                std[j]
            );
            assert!(std[j] > 0.0 && std[j] < 0.5, "σ = {}", std[j]);
        }
        println!(
            "leg {}: rms {:.2e} mm, cond {:.0}, σ = {}",
            i + 1,
            leg.rms_after,
            leg.identifiability.condition_number,
            std.iter()
                .map(|s| format!("{s:.1e}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        // The residual is at the noise floor (≈ 2.3 µm combined), not at the 0.3 mm errors.
        assert!(
            leg.rms_after < 4e-3 && leg.rms_before > 2e-2,
            "{} {}",
            leg.rms_after,
            leg.rms_before
        );
        assert!(leg.outliers.is_empty());
    }
    let mean_z2 = sum_z2 / 42.0;
    println!(
        "seed {SEED}: worst |error|/σ over 42 parameters = {worst:.2}, mean z² = {mean_z2:.2}"
    );
    // The reported σ is neither far too small nor far too large: E[z²] = 1.
    assert!((0.3..2.5).contains(&mean_z2), "mean z² = {mean_z2}");
}

#[test]
fn noise_free_recovery_is_exact() {
    let truth = true_geometry(SEED);
    let m = measure(&truth, &random_poses(40, SEED + 3), 0.0, 0.0, 0.0, 0);
    for kind in [ResidualKind::Explicit, ResidualKind::Implicit] {
        let options = CalibrationOptions::default().residual(kind);
        let cal = calibrate(&m, &symmetric_geometry(80.0, 50.0), &options).unwrap();
        for (i, leg) in cal.legs.iter().enumerate() {
            for (g, w) in params(&leg.leg).iter().zip(params(&truth.leg(i))) {
                assert!((g - w).abs() < 1e-9, "{kind:?} leg {}: {g} vs {w}", i + 1);
            }
        }
        assert!(cal.rms_after < 1e-10);
    }
}

#[test]
fn linear_start_alone_is_exact_on_noise_free_data() {
    let truth = true_geometry(SEED + 10);
    // N = 17, the minimum, and a larger set.
    for n in [17, 30] {
        let m = measure(&truth, &random_poses(n, SEED + 11), 0.0, 0.0, 0.0, 0);
        // Zero iterations: the retained solution is a start, unrefined.
        let options = CalibrationOptions::default().max_iterations(0);
        let cal = calibrate(&m, &symmetric_geometry(80.0, 50.0), &options).unwrap();
        let mut worst: f64 = 0.0;
        for (i, leg) in cal.legs.iter().enumerate() {
            for (g, w) in params(&leg.leg).iter().zip(params(&truth.leg(i))) {
                worst = worst.max((g - w).abs());
            }
            assert_eq!(leg.start, Start::Linear);
            assert!(leg.linear_consistency.unwrap() < 1e-8);
            for (g, w) in params(&leg.leg).iter().zip(params(&truth.leg(i))) {
                assert!((g - w).abs() < 1e-9, "N = {n}, leg {}: {g} vs {w}", i + 1);
            }
        }
        println!("linear start alone, N = {n}: largest parameter error {worst:.1e} mm");
    }
}

#[test]
fn implicit_and_explicit_agree_to_the_noise_level() {
    let truth = true_geometry(SEED + 20);
    let m = measure(
        &truth,
        &random_poses(50, SEED + 21),
        2e-3,
        20e-6,
        0.5e-3,
        SEED + 22,
    );
    let nominal = symmetric_geometry(80.0, 50.0);
    let e = calibrate(&m, &nominal, &CalibrationOptions::default()).unwrap();
    let i = calibrate(
        &m,
        &nominal,
        &CalibrationOptions::default().residual(ResidualKind::Implicit),
    )
    .unwrap();
    for (le, li) in e.legs.iter().zip(&i.legs) {
        // The explicit fit minimises the explicit RSS: the implicit one cannot beat it.
        assert!(le.rms_after <= li.rms_after * (1.0 + 1e-9));
        for ((a, b), s) in params(&le.leg)
            .iter()
            .zip(params(&li.leg))
            .zip(le.parameter_std())
        {
            assert!((a - b).abs() < s, "{a} vs {b} (σ {s})");
        }
    }
}

#[test]
fn validate_reports_the_calibration_residuals() {
    let truth = true_geometry(SEED + 30);
    let m = measure(
        &truth,
        &random_poses(30, SEED + 31),
        2e-3,
        20e-6,
        0.5e-3,
        SEED + 32,
    );
    let cal = calibrate(
        &m,
        &symmetric_geometry(80.0, 50.0),
        &CalibrationOptions::default(),
    )
    .unwrap();
    let v = validate(&m, &cal.geometry(&symmetric_geometry(80.0, 50.0)).unwrap()).unwrap();
    for (l, c) in v.legs.iter().zip(&cal.legs) {
        assert!((l.rms - c.rms_after).abs() < 1e-12);
        assert!((l.max - c.max_after).abs() < 1e-12);
    }
    assert!((v.rms - cal.rms_after).abs() < 1e-12);
    // Cross-validation on fresh poses stays at the noise level.
    let fresh = measure(
        &truth,
        &random_poses(30, SEED + 33),
        2e-3,
        20e-6,
        0.5e-3,
        SEED + 34,
    );
    let v = validate(
        &fresh,
        &cal.geometry(&symmetric_geometry(80.0, 50.0)).unwrap(),
    )
    .unwrap();
    assert!(v.rms < 5e-3, "{}", v.rms);
    let before = validate(&fresh, &symmetric_geometry(80.0, 50.0)).unwrap();
    assert!(before.rms > 10.0 * v.rms);
}

#[test]
fn validate_rejects_non_finite_input() {
    let truth = true_geometry(1);
    let mut m = measure(&truth, &random_poses(10, 2), 0.0, 0.0, 0.0, 0);
    m[4].readings[2] = f64::NAN;
    let err = validate(&m, &truth).unwrap_err().to_string();
    assert!(err.contains("pose 5") && err.contains("q3"), "{err}");
    let err = calibrate(&m, &truth, &CalibrationOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("pose 5"), "{err}");
}
