//! A robot file with actuator offsets describes the same robot as the file with the offsets
//! added to its actuation: same tip and backbone, bending-only and torsion models.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use ctr_mechanics::{Configuration, ModelKind, Options, solve_shape};

fn parse(text: &str) -> Configuration {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .unwrap()
}

const TUBES: &str = "tubes: [
    (outer_diameter: 2.2e-3, inner_diameter: 1.9e-3, youngs_modulus: 60e9, poisson_ratio: 0.33,
     straight_length: 0.10, curved_length: 0.06, curvature: 8.0),
    (outer_diameter: 1.7e-3, inner_diameter: 1.4e-3, youngs_modulus: 60e9, poisson_ratio: 0.33,
     straight_length: 0.15, curved_length: 0.05, curvature: 12.0),
    (outer_diameter: 1.2e-3, inner_diameter: 0.9e-3, youngs_modulus: 60e9, poisson_ratio: 0.33,
     straight_length: 0.20, curved_length: 0.06, curvature: 16.0),
  ],";

#[test]
fn offsets_are_the_same_as_an_actuation_with_them_added() {
    let rotations = [0.0, 2.0, 4.0];
    let translations = [-0.05, -0.07, -0.09];
    let da = [0.031, -0.052, 0.017];
    let db = [1.5e-3, -2.0e-3, 0.7e-3];
    let with_offsets = parse(&format!(
        "({TUBES} rotations: {rotations:?}, translations: {translations:?},
          rotation_offsets: {da:?}, translation_offsets: {db:?},
          measurement_frame: (translation: [0.1, 0.0, 0.2],
                              rotation: [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]))"
    ));
    let added =
        |a: [f64; 3], b: [f64; 3]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + y).collect() };
    let plain = parse(&format!(
        "({TUBES} rotations: {:?}, translations: {:?})",
        added(rotations, da),
        added(translations, db)
    ));
    let (robot_a, actuation_a) = with_offsets.validate().unwrap();
    let (robot_b, actuation_b) = plain.validate().unwrap();
    assert!(
        with_offsets
            .measurement_frame
            .as_ref()
            .unwrap()
            .isometry()
            .is_ok()
    );
    for model in [ModelKind::Bending, ModelKind::Torsion] {
        let a = solve_shape(&robot_a, &actuation_a, &model, &Options::default()).unwrap();
        let b = solve_shape(&robot_b, &actuation_b, &model, &Options::default()).unwrap();
        assert!((a.tip.to_homogeneous() - b.tip.to_homogeneous()).amax() <= 1e-12);
        assert_eq!(a.backbone.len(), b.backbone.len());
        for (p, q) in a.backbone.iter().zip(&b.backbone) {
            assert!((p.frame.translation.vector - q.frame.translation.vector).amax() <= 1e-12);
        }
    }
    // The offsets go back out: the commanded actuation is the file's.
    let commanded = with_offsets.offsets().unwrap().commanded(&actuation_a);
    for (c, r) in commanded.rotations().iter().zip(rotations) {
        assert!((c - r).abs() <= 1e-15);
    }
}

#[test]
fn offsets_for_the_wrong_number_of_tubes_are_refused() {
    let config = parse(&format!(
        "({TUBES} rotations: [0.0, 0.0, 0.0], translations: [-0.05, -0.07, -0.09],
          rotation_offsets: [0.1, 0.2])"
    ));
    let err = config.validate().unwrap_err();
    assert!(
        err.is_bad_input() && err.to_string().contains("rotation_offsets"),
        "{err}"
    );
    let skewed = parse(&format!(
        "({TUBES} rotations: [0.0, 0.0, 0.0], translations: [-0.05, -0.07, -0.09],
          measurement_frame: (translation: [0.0, 0.0, 0.0],
                              rotation: [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))"
    ));
    assert!(
        skewed
            .measurement_frame
            .as_ref()
            .unwrap()
            .isometry()
            .unwrap_err()
            .is_bad_input()
    );
}
