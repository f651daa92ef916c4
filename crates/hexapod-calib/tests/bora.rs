//! Calibration of the real BORA hexapod measurements (skipped when the data are absent).
//! `/work/shared/data/bora-hexapod/measurements.csv`: columns pose,tx,ty,tz,rx,ry,rz,q1..q6
//! in mm and degrees, R = Rz(rz)·Ry(ry)·Rx(rx). The data are not copied into the repository.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{pose, symmetric_geometry};
use hexapod_calib::{CalibrationOptions, Measurement, calibrate, validate};
use std::path::Path;

const DATA: &str = "../../../shared/data/bora-hexapod/measurements.csv";

fn load(path: &Path) -> Vec<Measurement> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').map(str::trim).collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let names = [
        "tx", "ty", "tz", "rx", "ry", "rz", "q1", "q2", "q3", "q4", "q5", "q6",
    ];
    let idx: Vec<usize> = names.iter().map(|n| col(n)).collect();
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let fields: Vec<f64> = l.split(',').map(|f| f.trim().parse().unwrap()).collect();
            let v: Vec<f64> = idx.iter().map(|&i| fields[i]).collect();
            Measurement::new(
                pose([v[0], v[1], v[2]], [v[3], v[4], v[5]]),
                [v[6], v[7], v[8], v[9], v[10], v[11]],
            )
        })
        .collect()
}

#[test]
fn bora_robust_calibration_reaches_the_noise_floor() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(DATA);
    if !path.exists() {
        eprintln!("skipped: {} not found", path.display());
        return;
    }
    let m = load(&path);
    assert_eq!(m.len(), 40);
    let nominal = symmetric_geometry(80.0, 50.0);
    let cal = calibrate(&m, &nominal, &CalibrationOptions::default().robust(true)).unwrap();
    let plain = calibrate(&m, &nominal, &CalibrationOptions::default()).unwrap();
    println!(
        "BORA: {} poses, rms before {:.4} mm, after {:.2} µm",
        cal.poses,
        cal.rms_before,
        cal.rms_after * 1e3
    );
    for (i, (leg, p)) in cal.legs.iter().zip(&plain.legs).enumerate() {
        let a = leg.parameters;
        println!(
            "leg {}: rms {:.2} µm (non-robust {:.2} µm), max {:.2} µm, outliers {:?}, start {:?}, cond {:.0}, \
             L = {:.4}, A = ({:.3}, {:.3}, {:.3}), B = ({:.3}, {:.3}, {:.3}), σ = {:?}",
            i + 1,
            leg.rms_after * 1e3,
            p.rms_after * 1e3,
            leg.max_after * 1e3,
            leg.outlier_poses(),
            leg.start,
            leg.identifiability.condition_number,
            a.offset,
            a.base_joint.x,
            a.base_joint.y,
            a.base_joint.z,
            a.platform_joint.x,
            a.platform_joint.y,
            a.platform_joint.z,
            leg.parameter_std().map(|s| (s * 1e4).round() / 1e4),
        );
    }
    for (i, leg) in cal.legs.iter().enumerate() {
        assert!(
            leg.rms_after <= 12.5e-3,
            "leg {}: rms {:.2} µm",
            i + 1,
            leg.rms_after * 1e3
        );
        assert!(leg.outliers.len() <= 8);
    }
    // Pose 2, leg 6 reads 121.9974, the value of leg 5 copied: a gross error.
    assert!(cal.legs[5].outlier_poses().contains(&2));
    assert!(plain.legs[5].rms_after > 0.1);
    println!(
        "poses flagged on at least 4 legs: {:?}",
        cal.suspect_poses(4)
    );
    // validate agrees with the calibration on the kept readings.
    let v = validate(&m, &cal.parameters()).unwrap();
    assert!(v.rms >= cal.rms_after * (1.0 - 1e-12));
}
