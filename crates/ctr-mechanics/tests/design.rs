//! CTR design for a task (issue 18): recovery of known designs, constraint tests,
//! determinism.
#![allow(clippy::unwrap_used, missing_docs)]

use ctr_mechanics::design::{
    DesignBounds, DesignOptions, DesignTask, Material, SearchOptions, StockSize, TargetFile,
    TaskFile, design, snap_check, SnapOptions,
};
use ctr_mechanics::{ModelKind, Options, Robot, TranslationBox, Tube, solve_shape, MAX_TUBES};
use microkin_rng::SplitMix64;

fn stock() -> Vec<StockSize> {
    [(2.3e-3, 1.9e-3), (1.7e-3, 1.4e-3), (1.2e-3, 0.8e-3)]
        .iter()
        .map(|&(o, i)| StockSize { outer_diameter: o, inner_diameter: i })
        .collect()
}

fn known(sizes: &[usize], shape: &[(f64, f64, f64)]) -> Robot {
    let stock = stock();
    Robot::new(
        sizes
            .iter()
            .zip(shape)
            .map(|(&s, &(kappa, curved, straight))| Tube {
                outer_diameter: stock[s].outer_diameter,
                inner_diameter: stock[s].inner_diameter,
                youngs_modulus: 50e9,
                poisson_ratio: 0.3,
                straight_length: straight,
                curved_length: curved,
                curvature: kappa,
                density: None,
            })
            .collect(),
    )
    .unwrap()
}

/// Targets by FK of `robot` with `model` at `count` random actuations within the stroke.
fn targets(robot: &Robot, model: &ModelKind, stroke: (f64, f64), count: usize, seed: u64) -> Vec<TargetFile> {
    let mut rng = SplitMix64::new(seed);
    let b = TranslationBox::new(robot).unwrap().with_stroke(stroke.0, stroke.1);
    let n = robot.len();
    (0..count)
        .map(|_| {
            let mut t = [0.0; MAX_TUBES];
            let rotations: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
            for slot in t.iter_mut().take(n) {
                *slot = rng.uniform(0.1, 0.9);
            }
            let beta = b.translations(&b.at_fractions(&t));
            let a = robot.actuation(&rotations, &beta[..n]).unwrap();
            let shape = solve_shape(robot, &a, model, &Options::default()).unwrap();
            let p = shape.tip.translation.vector;
            TargetFile { position: [p.x, p.y, p.z], tolerance: 5e-4, direction: None, angle_tolerance: None }
        })
        .collect()
}

fn task(tubes: usize, model: &str, targets: Vec<TargetFile>, stroke: (f64, f64)) -> DesignTask {
    DesignTask::new(
        TaskFile {
            tubes,
            stock: stock(),
            material: Material { youngs_modulus: 50e9, poisson_ratio: 0.3, density: None },
            nesting_gap: Some(1e-4),
            bounds: DesignBounds {
                curvature: (0.0, 20.0),
                curved_length: (0.02, 0.08),
                straight_length: (0.05, 0.25),
                translation: stroke,
            },
            strain_limit: Some(0.06),
            model: model.to_owned(),
            targets,
            obstacles: Vec::new(),
            min_clearance: None,
        },
        None,
    )
    .unwrap()
}

#[test]
fn explore_two_tube() {
    let robot = known(&[0, 1], &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)]);
    let stroke = (-0.2, 0.0);
    let snap = snap_check(&robot, stroke, &SnapOptions::default());
    println!("known snap {snap:?}");
    let t = targets(&robot, &ModelKind::Torsion, stroke, 5, 7);
    let task = task(2, "torsion", t, stroke);
    let start = std::time::Instant::now();
    let options = DesignOptions { search: SearchOptions { population: 16, screening: 3, generations: 20, ..SearchOptions::default() }, ..DesignOptions::default() };
    let report = design(&task, &options, &|_| {}).unwrap();
    println!("{:.1} s, {} evaluations, feasible {}", start.elapsed().as_secs_f64(), report.evaluations, report.feasible);
    println!("{:?} {:?} sizes {:?}", report.margins, report.snap.method, report.sizes);
    for t in &report.targets { println!("  {} err {:.2e} S {:?}", t.reached, t.error, t.stability); }
    for t in report.robot.tubes() { println!("  {t:?}"); }
}

fn run_explore(name: &str, robot: &Robot, model: &str, kind: ModelKind, count: usize, options: DesignOptions) {
    let stroke = (-0.2, 0.0);
    let snap = snap_check(robot, stroke, &SnapOptions::default());
    println!("{name}: known snap {:.3} {:?}", snap.margin, snap.method);
    let t = targets(robot, &kind, stroke, count, 11);
    let task = task(robot.len(), model, t, stroke);
    let start = std::time::Instant::now();
    let report = design(&task, &options, &|_| {}).unwrap();
    let secs = start.elapsed().as_secs_f64();
    println!("{name}: {secs:.1} s, {} evaluations ({:.1}/s), {} generations, feasible {}", report.evaluations, report.evaluations as f64 / secs, report.generations, report.feasible);
    println!("{:?} {:?} sizes {:?}", report.margins, report.snap.method, report.sizes);
    for t in &report.targets { println!("  {} err {:.2e} S {:?}", t.reached, t.error, t.stability); }
}

#[test]
fn explore_bending_ten() {
    let robot = known(&[0, 1], &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)]);
    run_explore("bending10", &robot, "bending", ModelKind::Bending, 10, DesignOptions::default());
}

#[test]
fn explore_three() {
    let robot = known(&[0, 1, 2], &[(4.0, 0.05, 0.08), (6.0, 0.05, 0.13), (8.0, 0.04, 0.19)]);
    let options = DesignOptions { search: SearchOptions { population: 16, screening: 2, generations: 20, ..SearchOptions::default() }, ..DesignOptions::default() };
    run_explore("three", &robot, "torsion", ModelKind::Torsion, 4, options);
}
