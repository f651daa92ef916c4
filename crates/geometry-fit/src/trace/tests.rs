//! Synthetic images: anti-aliased arcs of known radius and width over seeded noise, crossed
//! by a straight bright grid; the fitted curvature must come back within 0.5 % and the
//! reported σ must describe the scatter over seeded trials.

use super::*;
use crate::{FitError, correlation_inflation};

use microkin_rng::SplitMix64 as Rng;

/// A synthetic scene.
struct Scene {
    size: usize,
    centre: [f64; 2],
    radius: f64,
    /// Start and end angles of the arc (radians, image frame: x right, y down).
    angles: [f64; 2],
    width: f64,
    noise: f64,
    /// Grid pitch (px), line width (px) and the x, y of one vertical and one horizontal
    /// line; brightness 0.8 of the tube's 1.0.
    grid: Option<(f64, f64, [f64; 2])>,
}

impl Scene {
    fn point(&self, angle: f64) -> [f64; 2] {
        [
            self.centre[0] + self.radius * angle.cos(),
            self.centre[1] + self.radius * angle.sin(),
        ]
    }

    /// 4×4 supersampled coverage of the arc band and of the grid, plus Gaussian noise.
    fn render(&self, rng: &mut Rng) -> GrayImage {
        let n = self.size;
        let mut img = GrayImage::new(n, n);
        let (a0, a1) = (
            self.angles[0].min(self.angles[1]),
            self.angles[0].max(self.angles[1]),
        );
        for y in 0..n {
            for x in 0..n {
                let mut tube: f64 = 0.0;
                let mut grid = 0.0;
                for sy in 0..4 {
                    for sx in 0..4 {
                        let px = x as f64 + (sx as f64 + 0.5) / 4.0 - 0.5;
                        let py = y as f64 + (sy as f64 + 0.5) / 4.0 - 0.5;
                        let (dx, dy) = (px - self.centre[0], py - self.centre[1]);
                        let a = dy.atan2(dx);
                        if ((dx.hypot(dy) - self.radius).abs() <= self.width / 2.0)
                            && a >= a0
                            && a <= a1
                        {
                            tube += 1.0 / 16.0;
                        }
                        if let Some((pitch, lw, phase)) = self.grid {
                            let on = |v: f64, at: f64| {
                                let m = (v - at).rem_euclid(pitch);
                                m.min(pitch - m) <= lw / 2.0
                            };
                            if on(px, phase[0]) || on(py, phase[1]) {
                                grid += 1.0 / 16.0;
                            }
                        }
                    }
                }
                let v = 0.1 + 0.9 * tube.max(0.8 * grid) + self.noise * rng.normal();
                img.data_mut()[y * n + x] = v as f32;
            }
        }
        img
    }
}

/// A geometric circle fit (Kåsa start, Gauss–Newton on orthogonal distances) for these
/// tests only, with σ_κ from the residual variance, inflated by `correlation_inflation`.
fn circle_fit(points: &[[f64; 2]]) -> (f64, f64, f64) {
    use nalgebra::{Matrix3, Vector3};
    let n = points.len() as f64;
    // Kåsa: x² + y² + D x + E y + F = 0, least squares
    let mut ata = Matrix3::zeros();
    let mut atb = Vector3::zeros();
    for p in points {
        let row = Vector3::new(p[0], p[1], 1.0);
        ata += row * row.transpose();
        atb += row * -(p[0] * p[0] + p[1] * p[1]);
    }
    let sol = ata.lu().solve(&atb).unwrap();
    let (mut a, mut b) = (-sol[0] / 2.0, -sol[1] / 2.0);
    let mut r = (a * a + b * b - sol[2]).sqrt();
    let mut jtj = Matrix3::zeros();
    for _ in 0..50 {
        jtj = Matrix3::zeros();
        let mut jtr = Vector3::zeros();
        for p in points {
            let d = (p[0] - a).hypot(p[1] - b);
            let j = Vector3::new(-(p[0] - a) / d, -(p[1] - b) / d, -1.0);
            jtj += j * j.transpose();
            jtr += j * (d - r);
        }
        let step = jtj.lu().solve(&-jtr).unwrap();
        a += step[0];
        b += step[1];
        r += step[2];
        if step.norm() < 1e-12 {
            break;
        }
    }
    let residuals: Vec<f64> = points
        .iter()
        .map(|p| (p[0] - a).hypot(p[1] - b) - r)
        .collect();
    let s2 = residuals.iter().map(|e| e * e).sum::<f64>() / (n - 3.0);
    let cov = jtj.try_inverse().unwrap() * s2;
    let sigma_r = cov[(2, 2)].sqrt() * correlation_inflation(&residuals);
    (1.0 / r, sigma_r / (r * r), s2.sqrt())
}

/// Traces a scene from slightly off the arc's ends and fits a circle.
fn trace_scene(scene: &Scene, seed: u64) -> (Trace, (f64, f64, f64)) {
    let mut rng = Rng::new(seed);
    let img = scene.render(&mut rng);
    let feature = contrast_map(&ColorImage::from_gray(&img), Polarity::Bright, 12.0);
    let ridge = ridge_map(&feature, &ridge_scales(3.0, 10.0));
    let ends = [scene.point(scene.angles[0]), scene.point(scene.angles[1])];
    let trace = trace_centreline(&ridge, &ends, &TraceOptions::default()).unwrap();
    let fit = circle_fit(&trace.points);
    (trace, fit)
}

const GRID: f64 = 115.0;

fn scene(radius: f64, span_deg: f64, width: f64, noise: f64) -> Scene {
    let size = 360;
    let span = span_deg.to_radians();
    // the arc's chord centred in the image, bulging toward the top
    let mid = -std::f64::consts::FRAC_PI_2;
    let centre = [
        size as f64 / 2.0,
        size as f64 / 2.0 + radius * (1.0 + (span / 2.0).cos()) / 2.0,
    ];
    Scene {
        size,
        centre,
        radius,
        angles: [mid - span / 2.0, mid + span / 2.0],
        width,
        noise,
        // no grid line tangent to the arc: the apex sits midway between horizontal lines
        grid: Some((
            GRID,
            4.0,
            [size as f64 / 2.0 + 20.0, centre[1] - radius + GRID / 2.0],
        )),
    }
}

#[test]
fn arcs_over_a_noisy_grid_give_curvature_within_half_a_percent() {
    // noise σ = 0.03 of a 0.9 contrast (SNR 30, like the real camera images); five seeds each
    for &(radius, span, width) in &[
        (300.0, 50.0, 4.0),
        (180.0, 90.0, 3.0),
        (500.0, 30.0, 5.0),
        (250.0, 45.0, 8.0),
    ] {
        let s = scene(radius, span, width, 0.03);
        for seed in 0..5 {
            let (trace, (kappa, sigma, rms)) = trace_scene(&s, 100 + seed);
            let err = (kappa * radius - 1.0).abs();
            assert!(
                err < 0.005,
                "R = {radius}, span {span}°, w = {width}, seed {seed}: |κ·R − 1| = {err:.2e} \
                 (σ/κ = {:.2e}, rms {rms:.3} px, {} points)",
                sigma * radius,
                trace.points.len()
            );
            assert!(!trace.dropped.is_empty(), "grid crossings must be dropped");
        }
    }
}

#[test]
fn no_kept_point_sits_on_a_grid_crossing() {
    let s = scene(300.0, 50.0, 4.0, 0.05);
    let (trace, _) = trace_scene(&s, 7);
    for p in &trace.points {
        let Some((_, _, phase)) = s.grid else {
            unreachable!()
        };
        for (v, at) in p.iter().zip(phase) {
            let m = (v - at).rem_euclid(GRID);
            let d = m.min(GRID - m);
            assert!(d > 2.0, "kept point {p:?} is {d:.1} px from a grid line");
        }
        let r = (p[0] - s.centre[0]).hypot(p[1] - s.centre[1]);
        assert!(
            (r - s.radius).abs() < 0.3,
            "point {p:?} is {:.2} px off the arc",
            r - s.radius
        );
    }
}

#[test]
fn reported_sigma_matches_the_scatter_over_seeded_trials() {
    // 20 trials of the same arc with independent noise (SNR 4.5, so that noise, not the
    // ≈ 0.05 % pixel-grid bias, dominates): z = (κ̂ − κ)/σ̂ should have RMS ≈ 1. With 20
    // trials the RMS of unit normals has a standard error of ≈ 1/√40 = 0.16, so [0.6, 1.5]
    // is a ±3 standard-error band. Without the correlation inflation σ̂ would be ≈ 1.3×
    // too small here.
    let s = scene(300.0, 50.0, 4.0, 0.2);
    let z: Vec<f64> = (0..20)
        .map(|t| {
            let (_, (kappa, sigma, _)) = trace_scene(&s, 1000 + t);
            (kappa - 1.0 / s.radius) / sigma
        })
        .collect();
    let rms = (z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64).sqrt();
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    assert!(
        (0.6..=1.5).contains(&rms),
        "z RMS {rms:.2} (mean {mean:.2}): {z:?}"
    );
}

#[test]
fn automatic_mode_finds_the_arc_and_not_the_grid() {
    let s = scene(250.0, 60.0, 5.0, 0.05);
    let img = s.render(&mut Rng::new(3));
    let feature = contrast_map(&ColorImage::from_gray(&img), Polarity::Bright, 12.0);
    let ridge = ridge_map(&feature, &ridge_scales(3.0, 10.0));
    let ends = find_tube(&ridge, 30.0).unwrap();
    let truth = [s.point(s.angles[0]), s.point(s.angles[1])];
    for p in [ends.from, ends.to] {
        let d = truth
            .iter()
            .map(|t| (t[0] - p[0]).hypot(t[1] - p[1]))
            .fold(f64::INFINITY, f64::min);
        assert!(
            d < 12.0,
            "end {p:?} is {d:.1} px from the arc's ends {truth:?}"
        );
    }
}

#[test]
fn dark_polarity_traces_a_dark_arc() {
    let s = scene(300.0, 50.0, 4.0, 0.03);
    let mut img = s.render(&mut Rng::new(5));
    for v in img.data_mut() {
        *v = 1.0 - *v;
    }
    let color = ColorImage::from_gray(&img);
    let ends = [s.point(s.angles[0]), s.point(s.angles[1])];
    let dark = ridge_map(&contrast_map(&color, Polarity::Dark, 12.0), &[2.0]);
    let trace = trace_centreline(&dark, &ends, &TraceOptions::default()).unwrap();
    let (kappa, _, _) = circle_fit(&trace.points);
    assert!((kappa * s.radius - 1.0).abs() < 0.005);
    // bright polarity sees no line there: the top-hat of the inverted image is noise
    let bright = contrast_map(&color, Polarity::Bright, 12.0);
    let c = s.point(-std::f64::consts::FRAC_PI_2);
    assert!(bright.sample(c[0], c[1]).unwrap() < 0.2);
}

#[test]
fn bad_waypoints_are_errors() {
    let ridge = ridge_map(&GrayImage::new(20, 10), &[1.0]);
    let opts = TraceOptions::default();
    assert!(matches!(
        trace_centreline(&ridge, &[[1.0, 1.0]], &opts),
        Err(FitError::TooFewWaypoints { given: 1 })
    ));
    assert!(matches!(
        trace_centreline(&ridge, &[[1.0, 1.0], [25.0, 3.0]], &opts),
        Err(FitError::PointOutside { .. })
    ));
    assert!(matches!(
        trace_centreline(&ridge, &[[1.0, 1.0], [f64::NAN, 3.0]], &opts),
        Err(FitError::PointOutside { .. })
    ));
    // a blank image has no ridge to keep
    assert!(matches!(
        trace_centreline(&ridge, &[[1.0, 1.0], [18.0, 8.0]], &opts),
        Err(FitError::WeakRidge { .. })
    ));
    assert!(matches!(
        find_tube(&ridge, 10.0),
        Err(FitError::NoTubeFound { .. })
    ));
}

#[test]
fn degenerate_images_do_not_panic() {
    for (w, h) in [(0, 0), (0, 5), (5, 0), (1, 1), (1, 7), (7, 1), (2, 2)] {
        let img = ColorImage::from_gray(&GrayImage::new(w, h));
        let ridge = ridge_map(&contrast_map(&img, Polarity::Bright, 12.0), &[1.5, 3.0]);
        assert!(find_tube(&ridge, 10.0).is_err());
        let far = [w as f64 - 1.0, h as f64 - 1.0];
        assert!(trace_centreline(&ridge, &[[0.0, 0.0], far], &TraceOptions::default()).is_err());
    }
}

#[test]
fn odd_spacings_fall_back_to_the_minimum() {
    let s = scene(300.0, 50.0, 4.0, 0.03);
    let img = s.render(&mut Rng::new(9));
    let ridge = ridge_map(
        &contrast_map(&ColorImage::from_gray(&img), Polarity::Bright, 12.0),
        &[2.0],
    );
    let ends = [s.point(s.angles[0]), s.point(s.angles[1])];
    for spacing in [0.0, -3.0, 1e-12, f64::NAN, f64::INFINITY] {
        let options = TraceOptions {
            spacing: Some(spacing),
            ..TraceOptions::default()
        };
        match trace_centreline(&ridge, &ends, &options) {
            Ok(t) => assert!(
                t.spacing >= 2.0 && t.spacing.is_finite(),
                "{spacing}: {}",
                t.spacing
            ),
            Err(e) => assert!(spacing.is_infinite(), "{spacing}: {e}"),
        }
    }
}
