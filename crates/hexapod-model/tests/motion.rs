//! Straight moves and reach: a path whose ends are valid but whose middle is not is
//! refused at the first violation of a dense brute-force scan; a typical move is
//! validated with far fewer samples than a dense scan; the reach along each axis from
//! home is the workspace's `axis_limits`; the trapezoidal profile and the leg velocities.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use hexapod_model::{
    Frame, Geometry, LimitKind, MotionLimits, Pose, StraightMove, Subject, SymmetricLayout,
    Trapezoid, Travel,
};
use nalgebra::{Isometry3, UnitQuaternion, Vector3, Vector6};

fn bora() -> Geometry {
    SymmetricLayout::bora_like().build().unwrap()
}

/// The first sample of `n + 1` uniform samples that violates a limit, as a fraction.
fn dense_first_violation(g: &Geometry, path: &StraightMove, n: usize) -> Option<f64> {
    (0..=n)
        .map(|k| k as f64 / n as f64)
        .find(|&s| !g.is_valid_with(&path.platform_at(s), g.leg_diameter()))
}

/// `pose` moved by the twist `dx` = [v; ω] (base frame, at the platform origin).
fn moved(pose: &Isometry3<f64>, dx: &Vector6<f64>) -> Isometry3<f64> {
    let v = Vector3::new(dx[0], dx[1], dx[2]);
    let w = Vector3::new(dx[3], dx[4], dx[5]);
    Isometry3::from_parts(
        (pose.translation.vector + v).into(),
        UnitQuaternion::from_scaled_axis(w) * pose.rotation,
    )
}

/// A straight path whose middle has leg 1 just below its stroke minimum (the other legs
/// at their home reading, through J⁻¹) and whose ends, symmetric about it, move the other
/// legs while leg 1 stays still to first order and lengthens to second order: both ends
/// valid, the middle not.
fn dip_through_the_stroke(g: &Geometry) -> Option<(Isometry3<f64>, Isometry3<f64>)> {
    let home = g.home().to_isometry();
    let q = g.readings(&home);
    let min = g.stroke().unwrap().min;
    let mut middle = home;
    for _ in 0..20 {
        let now = g.readings(&middle);
        let mut dq = Vector6::from_fn(|i, _| q[i] - now[i]);
        dq[0] = min - 0.05 - now[0];
        let dx = g.jacobian(&middle).lu().solve(&dq).unwrap();
        middle = moved(&middle, &dx);
    }
    assert!((g.readings(&middle)[0] - (min - 0.05)).abs() < 1e-9);
    let mut state = 5u64;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let j = g.jacobian(&middle).lu();
    for _ in 0..500 {
        let e = Vector6::new(0.0, next(), next(), next(), next(), next());
        for scale in [2.0, 4.0, 8.0] {
            let dx = j.solve(&(e * scale)).unwrap();
            let (a, b) = (moved(&middle, &-dx), moved(&middle, &dx));
            if g.within_limits(&a) && g.within_limits(&b) {
                return Some((a, b));
            }
        }
    }
    None
}

fn refused_at_the_dense_scan(g: &Geometry) {
    let (from, to) = dip_through_the_stroke(g).expect("a direction with valid ends");
    let path = g.straight_move(Frame::Base, &from, &to);
    let check = g.validate_move(&path).unwrap();
    let first = check.first_violation.expect("the middle is invalid");
    assert!(
        first
            .violations
            .iter()
            .any(|v| v.kind == LimitKind::StrokeMin && v.subject == Subject::Leg(1))
    );
    let n = 1 << 21;
    let dense = dense_first_violation(g, &path, n).expect("the dense scan sees it too");
    // The dense scan's first invalid sample lies at most one spacing after the crossing.
    assert!(
        dense >= first.fraction - 1e-12 && dense - first.fraction <= 1.0 / n as f64 + 1e-12,
        "adaptive {} vs dense {dense}",
        first.fraction
    );
    assert!((dense - first.fraction).abs() <= 1e-6);
    assert!(check.samples < 1000, "{} samples", check.samples);
    eprintln!(
        "refused path: first violation at s = {:.9} ({} limit evaluations; dense scan of {} samples: {:.9})",
        first.fraction, check.samples, n, dense
    );
}

#[test]
fn a_path_leaving_the_workspace_between_valid_ends_is_refused_where_a_dense_scan_says() {
    refused_at_the_dense_scan(&bora());
}

#[test]
fn the_same_with_the_strut_twist_term() {
    refused_at_the_dense_scan(&common::twisted(&bora(), 1.0));
}

#[test]
fn a_typical_move_is_validated_far_cheaper_than_a_dense_scan() {
    let g = bora();
    let home = g.home();
    let from = home.to_isometry();
    let axis = Vector3::new(1.0, 1.0, 1.0).normalize();
    let to = Isometry3::new(
        home.translation() + Vector3::new(6.0, 8.0, 0.0),
        axis * 5f64.to_radians(),
    );
    let path = g.straight_move(Frame::Base, &from, &to);
    assert!((path.distance() - 10.0).abs() < 1e-12);
    assert!((path.angle().to_degrees() - 5.0).abs() < 1e-9);
    let check = g.validate_move(&path).unwrap();
    assert!(check.is_valid());
    // A dense scan in which no platform joint moves more than 1 µm between samples.
    let fastest = g
        .platform_joints()
        .iter()
        .map(|b| 10.0 + 5f64.to_radians() * b.norm())
        .fold(0.0, f64::max);
    let dense = (fastest / 1e-3).ceil() as usize;
    assert!(dense_first_violation(&g, &path, dense).is_none());
    assert!(10 * check.samples <= dense, "{} vs {dense}", check.samples);
    eprintln!(
        "typical 10 mm / 5° move: {} limit evaluations, dense 1 µm scan {dense} ({}× fewer)",
        check.samples,
        dense / check.samples
    );
}

#[test]
fn no_violation_between_samples_is_missed_on_random_paths() {
    // Random moves around home with a travel box and the clearance of 12 mm legs: the
    // validation agrees with a dense scan on every one.
    let g = bora()
        .with_travel(Some(Travel {
            tx: Some((-20.0, 20.0)),
            ty: Some((-20.0, 20.0)),
            tz: Some((-10.0, 10.0)),
            rx: Some((-10.0, 10.0)),
            ry: Some((-10.0, 10.0)),
            rz: Some((-15.0, 15.0)),
        }))
        .unwrap()
        .with_leg_diameter(Some(12.0))
        .unwrap();
    let mut state = 99u64;
    let mut next = move |lo: f64, hi: f64| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let (mut refused, mut accepted) = (0, 0);
    for _ in 0..40 {
        let mut pose = || {
            g.from_home([
                next(-22.0, 22.0),
                next(-22.0, 22.0),
                next(-11.0, 11.0),
                next(-11.0, 11.0),
                next(-11.0, 11.0),
                next(-16.0, 16.0),
            ])
        };
        let (a, b) = (pose(), pose());
        let path = g.straight_move(Frame::Base, &a, &b);
        let check = g.validate_move(&path).unwrap();
        let dense = dense_first_violation(&g, &path, 20_000);
        match (&check.first_violation, dense) {
            (None, None) => accepted += 1,
            (Some(v), Some(d)) => {
                assert!(d >= v.fraction - 1e-12 && d - v.fraction <= 1.0 / 20_000.0 + 1e-12);
                refused += 1;
            }
            (v, d) => panic!("validation {v:?} disagrees with the dense scan {d:?}"),
        }
    }
    assert!(
        refused > 5 && accepted > 5,
        "{refused} refused, {accepted} accepted"
    );
}

#[test]
fn reach_along_each_axis_from_home_is_the_workspace_axis_limit() {
    for g in [bora(), common::h811(), common::twisted(&bora(), 1.0)] {
        let limits = g.axis_limits_with(None).unwrap();
        let home = g.home().to_array();
        for axis in 0..6 {
            for (side, sign) in [(0, -1.0), (1, 1.0)] {
                let mut d = [0.0; 6];
                d[axis] = sign;
                let r = g.reach(Frame::Base, &g.home().to_isometry(), &d).unwrap();
                let expected = sign * (limits[axis][side] - home[axis]);
                assert!(
                    (r.step - expected).abs() < 1e-6,
                    "axis {axis} side {side}: reach {} vs axis limit {expected}",
                    r.step
                );
                if expected < 180.0 - 1e-6 {
                    assert!(!r.limiting.is_empty());
                }
            }
        }
    }
}

#[test]
fn reach_names_the_travel_limit_and_rotates_about_the_pivot() {
    let g = bora()
        .with_travel(Some(Travel {
            rx: Some((-10.0, 10.0)),
            ..Travel::default()
        }))
        .unwrap()
        .with_frames(None, Some(Pose::new(0.0, 0.0, 30.0, 0.0, 0.0, 0.0)))
        .unwrap();
    let r = g
        .reach(
            Frame::Base,
            &g.home().to_isometry(),
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        )
        .unwrap();
    assert!((r.step - 10.0).abs() < 1e-9, "{}", r.step);
    assert_eq!(r.limiting[0].kind, LimitKind::TravelMax);
    assert_eq!(r.limiting[0].subject, Subject::Axis(3));
    // The pivot, 30 above the platform origin, has not moved.
    let pivot = |p: &Isometry3<f64>| g.object_pose(p).translation.vector;
    assert!((pivot(&r.pose) - pivot(&g.home().to_isometry())).norm() < 1e-9);
}

#[test]
fn trapezoid_respects_both_speeds_and_the_leg_velocities_are_derivatives() {
    let g = common::twisted(&bora(), 1.0);
    let home = g.home();
    let from = home.to_isometry();
    let to = Pose::new(home.tx + 6.0, home.ty + 8.0, home.tz, 2.0, -3.0, 4.0).to_isometry();
    let path = g.straight_move(Frame::Base, &from, &to);
    let limits = MotionLimits {
        speed: 5.0,
        angular_speed: 2.0,
        acceleration: Some(20.0),
        angular_acceleration: Some(4.0),
    };
    let profile = Trapezoid::new(&path, &limits).unwrap();
    let samples = g.sample_move(&path, &profile, 1e-3);
    let (d, theta) = (path.distance(), path.angle().to_degrees());
    assert!((samples.last().unwrap().fraction - 1.0).abs() < 1e-12);
    for w in samples.windows(2) {
        let dt = w[1].time - w[0].time;
        if dt <= 0.0 {
            continue;
        }
        let rate = (w[1].fraction - w[0].fraction) / dt;
        assert!(rate * d <= limits.speed * (1.0 + 1e-9) + 1e-12);
        assert!(rate * theta <= limits.angular_speed * (1.0 + 1e-9) + 1e-12);
        // Leg velocity against the difference of readings (mid-point rule).
        for i in 0..6 {
            let fd = (w[1].readings[i] - w[0].readings[i]) / dt;
            let mid = 0.5 * (w[0].velocities[i] + w[1].velocities[i]);
            assert!(
                (fd - mid).abs() < 1e-3 * (1.0 + fd.abs()),
                "leg {i}: {fd} vs {mid}"
            );
        }
    }
    // The rotation is the slower axis: the cruise runs at the angular speed.
    let peak = samples
        .iter()
        .map(|s| s.velocities.iter().map(|v| v.abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max);
    assert!(peak > 0.0);
    assert!((profile.peak_rate * theta - limits.angular_speed).abs() < 1e-9);
}

#[test]
fn reading_rates_match_finite_differences_along_a_path_with_a_pivot() {
    let g = common::twisted(&bora(), 1.5)
        .with_frames(
            Some(Pose::new(1.0, 2.0, 170.0, 0.0, 0.0, 30.0)),
            Some(Pose::new(3.0, -2.0, 25.0, 0.0, 10.0, 0.0)),
        )
        .unwrap();
    let from = Pose::new(1.0, -2.0, -3.0, 1.0, 2.0, -3.0).to_isometry();
    let to = Pose::new(-4.0, 5.0, 2.0, -3.0, -1.0, 6.0).to_isometry();
    let path = g.straight_move(Frame::User, &from, &to);
    // The path's ends are the given poses.
    let end = g.frame_pose(Frame::User, &path.platform_at(1.0));
    assert!((end.translation.vector - to.translation.vector).norm() < 1e-9);
    for s in [0.0, 0.3, 0.77] {
        let rates = g.reading_rates(&path, s);
        let h = 1e-6;
        let (a, b) = (
            g.readings(&path.platform_at(s - h)),
            g.readings(&path.platform_at(s + h)),
        );
        for i in 0..6 {
            let fd = (b[i] - a[i]) / (2.0 * h);
            assert!(
                (fd - rates[i]).abs() < 1e-6,
                "s {s} leg {i}: {fd} vs {}",
                rates[i]
            );
        }
    }
}

/// A pose commanded exactly at every travel limit is valid: the angles recovered from its
/// rotation matrix (15° as 15.000000000000002) are not called beyond the limit.
#[test]
fn a_pose_exactly_at_its_travel_limits_is_valid() {
    let geometry = SymmetricLayout::bora_like()
        .build()
        .unwrap()
        .with_travel(Some(Travel {
            rx: Some((-10.0, 10.0)),
            ry: Some((-10.0, 10.0)),
            rz: Some((-15.0, 15.0)),
            ..Travel::default()
        }))
        .unwrap();
    let home = geometry.home();
    for rz in [-15.0, 15.0] {
        let pose = Pose::new(home.tx, home.ty, home.tz, home.rx, home.ry, home.rz + rz);
        let violations = geometry.check_with(&pose.to_isometry(), None);
        assert!(violations.is_empty(), "rz {rz}: {violations:?}");
    }
    let beyond = Pose::new(
        home.tx,
        home.ty,
        home.tz,
        home.rx,
        home.ry,
        home.rz + 15.001,
    );
    assert!(!geometry.check_with(&beyond.to_isometry(), None).is_empty());
}
