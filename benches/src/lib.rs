//! Criterion benchmarks of microkin's hot paths live in `benches/`; this library holds what
//! they share: the seeded generator (microkin-rng's SplitMix64) and the bundled CTR
//! fixtures, read from the same RON files the CLI and the docs use.

use ctr_mechanics::{Actuation, Configuration, Robot};

pub use microkin_rng::SplitMix64;

/// The three-tube nitinol robot of `fixtures/ctr-three-tube.ron` and its actuation.
pub fn three_tube_robot() -> (Robot, Actuation) {
    ctr_fixture(include_str!("../../fixtures/ctr-three-tube.ron"))
}

/// The same robot with every tube's density (`fixtures/ctr-loaded.ron`), for gravity.
pub fn loaded_robot() -> (Robot, Actuation) {
    ctr_fixture(include_str!("../../fixtures/ctr-loaded.ron"))
}

/// docs/formats.md's two-tube example (`fixtures/ctr-two-tube.ron`).
pub fn two_tube_robot() -> (Robot, Actuation) {
    ctr_fixture(include_str!("../../fixtures/ctr-two-tube.ron"))
}

/// The rotations of the next step of a control loop, 0.02 rad away from `rotations`
/// (tube i turned by 0.02·(i − 1)): the target of the warm-start benches.
pub fn nudged(rotations: &[f64]) -> Vec<f64> {
    rotations
        .iter()
        .enumerate()
        .map(|(i, r)| r + 0.02 * (i as f64 - 1.0))
        .collect()
}

/// A seeded actuation of the three-tube fixtures, bases 3–6 cm, then 1–3 cm apart, behind
/// the plate and rotations in (−3, 3) rad (not necessarily feasible: check it).
#[allow(clippy::expect_used)]
pub fn random_actuation(rng: &mut SplitMix64) -> Actuation {
    let b0 = -rng.uniform(0.03, 0.06);
    let b1 = b0 - rng.uniform(0.01, 0.03);
    let b2 = b1 - rng.uniform(0.01, 0.03);
    let rotations: Vec<f64> = (0..3).map(|_| rng.uniform(-3.0, 3.0)).collect();
    Actuation::new(&rotations, &[b0, b1, b2]).expect("three rotations and translations")
}

/// A bundled fixture, parsed and validated. The fixtures are fixed text checked by the
/// CLI's tests, so a failure here is a broken checkout.
#[allow(clippy::expect_used)]
fn ctr_fixture(text: &str) -> (Robot, Actuation) {
    let config: Configuration = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .expect("bundled CTR fixture parses");
    config.validate().expect("bundled CTR fixture is valid")
}
