//! Unit tests of the torsion Jacobian (crate-private actuation columns against the full Jacobian).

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

/// Without the precurvature block the actuation columns are bit for bit those of the
/// full Jacobian, and its tip agrees with the Newton solve's tip far inside the IK's
/// screen slack (both integrate at the solver's tolerance, on different steps).
#[test]
fn actuation_columns_alone_are_the_full_jacobians_and_the_tip_the_solves() {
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
        let alone =
            torsion_actuation_jacobian(&robot, &actuation, &eq.tip_angles, options.tolerance);
        let (full, alone) = (full.unwrap(), alone.unwrap());
        assert_eq!(full.actuation, alone.actuation);
        assert_eq!(full.tip, alone.tip);
        assert!(alone.precurvature.iter().all(|&v| v == 0.0));
        worst = worst.max((alone.tip.translation.vector - eq.tip.translation.vector).norm());
    }
    assert!(worst < 1e-9, "tips differ by {worst:e} m");
}
