//! Candidate poses for pose-set design and the serde forms of the calibration results.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use hexapod_calib::{
    ATTEMPTS_PER_CANDIDATE, CandidateBox, CrossValidation, LegModel, ObservabilityIndices,
    ResidualKind, candidate_poses,
};
use hexapod_model::{Pose, SymmetricLayout};

#[test]
fn candidates_are_feasible_inside_the_box_and_repeat_with_the_seed() {
    let g = SymmetricLayout::bora_like().build().unwrap();
    let bounds = CandidateBox::around(&g);
    assert!((bounds.translation - 0.4 * g.platform_radius()).abs() < 1e-12);
    let c = candidate_poses(&g, &bounds, 200, 7);
    assert_eq!(c.poses.len(), 200);
    assert_eq!(c.attempts, 200 * ATTEMPTS_PER_CANDIDATE);
    let home = g.home().to_array();
    let half = [1.0, 1.0, 0.5];
    for p in &c.poses {
        assert!(g.within_limits(p));
        let x = Pose::from_isometry(p).to_array();
        for k in 0..3 {
            assert!((x[k] - home[k]).abs() <= half[k] * bounds.translation + 1e-9);
        }
        for (k, scale) in [(3, 1.0), (4, 1.0), (5, 1.5)] {
            assert!(
                (x[k] - home[k]).abs() <= scale * bounds.rotation + 1e-9,
                "{x:?}"
            );
        }
    }
    assert_eq!(candidate_poses(&g, &bounds, 200, 7), c);
    assert_ne!(candidate_poses(&g, &bounds, 200, 8).poses, c.poses);
}

#[test]
fn a_box_outside_the_limits_gives_up_after_its_attempts() {
    let g = SymmetricLayout::bora_like().build().unwrap();
    // Every pose 10 000 length units from home is beyond the stroke: none is feasible,
    // and the draws stop.
    let far = CandidateBox {
        translation: 1e4,
        rotation: 1e-9,
    };
    let c = candidate_poses(&g, &far, 5, 1);
    assert!(c.poses.len() < 5);
    assert_eq!(c.attempts, 5 * ATTEMPTS_PER_CANDIDATE);
}

#[test]
fn result_types_serialize_with_the_spec_keys_and_names_parse_back() {
    let o = ObservabilityIndices {
        o1: 1.0,
        o2: 2.0,
        o3: 3.0,
        o4: 4.0,
        o5: 5.0,
    };
    assert_eq!(
        serde_json::to_string(&o).unwrap(),
        r#"{"o1":1.0,"o2":2.0,"o3":3.0,"o4":4.0,"o5":5.0}"#
    );
    let cv = CrossValidation {
        classical: Some(0.5),
        twist: None,
    };
    assert_eq!(
        serde_json::to_string(&cv).unwrap(),
        r#"{"classical":0.5,"twist":null}"#
    );
    for m in [LegModel::Classical, LegModel::Twist, LegModel::Auto] {
        assert_eq!(m.name().parse::<LegModel>().unwrap(), m);
    }
    for r in [ResidualKind::Explicit, ResidualKind::Implicit] {
        assert_eq!(r.name().parse::<ResidualKind>().unwrap(), r);
    }
    assert!(
        "twisted"
            .parse::<LegModel>()
            .unwrap_err()
            .contains("\"twisted\"")
    );
    assert!(
        "x".parse::<ResidualKind>()
            .unwrap_err()
            .contains("explicit")
    );
}
