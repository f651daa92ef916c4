//! Benchmarks of the arc-parameter model: the chained tip transform of three arcs.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use ctr_kinematics::{Arc, Directions, chain_tip};
use microkin_benches::SplitMix64;
use std::hint::black_box;

fn three_arcs(rng: &mut SplitMix64) -> [Arc; 3] {
    [0, 1, 2].map(|_| {
        Arc::new(
            rng.uniform(0.0, 20.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(0.01, 0.08),
        )
    })
}

fn tip(c: &mut Criterion) {
    let mut rng = SplitMix64::new(7);
    let arcs = three_arcs(&mut rng);
    c.bench_function("ctr_kinematics/chain_tip_3_arcs", |b| {
        b.iter(|| chain_tip(black_box(&arcs), Directions::Relative))
    });
}

criterion_group!(benches, tip);
criterion_main!(benches);
