//! Benchmarks of the 3-D scenes (`--gltf`/`--html`) against the computations they draw:
//! the three-tube torsion shape, the snapping pair's 360-point sweep and a BORA move; each
//! scene is built, encoded as GLB once and embedded in its HTML page, as the command line
//! does.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use ctr_mechanics::{Configuration, ModelKind, Options, analyse_stability, solve_shape};
use hexapod_model::{Frame, Geometry};

fn robot(text: &str) -> (ctr_mechanics::Robot, ctr_mechanics::Actuation) {
    let config: Configuration = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .unwrap();
    config.validate().unwrap()
}

/// What `--gltf F.glb --html F.html` builds: the GLB, encoded once, and the page embedding
/// it.
fn page(scene: microkin_scene::Scene) -> usize {
    let glb = scene.into_document().glb().unwrap();
    glb.len() + microkin_scene::html::page("bench", &glb).len()
}

fn scenes(c: &mut Criterion) {
    let options = Options::default();
    let (three, actuation) = robot(include_str!("../../fixtures/ctr-three-tube.ron"));
    c.bench_function("ctr shape three-tube torsion: solve", |b| {
        b.iter(|| {
            solve_shape(&three, black_box(&actuation), &ModelKind::Torsion, &options).unwrap()
        })
    });
    let shape = solve_shape(&three, &actuation, &ModelKind::Torsion, &options).unwrap();
    c.bench_function("ctr shape three-tube torsion: scene, GLB and HTML", |b| {
        b.iter(|| page(microkin_scene::shape_scene(&three, black_box(&shape), None).unwrap()))
    });
    let (pair, snap) = robot(include_str!("../../fixtures/ctr-snapping.ron"));
    let mut group = c.benchmark_group("ctr stability snapping 360 points");
    group.sample_size(10);
    group.bench_function("sweep", |b| {
        b.iter(|| analyse_stability(&pair, black_box(&snap), &options, Some(360)).unwrap())
    });
    let curve = analyse_stability(&pair, &snap, &options, Some(360))
        .unwrap()
        .curve
        .unwrap();
    group.bench_function("scene, GLB and HTML", |b| {
        b.iter(|| {
            page(
                microkin_scene::stability_scene(&pair, &snap, black_box(&curve), &options).unwrap(),
            )
        })
    });
    group.finish();
    let bora: Geometry = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(include_str!("../../fixtures/hexapod-bora-controller.ron"))
        .unwrap();
    let from = bora.from_home([-5.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let to = bora.from_home([3.0, 6.0, 2.0, 0.0, 4.0, 5.0]);
    let path = bora.straight_move(Frame::Base, &from, &to);
    c.bench_function("hexapod move BORA: validate", |b| {
        b.iter(|| bora.validate_move(black_box(&path)).unwrap())
    });
    let check = bora.validate_move(&path).unwrap();
    let unit = microkin_scene::LengthUnit::Millimetre;
    c.bench_function("hexapod move BORA: scene, GLB and HTML", |b| {
        b.iter(|| {
            let scene = microkin_scene::move_scene(&bora, black_box(&path), &check, None, unit);
            page(scene.unwrap())
        })
    });
}

criterion_group!(benches, scenes);
criterion_main!(benches);
