//! Benchmarks of the tip-pose Jacobians and inverse kinematics on seeded three-tube
//! robots (the fixture's tubes): the analytic bending-only Jacobian, the torsion Jacobian
//! (one variational IVP at an equilibrium, 1e-10 tolerance), and one IK solve of each
//! model to a reachable target (the tip of another random feasible actuation) from the
//! fixture's actuation.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use ctr_mechanics::{
    Actuation, Equilibrium, IkOptions, IkTarget, InverseKinematics, Load, ModelKind, Options,
    Robot, TorsionModel, TorsionOptions, TranslationBox, bending_jacobian, bending_tip,
    torsion_jacobian,
};
use microkin_benches::{SplitMix64, loaded_robot, three_tube_robot};
use nalgebra::Vector3;
use std::hint::black_box;

/// Uniformly random feasible actuations.
fn actuations(robot: &Robot, rng: &mut SplitMix64, count: usize) -> Vec<Actuation> {
    let bounds = TranslationBox::new(robot).unwrap();
    (0..count)
        .map(|_| {
            let mut t = [0.0; 6];
            for v in t.iter_mut().take(3) {
                *v = rng.uniform(0.0, 1.0);
            }
            let beta = bounds.translations(&bounds.at_fractions(&t));
            let rotations: Vec<f64> = (0..3)
                .map(|_| rng.uniform(-std::f64::consts::PI, std::f64::consts::PI))
                .collect();
            Actuation::new(&rotations, &beta[..3]).unwrap()
        })
        .collect()
}

fn home() -> Actuation {
    Actuation::new(&[0.0, 2.0, 4.0], &[-0.05, -0.07, -0.09]).unwrap()
}

fn jacobians(c: &mut Criterion) {
    let robot = three_tube_robot().0;
    let acts = actuations(&robot, &mut SplitMix64::new(1), 64);
    let mut k = 0;
    c.bench_function("ctr_ik/bending_jacobian_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % acts.len();
            bending_jacobian(black_box(&robot), black_box(&acts[k]))
        })
    });
    let solved: Vec<(Actuation, Equilibrium)> = acts
        .iter()
        .filter_map(|a| {
            let model = TorsionModel::new(&robot, a, TorsionOptions::default());
            model.solve(a.rotations()).ok().map(|s| (*a, s.equilibrium))
        })
        .collect();
    c.bench_function("ctr_ik/torsion_jacobian_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % solved.len();
            let (a, eq) = &solved[k];
            torsion_jacobian(&robot, black_box(a), black_box(&eq.tip_angles), 1e-10).unwrap()
        })
    });
}

fn inverse(c: &mut Criterion) {
    let robot = three_tube_robot().0;
    let targets: Vec<IkTarget> = actuations(&robot, &mut SplitMix64::new(3), 64)
        .iter()
        .map(|a| IkTarget {
            position: bending_tip(&robot, a).translation.vector,
            direction: None,
        })
        .collect();
    let start = home();
    let ik = InverseKinematics::new(
        &robot,
        &ModelKind::Bending,
        &Options::default(),
        IkOptions::default(),
    )
    .unwrap();
    let mut k = 0;
    c.bench_function("ctr_ik/ik_bending_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % targets.len();
            ik.solve(black_box(&targets[k]), &start).unwrap()
        })
    });
    let torsion = InverseKinematics::new(
        &robot,
        &ModelKind::Torsion,
        &Options::default(),
        IkOptions::default(),
    )
    .unwrap();
    let mut group = c.benchmark_group("ctr_ik");
    group.sample_size(10);
    group.bench_function("ik_torsion_3_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % targets.len();
            torsion.solve(black_box(&targets[k]), &start)
        })
    });
    // Under gravity (the fixture's tubes with densities): same targets, loaded model.
    let loaded_robot = loaded_robot().0;
    let gravity = Load {
        gravity: Vector3::new(0.0, -9.81, 0.0),
        ..Load::default()
    };
    let loaded = InverseKinematics::new(
        &loaded_robot,
        &ModelKind::Loaded(gravity),
        &Options::default(),
        IkOptions::default(),
    )
    .unwrap();
    group.bench_function("ik_loaded_3_tubes_gravity", |b| {
        b.iter(|| {
            k = (k + 1) % targets.len();
            loaded.solve(black_box(&targets[k]), &start)
        })
    });
    group.finish();
}

criterion_group!(benches, jacobians, inverse);
criterion_main!(benches);
