//! Pose-set design by Fedorov exchange (issue 6).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{measure, random_poses, symmetric_geometry, true_geometry};
use hexapod_calib::{CalibError, CalibrationOptions, calibrate, design_indices, design_poses};

#[test]
fn designed_set_beats_random_sets_and_no_single_swap_improves_it() {
    let nominal = symmetric_geometry(80.0, 50.0);
    let candidates = random_poses(25, 5);
    let design = design_poses(&nominal, &candidates, 9, 1).unwrap();
    assert_eq!(design.selected.len(), 9);
    assert!(
        design.selected.windows(2).all(|w| w[0] < w[1]),
        "distinct, sorted"
    );
    assert!(design.indices.o1 > design.random_baseline.o1, "{design:?}");
    let o1 = design_indices(&nominal, &candidates, &design.selected).o1;
    assert!((o1 - design.indices.o1).abs() < 1e-12);
    // Local optimality of the exchange: every single swap lowers O1 (within rounding).
    for slot in 0..design.selected.len() {
        for c in (0..candidates.len()).filter(|c| !design.selected.contains(c)) {
            let mut set = design.selected.clone();
            set[slot] = c;
            let swapped = design_indices(&nominal, &candidates, &set).o1;
            assert!(
                swapped <= o1 * (1.0 + 1e-9),
                "swap {slot}->{c}: {swapped} > {o1}"
            );
        }
    }
}

#[test]
fn designed_poses_identify_the_parameters_better_than_random_ones() {
    let nominal = symmetric_geometry(80.0, 50.0);
    let truth = true_geometry(8);
    let candidates = random_poses(400, 9);
    let design = design_poses(&nominal, &candidates, 24, 2).unwrap();
    let chosen: Vec<_> = design.selected.iter().map(|&k| candidates[k]).collect();
    let random: Vec<_> = candidates[..24].to_vec();
    let std_sum = |poses: &[nalgebra::Isometry3<f64>]| {
        let m = measure(&truth, poses, 2e-3, 20e-6, 0.5e-3, 10);
        let cal = calibrate(&m, &nominal, &CalibrationOptions::default()).unwrap();
        cal.legs.iter().flat_map(|l| l.parameter_std()).sum::<f64>() / cal.rms_after
    };
    // Per unit of residual noise, the designed set's parameters are better determined.
    assert!(std_sum(&chosen) < std_sum(&random));
    println!(
        "design O1 {:.4} vs random {:.4}; O2 {:.2e} vs {:.2e}",
        design.indices.o1, design.random_baseline.o1, design.indices.o2, design.random_baseline.o2
    );
}

#[test]
fn design_rejects_impossible_counts() {
    let nominal = symmetric_geometry(80.0, 50.0);
    let candidates = random_poses(10, 1);
    assert!(matches!(
        design_poses(&nominal, &candidates, 6, 0),
        Err(CalibError::TooFewPoses { poses: 6, .. })
    ));
    let err = design_poses(&nominal, &candidates, 11, 0).unwrap_err();
    assert!(matches!(
        err,
        CalibError::NotEnoughCandidates {
            requested: 11,
            candidates: 10
        }
    ));
    assert!(
        err.to_string().contains("11 distinct poses from 10"),
        "{err}"
    );
}
