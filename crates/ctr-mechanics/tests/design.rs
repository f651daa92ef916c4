//! CTR design for a task (issue 18): recovery of known two- and three-tube designs from
//! targets made by FK at random stable actuations, verified independently; impossible
//! tasks; the constraint tests (strain, snapping pair, nesting); determinism across thread
//! counts; task validation by field path.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use ctr_mechanics::design::{
    DesignBounds, DesignOptions, DesignReport, DesignTask, Material, SearchOptions, SnapMethod,
    SnapOptions, StockSize, TargetFile, TaskFile, design, evaluate, nesting_margin, snap_check,
    strain_curvature_limit,
};
use ctr_mechanics::{
    MAX_TUBES, ModelKind, Obstacles, Options, Robot, TorsionModel, TorsionOptions, TranslationBox,
    Tube, UniquenessTest, pair_stability, solve_shape,
};
use microkin_rng::SplitMix64;
use nalgebra::Point3;

const STROKE: (f64, f64) = (-0.2, 0.0);

fn stock() -> Vec<StockSize> {
    [(2.3e-3, 1.9e-3), (1.7e-3, 1.4e-3), (1.2e-3, 0.8e-3)]
        .iter()
        .map(|&(o, i)| StockSize {
            outer_diameter: o,
            inner_diameter: i,
        })
        .collect()
}

/// A robot of stock `sizes` with (κ, curved, straight) per tube.
fn known(sizes: &[usize], shape: &[(f64, f64, f64)]) -> Robot {
    let stock = stock();
    Robot::new(
        sizes
            .iter()
            .zip(shape)
            .map(|(&s, &(curvature, curved_length, straight_length))| Tube {
                outer_diameter: stock[s].outer_diameter,
                inner_diameter: stock[s].inner_diameter,
                youngs_modulus: 50e9,
                poisson_ratio: 0.3,
                straight_length,
                curved_length,
                curvature,
                density: None,
            })
            .collect(),
    )
    .unwrap()
}

/// Targets by FK of `robot` with `model` at `count` seeded random actuations in the stroke
/// (every one a stable equilibrium: the known designs are snap-free).
fn fk_targets(robot: &Robot, model: &ModelKind, count: usize, seed: u64) -> Vec<TargetFile> {
    let mut rng = SplitMix64::new(seed);
    let b = TranslationBox::new(robot)
        .unwrap()
        .with_stroke(STROKE.0, STROKE.1);
    let n = robot.len();
    (0..count)
        .map(|_| {
            let rotations: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let mut t = [0.0; MAX_TUBES];
            for slot in t.iter_mut().take(n) {
                *slot = rng.uniform(0.1, 0.9);
            }
            let beta = b.translations(&b.at_fractions(&t));
            let a = robot.actuation(&rotations, &beta[..n]).unwrap();
            let shape = solve_shape(robot, &a, model, &Options::default()).unwrap();
            if let Some(eq) = &shape.equilibrium {
                assert!(eq.stability > 0.0);
            }
            let p = shape.tip.translation.vector;
            TargetFile {
                position: [p.x, p.y, p.z],
                tolerance: 5e-4,
                direction: None,
                angle_tolerance: None,
            }
        })
        .collect()
}

fn task_file(tubes: usize, model: &str, targets: Vec<TargetFile>) -> TaskFile {
    TaskFile {
        tubes,
        stock: stock(),
        material: Material {
            youngs_modulus: 50e9,
            poisson_ratio: 0.3,
            density: None,
        },
        nesting_gap: Some(1e-4),
        bounds: DesignBounds {
            curvature: (0.0, 20.0),
            curved_length: (0.02, 0.08),
            straight_length: (0.05, 0.25),
            translation: STROKE,
        },
        strain_limit: Some(0.06),
        model: model.to_owned(),
        targets,
        obstacles: Vec::new(),
        min_clearance: None,
    }
}

fn small(population: usize, screening: usize, generations: usize) -> DesignOptions {
    DesignOptions {
        search: SearchOptions {
            population,
            screening,
            generations,
            ..SearchOptions::default()
        },
        ..DesignOptions::default()
    }
}

/// Independent checks of a feasible design: each target's tip re-solved by the task's
/// model at the reported actuation within 0.5 mm; the strain limit; snap-free by the
/// design test at every target's translations (two tubes) or the certificate (more).
fn verify_independently(task: &DesignTask, report: &DesignReport) {
    assert!(report.feasible, "{report:#?}");
    for (k, t) in report.targets.iter().enumerate() {
        report.robot.check(&t.actuation).unwrap();
        let shape = solve_shape(
            &report.robot,
            &t.actuation,
            &task.model,
            &Options::default(),
        )
        .unwrap();
        let error = (shape.tip.translation.vector - task.targets[k].position).norm();
        assert!(error <= 5e-4, "target {k}: {error}");
        let torsion = TorsionModel::new(&report.robot, &t.actuation, TorsionOptions::default())
            .solve(t.actuation.rotations())
            .unwrap();
        assert_eq!(torsion.equilibria.len(), 1, "target {k}: not unique");
        assert!(torsion.equilibrium.stability > 0.0);
        if report.robot.len() == 2 {
            assert!(
                pair_stability(&report.robot, &t.actuation)
                    .iter()
                    .all(|p| p.snap_free())
            );
        } else {
            assert!(UniquenessTest::new(&report.robot, &t.actuation).every_rotation());
        }
    }
    for tube in report.robot.tubes() {
        assert!(tube.curvature <= strain_curvature_limit(tube.outer_diameter, 0.06) + 1e-12);
    }
    assert!(report.snap.snap_free() && report.margins.snap > 0.0);
    assert!(report.margins.strain.unwrap() >= 0.0);
    assert!(report.margins.nesting.unwrap() >= 0.0);
}

#[test]
fn recovers_a_two_tube_design_with_the_torsion_model() {
    let robot = known(&[0, 2], &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)]);
    assert!(snap_check(&robot, STROKE, &SnapOptions::default()).snap_free());
    let targets = fk_targets(&robot, &ModelKind::Torsion, 3, 7);
    let task = DesignTask::new(task_file(2, "torsion", targets), None).unwrap();
    let report = design(&task, &small(12, 2, 10), &|_| {}).unwrap();
    verify_independently(&task, &report);
    assert_eq!(report.snap.method, SnapMethod::PairTest);
}

#[test]
fn recovers_a_three_tube_design_with_the_bending_model() {
    let robot = known(
        &[0, 1, 2],
        &[(4.0, 0.05, 0.08), (6.0, 0.05, 0.13), (8.0, 0.04, 0.19)],
    );
    assert!(snap_check(&robot, STROKE, &SnapOptions::default()).snap_free());
    let targets = fk_targets(&robot, &ModelKind::Bending, 4, 11);
    let task = DesignTask::new(task_file(3, "bending", targets), None).unwrap();
    let report = design(&task, &small(12, 2, 15), &|_| {}).unwrap();
    verify_independently(&task, &report);
    assert_eq!(report.sizes, vec![0, 1, 2]);
}

/// The acceptance run of the three-tube torsion design (minutes; numbers in docs/benchmarks.md).
#[test]
#[ignore = "acceptance timing: a three-tube torsion design (about a minute)"]
fn recovers_a_three_tube_design_with_the_torsion_model() {
    let robot = known(
        &[0, 1, 2],
        &[(4.0, 0.05, 0.08), (6.0, 0.05, 0.13), (8.0, 0.04, 0.19)],
    );
    let targets = fk_targets(&robot, &ModelKind::Torsion, 4, 11);
    let task = DesignTask::new(task_file(3, "torsion", targets), None).unwrap();
    let start = std::time::Instant::now();
    let report = design(&task, &small(16, 2, 20), &|_| {}).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "three-tube torsion: {seconds:.1} s, {} evaluations ({:.1}/s)",
        report.evaluations,
        report.evaluations as f64 / seconds
    );
    verify_independently(&task, &report);
}

/// The acceptance run of a two-tube, ten-target bending design.
#[test]
#[ignore = "acceptance timing: a two-tube ten-target bending design (seconds)"]
fn designs_two_tubes_for_ten_bending_targets() {
    let robot = known(&[0, 1], &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)]);
    let targets = fk_targets(&robot, &ModelKind::Bending, 10, 11);
    let task = DesignTask::new(task_file(2, "bending", targets), None).unwrap();
    let start = std::time::Instant::now();
    let report = design(&task, &DesignOptions::default(), &|_| {}).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "two-tube bending, 10 targets: {seconds:.1} s, {} evaluations ({:.1}/s)",
        report.evaluations,
        report.evaluations as f64 / seconds
    );
    verify_independently(&task, &report);
}

#[test]
fn a_target_beyond_reach_is_reported_missed() {
    let robot = known(&[0, 2], &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)]);
    let mut targets = fk_targets(&robot, &ModelKind::Bending, 2, 3);
    // Every tube is at most 0.33 m long: 1 m ahead is out of reach.
    targets.push(TargetFile {
        position: [0.0, 0.0, 1.0],
        tolerance: 5e-4,
        direction: None,
        angle_tolerance: None,
    });
    let task = DesignTask::new(task_file(2, "bending", targets), None).unwrap();
    let report = design(&task, &small(8, 1, 3), &|_| {}).unwrap();
    assert!(!report.feasible);
    assert!(report.missed().contains(&2), "{:?}", report.missed());
    assert!(report.targets[2].error > 0.5);
}

/// A closed cube (edge 2h, centred at `c`) as obstacles.
fn cube(c: [f64; 3], h: f64) -> Obstacles {
    let mut vertices = Vec::new();
    for k in 0..8 {
        let s = |bit: usize| if k >> bit & 1 == 1 { h } else { -h };
        vertices.push(Point3::new(c[0] + s(0), c[1] + s(1), c[2] + s(2)));
    }
    let faces = [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ];
    let triangles = faces
        .iter()
        .flat_map(|f| [[f[0], f[1], f[2]], [f[0], f[2], f[3]]])
        .collect();
    Obstacles::new(vertices, triangles).unwrap()
}

#[test]
fn a_target_inside_an_obstacle_is_reported_missed() {
    let robot = known(&[0, 2], &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)]);
    let targets = fk_targets(&robot, &ModelKind::Bending, 2, 3);
    let inside = targets[1].position;
    let mut file = task_file(2, "bending", targets);
    file.min_clearance = Some(0.0);
    file.obstacles = vec!["cube.obj".to_owned()];
    let task = DesignTask::new(file, Some(cube(inside, 0.004))).unwrap();
    let report = design(&task, &small(8, 1, 3), &|_| {}).unwrap();
    assert!(!report.feasible);
    assert!(report.missed().contains(&1), "{:?}", report.missed());
}

#[test]
fn the_strain_bound_rejects_an_overbent_tube() {
    let limit = strain_curvature_limit(2.3e-3, 0.06);
    let task = DesignTask::new(
        task_file(
            2,
            "bending",
            fk_targets(
                &known(&[0, 2], &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)]),
                &ModelKind::Bending,
                1,
                3,
            ),
        ),
        None,
    )
    .unwrap();
    let overbent = known(&[0, 2], &[(1.1 * limit, 0.05, 0.1), (5.0, 0.05, 0.15)]);
    let e = evaluate(&task, overbent, &[0, 2], 0.0, &[], &Default::default());
    let strain = e.strain.unwrap();
    assert!((strain - (1.0 - 1.1)).abs() < 1e-12, "{strain}");
    assert!(e.score.constraints > 0.0 && !e.score.feasible());
    // The search's own bounds never exceed the strain limit of the stock size.
    assert!((task.curvature_limit(0) - 20.0_f64.min(limit)).abs() < 1e-12);
    assert!(task.curvature_limit(2) <= strain_curvature_limit(1.2e-3, 0.06));
}

#[test]
fn a_known_snapping_pair_is_rejected_with_a_negative_margin() {
    // Curved parts fully overlapping over the stroke, λ well beyond λ*.
    let snapping = known(&[0, 2], &[(18.0, 0.08, 0.05), (18.0, 0.08, 0.05)]);
    let check = snap_check(&snapping, STROKE, &SnapOptions::default());
    assert!(!check.snap_free() && check.margin < 0.0, "{check:?}");
    let pairs = pair_stability(&snapping, &check.worst);
    assert!(pairs[0].lambda > pairs[0].lambda_critical);
    assert!((check.margin - pairs[0].margin()).abs() < 1e-12);
    // The S-curve folds there: an independent witness.
    let model = TorsionModel::new(&snapping, &check.worst, TorsionOptions::default());
    assert!(ctr_mechanics::has_fold(
        &ctr_mechanics::s_curve(&model, 200).unwrap()
    ));
    let task = DesignTask::new(
        task_file(
            2,
            "bending",
            Vec::from([TargetFile {
                position: [0.0, 0.0, 0.1],
                tolerance: 5e-4,
                direction: None,
                angle_tolerance: None,
            }]),
        ),
        None,
    )
    .unwrap();
    let e = evaluate(&task, snapping, &[0, 2], 0.0, &[], &Default::default());
    assert!((e.score.constraints + check.margin).abs() < 1e-9 && e.targets.is_empty());
    // A mild pair is snap-free with a positive margin over the same stroke.
    let mild = known(&[0, 2], &[(3.0, 0.04, 0.05), (3.0, 0.04, 0.05)]);
    assert!(snap_check(&mild, STROKE, &SnapOptions::default()).margin > 0.0);
}

#[test]
fn the_snap_margin_over_the_stroke_is_the_least_at_any_translation() {
    let robot = known(&[0, 2], &[(12.0, 0.06, 0.08), (12.0, 0.06, 0.12)]);
    let check = snap_check(&robot, STROKE, &SnapOptions::default());
    let b = TranslationBox::new(&robot)
        .unwrap()
        .with_stroke(STROKE.0, STROKE.1);
    let mut rng = SplitMix64::new(5);
    for _ in 0..500 {
        let t = [rng.next_f64(), rng.next_f64(), 0.0, 0.0, 0.0, 0.0];
        let beta = b.translations(&b.at_fractions(&t));
        let a = robot.actuation(&[0.0, 0.0], &beta[..2]).unwrap();
        let m = pair_stability(&robot, &a)
            .iter()
            .map(|p| p.margin())
            .fold(1.0, f64::min);
        assert!(
            check.margin <= m + 2e-3,
            "{} > {m} at {beta:?}",
            check.margin
        );
    }
}

#[test]
fn nesting_is_violated_by_a_wrong_diameter() {
    let fits = known(&[0, 1], &[(5.0, 0.05, 0.1), (5.0, 0.05, 0.15)]);
    assert!((nesting_margin(&fits, 1e-4).unwrap() - 1e-4).abs() < 1e-12);
    let mut tubes = fits.tubes().to_vec();
    tubes[1].outer_diameter = 1.85e-3; // 0.05 mm play, gap 0.1 mm
    let tight = Robot::new(tubes).unwrap();
    assert!(nesting_margin(&tight, 1e-4).unwrap() < 0.0);
    // The stock sets never pair sizes that do not nest; with none the task is refused.
    let mut file = task_file(3, "bending", fk_targets(&fits, &ModelKind::Bending, 1, 1));
    let task = DesignTask::new(file.clone(), None).unwrap();
    assert_eq!(task.stock_sets(), vec![vec![0, 1, 2]]);
    file.nesting_gap = Some(3e-4);
    let err = DesignTask::new(file, None).unwrap_err();
    assert_eq!(err.field, "stock");
}

#[test]
fn the_same_seed_gives_the_same_design_on_any_number_of_threads() {
    let robot = known(&[0, 2], &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)]);
    let targets = fk_targets(&robot, &ModelKind::Bending, 3, 9);
    let task = DesignTask::new(task_file(2, "bending", targets), None).unwrap();
    let options = small(8, 1, 4);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| design(&task, &options, &|_| {}).unwrap())
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.robot, two.robot);
    assert_eq!(one.evaluations, two.evaluations);
    for (a, b) in one.targets.iter().zip(&two.targets) {
        assert_eq!(a.actuation, b.actuation);
    }
}

/// One change to a task file.
type Edit = Box<dyn Fn(&mut TaskFile)>;

#[test]
fn task_errors_name_the_field_path() {
    let base = task_file(
        2,
        "bending",
        fk_targets(
            &known(&[0, 2], &[(8.0, 0.05, 0.1), (10.0, 0.05, 0.15)]),
            &ModelKind::Bending,
            2,
            1,
        ),
    );
    let cases: Vec<(&str, Edit)> = vec![
        ("tubes", Box::new(|f| f.tubes = 0)),
        (
            "stock[1].inner_diameter",
            Box::new(|f| f.stock[1].inner_diameter = 2e-3),
        ),
        (
            "material.poisson_ratio",
            Box::new(|f| f.material.poisson_ratio = 0.5),
        ),
        ("nesting_gap", Box::new(|f| f.nesting_gap = Some(f64::NAN))),
        (
            "bounds.curvature",
            Box::new(|f| f.bounds.curvature = (5.0, 1.0)),
        ),
        (
            "bounds.translation",
            Box::new(|f| f.bounds.translation = (-0.1, 0.05)),
        ),
        ("strain_limit", Box::new(|f| f.strain_limit = Some(1.5))),
        ("model", Box::new(|f| f.model = "loaded".to_owned())),
        ("targets", Box::new(|f| f.targets.clear())),
        (
            "targets[1].tolerance",
            Box::new(|f| f.targets[1].tolerance = 0.0),
        ),
        (
            "targets[0].position.y",
            Box::new(|f| f.targets[0].position[1] = f64::INFINITY),
        ),
        (
            "targets[1].direction",
            Box::new(|f| {
                f.targets[1].direction = Some([0.0; 3]);
                f.targets[1].angle_tolerance = Some(0.1);
            }),
        ),
        (
            "targets[0].angle_tolerance",
            Box::new(|f| f.targets[0].direction = Some([0.0, 0.0, 1.0])),
        ),
        ("min_clearance", Box::new(|f| f.min_clearance = Some(1e-3))),
    ];
    for (path, spoil) in cases {
        let mut file = base.clone();
        spoil(&mut file);
        let err = DesignTask::new(file, None).unwrap_err();
        assert_eq!(err.field_path().as_deref(), Some(path), "{err}");
        assert!(err.to_string().starts_with(path));
    }
}
