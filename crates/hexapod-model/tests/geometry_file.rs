//! The RON form of a geometry: the docs/formats.md format in, the same format out, and every
//! validation failure named with field and index.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use hexapod_model::{Geometry, ModelError, SymmetricLayout};

fn parse(text: &str) -> Result<Geometry, ron::error::SpannedError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
}

const H811: &str = include_str!("../../../fixtures/hexapod-h811.ron");
const BORA: &str = include_str!("../../../fixtures/hexapod-bora.ron");

#[test]
fn serializes_back_to_a_loadable_file() {
    for geometry in [
        parse(H811).unwrap(),
        parse(BORA).unwrap(),
        SymmetricLayout::bora_like().build().unwrap(),
    ] {
        let config =
            ron::ser::PrettyConfig::new().extensions(ron::extensions::Extensions::IMPLICIT_SOME);
        let text = ron::ser::to_string_pretty(&geometry, config).unwrap();
        assert!(!text.contains("Some("), "{text}");
        assert!(text.contains("base_joints") && text.contains("leg_offsets"));
        let again = parse(&text).unwrap();
        assert_eq!(again, geometry);
    }
}

#[test]
fn fixture_matches_the_library_layout() {
    let file = parse(BORA).unwrap();
    let lib = SymmetricLayout::bora_like().build().unwrap();
    for i in 0..6 {
        assert!((file.base_joints()[i] - lib.base_joints()[i]).norm() < 1e-6);
        assert!((file.platform_joints()[i] - lib.platform_joints()[i]).norm() < 1e-6);
        assert!((file.leg_offsets()[i] - lib.leg_offsets()[i]).abs() < 1e-6);
    }
    assert_eq!(file.stroke(), lib.stroke());
    assert_eq!(file.home(), lib.home());
}

#[test]
fn optional_fields_default() {
    let g = parse(
        "( base_joints: [(80,0,0),(0,80,0),(-80,0,0),(0,-80,0),(50,50,0),(-50,-50,0)],
           platform_joints: [(40,0,0),(0,40,0),(-40,0,0),(0,-40,0),(25,25,0),(-25,-25,0)] )",
    )
    .unwrap();
    assert!(g.leg_offsets().iter().all(|l| l.abs() < 1e-300));
    assert!(g.stroke().is_none() && g.base_joint_max_angle().is_none());
    assert!(g.home().tz > 0.0);
}

#[test]
fn errors_name_field_index_and_count() {
    let five = H811.replacen("(55.773843, 12.801635, -88.326097), ", "", 1);
    let msg = parse(&five).unwrap_err().to_string();
    assert!(
        msg.contains("base_joints") && msg.contains("found 5"),
        "{msg}"
    );
    let seven = H811.replacen(
        "(29.355221, 25.682309, 0.0),",
        "(29.355221, 25.682309, 0.0), (1, 2, 3),",
        1,
    );
    let msg = parse(&seven).unwrap_err().to_string();
    assert!(
        msg.contains("platform_joints") && msg.contains("found 7"),
        "{msg}"
    );
    let nan = H811.replacen("-38.973463, -41.900748", "-38.973463, inf", 1);
    let msg = parse(&nan).unwrap_err().to_string();
    assert!(
        msg.contains("base_joints[3].y") && msg.contains("inf"),
        "{msg}"
    );
    let angle = H811.replacen("  home: (", "  base_joint_max_angle: -3.0, home: (", 1);
    let msg = parse(&angle).unwrap_err().to_string();
    assert!(msg.contains("base_joint_max_angle"), "{msg}");
    let home = H811.replacen("rz: 0)", "rz: NaN)", 1);
    let msg = parse(&home).unwrap_err().to_string();
    assert!(msg.contains("home.rz"), "{msg}");
    let err = hexapod_model::Stroke::new(2.0, 2.0).unwrap_err();
    assert!(matches!(err, ModelError::StrokeOrder { .. }));
}
