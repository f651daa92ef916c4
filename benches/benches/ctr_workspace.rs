//! Benchmarks of the workspace and clearance layer: one workspace sample (Sobol point →
//! feasible actuation → bending tip) of the three-tube fixture robot, one torsion-model
//! sample of a two-tube robot, one clearance query of a sampled backbone (51 points)
//! against a 3200-triangle tissue-like sheet that cuts the robot or clears it, and the
//! voxel volume of 100 000 points.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use ctr_mechanics::{
    Actuation, ActuationSpace, BendingShape, ModelKind, Obstacles, Options, PointSequence,
    Sequence, VoxelVolume, Workspace,
};
use microkin_benches::{SplitMix64, random_actuation, three_tube_robot, two_tube_robot};
use nalgebra::Point3;
use std::hint::black_box;

/// A wavy sheet z = z0 + 0.01 sin(40x) cos(40y) over [−0.1, 0.1]², 40 × 40 quads.
fn sheet(z0: f64) -> Obstacles {
    let n = 40;
    let mut vertices = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let x = -0.1 + 0.2 * i as f64 / n as f64;
            let y = -0.1 + 0.2 * j as f64 / n as f64;
            vertices.push(Point3::new(
                x,
                y,
                z0 + 0.01 * (40.0 * x).sin() * (40.0 * y).cos(),
            ));
        }
    }
    let mut triangles = Vec::new();
    let at = |i: u32, j: u32| i * (n + 1) + j;
    for i in 0..n {
        for j in 0..n {
            triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    Obstacles::new(vertices, triangles).unwrap()
}

fn workspace(c: &mut Criterion) {
    let robot = three_tube_robot().0;
    let space = ActuationSpace::new(&robot).unwrap();
    let dim = space.dimension();
    let bending = Workspace::new(
        &robot,
        space,
        PointSequence::new(Sequence::Sobol, dim),
        &ModelKind::Bending,
        &Options::default(),
    );
    let mut i = 0u64;
    c.bench_function("ctr_workspace/bending_sample_3_tubes", |b| {
        b.iter(|| {
            i = (i + 1) % 4096;
            bending.evaluate(black_box(i)).unwrap().tip
        })
    });
    let (two, _) = two_tube_robot();
    let space = ActuationSpace::new(&two).unwrap();
    let dim = space.dimension();
    let torsion = Workspace::new(
        &two,
        space,
        PointSequence::new(Sequence::Sobol, dim),
        &ModelKind::Torsion,
        &Options::default(),
    );
    let mut group = c.benchmark_group("ctr_workspace");
    group.sample_size(20);
    let mut k = 0u64;
    group.bench_function("torsion_sample_2_tubes", |b| {
        b.iter(|| {
            k = (k + 1) % 256;
            torsion.evaluate(black_box(k)).is_ok()
        })
    });
    group.finish();
}

fn clearance(c: &mut Criterion) {
    let robot = three_tube_robot().0;
    let mut rng = SplitMix64::new(5);
    let cases: Vec<(Actuation, Vec<ctr_mechanics::BackbonePoint>)> = (0..32)
        .map(|_| {
            let act = random_actuation(&mut rng);
            let backbone = BendingShape::new(&robot, &act).unwrap().backbone(10);
            (act, backbone)
        })
        .collect();
    // The sheet at z0 = 0.12 cuts most of these robots; at 0.25 it clears them all.
    for (name, z0) in [("crossing", 0.12), ("clear", 0.25)] {
        let mesh = sheet(z0);
        let mut k = 0;
        c.bench_function(
            &format!("ctr_workspace/clearance_3_tubes_3200_triangles_{name}"),
            |b| {
                b.iter(|| {
                    k = (k + 1) % cases.len();
                    let (act, backbone) = &cases[k];
                    mesh.clearance(&robot, act, black_box(backbone))
                        .unwrap()
                        .distance
                })
            },
        );
    }
    let mut rng = SplitMix64::new(9);
    let points: Vec<Point3<f64>> = (0..100_000)
        .map(|_| {
            Point3::new(
                rng.uniform(-0.05, 0.05),
                rng.uniform(-0.05, 0.05),
                rng.uniform(0.0, 0.2),
            )
        })
        .collect();
    let mut group = c.benchmark_group("ctr_workspace");
    group.sample_size(20);
    group.bench_function("voxel_volume_100k_points", |b| {
        b.iter(|| VoxelVolume::of(black_box(&points), 4e-3).voxels)
    });
    group.finish();
}

criterion_group!(benches, workspace, clearance);
criterion_main!(benches);
