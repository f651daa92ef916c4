//! Robots shared by the integration tests.
#![allow(
    dead_code,
    unreachable_pub,
    missing_docs,
    clippy::approx_constant,
    clippy::panic
)]

use std::path::PathBuf;

use ctr_mechanics::{Actuation, Configuration, Robot, Tube};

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

/// docs/formats.md's two-tube example.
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

/// The Khadem set: the three-tube robot of Khadem, da Cruz & Bergeles, "Force/velocity
/// manipulability analysis for 3D continuum robots", IROS 2018 (their published example,
/// tubes listed innermost first there). Lengths 431/332/174 mm with curved parts
/// 103/113/134 mm, diameters 0.7–1.1, 1.4–1.8, 2.0–2.2 mm, E = 64.3/52.5/47.1 GPa,
/// G = 25.0/21.4/29.7 GPa, curvatures 21.3/13.108/3.5 1/m. Here outermost first, with
/// ν = E/(2G) − 1 so that G·J is theirs.
pub fn khadem() -> Robot {
    let t = |od: f64, id: f64, e: f64, g: f64, length: f64, curved: f64, kappa: f64| Tube {
        outer_diameter: od,
        inner_diameter: id,
        youngs_modulus: e,
        poisson_ratio: e / (2.0 * g) - 1.0,
        straight_length: length - curved,
        curved_length: curved,
        curvature: kappa,
        density: None,
    };
    Robot::new(vec![
        t(2.2e-3, 2.0e-3, 4.71e10, 2.97e10, 0.174, 0.134, 3.5),
        t(1.8e-3, 1.4e-3, 5.25e10, 2.14e10, 0.332, 0.113, 13.108),
        t(1.1e-3, 0.7e-3, 6.43e10, 2.50e10, 0.431, 0.103, 21.3),
    ])
    .unwrap()
}

/// Every bundled robot fixture (fixtures/ctr-*.ron but the design tasks), by file name.
pub fn fixture_robots() -> Vec<(String, Robot)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    let mut robots = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        // Design tasks (ctr-design-*.ron) are not robots.
        if !(name.starts_with("ctr-") && name.ends_with(".ron")) || name.starts_with("ctr-design-")
        {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let config: Configuration = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
            .from_str(&text)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        robots.push((name, config.validate().unwrap().0));
    }
    robots.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(robots.len() >= 3, "{robots:?}");
    robots
}
