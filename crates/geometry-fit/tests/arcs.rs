//! Arc chains: recovering sections of a synthetic tube, choosing their number, and the
//! first-order curvature σ against seeded Monte-Carlo spread.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use geometry_fit::{ArcsFit, SectionCount, SectionOptions, SplitMix64, fit_arcs, fit_sections};
use nalgebra::{Point2, Rotation2, Vector2};

/// The sections `fit_sections` chooses, at most `max`.
fn auto(points: &[Point2<f64>], max: usize) -> ArcsFit {
    let options = SectionOptions {
        count: SectionCount::Auto { max },
        ..SectionOptions::default()
    };
    fit_sections(points, &options).unwrap().fit
}

/// Points every `step` along a chain of (curvature, length) sections starting at `start`
/// with heading `heading`, plus isotropic Gaussian noise σ.
fn trace(sections: &[(f64, f64)], step: f64, sigma: f64, rng: &mut SplitMix64) -> Vec<Point2<f64>> {
    let total: f64 = sections.iter().map(|s| s.1).sum();
    let count = (total / step).round() as usize;
    let rot = Rotation2::new(0.35);
    (0..=count)
        .map(|i| {
            let mut s = i as f64 * step;
            let (mut p, mut theta) = (Vector2::new(0.0, 0.0), 0.0_f64);
            for &(k, l) in sections {
                let u = s.min(l);
                let (a, b) = if k.abs() < 1e-12 {
                    (u, 0.0)
                } else {
                    ((k * u).sin() / k, (1.0 - (k * u).cos()) / k)
                };
                p += a * Vector2::new(theta.cos(), theta.sin())
                    + b * Vector2::new(-theta.sin(), theta.cos());
                theta += k * u;
                s -= u;
                if s <= 0.0 {
                    break;
                }
            }
            let noise = Vector2::new(rng.normal(), rng.normal()) * sigma;
            Point2::from(rot * p + Vector2::new(3.0, -1.0) + noise)
        })
        .collect()
}

#[test]
fn straight_then_curved_tube_is_recovered() {
    let mut rng = SplitMix64::new(1);
    // 20 mm straight, then 30 mm at 0.04 /mm, a point every 0.5 mm, σ = 0.01 mm.
    let points = trace(&[(0.0, 20.0), (0.04, 30.0)], 0.5, 0.01, &mut rng);
    let fit = fit_arcs(&points, 2).unwrap();
    let (a, b) = (&fit.sections[0], &fit.sections[1]);
    let (sa, sb) = (a.curvature_std.unwrap(), b.curvature_std.unwrap());
    assert!(a.curvature.abs() < 4.0 * sa, "{a:?}");
    assert!((b.curvature - 0.04).abs() < 4.0 * sb, "{b:?}");
    assert!((a.length - 20.0).abs() < 0.3, "{a:?}");
    assert!((b.length - 30.0).abs() < 0.3, "{b:?}");
    assert_eq!((a.first, b.last), (0, points.len() - 1));
    assert!(
        a.last.abs_diff(40) <= 1 && b.first == a.last + 1,
        "{a:?} {b:?}"
    );
    assert!(fit.rms_residual < 0.012);
    let auto = auto(&points, 4);
    assert_eq!(auto.sections.len(), 2);
}

#[test]
fn opposite_curvatures_and_automatic_count() {
    let mut rng = SplitMix64::new(2);
    let points = trace(
        &[(0.05, 25.0), (-0.03, 25.0), (0.0, 15.0)],
        0.5,
        0.01,
        &mut rng,
    );
    let fit = auto(&points, 5);
    assert_eq!(fit.sections.len(), 3, "{fit:?}");
    for (section, (k, l)) in fit
        .sections
        .iter()
        .zip([(0.05, 25.0), (-0.03, 25.0), (0.0, 15.0)])
    {
        assert!(
            (section.curvature - k).abs() < 4.0 * section.curvature_std.unwrap(),
            "{section:?}"
        );
        assert!((section.length - l).abs() < 0.5, "{section:?}");
    }
}

#[test]
fn one_circle_is_one_section() {
    let mut rng = SplitMix64::new(3);
    let points = trace(&[(0.02, 60.0)], 1.0, 0.02, &mut rng);
    let fit = auto(&points, 4);
    assert_eq!(fit.sections.len(), 1);
    let one = fit_arcs(&points, 1).unwrap();
    let circle = geometry_fit::fit_circle(&points, geometry_fit::Method::Geometric).unwrap();
    assert!((one.sections[0].curvature.abs() - circle.curvature).abs() < 1e-8);
    // the same optimum: the chain stops once a step gains less than 1 % of σ² (≈ 0.1 σ
    // in the parameters), which leaves the RMS within ≈ 1e-8 of its minimum, relatively
    let gap = (one.rms_residual - circle.rms_residual).abs();
    assert!(gap < 1e-7 * circle.rms_residual, "{gap:e}");
}

#[test]
fn curvature_sigma_matches_monte_carlo_spread() {
    let trials = 200;
    let (mut sum, mut sum2, mut predicted) = (0.0, 0.0, 0.0);
    for seed in 0..trials {
        let mut rng = SplitMix64::new(100 + seed);
        let points = trace(&[(0.0, 20.0), (0.04, 30.0)], 1.0, 0.02, &mut rng);
        let fit = fit_arcs(&points, 2).unwrap();
        let k = fit.sections[1].curvature;
        sum += k;
        sum2 += k * k;
        predicted += fit.sections[1].curvature_std.unwrap();
    }
    let n = trials as f64;
    let mean = sum / n;
    let spread = (sum2 / n - mean * mean).sqrt();
    let predicted = predicted / n;
    assert!((mean - 0.04).abs() < 3.0 * spread / n.sqrt(), "mean {mean}");
    assert!(
        (predicted / spread - 1.0).abs() < 0.2,
        "predicted {predicted} spread {spread}"
    );
}

#[test]
fn too_few_points_for_the_sections() {
    let points: Vec<_> = (0..5).map(|i| Point2::new(i as f64, 0.0)).collect();
    assert!(matches!(
        fit_arcs(&points, 2),
        Err(geometry_fit::FitError::TooFewPoints {
            found: 5,
            needed: 6
        })
    ));
}
