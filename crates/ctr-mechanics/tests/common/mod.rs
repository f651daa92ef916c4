//! Robots shared by the integration tests.
#![allow(dead_code, unreachable_pub, missing_docs, clippy::approx_constant)]

use ctr_mechanics::{Actuation, Robot, Tube};

/// The workspace's one seeded generator.
pub use microkin_rng::SplitMix64 as Rng;

pub fn tube(od: f64, id: f64, straight: f64, curved: f64, curvature: f64) -> Tube {
    Tube {
        outer_diameter: od,
        inner_diameter: id,
        youngs_modulus: 60e9,
        poisson_ratio: 0.33,
        straight_length: straight,
        curved_length: curved,
        curvature,
        density: None,
    }
}

/// The three-tube nitinol robot of fixtures/ctr-three-tube.ron.
pub fn three_tubes() -> Robot {
    Robot::new(vec![
        tube(2.2e-3, 1.9e-3, 0.10, 0.06, 8.0),
        tube(1.7e-3, 1.4e-3, 0.15, 0.05, 12.0),
        tube(1.2e-3, 0.9e-3, 0.20, 0.06, 16.0),
    ])
    .unwrap()
}

/// A random valid 3-tube robot and actuation.
pub fn random_three(rng: &mut Rng) -> (Robot, Actuation) {
    let diameters = [(2.2e-3, 1.9e-3), (1.7e-3, 1.4e-3), (1.2e-3, 0.9e-3)];
    loop {
        let tubes: Vec<Tube> = diameters
            .iter()
            .map(|&(od, id)| {
                tube(
                    od,
                    id,
                    rng.uniform(0.05, 0.2),
                    rng.uniform(0.02, 0.1),
                    rng.uniform(2.0, 20.0),
                )
            })
            .collect();
        let mut beta = [0.0; 3];
        beta[0] = -rng.uniform(0.0, 0.1);
        for i in 1..3 {
            beta[i] = beta[i - 1] - rng.uniform(0.0, 0.05);
        }
        let rotations: Vec<f64> = (0..3).map(|_| rng.uniform(-3.2, 3.2)).collect();
        let robot = Robot::new(tubes).unwrap();
        let actuation = Actuation::new(&rotations, &beta).unwrap();
        if robot.check(&actuation).is_ok() {
            return (robot, actuation);
        }
    }
}

/// SPEC.md's two-tube example.
pub fn spec_two_tube() -> (Robot, Actuation) {
    let mut a = tube(1.07e-3, 0.77e-3, 0.10, 0.064, 14.4);
    let mut b = tube(0.65e-3, 0.42e-3, 0.15, 0.05, 11.02);
    a.youngs_modulus = 80e9;
    b.youngs_modulus = 80e9;
    a.poisson_ratio = 0.3;
    b.poisson_ratio = 0.3;
    (
        Robot::new(vec![a, b]).unwrap(),
        Actuation::new(&[1.5708, 1.5708], &[-0.02, -0.025]).unwrap(),
    )
}

/// A seeded three-tube actuation, not necessarily feasible (check it): β_0 up to
/// `steps[0]` behind the plate, each further base up to `steps[i]` behind the one before,
/// rotations in (−3.2, 3.2) rad.
pub fn random_actuation(rng: &mut Rng, steps: [f64; 3]) -> Actuation {
    let b0 = -rng.uniform(0.0, steps[0]);
    let b1 = b0 - rng.uniform(0.0, steps[1]);
    let b2 = b1 - rng.uniform(0.0, steps[2]);
    let rotations: Vec<f64> = (0..3).map(|_| rng.uniform(-3.2, 3.2)).collect();
    Actuation::new(&rotations, &[b0, b1, b2]).unwrap()
}
