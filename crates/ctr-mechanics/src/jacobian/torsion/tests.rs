//! Unit tests of the torsion Jacobian (the crate-private group columns against the full
//! Jacobian and against differences of group motions).

use super::*;
use crate::{TorsionModel, TorsionOptions, Tube};

/// The fixture's three tubes (fixtures/ctr-three-tube.ron).
fn robot() -> Robot {
    let tube = |od: f64, id: f64, ls: f64, lc: f64, kappa: f64| Tube {
        outer_diameter: od,
        inner_diameter: id,
        youngs_modulus: 60e9,
        poisson_ratio: 0.33,
        straight_length: ls,
        curved_length: lc,
        curvature: kappa,
        density: None,
    };
    Robot::new(vec![
        tube(2.2e-3, 1.9e-3, 0.10, 0.06, 8.0),
        tube(1.7e-3, 1.4e-3, 0.15, 0.05, 12.0),
        tube(1.2e-3, 0.9e-3, 0.20, 0.06, 16.0),
    ])
    .unwrap()
}

/// The group Jacobian's rotation columns are bit for bit those of the full Jacobian (the
/// same steps), its precurvature block is left zero, and its tip agrees with the Newton
/// solve's tip far inside the IK's screen slack (both integrate at the solver's
/// tolerance, on different steps).
#[test]
fn group_jacobian_rotation_columns_are_the_full_jacobians_and_the_tip_the_solves() {
    let robot = robot();
    let options = TorsionOptions::default();
    let mut worst: f64 = 0.0;
    for k in 0..24 {
        let x = f64::from(k);
        let rotations = [0.0, (2.3 * x).sin() * 3.0, (1.7 * x + 1.0).cos() * 3.0];
        let b0 = -0.02 - 0.004 * x;
        let translations = [b0, b0 - 0.01 - 0.001 * x, b0 - 0.03 - 0.002 * x];
        let actuation = Actuation::new(&rotations, &translations).unwrap();
        robot.check(&actuation).unwrap();
        let model = TorsionModel::new(&robot, &actuation, options);
        let Ok(eq) = model.solve_zero_twist(&rotations) else {
            continue;
        };
        if !eq.is_stable() {
            continue;
        }
        let full = torsion_jacobian(&robot, &actuation, &eq.tip_angles, options.tolerance);
        let groups = torsion_group_jacobian(&robot, &actuation, &eq.tip_angles, options.tolerance);
        let (full, groups) = (full.unwrap(), groups.unwrap());
        assert_eq!(
            full.actuation.fixed_columns::<3>(0),
            groups.actuation.fixed_columns::<3>(0)
        );
        assert_eq!(full.tip, groups.tip);
        assert!(groups.precurvature.iter().all(|&v| v == 0.0));
        worst = worst.max((groups.tip.translation.vector - eq.tip.translation.vector).norm());
    }
    assert!(worst < 1e-9, "tips differ by {worst:e} m");
}

/// Tolerances far below the differences' truncation error.
fn tight() -> TorsionOptions {
    TorsionOptions {
        tolerance: 1e-12,
        newton_tolerance: 1e-13,
        ..TorsionOptions::default()
    }
}

/// The tip of the torsion equilibrium near `eq` at `actuation` with every tube from
/// `group` on moved forward by `h` (m).
fn group_moved_tip(
    robot: &Robot,
    actuation: &Actuation,
    eq: &crate::Equilibrium,
    group: usize,
    h: f64,
) -> nalgebra::Vector3<f64> {
    let mut moved = *actuation;
    for b in &mut moved.translations_mut()[group..] {
        *b += h;
    }
    TorsionModel::new(robot, &moved, tight())
        .solve_near(moved.rotations(), eq)
        .unwrap()
        .tip
        .translation
        .vector
}

/// Group columns are the derivatives of the group motions: equal to the sums of the
/// per-tube columns where no features of a group coincide, and still the (one-sided,
/// extension) derivative where they do — every tip aligned, the bound of inverse
/// kinematics' box, where the sum of per-tube columns is far off.
#[test]
fn group_columns_differentiate_the_group_motions_even_with_the_tips_aligned() {
    let robot = robot();
    let lengths: Vec<f64> = robot.tubes().iter().map(|t| t.length()).collect();
    let aligned = |b0: f64| {
        [
            b0,
            b0 + lengths[0] - lengths[1],
            b0 + lengths[0] - lengths[2],
        ]
    };
    let cases = [
        ([0.4, -2.5, 2.5], aligned(-0.0616)),
        ([0.1, 1.2, -2.0], aligned(-0.04)),
        ([0.3, -1.0, 2.0], [-0.05, -0.073, -0.118]),
    ];
    for (rotations, translations) in cases {
        let actuation = Actuation::new(&rotations, &translations).unwrap();
        robot.check(&actuation).unwrap();
        let eq = TorsionModel::new(&robot, &actuation, tight())
            .solve(&rotations)
            .unwrap()
            .equilibrium;
        let groups = torsion_group_jacobian(&robot, &actuation, &eq.tip_angles, 1e-12).unwrap();
        let tubes = torsion_jacobian(&robot, &actuation, &eq.tip_angles, 1e-12).unwrap();
        let h = 1e-6;
        for g in 0..3 {
            let column = groups.actuation.fixed_view::<3, 1>(0, 3 + g).into_owned();
            let forward =
                (group_moved_tip(&robot, &actuation, &eq, g, h) - eq.tip.translation.vector) / h;
            let error = (column - forward).norm() / forward.norm();
            assert!(
                error < 1e-4,
                "group {g} at {translations:?}: relative error {error:e}"
            );
            let mut sum = nalgebra::Vector3::zeros();
            for i in g..3 {
                sum += tubes.actuation.fixed_view::<3, 1>(0, 3 + i);
            }
            let gap = (sum - column).norm() / column.norm();
            eprintln!(
                "group {g} at {translations:?}: forward difference {error:e}, per-tube sum off by {gap:e}"
            );
        }
        assert_eq!(
            groups.actuation.fixed_columns::<3>(0),
            tubes.actuation.fixed_columns::<3>(0)
        );
    }
}
