//! Two-tube stability: λ and λ* of the design test, the anti-aligned S against the
//! numerical det(∂α/∂ψ_L), and the S-curve folding exactly when the design test fails.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use common::tube;
use ctr_mechanics::{
    Actuation, Robot, TorsionModel, TorsionOptions, TubeVector, anti_aligned_stability, has_fold,
    lambda_critical, pair_stability, s_curve,
};
use std::f64::consts::{FRAC_PI_2, PI};

/// Two tubes curved over the whole exposed length `overlap` with curvature `kappa`,
/// transmissions of length `transmission` (both bases at −transmission).
fn ideal_pair(kappa: f64, overlap: f64, transmission: f64) -> (Robot, Actuation) {
    let mut outer = tube(2.0e-3, 1.6e-3, transmission, overlap, kappa);
    let mut inner = tube(1.5e-3, 1.1e-3, transmission, overlap, kappa);
    outer.poisson_ratio = 0.3;
    inner.poisson_ratio = 0.3;
    let robot = Robot::new(vec![outer, inner]).unwrap();
    let act = Actuation::new(&[0.0, 0.0], &[-transmission, -transmission]).unwrap();
    robot.check(&act).unwrap();
    (robot, act)
}

#[test]
fn lambda_critical_table_of_models_md() {
    for (ratio, want) in [
        (0.1, 1.4289),
        (0.5, 1.0769),
        (1.0, 0.8603),
        (2.0, 0.6533),
        (5.0, 0.4328),
    ] {
        let l = lambda_critical(ratio);
        assert!(
            (l - want).abs() < 5e-5,
            "L_t/L = {ratio}: λ* = {l}, docs/models.md says {want}"
        );
        assert!((l * l.tan() - 1.0 / ratio).abs() < 1e-9);
    }
    assert!((lambda_critical(0.0) - FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn lambda_is_overlap_times_root_c_for_one_material() {
    let (robot, act) = ideal_pair(10.0, 0.1, 0.05);
    let pairs = pair_stability(&robot, &act);
    assert_eq!(pairs.len(), 1);
    let c = 1.3 * 10.0 * 10.0;
    assert!((pairs[0].coupling - c).abs() < 1e-9 * c);
    assert!((pairs[0].lambda - 0.1 * c.sqrt()).abs() < 1e-12);
    assert!((pairs[0].transmission - 0.05).abs() < 1e-15);
    // Critical overlap without transmission: κ = 10, ν = 0.3 → 0.13777 m.
    let critical = FRAC_PI_2 / c.sqrt();
    assert!((critical - 0.13777).abs() < 5e-6, "{critical}");
    for (overlap, free) in [(critical * 0.999, true), (critical * 1.001, false)] {
        let (robot, act) = ideal_pair(10.0, overlap, 0.0);
        let p = pair_stability(&robot, &act)[0];
        assert_eq!(p.snap_free(), free, "overlap {overlap}: {p:?}");
        assert!((p.lambda_critical - FRAC_PI_2).abs() < 1e-15);
    }
}

#[test]
fn anti_aligned_stability_matches_the_numerical_measure() {
    for ratio in [0.0, 0.1, 0.5, 1.0, 2.0] {
        for lambda in [0.3, 0.8, 1.2, 1.6, 2.0] {
            let overlap = 0.1;
            let kappa = lambda / overlap / 1.3f64.sqrt();
            let (robot, act) = ideal_pair(kappa, overlap, ratio * overlap);
            let model = TorsionModel::new(
                &robot,
                &act,
                TorsionOptions {
                    tolerance: 1e-11,
                    ..Default::default()
                },
            );
            let mut psi = TubeVector::zeros();
            psi[1] = PI;
            let s = model.evaluate(&psi).unwrap().jacobian.determinant();
            let want = anti_aligned_stability(lambda, ratio);
            assert!(
                (s - want).abs() < 1e-7,
                "λ {lambda}, L_t/L {ratio}: S {s} vs {want}"
            );
        }
    }
}

#[test]
fn sweep_folds_exactly_when_the_design_test_fails() {
    for ratio in [0.0, 0.1, 1.0, 5.0] {
        let critical = lambda_critical(ratio);
        for factor in [0.98, 1.02, 0.7, 1.5] {
            let lambda = critical * factor;
            let overlap = 0.08;
            let kappa = lambda / overlap / 1.3f64.sqrt();
            let (robot, act) = ideal_pair(kappa, overlap, ratio * overlap);
            let pair = pair_stability(&robot, &act)[0];
            assert!((pair.lambda - lambda).abs() < 1e-9);
            let model = TorsionModel::new(&robot, &act, TorsionOptions::default());
            let curve = s_curve(&model, 200).unwrap();
            assert_eq!(
                has_fold(&curve),
                !pair.snap_free(),
                "L_t/L {ratio}, λ/λ* {factor}"
            );
            // The curve covers a full turn of the base rotation.
            let span = curve.last().unwrap().base - curve[0].base;
            assert!((span - 2.0 * PI).abs() < 1e-9, "{span}");
        }
    }
}

#[test]
fn snapping_design_has_several_equilibria_near_anti_aligned() {
    let (robot, act) = ideal_pair(13.0, 0.15, 0.05);
    assert!(!pair_stability(&robot, &act)[0].snap_free());
    let model = TorsionModel::new(&robot, &act, TorsionOptions::default());
    let sol = model.solve(&[0.0, PI]).unwrap();
    assert_eq!(sol.equilibria.len(), 3, "{:?}", sol.equilibria);
    assert_eq!(sol.equilibria.iter().filter(|e| e.is_stable()).count(), 2);
    // Zero twist is the exact, unstable anti-aligned equilibrium.
    let zero = model.solve_zero_twist(&[0.0, PI]).unwrap();
    assert!(!zero.is_stable());
    assert!(sol.equilibrium.is_stable());
}

/// Regression (engineer E's finding): the straight length in front of the plate before
/// the curved overlap starts twists freely, so it transmits like the part behind the
/// plate. The old design test counted only −β_i and called this snapping pair snap-free.
#[test]
fn straight_exposure_before_the_overlap_is_transmission_in_the_design_test() {
    // Curved parts 0.08 m, starting 0.06 m in front of the plate; bases at −0.01 m.
    let (overlap, exposed, behind) = (0.08, 0.06, 0.01);
    let old_ratio = behind / overlap;
    let new_ratio = (behind + exposed) / overlap;
    // λ between the two critical values: snap-free by the old test, snapping in truth.
    let lambda = 0.5 * (lambda_critical(old_ratio) + lambda_critical(new_ratio));
    let kappa = lambda / overlap / 1.3f64.sqrt();
    let mut outer = tube(2.0e-3, 1.6e-3, behind + exposed, overlap, kappa);
    let mut inner = tube(1.5e-3, 1.1e-3, behind + exposed, overlap, kappa);
    outer.poisson_ratio = 0.3;
    inner.poisson_ratio = 0.3;
    let robot = Robot::new(vec![outer, inner]).unwrap();
    let act = Actuation::new(&[0.0, 0.0], &[-behind, -behind]).unwrap();
    let pair = pair_stability(&robot, &act)[0];
    assert!(
        (pair.transmission - (behind + exposed)).abs() < 1e-15,
        "{pair:?}"
    );
    assert!((pair.lambda - lambda).abs() < 1e-9);
    assert!(lambda < lambda_critical(old_ratio) && !pair.snap_free());
    assert!(pair.margin() < 0.0);
    // Independently: the S-curve folds, and the certificate's exact two-tube margin agrees.
    let model = TorsionModel::new(&robot, &act, TorsionOptions::default());
    assert!(has_fold(&s_curve(&model, 400).unwrap()));
    let certificate = ctr_mechanics::uniqueness_certificate(&robot, &act);
    assert!(
        (certificate.every_rotation_margin - pair.margin()).abs() < 1e-8,
        "{certificate:?} {}",
        pair.margin()
    );
}
