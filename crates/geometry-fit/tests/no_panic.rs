//! Any finite input gives either an error or a fit whose every number is finite:
//! duplicates, collinear and nearly collinear points, extreme magnitudes.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use geometry_fit::{Method, RobustOptions, fit_arcs, fit_circle, fit_circle_3d, fit_circle_robust};
use nalgebra::{Point2, Point3};
use proptest::prelude::*;

fn awkward_points() -> impl Strategy<Value = Vec<Point2<f64>>> {
    let coordinate = prop_oneof![
        -10.0..10.0f64,
        Just(0.0),
        Just(1.0),
        -1e-9..1e-9f64,
        -1e12..1e12f64,
    ];
    let scattered =
        proptest::collection::vec((coordinate.clone(), coordinate), 0..12).prop_map(|v| {
            v.into_iter()
                .map(|(x, y)| Point2::new(x, y))
                .collect::<Vec<_>>()
        });
    let on_line = (
        proptest::collection::vec(-5.0..5.0f64, 3..12),
        -3.0..3.0f64,
        -1e-12..1e-12f64,
    )
        .prop_map(|(ts, slope, wobble)| {
            ts.iter()
                .enumerate()
                .map(|(i, t)| Point2::new(*t, slope * t + wobble * (i % 2) as f64))
                .collect()
        });
    prop_oneof![scattered, on_line]
}

fn finite_circle(fit: &geometry_fit::CircleFit) -> bool {
    let mut values = vec![
        fit.curvature,
        fit.rms_residual,
        fit.max_residual,
        fit.angular_span,
        fit.curve.anchor.x,
        fit.curve.anchor.y,
        fit.curve.heading,
    ];
    values.extend(fit.center.iter().flat_map(|c| [c.x, c.y]));
    values.extend(fit.radius);
    if let Some(s) = &fit.std {
        values.push(s.curvature);
        values.extend(s.radius);
        values.extend(s.center.iter().flatten());
    }
    values.iter().all(|v| v.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn circle_fits_are_finite_or_errors(points in awkward_points()) {
        for method in Method::ALL {
            if let Ok(fit) = fit_circle(&points, method) {
                prop_assert!(finite_circle(&fit), "{method:?} {fit:?}");
            }
        }
        if let Ok(robust) = fit_circle_robust(&points, &RobustOptions::default()) {
            prop_assert!(finite_circle(&robust.fit));
            prop_assert!(robust.outliers.iter().all(|&i| i < points.len()));
        }
        let space: Vec<_> = points.iter().map(|p| Point3::new(p.x, p.y, 0.5 * p.x)).collect();
        if let Ok(fit) = fit_circle_3d(&space, Method::Geometric) {
            prop_assert!(finite_circle(&fit.fit));
            prop_assert!(fit.plane.normal.iter().all(|v| v.is_finite()));
        }
    }

    #[test]
    fn arc_fits_are_finite_or_errors(points in awkward_points(), k in 1usize..4) {
        if let Ok(fit) = fit_arcs(&points, k) {
            prop_assert_eq!(fit.sections.len(), k);
            prop_assert!(fit.rms_residual.is_finite() && fit.bic.is_finite());
            for s in &fit.sections {
                prop_assert!(s.curvature.is_finite() && s.length.is_finite() && s.length >= 0.0);
                prop_assert!(s.curvature_std.is_none_or(f64::is_finite));
                prop_assert!(s.first <= s.last && s.last < points.len());
            }
        }
    }
}
