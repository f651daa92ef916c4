//! Robust fitting with gross outliers, and circles in space.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]
// Straight lines report a curvature of exactly 0.
#![allow(clippy::float_cmp)]

use geometry_fit::{
    Method, Plane, RobustOptions, SplitMix64, fit_circle, fit_circle_3d, fit_circle_robust,
};
use nalgebra::{Point2, Point3, Rotation3, Vector3};

/// A 25° arc of radius 40 mm, 30 clicks with σ = 0.02 mm, and 3 bad clicks 1–3 mm off
/// (≥ 50σ) at rows 4, 17 and 25, in ten seeded draws. Every bad click is flagged; a clean
/// click is flagged only when it is itself far out (≥ 2.5σ; the MAD scale of 30 points
/// can be low), at most twice in the 270 clean clicks; and the robust fit is the geometric
/// fit of the clicks it keeps.
#[test]
fn robust_fit_flags_the_bad_clicks_and_matches_the_fit_of_the_kept_ones() {
    let bad = [4usize, 17, 25];
    let mut false_alarms = 0;
    for seed in 0..10 {
        let mut rng = SplitMix64::new(seed);
        let mut points: Vec<_> = (0..30)
            .map(|i| {
                let a = 0.3 + 25f64.to_radians() * i as f64 / 29.0;
                let r = 40.0 + 0.02 * rng.normal();
                Point2::new(12.0 + r * a.cos(), -7.0 + r * a.sin())
            })
            .collect();
        let noise: Vec<f64> = points
            .iter()
            .map(|p| ((p - Point2::new(12.0, -7.0)).norm() - 40.0) / 0.02)
            .collect();
        for (k, &row) in bad.iter().enumerate() {
            let push = [1.0, -2.0, 3.0][k] * (1.0 + 0.1 * rng.next_f64());
            let p = points[row];
            let outward = (p - Point2::new(12.0, -7.0)).normalize();
            points[row] =
                p + push * outward + 0.5 * push * nalgebra::Vector2::new(-outward.y, outward.x);
        }
        let robust = fit_circle_robust(&points, &RobustOptions::default()).unwrap();
        assert!(
            bad.iter().all(|b| robust.outliers.contains(b)),
            "seed {seed}"
        );
        for &row in robust.outliers.iter().filter(|r| !bad.contains(r)) {
            assert!(
                noise[row].abs() >= 2.5,
                "seed {seed}: row {row} at {}σ",
                noise[row]
            );
            false_alarms += 1;
        }
        let kept: Vec<_> = points
            .iter()
            .enumerate()
            .filter(|(i, _)| !robust.outliers.contains(i))
            .map(|(_, p)| *p)
            .collect();
        let reference = fit_circle(&kept, Method::Geometric).unwrap();
        let (a, b) = (robust.fit.center.unwrap(), reference.center.unwrap());
        assert!((a - b).norm() < 1e-9, "seed {seed}: {a} vs {b}");
        assert!((robust.fit.radius.unwrap() - reference.radius.unwrap()).abs() < 1e-9);
        // The plain fit is dragged away by the bad clicks.
        let plain = fit_circle(&points, Method::Geometric).unwrap();
        assert!(
            (plain.radius.unwrap() - 40.0).abs() > 10.0 * reference.std.unwrap().radius.unwrap()
        );
    }
    assert!(false_alarms <= 2, "{false_alarms} clean clicks flagged");
}

#[test]
fn robust_fit_is_deterministic() {
    let mut rng = SplitMix64::new(3);
    let points: Vec<_> = (0..200)
        .map(|i| {
            let a = 0.01 * i as f64;
            let r = if i % 17 == 0 {
                13.0
            } else {
                10.0 + 0.01 * rng.normal()
            };
            Point2::new(r * a.cos(), r * a.sin())
        })
        .collect();
    let options = RobustOptions::default();
    let first = fit_circle_robust(&points, &options).unwrap();
    assert_eq!(first, fit_circle_robust(&points, &options).unwrap());
    let expected: Vec<usize> = (0..200).filter(|i| i % 17 == 0).collect();
    assert_eq!(first.outliers, expected);
}

#[test]
fn tilted_noisy_circle_in_space() {
    let mut rng = SplitMix64::new(11);
    let rotation = Rotation3::from_euler_angles(0.4, -0.9, 2.0);
    let centre = Point3::new(1.0, 2.0, -3.0);
    let points: Vec<_> = (0..40)
        .map(|i| {
            let a = 0.05 * i as f64;
            let local = Vector3::new(5.0 * a.cos(), 5.0 * a.sin(), 0.001 * rng.normal());
            centre + rotation * local
        })
        .collect();
    let fit = fit_circle_3d(&points, Method::Geometric).unwrap();
    let normal = rotation * Vector3::z();
    assert!(fit.plane.normal.cross(&normal).norm() < 1e-3);
    assert!((fit.fit.radius.unwrap() - 5.0).abs() < 1e-2);
    assert!((fit.center.unwrap() - centre).norm() < 2e-2);
    assert!((fit.plane.rms_distance - 0.001).abs() < 5e-4);
    assert!(!fit.plane.is_ill_defined());
}

#[test]
fn straight_points_in_space_make_an_ill_defined_plane_and_a_line() {
    let points: Vec<_> = (0..6)
        .map(|i| Point3::new(i as f64, 2.0 * i as f64, 1.0))
        .collect();
    let plane = Plane::fit(&points).unwrap();
    assert!(plane.is_ill_defined());
    let fit = fit_circle_3d(&points, Method::Geometric).unwrap();
    assert_eq!(fit.fit.curvature, 0.0);
    assert!(fit.center.is_none());
}
