//! Calibration of the real BORA hexapod measurements (skipped when `../shared` is absent).
//! `../shared/data/bora-hexapod/measurements.csv`: columns pose,tx,ty,tz,rx,ry,rz,q1..q6
//! in mm and degrees, R = Rz(rz)·Ry(ry)·Rx(rx). The data are not copied into the repository.
//! Nominal start: base radius 80, platform radius 50 (`SymmetricLayout::bora_nominal`).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{bora_measurements, symmetric_geometry};
use hexapod_calib::{CalibrationOptions, LegModel, calibrate, validate};

#[test]
fn bora_twist_calibration_explains_the_real_data() {
    let Some(m) = bora_measurements() else {
        return;
    };
    assert_eq!(m.len(), 40);
    let nominal = symmetric_geometry(80.0, 50.0);
    let cal = calibrate(&m, &nominal, &CalibrationOptions::default().robust(true)).unwrap();
    let leads: Vec<f64> = cal.legs.iter().map(|l| l.lead().unwrap().0).collect();
    let mean = leads.iter().sum::<f64>() / 6.0;
    println!("leg  model  fit µm  max µm  cv classical µm  cv twist µm  lead mm  σ lead  outliers");
    for (i, leg) in cal.legs.iter().enumerate() {
        let (lead, std) = leg.lead().unwrap();
        println!(
            "{}  {}  {:.3}  {:.3}  {:.2}  {:.3}  {:.5}  {:.1e}  {:?}",
            i + 1,
            leg.model.name(),
            leg.rms_after * 1e3,
            leg.max_after * 1e3,
            leg.cv_rms.classical.unwrap() * 1e3,
            leg.cv_rms.twist.unwrap() * 1e3,
            lead,
            std,
            leg.outlier_poses()
        );
    }
    for (i, leg) in cal.legs.iter().enumerate() {
        assert_eq!(leg.model, LegModel::Twist, "leg {}", i + 1);
        assert!(
            leg.rms_after <= 1e-3,
            "leg {}: fit {:.3} µm",
            i + 1,
            leg.rms_after * 1e3
        );
        let cv = leg.cv_rms.twist.unwrap();
        assert!(cv <= 1.5e-3, "leg {}: cv {:.3} µm", i + 1, cv * 1e3);
        let expected: Vec<usize> = if i == 5 { vec![2] } else { vec![] };
        assert_eq!(leg.outlier_poses(), expected, "leg {}", i + 1);
        assert!(
            (leads[i] - mean).abs() <= 0.05 * mean.abs(),
            "leg {}: lead {} vs mean {mean}",
            i + 1,
            leads[i]
        );
        // The classical model, cross-validated on the same readings, is an order worse.
        assert!(leg.cv_rms.classical.unwrap() > 5.0 * cv);
    }
    // The calibrated geometry (axes and leads) reproduces the fit through `validate`.
    let geometry = cal.geometry(&nominal).unwrap();
    let v = validate(&m, &geometry).unwrap();
    for (i, (l, c)) in v.legs.iter().zip(&cal.legs).enumerate() {
        let kept: Vec<f64> = (0..m.len())
            .filter(|k| !c.outliers.contains(k))
            .map(|k| l.residuals[k])
            .collect();
        let rms = (kept.iter().map(|r| r * r).sum::<f64>() / kept.len() as f64).sqrt();
        assert!((rms - c.rms_after).abs() < 1e-9, "leg {}", i + 1);
    }
}

#[test]
fn bora_classical_calibration_shows_the_rz_signature() {
    let Some(m) = bora_measurements() else {
        return;
    };
    let nominal = symmetric_geometry(80.0, 50.0);
    let options = CalibrationOptions::default().model(LegModel::Classical);
    let cal = calibrate(&m, &nominal, &options).unwrap();
    // docs/models.md §6b: fit 10.2–12.0 µm per leg (pose 2 left out on leg 6), cross-validated
    // 12.8–16.0 µm. Here pose 2 is kept on leg 6, so only legs 1–5 compare.
    for leg in &cal.legs[..5] {
        assert!(
            (10.0e-3..12.5e-3).contains(&leg.rms_after),
            "{}",
            leg.rms_after
        );
        let cv = leg.cv_rms.classical.unwrap();
        assert!((12.5e-3..16.5e-3).contains(&cv), "{cv}");
    }
    // Residuals common to all legs and proportional to rz: poses 12 (rz = 15°) and 13
    // (rz = −15°) have opposite residuals of the same sign on every leg.
    for leg in &cal.legs[..5] {
        assert!(leg.residuals[11] * leg.residuals[12] < 0.0);
        assert!(leg.residuals[11].signum() == cal.legs[0].residuals[11].signum());
    }
}
