//! Benchmarks of the arc-parameter model: the chained tip transform of three arcs, and
//! the backbone of three arcs sampled at 100 points per arc (301 samples) and at 100
//! points in all (34 per arc, 103 samples), into a reused buffer.
#![allow(clippy::expect_used, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use ctr_kinematics::{Arc, ArcChain, Directions, chain_tip};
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

fn backbone(c: &mut Criterion) {
    let mut rng = SplitMix64::new(11);
    let arcs = three_arcs(&mut rng);
    let chain = ArcChain::new(&arcs, Directions::Relative).expect("valid arcs");
    let mut out = Vec::new();
    chain.sample_into(100, &mut out);
    c.bench_function("ctr_kinematics/backbone_3_arcs_100_per_arc", |b| {
        b.iter(|| black_box(&chain).sample_into(black_box(100), &mut out))
    });
    c.bench_function("ctr_kinematics/backbone_3_arcs_34_per_arc", |b| {
        b.iter(|| black_box(&chain).sample_into(black_box(34), &mut out))
    });
    c.bench_function(
        "ctr_kinematics/chain_new_and_backbone_3_arcs_100_per_arc",
        |b| {
            b.iter(|| {
                let chain = ArcChain::new(black_box(&arcs), Directions::Relative).expect("valid");
                chain.sample_into(100, &mut out);
            })
        },
    );
}

criterion_group!(benches, tip, backbone);
criterion_main!(benches);
