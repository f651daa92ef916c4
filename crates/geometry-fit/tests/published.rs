//! Published data sets and the bias regimes of the algebraic fits.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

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

#[test]
fn print_all() {
    for m in Method::ALL {
        let fit = fit_circle(&gander(), m).unwrap();
        println!("{m:?} {:?} {:?} {:?}", fit.center, fit.radius, fit.std);
    }
}
