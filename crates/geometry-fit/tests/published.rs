//! Published data sets and the bias regimes of the algebraic fits.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]
// Straight lines report a curvature of exactly 0.
#![allow(clippy::float_cmp)]

use geometry_fit::{Method, fit_circle};
use nalgebra::Point2;

/// Gander, Golub & Strebel, "Least-squares fitting of circles and ellipses", BIT 34 (1994).
fn gander() -> Vec<Point2<f64>> {
    [
        (1.0, 7.0),
        (2.0, 6.0),
        (5.0, 8.0),
        (7.0, 7.0),
        (9.0, 5.0),
        (3.0, 7.0),
    ]
    .map(|(x, y)| Point2::new(x, y))
    .to_vec()
}

#[test]
fn gander_golub_strebel_geometric() {
    let fit = fit_circle(&gander(), Method::Geometric).unwrap();
    let c = fit.center.unwrap();
    assert!((c.x - 4.7398).abs() < 5e-5, "{c}");
    assert!((c.y - 2.9835).abs() < 5e-5, "{c}");
    assert!((fit.radius.unwrap() - 4.7142).abs() < 5e-5);
}

#[test]
fn gander_golub_strebel_kasa() {
    let fit = fit_circle(&gander(), Method::Kasa).unwrap();
    let c = fit.center.unwrap();
    assert!((c.x - 4.7423).abs() < 5e-5, "{c}");
    assert!((c.y - 3.8351).abs() < 5e-5, "{c}");
    assert!((fit.radius.unwrap() - 4.1088).abs() < 5e-5);
}

/// Pratt, Taubin and Hyper each minimise the Rayleigh quotient `AᵀMA / AᵀNA` over the
/// circle coefficients (centred data, docs/models.md §4): no nearby circle does better.
#[test]
fn algebraic_fits_minimise_their_own_objective() {
    let points = gander();
    let mean = points
        .iter()
        .map(|p| p.coords)
        .sum::<nalgebra::Vector2<f64>>()
        / 6.0;
    let centred: Vec<_> = points.iter().map(|p| p.coords - mean).collect();
    let z_bar = centred.iter().map(|p| p.norm_squared()).sum::<f64>() / 6.0;
    let quotient = |method: Method, cx: f64, cy: f64, r: f64| {
        let (a, b, c, d) = (1.0, -2.0 * cx, -2.0 * cy, cx * cx + cy * cy - r * r);
        let num: f64 = centred
            .iter()
            .map(|p| (a * p.norm_squared() + b * p.x + c * p.y + d).powi(2))
            .sum();
        let den = match method {
            Method::Pratt => b * b + c * c - 4.0 * a * d,
            Method::Taubin => 4.0 * z_bar * a * a + b * b + c * c,
            _ => 8.0 * z_bar * a * a + b * b + c * c + 4.0 * a * d,
        };
        num / den
    };
    let mut rng = geometry_fit::SplitMix64::new(5);
    for method in [Method::Pratt, Method::Taubin, Method::Hyper] {
        let fit = fit_circle(&points, method).unwrap();
        let c = fit.center.unwrap().coords - mean;
        let r = fit.radius.unwrap();
        let best = quotient(method, c.x, c.y, r);
        for _ in 0..200 {
            let e = [0, 1, 2].map(|_| 1e-3 * (rng.next_f64() - 0.5));
            assert!(
                quotient(method, c.x + e[0], c.y + e[1], r + e[2]) >= best,
                "{method:?}"
            );
        }
    }
    let hyper = fit_circle(&gander(), Method::Hyper).unwrap();
    let pratt = fit_circle(&gander(), Method::Pratt).unwrap();
    assert!((hyper.center.unwrap() - pratt.center.unwrap()).norm() < 1e-9);
}

#[test]
fn collinear_points_give_a_line_with_zero_curvature() {
    let points: Vec<_> = (0..10)
        .map(|i| Point2::new(i as f64, 2.0 * i as f64 + 1.0))
        .collect();
    for method in [
        Method::Pratt,
        Method::Taubin,
        Method::Hyper,
        Method::Geometric,
    ] {
        let fit = fit_circle(&points, method).unwrap();
        assert!(fit.is_line(), "{method:?} {fit:?}");
        assert_eq!(fit.curvature, 0.0);
        assert!(fit.rms_residual < 1e-12);
        let std = fit.std.unwrap();
        assert!(std.curvature.is_finite() && std.radius.is_none());
        let t = fit.curve.tangent();
        assert!((t.y / t.x - 2.0).abs() < 1e-9);
    }
    assert!(matches!(
        fit_circle(&points, Method::Kasa),
        Err(geometry_fit::FitError::Collinear { .. })
    ));
}

#[test]
fn nearly_straight_points_give_a_small_stable_curvature() {
    // Sagitta 1e-9 over a chord of 10: κ = 8·1e-9/100.
    let k = 8e-11;
    let points: Vec<_> = (0..=10)
        .map(|i| {
            let x = i as f64 - 5.0;
            Point2::new(x, 0.5 * k * x * x)
        })
        .collect();
    for method in [
        Method::Pratt,
        Method::Taubin,
        Method::Hyper,
        Method::Geometric,
    ] {
        let fit = fit_circle(&points, method).unwrap();
        assert!(
            (fit.curvature - k).abs() < 1e-3 * k,
            "{method:?} {}",
            fit.curvature
        );
    }
}

#[test]
fn too_few_equal_and_non_finite_points_are_errors() {
    use geometry_fit::FitError;
    let two = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)];
    assert_eq!(
        fit_circle(&two, Method::Geometric),
        Err(FitError::TooFewPoints {
            found: 2,
            needed: 3
        })
    );
    let same = [Point2::new(1.0, 1.0); 5];
    assert!(matches!(
        fit_circle(&same, Method::Geometric),
        Err(FitError::Degenerate { .. })
    ));
    let nan = [
        Point2::new(0.0, 0.0),
        Point2::new(1.0, f64::NAN),
        Point2::new(2.0, 0.0),
    ];
    assert_eq!(
        fit_circle(&nan, Method::Hyper),
        Err(FitError::NonFinite { index: 1 })
    );
}

#[test]
fn angular_span_of_short_and_long_arcs() {
    for degrees in [10.0f64, 90.0, 179.0, 181.0, 300.0] {
        let span = degrees.to_radians();
        let points: Vec<_> = (0..25)
            .map(|i| {
                let a = 2.0 + span * i as f64 / 24.0;
                Point2::new(3.0 + 2.0 * a.cos(), 1.0 + 2.0 * a.sin())
            })
            .collect();
        let fit = fit_circle(&points, Method::Geometric).unwrap();
        assert!(
            (fit.angular_span - span).abs() < 1e-9,
            "{degrees}: {}",
            fit.angular_span
        );
    }
}
