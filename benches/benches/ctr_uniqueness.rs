//! Benchmarks of the uniqueness certificate on the fixture robots at seeded actuations
//! spread over the whole actuation space: the cheap forms (every rotation at these
//! translations; at these rotations) and the full certificate with both margins, beside
//! one torsion solve (`ctr_mechanics/torsion_cold_3_tubes`) they are meant to replace a
//! search in front of.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use ctr_mechanics::{Actuation, ActuationSpace, Robot, UniquenessTest};
use microkin_benches::{SplitMix64, three_tube_robot, two_tube_robot};
use std::hint::black_box;

fn actuations(robot: &Robot, seed: u64, count: usize) -> Vec<Actuation> {
    let space = ActuationSpace::new(robot).unwrap();
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|_| {
            let unit: Vec<f64> = (0..space.dimension()).map(|_| rng.next_f64()).collect();
            space.actuation(&unit)
        })
        .collect()
}

fn certificate(c: &mut Criterion) {
    for (label, robot) in [
        ("2_tubes", two_tube_robot().0),
        ("3_tubes", three_tube_robot().0),
    ] {
        let acts = actuations(&robot, 19, 64);
        let mut k = 0;
        c.bench_function(&format!("ctr_uniqueness/every_rotation_{label}"), |b| {
            b.iter(|| {
                k = (k + 1) % acts.len();
                UniquenessTest::new(black_box(&robot), black_box(&acts[k])).every_rotation()
            })
        });
        c.bench_function(&format!("ctr_uniqueness/at_rotations_{label}"), |b| {
            b.iter(|| {
                k = (k + 1) % acts.len();
                let a = &acts[k];
                UniquenessTest::new(black_box(&robot), black_box(a)).at(a.rotations())
            })
        });
        c.bench_function(&format!("ctr_uniqueness/certificate_{label}"), |b| {
            b.iter(|| {
                k = (k + 1) % acts.len();
                let a = &acts[k];
                UniquenessTest::new(black_box(&robot), black_box(a)).certificate(a.rotations())
            })
        });
    }
}

criterion_group!(benches, certificate);
criterion_main!(benches);
