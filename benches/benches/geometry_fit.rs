//! Benchmarks of circle and arc fitting on seeded noisy arcs of 100 points, and the large
//! inputs of issue 20: Kåsa on 10⁶ points (one streaming pass) and the section rule on
//! 10⁵ ordered points (prefix-sum breakpoint search, normal equations without a Jacobian).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use geometry_fit::{
    Method, RobustOptions, SectionOptions, fit_arcs, fit_circle, fit_circle_robust, fit_sections,
};
use microkin_benches::SplitMix64;
use nalgebra::Point2;
use std::hint::black_box;

/// 100 points on a 60° arc of radius 50 with uniform noise of ±0.05.
fn arc(rng: &mut SplitMix64) -> Vec<Point2<f64>> {
    (0..100)
        .map(|i| {
            let a = 0.3 + 60f64.to_radians() * i as f64 / 99.0;
            let r = 50.0 + rng.uniform(-0.05, 0.05);
            Point2::new(10.0 + r * a.cos(), -4.0 + r * a.sin())
        })
        .collect()
}

fn circles(c: &mut Criterion) {
    let points = arc(&mut SplitMix64::new(4));
    for method in Method::ALL {
        c.bench_function(&format!("geometry_fit/{}_100_points", method.name()), |b| {
            b.iter(|| fit_circle(black_box(&points), method).unwrap())
        });
    }
    let mut bad = points.clone();
    for i in [5, 40, 77] {
        bad[i].x += 3.0;
    }
    c.bench_function("geometry_fit/robust_100_points_3_outliers", |b| {
        b.iter(|| fit_circle_robust(black_box(&bad), &RobustOptions::default()).unwrap())
    });
}

fn arcs(c: &mut Criterion) {
    let mut rng = SplitMix64::new(5);
    // 30 straight then 70 curved points along a tube.
    let points: Vec<Point2<f64>> = (0..100)
        .map(|i| {
            let s = i as f64 * 0.5;
            let (x, y) = if s <= 15.0 {
                (s, 0.0)
            } else {
                let u = s - 15.0;
                (
                    15.0 + (0.04 * u).sin() / 0.04,
                    (1.0 - (0.04 * u).cos()) / 0.04,
                )
            };
            Point2::new(x + rng.uniform(-0.02, 0.02), y + rng.uniform(-0.02, 0.02))
        })
        .collect();
    c.bench_function("geometry_fit/arcs_2_sections_100_points", |b| {
        b.iter(|| fit_arcs(black_box(&points), 2).unwrap())
    });
}

/// 30 straight then 70 curved units with `n` points, σ = 0.02.
fn tube(n: usize, rng: &mut SplitMix64) -> Vec<Point2<f64>> {
    (0..n)
        .map(|i| {
            let s = 60.0 * i as f64 / (n - 1) as f64;
            let (x, y) = if s <= 20.0 {
                (s, 0.0)
            } else {
                let u = s - 20.0;
                (
                    20.0 + (0.04 * u).sin() / 0.04,
                    (1.0 - (0.04 * u).cos()) / 0.04,
                )
            };
            Point2::new(x + 0.02 * rng.normal(), y + 0.02 * rng.normal())
        })
        .collect()
}

fn large(c: &mut Criterion) {
    let mut rng = SplitMix64::new(6);
    let million: Vec<Point2<f64>> = (0..1_000_000)
        .map(|i| {
            let a = 1.5 * i as f64 / 999_999.0;
            let r = 50.0 + 0.05 * rng.normal();
            Point2::new(r * a.cos(), r * a.sin())
        })
        .collect();
    c.bench_function("geometry_fit/kasa_1m_points", |b| {
        b.iter(|| fit_circle(black_box(&million), Method::Kasa).unwrap())
    });
    let points = tube(100_000, &mut rng);
    c.bench_function("geometry_fit/sections_auto_100k_points", |b| {
        b.iter(|| fit_sections(black_box(&points), &SectionOptions::default()).unwrap())
    });
}

criterion_group! {
    name = large_inputs;
    config = Criterion::default().sample_size(10);
    targets = large
}
criterion_group!(benches, circles, arcs);
criterion_main!(benches, large_inputs);
