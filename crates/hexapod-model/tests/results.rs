//! The serde form of a violated limit, the fastest leg of a trajectory and the Jacobian
//! report in the user frame.
// Exact comparisons: a maximum of given values and one computation done twice.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::float_cmp,
    missing_docs
)]

use hexapod_model::{
    Frame, Geometry, LimitKind, Pose, Subject, TrajectorySample, Violation, peak_leg_velocity,
};
use nalgebra::Isometry3;

fn bora() -> Geometry {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/hexapod-bora-controller.ron"
    );
    let file: hexapod_model::GeometryFile = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(&std::fs::read_to_string(path).unwrap())
        .unwrap();
    Geometry::try_from(file).unwrap()
}

#[test]
fn a_violation_serializes_with_its_subject_key() {
    let v = |subject| Violation {
        kind: LimitKind::TravelMax,
        subject,
        value: 12.0,
        limit: 10.0,
    };
    let json = |v: Violation| serde_json::to_string(&v).unwrap();
    assert_eq!(
        json(v(Subject::Axis(3))),
        r#"{"kind":"travel_max","axis":"rx","value":12.0,"limit":10.0}"#
    );
    assert_eq!(
        json(v(Subject::Leg(2))),
        r#"{"kind":"travel_max","leg":2,"value":12.0,"limit":10.0}"#
    );
    assert_eq!(
        json(v(Subject::Legs(1, 4))),
        r#"{"kind":"travel_max","legs":[1,4],"value":12.0,"limit":10.0}"#
    );
}

#[test]
fn the_peak_leg_velocity_is_the_largest_magnitude_over_samples_and_legs() {
    let sample = |velocities| TrajectorySample {
        time: 0.0,
        fraction: 0.0,
        pose: Isometry3::identity(),
        readings: [0.0; 6],
        velocities,
    };
    assert_eq!(peak_leg_velocity(&[]), 0.0);
    let samples = [
        sample([0.1, -0.2, 0.0, 0.0, 0.0, 0.0]),
        sample([0.0, 0.0, 0.0, 0.0, -0.7, 0.3]),
    ];
    assert_eq!(peak_leg_velocity(&samples), 0.7);
}

#[test]
fn the_user_frame_jacobian_is_the_pivot_jacobian_with_the_same_conditioning() {
    let g = bora();
    let p = Pose::new(1.0, -2.0, 145.0, 2.0, -1.0, 3.0).to_isometry();
    let base = g.frame_jacobian_report(Frame::Base, &p).unwrap();
    assert_eq!(base, g.jacobian_report(&p).unwrap());
    let user = g.frame_jacobian_report(Frame::User, &p).unwrap();
    let j = g.pivot_jacobian(Frame::User, &p);
    assert_eq!(user.jacobian, j);
    assert!((user.determinant - j.determinant()).abs() <= 1e-12 * j.determinant().abs());
    assert_eq!(user.condition_number, base.condition_number);
    // The fixture's pivot is off the platform origin: the matrices differ.
    assert!((user.jacobian - base.jacobian).norm() > 1e-6);
}
