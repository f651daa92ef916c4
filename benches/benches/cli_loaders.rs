//! Benchmarks of the CLI's file loaders (`microkin_app::inputs`): a point CSV of 10⁶ rows
//! (issue 20: `fit circle` on 10⁶ points within 1 s, parsing included) and the bundled
//! three-tube robot RON file.
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use microkin_app::inputs::Loader;
use microkin_benches::SplitMix64;
use std::fmt::Write;
use std::hint::black_box;

/// `x,y` header and `rows` noisy points of a circle, 9 decimals (about 24 bytes a row).
fn points_csv(rows: usize) -> String {
    let mut rng = SplitMix64::new(11);
    let mut text = String::from("x,y\n");
    for _ in 0..rows {
        let t = rng.uniform(0.0, std::f64::consts::TAU);
        let (x, y) = (3.0 + 2.0 * t.cos(), -1.0 + 2.0 * t.sin());
        let _ = writeln!(text, "{:.9},{:.9}", x + rng.uniform(-0.01, 0.01), y);
    }
    text
}

fn loaders(c: &mut Criterion) {
    let csv = points_csv(1_000_000);
    let mut group = c.benchmark_group("cli_loaders");
    group.sample_size(10);
    group.bench_function("points_csv_1e6_rows", |b| {
        b.iter(|| Loader::Points.load(black_box(csv.as_bytes())).unwrap())
    });
    group.finish();
    let robot = include_bytes!("../../fixtures/ctr-three-tube.ron");
    c.bench_function("cli_loaders/robot_ron_three_tubes", |b| {
        b.iter(|| Loader::Robot.load(black_box(robot)).unwrap())
    });
}

criterion_group!(benches, loaders);
criterion_main!(benches);
