//! Statics and stiffness: the closed form of a centred payload on a 3-fold symmetric
//! hexapod, virtual work against finite differences of the readings, K·C = I, and the
//! compliance against finite differences of the loaded equilibrium.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use hexapod_model::{Frame, Geometry, Load, Payload, Pose, SymmetricLayout};
use nalgebra::{Isometry3, Matrix6, UnitQuaternion, Vector3, Vector6};

fn loaded_geometry() -> Geometry {
    common::twisted(&SymmetricLayout::bora_like().build().unwrap(), 1.0)
        .with_frames(
            Some(Pose::new(2.0, -1.0, 170.0, 3.0, 0.0, 40.0)),
            Some(Pose::new(4.0, -3.0, 28.0, 0.0, 5.0, 10.0)),
        )
        .unwrap()
        .with_statics(Some(500.0), Some(2.0e4))
        .unwrap()
}

/// The platform pose after a pivot displacement δx = [δp; δθ] (axes of `frame`): the
/// pivot moves by δp and the object turns by exp(δθ) about it.
fn displaced(
    g: &Geometry,
    frame: Frame,
    platform: &Isometry3<f64>,
    dx: &Vector6<f64>,
) -> Isometry3<f64> {
    let r = g.frame_axes(frame);
    let y = g.object_pose(platform);
    let dp = r * Vector3::new(dx[0], dx[1], dx[2]);
    let dth = r * Vector3::new(dx[3], dx[4], dx[5]);
    let moved = Isometry3::from_parts(
        (y.translation.vector + dp).into(),
        UnitQuaternion::from_scaled_axis(dth) * y.rotation,
    );
    moved * g.object_frame().inverse()
}

/// ∂q/∂δx by central differences of the readings.
fn fd_jacobian(g: &Geometry, frame: Frame, platform: &Isometry3<f64>) -> Matrix6<f64> {
    let h = 1e-6;
    let mut j = Matrix6::zeros();
    for k in 0..6 {
        let mut dx = Vector6::zeros();
        dx[k] = h;
        let a = g.readings(&displaced(g, frame, platform, &-dx));
        let b = g.readings(&displaced(g, frame, platform, &dx));
        for i in 0..6 {
            j[(i, k)] = (b[i] - a[i]) / (2.0 * h);
        }
    }
    j
}

#[test]
fn centred_vertical_payload_at_home_gives_six_equal_forces() {
    // Two exactly 3-fold symmetric layouts (the H-811 of docs/models.md §7 is symmetric only to
    // its 6 printed decimals).
    let other = SymmetricLayout {
        base_half_angle: 25.0,
        platform_half_angle: 8.0,
        platform_height: 0.0,
        home_height: 120.0,
        ..SymmetricLayout::bora_like()
    };
    for g in [
        SymmetricLayout::bora_like().build().unwrap(),
        other.build().unwrap(),
    ] {
        let home = g.home().to_isometry();
        let (m, gravity) = (10.0, 9.81);
        let load = Load::payload(
            m,
            Vector3::new(0.0, 0.0, 17.0),
            Vector3::new(0.0, 0.0, -gravity),
        );
        let s = g.statics(Frame::Base, &home, &load).unwrap();
        let theta = g.inverse(&home).base_joint_angles[0].to_radians();
        let expected = m * gravity / (6.0 * theta.cos());
        for f in s.forces {
            assert!((f - expected).abs() < 1e-9 * expected, "{f} vs {expected}");
        }
    }
}

#[test]
fn virtual_work_of_the_forces_equals_the_work_of_the_load() {
    let g = loaded_geometry();
    let load = Load {
        payload: Some(Payload {
            mass: 3.0,
            centre_of_mass: Vector3::new(5.0, -7.0, 12.0),
        }),
        gravity: Vector3::new(0.0, -9.81, -1.0),
        wrench: Vector6::new(4.0, -2.0, 7.0, 100.0, -50.0, 30.0),
    };
    for frame in [Frame::Base, Frame::User] {
        for pose in [
            Pose::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            Pose::new(3.0, -5.0, 4.0, 2.0, -3.0, 5.0),
        ] {
            let platform = match frame {
                Frame::Base => g.from_home(pose.to_array()),
                Frame::User => g.platform_pose(frame, &pose.to_isometry()),
            };
            let s = g.statics(frame, &platform, &load).unwrap();
            let j = fd_jacobian(&g, frame, &platform);
            let w = -s.load;
            for k in 0..6 {
                let mut dx = Vector6::zeros();
                dx[k] = 1.0;
                let dq = j * dx;
                let work_f: f64 = s.forces.iter().zip(dq.iter()).map(|(f, q)| f * q).sum();
                let work_w = w.dot(&dx);
                let scale = s.forces.iter().map(|f| f.abs()).sum::<f64>() * j.abs().max();
                assert!(
                    (work_f - work_w).abs() <= 1e-9 * scale,
                    "{frame:?} {k}: {work_f} vs {work_w}"
                );
            }
        }
    }
}

#[test]
fn stiffness_times_compliance_is_the_identity() {
    let g = loaded_geometry();
    for frame in [Frame::Base, Frame::User] {
        let platform = g.from_home([2.0, 1.0, -3.0, 4.0, -2.0, 6.0]);
        let s = g.statics(frame, &platform, &Load::default()).unwrap();
        let (k, c) = (s.stiffness.unwrap(), s.compliance.unwrap());
        let err = (k * c - Matrix6::identity()).abs().max();
        assert!(err < 1e-9, "{err}");
        assert!((k - k.transpose()).abs().max() < 1e-9 * k.abs().max());
    }
}

#[test]
fn compliance_matches_finite_differences_of_the_loaded_equilibrium() {
    // Actuators held at the unloaded readings q0; legs of stiffness k. Under a load εW the
    // platform settles where the leg forces −k·(q(x) − q0) balance it:
    // Jᵀ(x)·k·(q(x) − q0) = εW. Solved by Gauss–Newton on finite-difference Jacobians.
    let g = loaded_geometry();
    let k = g.leg_stiffness().unwrap();
    for frame in [Frame::Base, Frame::User] {
        let platform = g.from_home([1.0, -2.0, 2.0, -3.0, 2.0, 4.0]);
        let q0 = g.readings(&platform);
        let w = Vector6::new(30.0, -20.0, 50.0, 400.0, -300.0, 200.0);
        let s = g
            .statics(
                frame,
                &platform,
                &Load {
                    wrench: w,
                    ..Load::default()
                },
            )
            .unwrap();
        let settle = |eps: f64| {
            let mut dx = Vector6::zeros();
            for _ in 0..8 {
                let x = displaced(&g, frame, &platform, &dx);
                let q = g.readings(&x);
                let j = fd_jacobian(&g, frame, &x);
                let stretch = Vector6::from_fn(|i, _| q[i] - q0[i]);
                let residual = j.transpose() * stretch * k - w * eps;
                let step = (j.transpose() * j * k).lu().solve(&residual).unwrap();
                dx -= step;
            }
            dx
        };
        let eps = 1e-2;
        let fd = (settle(eps) - settle(-eps)) / (2.0 * eps);
        let predicted = s.deflection.unwrap();
        let err = (fd - predicted).abs().max();
        assert!(
            err < 1e-6 * predicted.abs().max(),
            "{frame:?}: {fd} vs {predicted}"
        );
    }
}

#[test]
fn forces_beyond_the_limit_are_flagged_and_bad_loads_named() {
    let g = SymmetricLayout::bora_like()
        .build()
        .unwrap()
        .with_statics(Some(20.0), None)
        .unwrap();
    let home = g.home().to_isometry();
    let light = Load::payload(1.0, Vector3::zeros(), Vector3::new(0.0, 0.0, -9.81));
    assert!(g.statics(Frame::Base, &home, &light).unwrap().within_limits);
    let heavy = Load::payload(20.0, Vector3::zeros(), Vector3::new(0.0, 0.0, -9.81));
    assert!(!g.statics(Frame::Base, &home, &heavy).unwrap().within_limits);
    assert!(!g.forces_allowed(&home, &heavy));
    let bad = Load::payload(-1.0, Vector3::zeros(), Vector3::z());
    assert!(
        bad.checked()
            .unwrap_err()
            .to_string()
            .contains("payload mass")
    );
    let nan = Load::payload(1.0, Vector3::new(0.0, f64::NAN, 0.0), Vector3::z());
    assert!(
        nan.checked()
            .unwrap_err()
            .to_string()
            .contains("centre of mass y")
    );
    assert!(
        g.clone()
            .with_statics(Some(-3.0), None)
            .unwrap_err()
            .to_string()
            .contains("force_limit")
    );
    assert!(
        g.with_statics(None, Some(f64::INFINITY))
            .unwrap_err()
            .to_string()
            .contains("leg_stiffness")
    );
}
