//! Benchmarks of the hexapod models on the BORA-like geometry: inverse model, direct model
//! cold (from home) and warm (from a pose 0.05 mm / 0.05° away, as along a trajectory),
//! the Jacobian with its conditioning, and the search for every assembly mode (PI H-811).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hexapod_model::{AssemblyOptions, Geometry, Pose, SymmetricLayout};
use microkin_benches::SplitMix64;
use nalgebra::Isometry3;

fn poses(g: &Geometry, n: usize, rng: &mut SplitMix64) -> Vec<Isometry3<f64>> {
    let h = g.home();
    (0..n)
        .map(|_| {
            Pose::new(
                h.tx + rng.uniform(-15.0, 15.0),
                h.ty + rng.uniform(-15.0, 15.0),
                h.tz + rng.uniform(-8.0, 8.0),
                rng.uniform(-8.0, 8.0),
                rng.uniform(-8.0, 8.0),
                rng.uniform(-12.0, 12.0),
            )
            .to_isometry()
        })
        .collect()
}

/// PI H-811 (docs/models.md §7), from the fixture the CLI uses.
fn h811() -> Geometry {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(include_str!("../../fixtures/hexapod-h811.ron"))
        .unwrap()
}

fn models(c: &mut Criterion) {
    let g = SymmetricLayout::bora_like().build().unwrap();
    let mut rng = SplitMix64::new(11);
    let targets = poses(&g, 256, &mut rng);
    let lengths: Vec<[f64; 6]> = targets.iter().map(|p| g.readings(p)).collect();
    let nearby: Vec<Isometry3<f64>> = targets
        .iter()
        .map(|p| {
            let mut q = Pose::from_isometry(p).to_array();
            for (k, v) in q.iter_mut().enumerate() {
                *v += if k % 2 == 0 { 0.05 } else { -0.05 };
            }
            Pose::from_array(q).to_isometry()
        })
        .collect();
    let home = g.home().to_isometry();

    let mut k = 0;
    c.bench_function("hexapod_model/ik_leg_lengths", |b| {
        b.iter(|| {
            k = (k + 1) % targets.len();
            g.leg_lengths(black_box(&targets[k]))
        })
    });
    let mut k = 0;
    c.bench_function("hexapod_model/fk_cold_from_home", |b| {
        b.iter(|| {
            k = (k + 1) % lengths.len();
            g.forward(black_box(&lengths[k]), black_box(&home))
        })
    });
    let mut k = 0;
    c.bench_function("hexapod_model/fk_warm", |b| {
        b.iter(|| {
            k = (k + 1) % lengths.len();
            g.forward(black_box(&lengths[k]), black_box(&nearby[k]))
        })
    });
    let mut k = 0;
    c.bench_function("hexapod_model/jacobian_report", |b| {
        b.iter(|| {
            k = (k + 1) % targets.len();
            g.jacobian_report(black_box(&targets[k]))
        })
    });

    let h = h811();
    let rho = [2.0, 1.0, 0.5, -1.0, 0.0, 1.0];
    let mut group = c.benchmark_group("hexapod_model");
    group.sample_size(10);
    group.bench_function("fk_all_assembly_modes_h811", |b| {
        b.iter(|| h.assembly_modes(black_box(&rho), AssemblyOptions::default()))
    });
    group.finish();
}

criterion_group!(benches, models);
criterion_main!(benches);
