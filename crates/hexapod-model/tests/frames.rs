//! User and object frames: a pure rotation about a pivot given in a user frame against
//! the base-frame pose written out by hand, and base → user → base round trips.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use hexapod_model::{Frame, Geometry, Pose, SymmetricLayout};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

fn bora() -> Geometry {
    SymmetricLayout::bora_like().build().unwrap()
}

/// Largest difference of translation and rotation-matrix entries.
fn distance(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    let dr = (a.rotation.to_rotation_matrix().into_inner()
        - b.rotation.to_rotation_matrix().into_inner())
    .abs()
    .max();
    (a.translation.vector - b.translation.vector)
        .abs()
        .max()
        .max(dr)
}

fn lengths_close(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn rotation_about_a_pivot_in_a_user_frame_matches_the_closed_form() {
    // Pivot h above the platform origin; the user frame sits on the pivot at home, turned
    // by 90° about z (its x axis is the base y axis).
    let h = 37.5;
    let home = bora().home();
    let centre = Vector3::new(home.tx, home.ty, home.tz + h);
    let g = bora()
        .with_frames(
            Some(Pose::new(centre.x, centre.y, centre.z, 0.0, 0.0, 90.0)),
            Some(Pose::new(0.0, 0.0, h, 0.0, 0.0, 0.0)),
        )
        .unwrap();
    for alpha in [-7.0f64, -2.5, 0.0, 3.0, 8.0] {
        let a = alpha.to_radians();
        // Rotation about the user x axis = the base y axis: R = Ry(α)·Rz(90°); the platform
        // origin is the pivot minus R·(0, 0, h) = centre − h·(sin α, 0, cos α).
        let user = Pose::new(0.0, 0.0, 0.0, alpha, 0.0, 0.0).to_isometry();
        let r = Rotation3::from_axis_angle(&Vector3::y_axis(), a)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), 90f64.to_radians());
        let t = centre - h * Vector3::new(a.sin(), 0.0, a.cos());
        let base = Isometry3::from_parts(
            Translation3::from(t),
            UnitQuaternion::from_rotation_matrix(&r),
        );
        let from_user = g.leg_lengths(&g.platform_pose(Frame::User, &user));
        assert!(
            lengths_close(&from_user, &g.leg_lengths(&base)) < 1e-9,
            "α = {alpha}"
        );
        // About the user z axis (the base z axis) the platform origin stays put.
        let spin = Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, alpha).to_isometry();
        let base = Pose::new(home.tx, home.ty, home.tz, 0.0, 0.0, 90.0 + alpha).to_isometry();
        let from_user = g.leg_lengths(&g.platform_pose(Frame::User, &spin));
        assert!(lengths_close(&from_user, &g.leg_lengths(&base)) < 1e-9);
    }
}

#[test]
fn base_user_base_round_trips_are_exact() {
    let g = bora()
        .with_frames(
            Some(Pose::new(3.0, -4.0, 150.0, 5.0, -8.0, 33.0)),
            Some(Pose::new(1.0, 2.0, 25.0, -3.0, 4.0, -60.0)),
        )
        .unwrap();
    let mut state = 7u64;
    let mut next = move |lo: f64, hi: f64| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    for _ in 0..200 {
        let p = Pose::new(
            next(-20.0, 20.0),
            next(-20.0, 20.0),
            next(130.0, 160.0),
            next(-20.0, 20.0),
            next(-20.0, 20.0),
            next(-180.0, 180.0),
        )
        .to_isometry();
        let x = g.frame_pose(Frame::User, &p);
        let back = g.platform_pose(Frame::User, &x);
        assert!(distance(&back, &p) < 1e-12);
        let again = g.frame_pose(Frame::User, &back);
        assert!(distance(&again, &x) < 1e-12);
        assert_eq!(g.platform_pose(Frame::Base, &p), p);
    }
}

#[test]
fn frames_survive_the_file_format() {
    let g = bora()
        .with_frames(
            Some(Pose::new(0.0, 0.0, 180.0, 0.0, 0.0, 45.0)),
            Some(Pose::new(0.0, 0.0, 36.0, 0.0, 0.0, 0.0)),
        )
        .unwrap();
    let text = ron::ser::to_string(&g).unwrap();
    let back: Geometry = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(&text)
        .unwrap();
    assert_eq!(back, g);
    let bad = text.replacen("tz:36.0", "tz:inf", 1);
    let err = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str::<Geometry>(&bad)
        .unwrap_err();
    assert!(err.to_string().contains("object_frame.tz"), "{err}");
}
