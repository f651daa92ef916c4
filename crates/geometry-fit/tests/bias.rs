//! Monte-Carlo bias on a short arc (Al-Sharadqah & Chernov 2009): Kåsa shrinks the
//! radius, the other fits do not.
#![allow(clippy::unwrap_used, missing_docs)]

use geometry_fit::{Method, SplitMix64, fit_circle};
use nalgebra::Point2;

/// A 10° arc of radius 1 with 100 equally spaced points and radial Gaussian noise of
/// σ = 5·10⁻⁴ R. The arc's sagitta is R(1 − cos 5°) = 3.8·10⁻³ R, so the noise is 13 % of
/// it: the regime of a weakly curved tube clicked in an image, where Kåsa's error is
/// dominated by its essential bias (the radius comes out ≈ 15 % short) while the first-order
/// spread of the curvature is ≈ 4 % per trial. Over 2000 seeded trials the mean radius
/// of Pratt, Taubin, Hyper and geometric is within 0.2 % (the remaining +0.16 % is the
/// E[1/κ] − 1/E[κ] effect of that spread, common to all four), Kåsa's below −10 %.
#[test]
fn kasa_is_biased_on_a_ten_degree_arc_and_the_others_are_not() {
    let (n, sigma, trials) = (100, 5e-4, 2000);
    let span = 10f64.to_radians();
    let mut rng = SplitMix64::new(2009);
    let mut sums = [0.0; 5];
    let (mut k_sum, mut k2_sum, mut predicted) = (0.0, 0.0, 0.0);
    for _ in 0..trials {
        let points: Vec<_> = (0..n)
            .map(|i| {
                let a = span * (i as f64 / (n - 1) as f64 - 0.5);
                let r = 1.0 + sigma * rng.normal();
                Point2::new(r * a.cos(), r * a.sin())
            })
            .collect();
        for (sum, method) in sums.iter_mut().zip(Method::ALL) {
            *sum += fit_circle(&points, method).unwrap().radius.unwrap();
        }
        let geometric = fit_circle(&points, Method::Geometric).unwrap();
        k_sum += geometric.curvature;
        k2_sum += geometric.curvature.powi(2);
        predicted += geometric.std.unwrap().curvature;
    }
    let bias = sums.map(|s| s / trials as f64 - 1.0);
    println!("relative bias of the mean radius (kasa, pratt, taubin, hyper, geometric): {bias:?}");
    assert!(bias[0] < -0.10, "Kåsa bias {}", bias[0]);
    for (b, method) in bias.iter().zip(Method::ALL).skip(1) {
        assert!(b.abs() < 0.005, "{method:?} bias {b}");
    }
    // The first-order σ of the curvature predicts the spread over the trials.
    let mean = k_sum / trials as f64;
    let spread = (k2_sum / trials as f64 - mean * mean).sqrt();
    let predicted = predicted / trials as f64;
    println!("curvature spread {spread}, predicted σ {predicted}");
    assert!((predicted / spread - 1.0).abs() < 0.1);
}
