//! `fit image` on one 1024×768 colour image: contrast map, multi-scale ridge, minimal path,
//! refinement and filtering, and the two-section arc fit (target ≤ 200 ms).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use geometry_fit::{
    ColorImage, Polarity, TraceOptions, contrast_map, fit_arcs, ridge_map, ridge_scales,
    trace_centreline,
};
use microkin_benches::SplitMix64;
use nalgebra::Point2;

/// A gold 8-px arc then a 4-px pink arc over a dark noisy background with a bright grid,
/// like the camera images (1024×768).
fn synthetic() -> (ColorImage, [f64; 2], [f64; 2]) {
    let (w, h) = (1024_usize, 768_usize);
    let mut rng = SplitMix64::new(7);
    let (k1, k2) = (-1.0 / 900.0, -1.0 / 800.0);
    let (l1, l2) = (420.0, 480.0);
    let start = [290.0, 690.0];
    let heading = -20_f64.to_radians();
    let at = |s: f64| {
        let (k, t, p, s) = if s <= l1 {
            (k1, heading, start, s)
        } else {
            let p = [
                start[0] + ((heading + k1 * l1).sin() - heading.sin()) / k1,
                start[1] + (heading.cos() - (heading + k1 * l1).cos()) / k1,
            ];
            (k2, heading + k1 * l1, p, s - l1)
        };
        [
            p[0] + ((t + k * s).sin() - t.sin()) / k,
            p[1] + (t.cos() - (t + k * s).cos()) / k,
        ]
    };
    let mut data = vec![[0.2_f32, 0.17, 0.16]; w * h];
    for (i, px) in data.iter_mut().enumerate() {
        let (x, y) = (i % w, i / w);
        if (x + 100) % 230 < 4 || (y + 50) % 230 < 4 {
            *px = [0.75, 0.75, 0.75];
        }
    }
    // rasterise the tube by stamping discs along it
    let mut s = 0.0;
    while s <= l1 + l2 {
        let p = at(s);
        let (r, colour) = if s <= l1 {
            (4.0, [0.9, 0.75, 0.3])
        } else {
            (2.0, [0.75, 0.62, 0.62])
        };
        let (x0, y0) = (p[0].round() as i64, p[1].round() as i64);
        for dy in -5..=5_i64 {
            for dx in -5..=5_i64 {
                let (x, y) = (x0 + dx, y0 + dy);
                if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
                    continue;
                }
                if (x as f64 - p[0]).hypot(y as f64 - p[1]) <= r {
                    data[y as usize * w + x as usize] = colour;
                }
            }
        }
        s += 0.5;
    }
    for px in &mut data {
        let n = (rng.next_f64() - 0.5) as f32 * 0.1;
        *px = px.map(|v| (v + n).clamp(0.0, 1.0));
    }
    (
        ColorImage::from_vec(w, h, data).unwrap(),
        start,
        at(l1 + l2),
    )
}

fn bench(c: &mut Criterion) {
    let (image, from, to) = synthetic();
    c.bench_function("fit_image/trace_and_fit_1024x768", |b| {
        b.iter(|| {
            let feature = contrast_map(&image, Polarity::Bright, 12.0);
            let ridge = ridge_map(&feature, &ridge_scales(3.0, 12.0));
            let trace = trace_centreline(&ridge, &[from, to], &TraceOptions::default()).unwrap();
            let points: Vec<Point2<f64>> = trace
                .points
                .iter()
                .map(|p| Point2::new(p[0], p[1]))
                .collect();
            fit_arcs(&points, 2).unwrap()
        });
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
