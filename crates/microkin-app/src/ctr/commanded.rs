//! Commanded and true actuations. A robot file's actuator offsets δα_i (rad) and δβ_i (m)
//! ([`Offsets`]) relate the actuation a user commands to the true one the models take:
//! α_i + δα_i and β_i + δβ_i. Every front end (the `ctr` commands, the Python package)
//! adds the offsets to each actuation it is given (the file's own, the rows of an
//! actuation table, a call's arguments) before a solve, and subtracts them from each
//! actuation a solver returns (inverse-kinematics solutions, workspace samples) before
//! reporting it, so that what it reports can be commanded as it is.

use ctr_mechanics::{Actuation, MechanicsError, Offsets, Robot, TipSample};
use microkin_report::ctr::SolutionReport;

/// The true actuation of commanded `rotations` (rad) and `translations` (m): the offsets
/// added, then checked against `robot`.
pub fn true_actuation(
    robot: &Robot,
    offsets: &Offsets,
    rotations: &[f64],
    translations: &[f64],
) -> Result<Actuation, MechanicsError> {
    let (rotations, translations) = offsets.apply(rotations, translations);
    robot.actuation(&rotations, &translations)
}

/// The inverse-kinematics solutions of `rows` reported as commanded: the offsets
/// subtracted from the true actuations the solver found.
pub fn commanded_solutions<'a>(
    offsets: &Offsets,
    rows: impl IntoIterator<Item = &'a mut SolutionReport>,
) {
    for row in rows {
        row.solution.actuation = offsets.commanded(&row.solution.actuation);
    }
}

/// The workspace samples of `cloud` reported as commanded: the offsets subtracted from
/// the true actuations sampled.
pub fn commanded_cloud(offsets: &Offsets, cloud: &mut [TipSample]) {
    for sample in cloud {
        sample.actuation = offsets.commanded(&sample.actuation);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ctr_mechanics::{Configuration, IkSolution, IkTarget, Tube};
    use nalgebra::{Isometry3, Point3, Vector3};

    fn robot() -> Robot {
        let tube = |od: f64, id: f64, straight: f64| Tube {
            outer_diameter: od,
            inner_diameter: id,
            youngs_modulus: 60e9,
            poisson_ratio: 0.33,
            straight_length: straight,
            curved_length: 0.05,
            curvature: 10.0,
            density: None,
        };
        let tubes = vec![tube(2.2e-3, 1.9e-3, 0.1), tube(1.2e-3, 0.9e-3, 0.2)];
        Robot::new(tubes).unwrap_or_else(|err| unreachable!("{err}"))
    }

    fn offsets() -> Offsets {
        Offsets::new(2, Some(&[0.25, -0.5]), Some(&[-1e-3, 2e-3]))
            .unwrap_or_else(|err| unreachable!("{err}"))
    }

    #[test]
    fn true_actuation_is_the_commanded_one_plus_the_offsets() -> Result<(), MechanicsError> {
        let a = true_actuation(&robot(), &offsets(), &[1.0, 2.0], &[-0.03, -0.05])?;
        assert_eq!(a.rotations(), &[1.25, 1.5]);
        assert_eq!(a.translations(), &[-0.031, -0.048]);
        // The robot file's true actuation is the same sum.
        let config = Configuration {
            tubes: robot().tubes().to_vec(),
            rotations: vec![1.0, 2.0],
            translations: vec![-0.03, -0.05],
            rotation_offsets: Some(vec![0.25, -0.5]),
            translation_offsets: Some(vec![-1e-3, 2e-3]),
            measurement_frame: None,
        };
        assert_eq!(config.validate()?.1, a);
        // Checked against the robot after the offsets: −0.0005 + 0.002 > 0 is refused.
        let err = true_actuation(&robot(), &offsets(), &[0.0, 0.0], &[-0.03, -5e-4]);
        assert!(matches!(err, Err(e) if e.to_string().starts_with("translations[1]")));
        Ok(())
    }

    #[test]
    fn reported_actuations_are_the_true_ones_minus_the_offsets() -> Result<(), MechanicsError> {
        let offsets = offsets();
        let truth = Actuation::new(&[1.25, 1.5], &[-0.031, -0.048])?;
        let mut rows = vec![SolutionReport {
            target: IkTarget {
                position: Vector3::zeros(),
                direction: None,
            },
            solution: IkSolution {
                actuation: truth,
                tip: Isometry3::identity(),
                residual: 0.0,
                direction_error: None,
                reached: true,
                iterations: 0,
                starts: 1,
                equilibrium: None,
                loaded: None,
                clearance: None,
                rule: None,
            },
        }];
        commanded_solutions(&offsets, &mut rows);
        let mut cloud = vec![TipSample {
            index: 0,
            actuation: truth,
            tip: Point3::origin(),
            depth: 0.0,
            stability: None,
            clearance: None,
            rule: None,
        }];
        commanded_cloud(&offsets, &mut cloud);
        let commanded = [1.0, 2.0, -0.03, -0.05];
        for a in [rows[0].solution.actuation, cloud[0].actuation] {
            let values = a.rotations().iter().chain(a.translations());
            for (x, y) in values.zip(commanded) {
                assert!((x - y).abs() < 1e-15, "{x} != {y}");
            }
        }
        Ok(())
    }
}
