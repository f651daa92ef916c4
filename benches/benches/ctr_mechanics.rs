//! Benchmarks of the mechanics models on seeded three-tube robots: the bending-only tip,
//! one tip-angle IVP of the torsion model, a cold and a warm Newton solve, the full
//! multi-start equilibrium search (and the search as it was before issue 19), the
//! certified path (certificate, then one Newton solve), and a warm-started batch along a
//! trajectory.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use ctr_mechanics::{Actuation, TorsionModel, TorsionOptions, UniquenessTest, bending_tip};
use microkin_benches::{SplitMix64, nudged, random_actuation, three_tube_robot};
use std::hint::black_box;

fn actuations(rng: &mut SplitMix64, count: usize) -> Vec<Actuation> {
    (0..count).map(|_| random_actuation(rng)).collect()
}

fn bending(c: &mut Criterion) {
    let robot = three_tube_robot().0;
    let acts = actuations(&mut SplitMix64::new(1), 64);
    let mut k = 0;
    c.bench_function("ctr_mechanics/bending_tip_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % acts.len();
            bending_tip(black_box(&robot), black_box(&acts[k]))
        })
    });
}

fn torsion(c: &mut Criterion) {
    let robot = three_tube_robot().0;
    let acts: Vec<Actuation> = actuations(&mut SplitMix64::new(2), 64)
        .into_iter()
        .filter(|a| robot.check(a).is_ok())
        .collect();
    let models: Vec<TorsionModel> = acts
        .iter()
        .map(|a| TorsionModel::new(&robot, a, TorsionOptions::default()))
        .collect();
    let solved: Vec<_> = models
        .iter()
        .zip(&acts)
        .filter_map(|(m, a)| m.solve_zero_twist(a.rotations()).ok().map(|e| (m, a, e)))
        .collect();
    let mut k = 0;
    c.bench_function("ctr_mechanics/torsion_ivp_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (m, _, e) = &solved[k];
            m.evaluate(black_box(&e.tip_angles)).unwrap()
        })
    });
    c.bench_function("ctr_mechanics/torsion_cold_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (m, a, _) = &solved[k];
            m.solve_zero_twist(black_box(a.rotations()))
        })
    });
    // Warm: the previous solution at rotations 0.02 rad away (a control-loop step).
    // The targets are computed outside the timed loop.
    let targets: Vec<Vec<f64>> = solved
        .iter()
        .map(|(_, a, _)| nudged(a.rotations()))
        .collect();
    c.bench_function("ctr_mechanics/torsion_warm_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (m, _, e) = &solved[k];
            m.solve_near(black_box(&targets[k]), e)
        })
    });
    let mut group = c.benchmark_group("ctr_mechanics");
    group.sample_size(20);
    group.bench_function("torsion_search_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (m, a, _) = &solved[k];
            m.solve(black_box(a.rotations()))
        })
    });
    // The search as it was before issue 19 (one integration tolerance, no budget per start).
    let reference = TorsionOptions {
        search_tolerance: 0.0,
        search_evaluations: 0,
        ..TorsionOptions::default()
    };
    let old: Vec<TorsionModel> = acts
        .iter()
        .map(|a| TorsionModel::new(&robot, a, reference))
        .collect();
    group.bench_function("torsion_search_3_tubes_reference", |b| {
        b.iter(|| {
            k = (k + 1) % old.len();
            old[k].solve(black_box(acts[k].rotations()))
        })
    });
    // The certified path: the certificate at the rotations, then one Newton solve from
    // zero twist (on the actuations where it certifies).
    let certified: Vec<(&TorsionModel, &Actuation)> = models
        .iter()
        .zip(&acts)
        .filter(|(_, a)| UniquenessTest::new(&robot, a).at(a.rotations()))
        .collect();
    group.bench_function("torsion_certified_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % certified.len();
            let (m, a) = certified[k];
            let test = UniquenessTest::new(&robot, black_box(a));
            test.at(a.rotations())
                .then(|| m.solve_zero_twist(a.rotations()))
        })
    });
    // Batch: 100 rows along a rotation trajectory, warm-started row to row (one core).
    let act = &acts[0];
    let model = TorsionModel::new(&robot, act, TorsionOptions::default());
    let rows: Vec<Vec<f64>> = (0..100)
        .map(|j| {
            let t = j as f64 / 99.0;
            vec![0.0, 2.0 * t, 4.0 * t]
        })
        .collect();
    group.bench_function("torsion_batch_100_rows_warm", |b| {
        b.iter_batched(
            || model.solve_zero_twist(&rows[0]).unwrap(),
            |first| {
                let mut prev = first;
                for r in &rows[1..] {
                    prev = model.solve_near(r, &prev).unwrap();
                }
                prev
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

criterion_group!(benches, bending, torsion);
criterion_main!(benches);
