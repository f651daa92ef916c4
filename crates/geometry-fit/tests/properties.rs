//! Property tests: Pratt and Hyper share their centre; every fit is equivariant under
//! translation, rotation and scaling of the points.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use geometry_fit::{CircleFit, Method, fit_circle};
use nalgebra::{Point2, Rotation2, Vector2};
use proptest::prelude::*;

/// Noisy points on an arc of a random circle (never degenerate), or scattered points.
fn point_sets() -> impl Strategy<Value = Vec<Point2<f64>>> {
    let arc = (
        -50.0..50.0f64,
        -50.0..50.0f64,
        0.5..40.0f64,
        -3.2..3.2f64,
        0.2..6.2f64,
        proptest::collection::vec((0.0..1.0f64, -0.05..0.05f64), 4..40),
    )
        .prop_map(|(cx, cy, r, start, span, samples)| {
            samples
                .into_iter()
                .map(|(u, e)| {
                    let a = start + span * u;
                    Point2::new(cx + r * (1.0 + e) * a.cos(), cy + r * (1.0 + e) * a.sin())
                })
                .collect()
        });
    let scatter = proptest::collection::vec((-10.0..10.0f64, -10.0..10.0f64), 5..30)
        .prop_map(|v| v.into_iter().map(|(x, y)| Point2::new(x, y)).collect());
    prop_oneof![3 => arc, 1 => scatter]
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-7 * scale
}

/// `moved` is `fit` moved by x ↦ s·R·x + t.
fn check_moved(fit: &CircleFit, moved: &CircleFit, s: f64, rot: &Rotation2<f64>, t: &Vector2<f64>) {
    let (Some(c), Some(r)) = (fit.center, fit.radius) else {
        return;
    };
    // Far-away centres (near-straight fits) are ill-conditioned: compare relative to R.
    let c2 = moved.center.unwrap();
    let expected = Point2::from(s * (rot * c.coords) + t);
    let scale = s * (1.0 + r + c.coords.norm());
    assert!((c2 - expected).norm() <= 1e-6 * scale, "{c2} vs {expected}");
    let r2 = moved.radius.unwrap();
    assert!((r2 - s * r).abs() <= 1e-6 * s * r, "{r2} vs {}", s * r);
    assert!((moved.curvature * s - fit.curvature).abs() <= 1e-6 * fit.curvature);
    assert!((moved.rms_residual - s * fit.rms_residual).abs() <= 1e-6 * s * (r + fit.rms_residual));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn pratt_and_hyper_share_the_centre(points in point_sets()) {
        let pratt = fit_circle(&points, Method::Pratt).unwrap();
        let hyper = fit_circle(&points, Method::Hyper).unwrap();
        match (pratt.center, hyper.center) {
            (Some(a), Some(b)) => {
                let r = pratt.radius.unwrap().max(hyper.radius.unwrap());
                prop_assert!(close(a.x, b.x, 1.0 + r) && close(a.y, b.y, 1.0 + r), "{a} vs {b}");
            }
            (None, None) => {}
            (a, b) => prop_assert!(false, "one is a line: {a:?} {b:?}"),
        }
    }

    #[test]
    fn fits_move_with_the_points(
        points in point_sets(),
        s in 0.01..100.0f64,
        angle in -3.2..3.2f64,
        tx in -1e3..1e3f64,
        ty in -1e3..1e3f64,
    ) {
        let rot = Rotation2::new(angle);
        let t = Vector2::new(tx, ty);
        let moved: Vec<_> = points.iter().map(|p| Point2::from(s * (rot * p.coords) + t)).collect();
        for method in Method::ALL {
            let Ok(fit) = fit_circle(&points, method) else { continue };
            let other = fit_circle(&moved, method).unwrap();
            check_moved(&fit, &other, s, &rot, &t);
        }
    }
}
