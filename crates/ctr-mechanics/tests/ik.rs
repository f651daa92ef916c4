//! Inverse kinematics: round trips FK ∘ IK on seeded random feasible actuations, targets
//! out of reach, tip directions and warm-started paths.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{Rng, three_tubes};
use ctr_mechanics::{
    Actuation, BendingShape, CLEARANCE_SAMPLES, IkOptions, IkTarget, InverseKinematics, Load,
    LoadedModel, ModelKind, Obstacles, Options, Robot, TorsionModel, TorsionOptions,
    TranslationBox, bending_tip,
};
use nalgebra::{Point3, Vector3};

/// A uniformly random feasible actuation (rotations in [−π, π), translations uniform in
/// the box of feasible coordinates).
fn random_actuation(robot: &Robot, rng: &mut Rng) -> Actuation {
    let bounds = TranslationBox::new(robot).unwrap();
    let n = robot.len();
    let mut t = [0.0; 6];
    for v in t.iter_mut().take(n) {
        *v = rng.next_f64();
    }
    let beta = bounds.translations(&bounds.at_fractions(&t));
    let rotations: Vec<f64> = (0..n)
        .map(|_| std::f64::consts::PI * (2.0 * rng.next_f64() - 1.0))
        .collect();
    Actuation::new(&rotations, &beta[..n]).unwrap()
}

fn home() -> Actuation {
    Actuation::new(&[0.0, 2.0, 4.0], &[-0.05, -0.07, -0.09]).unwrap()
}

#[test]
fn bending_ik_reaches_random_reachable_targets() {
    let robot = three_tubes();
    let ik = InverseKinematics::new(
        &robot,
        &ModelKind::Bending,
        &Options::default(),
        IkOptions::default(),
    )
    .unwrap();
    let mut rng = Rng::new(2024);
    let trials = 200;
    let mut reached = 0;
    let mut worst_reached: f64 = 0.0;
    for _ in 0..trials {
        let goal = random_actuation(&robot, &mut rng);
        let target = IkTarget {
            position: bending_tip(&robot, &goal).translation.vector,
            direction: None,
        };
        let solution = ik.solve(&target, &home()).unwrap();
        robot.check(&solution.actuation).unwrap();
        // The reported tip and residual are those of the returned actuation.
        let tip = bending_tip(&robot, &solution.actuation).translation.vector;
        assert!(((tip - target.position).norm() - solution.residual).abs() < 1e-12);
        if solution.reached {
            reached += 1;
            worst_reached = worst_reached.max(solution.residual);
        }
    }
    eprintln!("bending IK: {reached}/{trials} reached, worst residual {worst_reached:e} m");
    assert!(reached * 100 >= 99 * trials, "{reached}/{trials} reached");
    assert!(worst_reached <= 1e-6);
}

#[test]
fn bending_ik_with_direction_reaches_position_and_tangent() {
    let robot = three_tubes();
    let ik = InverseKinematics::new(
        &robot,
        &ModelKind::Bending,
        &Options::default(),
        IkOptions::default(),
    )
    .unwrap();
    let mut rng = Rng::new(99);
    let trials = 40;
    let mut reached = 0;
    for _ in 0..trials {
        let goal = random_actuation(&robot, &mut rng);
        let tip = bending_tip(&robot, &goal);
        let target = IkTarget {
            position: tip.translation.vector,
            direction: Some(3.0 * (tip.rotation * Vector3::z())),
        };
        let solution = ik.solve(&target, &home()).unwrap();
        if solution.reached {
            reached += 1;
            let t = solution.tip.rotation * Vector3::z();
            let d = (tip.rotation * Vector3::z()).normalize();
            assert!(t.cross(&d).norm() <= 1e-6 && t.dot(&d) > 0.0);
        }
    }
    eprintln!("bending IK with direction: {reached}/{trials} reached");
    assert!(reached * 100 >= 95 * trials, "{reached}/{trials} reached");
}

#[test]
fn unreachable_target_returns_the_closest_point() {
    let robot = three_tubes();
    let ik = InverseKinematics::new(
        &robot,
        &ModelKind::Bending,
        &Options::default(),
        IkOptions::default(),
    )
    .unwrap();
    // 40 mm off the axis at the plate: out of reach (the exposed tubes curve away from
    // the plate, never back to it this far out).
    let target = IkTarget {
        position: Vector3::new(0.0, 0.25, 0.3),
        direction: None,
    };
    let solution = ik.solve(&target, &home()).unwrap();
    assert!(!solution.reached);
    robot.check(&solution.actuation).unwrap();
    // No random feasible actuation comes closer than the solution (up to 1e-6 m).
    let mut rng = Rng::new(5);
    let mut best = f64::INFINITY;
    for _ in 0..20_000 {
        let a = random_actuation(&robot, &mut rng);
        best = best.min((bending_tip(&robot, &a).translation.vector - target.position).norm());
    }
    eprintln!(
        "unreachable: residual {} m, best of 20000 samples {best} m",
        solution.residual
    );
    assert!(solution.residual <= best + 1e-6);
    assert!(solution.residual > 0.01);
}

#[test]
fn path_following_is_warm_started_and_reaches_every_row() {
    let robot = three_tubes();
    let ik = InverseKinematics::new(
        &robot,
        &ModelKind::Bending,
        &Options::default(),
        IkOptions::default(),
    )
    .unwrap();
    // Targets along the tip path of a smooth actuation sweep.
    let targets: Vec<IkTarget> = (0..20)
        .map(|k| {
            let s = f64::from(k) / 19.0;
            let a = Actuation::new(
                &[0.3 * s, 1.0 + s, -1.0 + 0.5 * s],
                &[-0.05 + 0.01 * s, -0.07 + 0.01 * s, -0.1 + 0.02 * s],
            )
            .unwrap();
            IkTarget {
                position: bending_tip(&robot, &a).translation.vector,
                direction: None,
            }
        })
        .collect();
    let results = ik.follow(&targets, &home()).unwrap();
    assert_eq!(results.len(), targets.len());
    for r in &results {
        assert!(r.reached, "residual {}", r.residual);
    }
    // After the first row every warm start reaches its target without a restart.
    assert!(results[1..].iter().all(|r| r.starts == 1));
}

/// A wall: the plane y = `y`, as one large triangle over the robot's reach.
fn wall(y: f64) -> Obstacles {
    Obstacles::new(
        vec![
            Point3::new(-1.0, y, -1.0),
            Point3::new(1.0, y, -1.0),
            Point3::new(0.0, y, 2.0),
        ],
        vec![[0, 1, 2]],
    )
    .unwrap()
}

fn clearance_at(robot: &Robot, obstacles: &Obstacles, a: &Actuation, per_section: usize) -> f64 {
    let backbone = BendingShape::new(robot, a).unwrap().backbone(per_section);
    obstacles.clearance(robot, a, &backbone).unwrap().distance
}

#[test]
fn ik_keeps_the_minimum_clearance() {
    let robot = three_tubes();
    let obstacles = wall(-0.03);
    let mut rng = Rng::new(31);
    let mut tested = 0;
    while tested < 10 {
        let goal = random_actuation(&robot, &mut rng);
        let c_goal = clearance_at(&robot, &obstacles, &goal, CLEARANCE_SAMPLES);
        if c_goal < 2e-3 {
            continue;
        }
        tested += 1;
        let minimum = 0.5 * c_goal;
        let ik = InverseKinematics::new(
            &robot,
            &ModelKind::Bending,
            &Options::default(),
            IkOptions::default(),
        )
        .unwrap()
        .with_clearance(&obstacles, minimum);
        let target = IkTarget {
            position: bending_tip(&robot, &goal).translation.vector,
            direction: None,
        };
        let solution = ik.solve(&target, &home()).unwrap();
        assert!(solution.reached, "residual {}", solution.residual);
        let reported = solution.clearance.unwrap().distance;
        let independent = clearance_at(&robot, &obstacles, &solution.actuation, CLEARANCE_SAMPLES);
        assert!((reported - independent).abs() < 1e-12);
        assert!(reported >= minimum);
    }
    // A target 1 mm from the wall cannot be reached with 5 mm clearance: the closest
    // admissible point is returned instead, not an error.
    let ik = InverseKinematics::new(
        &robot,
        &ModelKind::Bending,
        &Options::default(),
        IkOptions::default(),
    )
    .unwrap()
    .with_clearance(&obstacles, 5e-3);
    let target = IkTarget {
        position: Vector3::new(0.0, -0.029, 0.12),
        direction: None,
    };
    let solution = ik.solve(&target, &home()).unwrap();
    assert!(!solution.reached);
    assert!(solution.clearance.unwrap().distance >= 5e-3);
    // The tip's outer surface stays 5 mm from the wall, so the tip at least 5.6 mm.
    assert!(solution.residual >= 5e-3 + 0.6e-3 - 1e-3 - 1e-9);
}

#[test]
fn torsion_ik_reaches_stable_reachable_targets() {
    let robot = three_tubes();
    let options = TorsionOptions::default();
    let ik_options = IkOptions {
        restarts: 4,
        ..IkOptions::default()
    };
    let ik = InverseKinematics::new(&robot, &ModelKind::Torsion, &Options::default(), ik_options)
        .unwrap();
    let mut rng = Rng::new(77);
    let (mut trials, mut reached) = (0, 0);
    while trials < 12 {
        let goal = random_actuation(&robot, &mut rng);
        let model = TorsionModel::new(&robot, &goal, options);
        let solution = model.solve(goal.rotations()).unwrap();
        trials += 1;
        let target = IkTarget {
            position: solution.equilibrium.tip.translation.vector,
            direction: None,
        };
        let result = ik.solve(&target, &home()).unwrap();
        robot.check(&result.actuation).unwrap();
        let eq = result.equilibrium.unwrap();
        assert!(eq.is_stable());
        // The result is what `ctr shape` would return at that actuation.
        let model = TorsionModel::new(&robot, &result.actuation, options);
        let least = model
            .solve(result.actuation.rotations())
            .unwrap()
            .equilibrium;
        assert!((least.tip.translation.vector - result.tip.translation.vector).norm() < 1e-8);
        if result.reached {
            reached += 1;
        }
    }
    eprintln!("torsion IK: {reached}/{trials} reached");
    assert!(reached * 100 >= 90 * trials, "{reached}/{trials} reached");
}

/// Under gravity and a tip force: FK ∘ IK of the loaded model, with the answer being the
/// loaded model's least-energy stable equilibrium at the actuation found, and the load
/// mattering (the unloaded robot at that actuation misses the target).
#[test]
fn loaded_ik_reaches_targets_under_gravity_and_a_tip_force() {
    let mut tubes = three_tubes().tubes().to_vec();
    for t in &mut tubes {
        t.density = Some(6450.0);
    }
    let robot = Robot::new(tubes).unwrap();
    let load = Load {
        tip_force: Vector3::new(0.03, 0.0, -0.02),
        gravity: Vector3::new(0.0, -9.81, 0.0),
        ..Load::default()
    };
    let options = Options::default();
    let ik_options = IkOptions {
        restarts: 3,
        ..IkOptions::default()
    };
    let ik =
        InverseKinematics::new(&robot, &ModelKind::Loaded(load), &options, ik_options).unwrap();
    let mut rng = Rng::new(41);
    let (mut trials, mut reached) = (0, 0);
    while trials < 6 {
        let goal = random_actuation(&robot, &mut rng);
        let model = LoadedModel::new(&robot, &goal, &load, &options).unwrap();
        let solution = model.solve(goal.rotations()).unwrap();
        trials += 1;
        let target = IkTarget {
            position: solution.equilibrium.tip.translation.vector,
            direction: None,
        };
        let result = ik.solve(&target, &home()).unwrap();
        robot.check(&result.actuation).unwrap();
        let eq = result.loaded.unwrap();
        assert!(eq.is_stable() && result.equilibrium.is_none());
        let model = LoadedModel::new(&robot, &result.actuation, &load, &options).unwrap();
        let least = model
            .solve(result.actuation.rotations())
            .unwrap()
            .equilibrium;
        assert!((least.tip.translation.vector - result.tip.translation.vector).norm() < 1e-8);
        if result.reached {
            reached += 1;
            let unloaded = TorsionModel::new(&robot, &result.actuation, TorsionOptions::default())
                .solve(result.actuation.rotations())
                .unwrap()
                .equilibrium;
            let sag = (unloaded.tip.translation.vector - target.position).norm();
            // Far beyond the 1e-6 m tolerance: the unloaded model would miss the target.
            assert!(sag > 1e-5, "the load moved the tip only {sag} m");
        }
    }
    eprintln!("loaded IK: {reached}/{trials} reached");
    assert!(reached == trials, "{reached}/{trials} reached");
}
