//! Inverse and direct models, Jacobian and mirror modes against independent results.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use hexapod_model::{Geometry, Pose, SymmetricLayout};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3, Vector6};
use proptest::prelude::*;

fn bora() -> Geometry {
    SymmetricLayout::bora_like().build().unwrap()
}

#[test]
fn h811_home_lengths_are_published_value() {
    let g = common::h811();
    let rho = g.leg_lengths(&Pose::default().to_isometry());
    for r in rho {
        assert!((r - 93.0878873).abs() < 1e-6, "{r}");
    }
    let q = g.readings(&Pose::default().to_isometry());
    assert!(q.iter().all(|q| q.abs() < 1e-6));
}

#[test]
fn symmetric_layout_reproduces_h811() {
    let rb = 55.773843f64.hypot(12.801635);
    let rp = 29.355221f64.hypot(25.682309);
    let alpha_a = 60.0 - 12.801635f64.atan2(55.773843).to_degrees();
    let alpha_p = 25.682309f64.atan2(29.355221).to_degrees();
    let layout = SymmetricLayout {
        base_radius: rb,
        platform_radius: rp,
        base_half_angle: alpha_a,
        platform_half_angle: alpha_p,
        phase: 60.0,
        base_height: -88.326097,
        platform_height: 0.0,
        home_height: 0.0,
        home_reading: 0.0,
        stroke: None,
        joint_max_angles: (None, None),
    };
    let g = layout.build().unwrap();
    let h = common::h811();
    for i in 0..6 {
        assert!(
            (g.base_joints()[i] - h.base_joints()[i]).norm() < 1e-5,
            "A{i}"
        );
        assert!(
            (g.platform_joints()[i] - h.platform_joints()[i]).norm() < 1e-5,
            "B{i}"
        );
        assert!((g.leg_offsets()[i] - 93.0878873).abs() < 1e-5);
    }
}

#[test]
fn bora_like_readings_match_the_lab_home_reading() {
    let g = bora();
    let q = g.readings(&g.home().to_isometry());
    assert!(q.iter().all(|q| (q - 115.35).abs() < 1e-9));
}

fn pose_strategy() -> impl Strategy<Value = Pose> {
    (
        -12.0..12.0,
        -12.0..12.0,
        -6.0..6.0,
        -8.0..8.0,
        -8.0..8.0,
        -15.0..15.0,
    )
        .prop_map(|(tx, ty, tz, rx, ry, rz)| Pose::new(tx, ty, tz, rx, ry, rz))
}

fn shifted(g: &Geometry, p: Pose) -> Isometry3<f64> {
    let h = g.home();
    Pose::new(h.tx + p.tx, h.ty + p.ty, h.tz + p.tz, p.rx, p.ry, p.rz).to_isometry()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn fk_of_ik_round_trips(p in pose_strategy(), which in 0usize..3) {
        let g = [bora(), common::h811(), common::generic()][which].clone();
        let target = shifted(&g, p);
        let q = g.readings(&target);
        let found = g.forward(&q, &g.home().to_isometry()).unwrap();
        // Length units: platform joint positions agree to 1e-9.
        let r_found = found.pose.rotation.to_rotation_matrix();
        let r_target = target.rotation.to_rotation_matrix();
        for b in g.platform_joints() {
            let d = (r_found * b + found.pose.translation.vector) - (r_target * b + target.translation.vector);
            prop_assert!(d.norm() < 1e-9, "joint error {}", d.norm());
        }
        prop_assert!(found.residual < 1e-9);
        prop_assert!(found.iterations <= 8, "{} iterations", found.iterations);
    }

    #[test]
    fn jacobian_matches_finite_differences(p in pose_strategy(), which in 0usize..3) {
        let g = [bora(), common::h811(), common::generic()][which].clone();
        let x = shifted(&g, p);
        let j = g.jacobian(&x);
        let h = 1e-6;
        for k in 0..6 {
            let mut e = Vector6::zeros();
            e[k] = h;
            let moved = |s: f64| {
                let dv = Vector3::new(e[0], e[1], e[2]) * s;
                let dw = Vector3::new(e[3], e[4], e[5]) * s;
                Isometry3::from_parts(
                    Translation3::from(x.translation.vector + dv),
                    UnitQuaternion::from_scaled_axis(dw) * x.rotation,
                )
            };
            let plus = g.leg_lengths(&moved(1.0));
            let minus = g.leg_lengths(&moved(-1.0));
            for i in 0..6 {
                let fd = (plus[i] - minus[i]) / (2.0 * h);
                prop_assert!((fd - j[(i, k)]).abs() < 1e-6 * (1.0 + j[(i, k)].abs()),
                    "J[{i},{k}] = {} vs {fd}", j[(i, k)]);
            }
        }
    }

    #[test]
    fn planar_mirror_has_same_lengths_and_is_found(p in pose_strategy()) {
        let g = common::h811();
        let c = g.planar_base_height().unwrap();
        let x = shifted(&g, p);
        let m = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        let r = m * x.rotation.to_rotation_matrix().into_inner() * m;
        let t = m * x.translation.vector + Vector3::new(0.0, 0.0, 2.0 * c);
        let mirror = Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_matrix(&r));
        let a = g.leg_lengths(&x);
        let b = g.leg_lengths(&mirror);
        for i in 0..6 {
            prop_assert!((a[i] - b[i]).abs() < 1e-10);
        }
        // The direct model started near the mirror converges to it.
        let start = Isometry3::from_parts(
            Translation3::from(t + Vector3::new(0.5, -0.5, 1.0)),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.01, 0.02, -0.01)) * mirror.rotation,
        );
        let found = g.forward(&g.readings(&x), &start).unwrap();
        prop_assert!(g.pose_distance(&found.pose, &mirror) < 1e-9);
    }
}

#[test]
fn unreachable_lengths_fail_with_the_residual() {
    let g = bora();
    // Legs far too short for the joints to be that close in any pose.
    let q = std::array::from_fn(|i| 1.0 - g.leg_offsets()[i]);
    let err = g.forward(&q, &g.home().to_isometry()).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("residual"), "{msg}");
    match err {
        hexapod_model::ModelError::NoAssembly { residual, .. }
        | hexapod_model::ModelError::Singular { residual, .. } => assert!(residual > 1.0),
        other => panic!("{other:?}"),
    }
}

#[test]
fn batch_matches_single_solves() {
    let g = bora();
    let rows: Vec<[f64; 6]> = (0..200)
        .map(|k| {
            let s = k as f64 / 200.0;
            let p = Pose::new(
                10.0 * (6.0 * s).sin(),
                8.0 * (4.0 * s).cos(),
                144.0 + 5.0 * s,
                3.0 * s,
                -2.0,
                10.0 * s,
            );
            g.readings(&p.to_isometry())
        })
        .collect();
    let batch = g.forward_batch(&rows, 16);
    assert_eq!(batch.len(), rows.len());
    for (row, result) in rows.iter().zip(&batch) {
        let s = result.as_ref().unwrap();
        let q = g.readings(&s.pose);
        for i in 0..6 {
            assert!((q[i] - row[i]).abs() < 1e-9);
        }
    }
}

#[test]
fn jacobian_report_scales_rotations_by_platform_radius() {
    let g = common::h811();
    let x = Pose::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0).to_isometry();
    let report = g.jacobian_report(&x).unwrap();
    let r = g.platform_radius();
    assert!((r - 39.0).abs() < 0.1);
    let mut scaled = report.jacobian;
    for c in 3..6 {
        scaled.column_mut(c).scale_mut(1.0 / r);
    }
    let sv = scaled.singular_values();
    assert!((report.condition_number - sv.max() / sv.min()).abs() < 1e-9 * report.condition_number);
    assert!((report.determinant - report.jacobian.determinant()).abs() < 1e-12);
    assert!(report.condition_number >= 1.0 && report.condition_number < 100.0);
}

#[test]
fn a_leg_of_zero_length_makes_the_jacobian_undefined_not_nan() {
    let g = common::h811();
    // Platform joint 1 placed on base joint 1: leg 1 has length 0.
    let a = g.leg(0).base_joint - g.leg(0).platform_joint;
    let x = Pose::new(a.x, a.y, a.z, 0.0, 0.0, 0.0).to_isometry();
    assert!(g.leg(0).length(&x) < 1e-9);
    let err = g.jacobian_report(&x).unwrap_err();
    assert!(!err.is_bad_input());
    assert!(err.to_string().contains("leg 1 has zero length"), "{err}");
    let load = hexapod_model::Load::default();
    let err = g
        .statics(hexapod_model::Frame::Base, &x, &load)
        .unwrap_err();
    assert!(err.to_string().contains("leg 1 has zero length"), "{err}");
    let nan = nalgebra::Matrix6::from_element(f64::NAN);
    assert!(hexapod_model::singular_values("m", &nan).is_err());
}
