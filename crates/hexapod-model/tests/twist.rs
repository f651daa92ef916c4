//! The strut twist through the screw (docs/models.md §6b) in the models: IK∘FK, the Jacobian of
//! the corrected readings against finite differences, the closed form of a pure spin, the
//! geometry file's three fields.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use hexapod_model::{Geometry, Pose, ScrewTwist, SymmetricLayout};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use proptest::prelude::*;

fn bora_twisted() -> Geometry {
    common::twisted(&SymmetricLayout::bora_like().build().unwrap(), 1.0)
}

fn parse(text: &str) -> Result<Geometry, ron::error::SpannedError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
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
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn fk_of_ik_round_trips_with_the_correction(p in pose_strategy(), which in 0usize..2) {
        let g = [bora_twisted(), common::twisted(&common::h811(), -0.5)][which].clone();
        let target = shifted(&g, p);
        let q = g.readings(&target);
        let found = g.forward(&q, &g.home().to_isometry()).unwrap();
        prop_assert!(g.pose_distance(&found.pose, &target) < 1e-9,
            "pose error {}", g.pose_distance(&found.pose, &target));
        prop_assert!(found.residual < 1e-9);
        prop_assert!(found.iterations <= 8, "{} iterations", found.iterations);
    }

    #[test]
    fn jacobian_of_corrected_readings_matches_finite_differences(p in pose_strategy()) {
        let g = bora_twisted();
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
            let plus = g.readings(&moved(1.0));
            let minus = g.readings(&moved(-1.0));
            for i in 0..6 {
                let fd = (plus[i] - minus[i]) / (2.0 * h);
                prop_assert!((fd - j[(i, k)]).abs() < 1e-6 * (1.0 + j[(i, k)].abs()),
                    "J[{i},{k}] = {} vs {fd}", j[(i, k)]);
            }
        }
    }
}

#[test]
fn the_correction_differs_from_the_classical_jacobian() {
    // A test that could not fail if the twist terms were dropped from the rows.
    let g = bora_twisted();
    let classical = SymmetricLayout::bora_like().build().unwrap();
    let x = Pose::new(2.0, -1.0, 145.0, 3.0, -2.0, 8.0).to_isometry();
    let d = (g.jacobian(&x) - classical.jacobian(&x)).abs().max();
    assert!(d > 1e-4, "{d}");
}

#[test]
#[allow(clippy::needless_range_loop)]
fn a_spin_about_the_strut_changes_the_reading_by_the_lead_fraction() {
    // Closed form: turn the platform axis about the strut by φ; the reading grows by p·φ/2π.
    let g = bora_twisted();
    let home = g.home().to_isometry();
    let base = g.readings(&home);
    for i in 0..6 {
        let mut leg = g.leg(i);
        let u = (home * nalgebra::Point3::from(leg.platform_joint)).coords - leg.base_joint;
        let u = u / u.norm();
        let mut twist = leg.twist.unwrap();
        let phi = 10f64.to_radians();
        twist.platform_axis = UnitQuaternion::from_scaled_axis(u * phi) * twist.platform_axis;
        leg.twist = Some(twist);
        let spin0 = g
            .leg(i)
            .state(&nalgebra::Matrix3::identity(), &home.translation.vector)
            .spin;
        let state = leg.state(&nalgebra::Matrix3::identity(), &home.translation.vector);
        assert!(((state.spin - spin0).abs() - phi).abs() < 1e-12, "leg {i}");
        let dq = state.reading - base[i];
        assert!((dq.abs() - twist.lead * phi / std::f64::consts::TAU).abs() < 1e-12);
    }
}

#[test]
fn zero_lead_is_the_classical_model() {
    let g = SymmetricLayout::bora_like().build().unwrap();
    let zero = common::twisted(&g, 0.0);
    let x = Pose::new(5.0, 3.0, 140.0, 4.0, -6.0, 12.0).to_isometry();
    let (a, b) = (g.readings(&x), zero.readings(&x));
    assert!((0..6).all(|i| (a[i] - b[i]).abs() < 1e-12));
    assert!((g.jacobian(&x) - zero.jacobian(&x)).abs().max() < 1e-12);
}

#[test]
fn workspace_and_limits_see_the_correction() {
    // A reading at the stroke's edge: the lead moves it across.
    let g = SymmetricLayout::bora_like().build().unwrap();
    let x = Pose::new(0.0, 0.0, 144.0, 0.0, 0.0, 14.0).to_isometry();
    let classical = g.inverse(&x);
    let twisted = common::twisted(&g, 5.0).inverse(&x);
    assert!(
        (0..6).any(|i| (classical.legs[i] - twisted.legs[i]).abs() > 0.05),
        "{:?} vs {:?}",
        classical.legs,
        twisted.legs
    );
}

#[test]
fn the_file_round_trips_with_leads_and_axes() {
    let g = bora_twisted();
    let config =
        ron::ser::PrettyConfig::new().extensions(ron::extensions::Extensions::IMPLICIT_SOME);
    let text = ron::ser::to_string_pretty(&g, config).unwrap();
    for field in ["screw_leads", "base_axes", "platform_axes"] {
        assert!(text.contains(field), "{text}");
    }
    let again = parse(&text).unwrap();
    let x = Pose::new(1.0, 2.0, 143.0, 2.0, 3.0, -9.0).to_isometry();
    let (a, b) = (g.readings(&x), again.readings(&x));
    assert!((0..6).all(|i| (a[i] - b[i]).abs() < 1e-12));
    // Without the fields the file means what it always meant: no twist written.
    let plain = SymmetricLayout::bora_like().build().unwrap();
    let text = ron::ser::to_string_pretty(&plain, ron::ser::PrettyConfig::new()).unwrap();
    assert!(!text.contains("screw_leads"));
}

const H811: &str = include_str!("../../../fixtures/hexapod-h811.ron");

fn with_fields(extra: &str) -> String {
    H811.replacen("  home: (", &format!("  {extra}\n  home: ("), 1)
}

const AXES: &str = "[(1,0,0),(0,1,0),(1,1,0),(1,0,0),(0,1,0),(1,-1,0)]";

#[test]
fn the_three_fields_go_together_and_are_checked() {
    let ok = with_fields(&format!(
        "screw_leads: [1, 1, 1, 1, 1, 1], base_axes: {AXES}, platform_axes: {AXES},"
    ));
    let g = parse(&ok).unwrap();
    assert!(g.twist().is_some());
    let t = g.twist().unwrap();
    assert!(
        (t[2].base_axis.norm() - 1.0).abs() < 1e-12,
        "axes are normalised"
    );
    let missing = with_fields(&format!(
        "screw_leads: [1, 1, 1, 1, 1, 1], base_axes: {AXES},"
    ));
    let msg = parse(&missing).unwrap_err().to_string();
    assert!(
        msg.contains("platform_axes") && msg.contains("all three"),
        "{msg}"
    );
    let short = with_fields(&format!(
        "screw_leads: [1, 1, 1, 1, 1], base_axes: {AXES}, platform_axes: {AXES},"
    ));
    let msg = parse(&short).unwrap_err().to_string();
    assert!(
        msg.contains("screw_leads") && msg.contains("found 5"),
        "{msg}"
    );
    let zero = with_fields(&format!(
        "screw_leads: [1, 1, 1, 1, 1, 1], base_axes: [(0,0,0),(0,1,0),(1,1,0),(1,0,0),(0,1,0),(1,-1,0)], platform_axes: {AXES},"
    ));
    let msg = parse(&zero).unwrap_err().to_string();
    assert!(
        msg.contains("base_axes[0]") && msg.contains("non-zero"),
        "{msg}"
    );
    let nan = with_fields(&format!(
        "screw_leads: [1, NaN, 1, 1, 1, 1], base_axes: {AXES}, platform_axes: {AXES},"
    ));
    let msg = parse(&nan).unwrap_err().to_string();
    assert!(msg.contains("screw_leads[1]"), "{msg}");
}

#[test]
fn an_axis_along_its_leg_is_refused() {
    // Leg 1 of the H-811 at home, as a base axis: the spin about the strut is undefined.
    let g = common::h811();
    let home = g.home().to_isometry();
    let d = home * nalgebra::Point3::from(g.platform_joints()[0])
        - nalgebra::Point3::from(g.base_joints()[0]);
    let mut twist = std::array::from_fn(|i| {
        ScrewTwist::tangential(1.0, &g.base_joints()[i], &g.platform_joints()[i])
    });
    twist[0].base_axis = d;
    let err = g.with_twist(Some(twist)).unwrap_err();
    assert!(err.is_bad_input());
    let msg = err.to_string();
    assert!(
        msg.contains("base_axes[0]") && msg.contains("leg 1"),
        "{msg}"
    );
}

#[test]
fn a_joint_at_1e308_is_too_large_not_coincident() {
    // Issue 20: the joint's norm overflowed and every pair "coincided".
    let far = H811.replacen("55.773843, 12.801635", "1e308, 12.801635", 1);
    let msg = parse(&far).unwrap_err().to_string();
    assert!(!msg.contains("coincide"), "{msg}");
    assert!(
        msg.contains("base_joints[0].x") && msg.contains("1e100"),
        "{msg}"
    );
    // One far joint (within range) does not make the others coincide either.
    let distant = H811.replacen("55.773843, 12.801635", "1e60, 12.801635", 1);
    assert!(parse(&distant).is_ok());
}
