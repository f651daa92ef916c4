//! Benchmarks of the externally loaded model on the three-tube fixture robot with tube
//! densities, under a tip force and gravity: a warm solve (the previous equilibrium at
//! rotations 0.02 rad away), a cold solve (torsion Newton from zero twist, then the loaded
//! Newton from that unloaded equilibrium), the 6×6 compliance, and the full search.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use ctr_mechanics::{Actuation, Load, LoadedModel, Options};
use microkin_benches::{SplitMix64, loaded_robot, nudged, random_actuation};
use nalgebra::Vector3;
use std::hint::black_box;

fn load() -> Load {
    Load {
        tip_force: Vector3::new(0.1, -0.05, 0.05),
        gravity: Vector3::new(0.0, -9.81, 0.0),
        ..Load::default()
    }
}

fn loaded(c: &mut Criterion) {
    let robot = loaded_robot().0;
    let mut rng = SplitMix64::new(2);
    let acts: Vec<Actuation> = (0..64)
        .map(|_| random_actuation(&mut rng))
        .filter(|a| robot.check(a).is_ok())
        .collect();
    let solved: Vec<_> = acts
        .iter()
        .filter_map(|a| {
            let model = LoadedModel::new(&robot, a, &load(), &Options::default()).unwrap();
            let unloaded = model.torsion().solve_zero_twist(a.rotations()).ok()?;
            let eq = model.solve_from(a.rotations(), &unloaded).ok()?;
            Some((model, a, eq))
        })
        .collect();
    let mut k = 0;
    // The targets are computed outside the timed loop.
    let targets: Vec<Vec<f64>> = solved
        .iter()
        .map(|(_, a, _)| nudged(a.rotations()))
        .collect();
    c.bench_function("ctr_loaded/warm_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (m, _, e) = &solved[k];
            m.solve_near(black_box(&targets[k]), e)
        })
    });
    c.bench_function("ctr_loaded/cold_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (m, a, _) = &solved[k];
            let unloaded = m
                .torsion()
                .solve_zero_twist(black_box(a.rotations()))
                .unwrap();
            m.solve_from(a.rotations(), &unloaded)
        })
    });
    c.bench_function("ctr_loaded/compliance_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (m, _, e) = &solved[k];
            m.compliance(black_box(e))
        })
    });
    let mut group = c.benchmark_group("ctr_loaded");
    group.sample_size(20);
    group.bench_function("search_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (m, a, _) = &solved[k];
            m.solve(black_box(a.rotations()))
        })
    });
    group.finish();
}

criterion_group!(benches, loaded);
criterion_main!(benches);
