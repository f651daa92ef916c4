//! The bending-only model against an independent evaluation written from docs/models.md §2:
//! breakpoints collected and merged here, the curvature vector u = [−κ_y, κ_x, 0] per
//! section, and the shape integrated with the exact exponential of a constant curvature
//! (Rodrigues), without ctr-kinematics.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use common::{Rng, random_three, spec_two_tube};
use ctr_mechanics::{Actuation, BendingShape, Robot, Sections, bending_tip};
use nalgebra::{Matrix3, Rotation3, Vector3};

struct RefSection {
    start: f64,
    end: f64,
    kx: f64,
    ky: f64,
    tubes: Vec<usize>,
}

fn reference_sections(robot: &Robot, act: &Actuation) -> Vec<RefSection> {
    let mut points = vec![0.0];
    for (i, t) in robot.tubes().iter().enumerate() {
        let b = act.translations()[i];
        points.push(b + t.straight_length);
        points.push(b + t.straight_length + t.curved_length);
    }
    let mut points: Vec<f64> = points.into_iter().filter(|&s| s >= 0.0).collect();
    points.sort_by(|a, b| a.partial_cmp(b).unwrap());
    points.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut out = Vec::new();
    for w in points.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        let (mut num_x, mut num_y, mut den) = (0.0, 0.0, 0.0);
        let mut tubes = Vec::new();
        for (i, t) in robot.tubes().iter().enumerate() {
            let b = act.translations()[i];
            if mid > b + t.straight_length + t.curved_length {
                continue;
            }
            tubes.push(i);
            let ei = t.youngs_modulus * std::f64::consts::PI / 64.0
                * (t.outer_diameter.powi(4) - t.inner_diameter.powi(4));
            den += ei;
            if mid > b + t.straight_length {
                num_x += ei * t.curvature * act.rotations()[i].cos();
                num_y += ei * t.curvature * act.rotations()[i].sin();
            }
        }
        out.push(RefSection {
            start: w[0],
            end: w[1],
            kx: num_x / den,
            ky: num_y / den,
            tubes,
        });
    }
    out
}

fn skew(u: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -u.z, u.y, u.z, 0.0, -u.x, -u.y, u.x, 0.0)
}

/// Tip position and rotation by the exact exponential of each constant curvature.
fn reference_tip(sections: &[RefSection]) -> (Vector3<f64>, Matrix3<f64>) {
    let (mut p, mut r) = (Vector3::zeros(), Matrix3::identity());
    for sec in sections {
        let u = Vector3::new(-sec.ky, sec.kx, 0.0);
        let l = sec.end - sec.start;
        let w = u.norm();
        let e_z = Vector3::z();
        let integral = if w == 0.0 {
            l * e_z
        } else {
            let s = skew(&u);
            l * e_z
                + (1.0 - (w * l).cos()) / (w * w) * s * e_z
                + (w * l - (w * l).sin()) / (w * w * w) * s * s * e_z
        };
        p += r * integral;
        r *= Rotation3::from_scaled_axis(u * l).into_inner();
    }
    (p, r)
}

fn check(robot: &Robot, act: &Actuation) {
    let reference = reference_sections(robot, act);
    let sections = Sections::new(robot, act);
    assert_eq!(sections.len(), reference.len());
    for (got, want) in sections.as_slice().iter().zip(&reference) {
        assert!((got.start - want.start).abs() < 1e-12);
        assert!((got.end - want.end).abs() < 1e-12);
        assert!((got.curvature_xy[0] - want.kx).abs() < 1e-9);
        assert!((got.curvature_xy[1] - want.ky).abs() < 1e-9);
        assert_eq!(got.tubes.iter().collect::<Vec<_>>(), want.tubes);
        let kappa = want.kx.hypot(want.ky);
        assert!((got.curvature - kappa).abs() < 1e-9);
        if kappa > 0.0 {
            let d = got.bending_direction - want.ky.atan2(want.kx);
            assert!(d.sin().abs() < 1e-12 && d.cos() > 0.0);
        }
    }
    let (p, r) = reference_tip(&reference);
    let tip = bending_tip(robot, act);
    assert!(
        (tip.translation.vector - p).norm() < 1e-12,
        "tip {} vs reference {}",
        tip.translation.vector,
        p
    );
    let rot = tip.rotation.to_rotation_matrix().into_inner();
    assert!((rot - r).norm() < 1e-12);
    let shape = BendingShape::new(robot, act).unwrap();
    assert!((shape.tip().translation.vector - p).norm() < 1e-12);
    let backbone = shape.backbone(7);
    assert_eq!(backbone.len(), 1 + 7 * reference.len());
    let last = backbone.last().unwrap();
    assert!((last.position().coords - p).norm() < 1e-12);
}

#[test]
fn random_three_tube_robots_match_the_reference() {
    let mut rng = Rng::new(42);
    for _ in 0..200 {
        let (robot, act) = random_three(&mut rng);
        check(&robot, &act);
    }
}

#[test]
fn spec_example_sections() {
    let (robot, act) = spec_two_tube();
    check(&robot, &act);
    // Breakpoints: 0, 0.08 (tube 0 curves), 0.125 (tube 1 curves), 0.144 (tube 0 tip), 0.175.
    let sections = Sections::new(&robot, &act);
    let ends: Vec<f64> = sections.as_slice().iter().map(|s| s.end).collect();
    for (got, want) in ends.iter().zip([0.08, 0.125, 0.144, 0.175]) {
        assert!((got - want).abs() < 1e-12, "{ends:?}");
    }
}

#[test]
fn curved_part_behind_the_plate_and_retracted_tubes() {
    // Tube 0 curves from s = -0.01 (behind the plate); tube 1 is retracted to s <= 0
    // except that tube 2 (innermost) reaches out.
    let t0 = common::tube(2.2e-3, 1.9e-3, 0.05, 0.06, 10.0);
    let t1 = common::tube(1.7e-3, 1.4e-3, 0.05, 0.02, 15.0);
    let t2 = common::tube(1.2e-3, 0.9e-3, 0.2, 0.05, 20.0);
    let robot = Robot::new(vec![t0, t1, t2]).unwrap();
    let act = Actuation::new(&[0.3, -1.0, 2.0], &[-0.06, -0.07, -0.08]).unwrap();
    // Tube 1 tip at 0.0: is it allowed? tips must be nondecreasing: tube 0 tip 0.05, tube 1
    // tip 0.0 < 0.05 is an error — so make tube 1 long enough and check the error too.
    assert!(robot.check(&act).is_err());
    let t1 = common::tube(1.7e-3, 1.4e-3, 0.09, 0.03, 15.0);
    let robot = Robot::new(vec![t0, t1, t2]).unwrap();
    robot.check(&act).unwrap();
    check(&robot, &act);
    let sections = Sections::new(&robot, &act);
    assert!(sections.as_slice()[0].is_curved(0));
    assert!((sections.as_slice()[0].start).abs() < 1e-15);
    // Every tube retracted: no sections, tip at the base.
    let act = Actuation::new(&[0.0; 3], &[-0.11, -0.12, -0.25]).unwrap();
    robot.check(&act).unwrap();
    assert!(Sections::new(&robot, &act).is_empty());
    assert!(bending_tip(&robot, &act).translation.vector.norm() < 1e-15);
}

#[test]
fn coincident_breakpoints_are_merged() {
    let t0 = common::tube(2.2e-3, 1.9e-3, 0.05, 0.05, 10.0);
    let t1 = common::tube(1.7e-3, 1.4e-3, 0.05, 0.05, 12.0);
    let robot = Robot::new(vec![t0, t1]).unwrap();
    let act = Actuation::new(&[0.0, 1.0], &[-0.02, -0.02 - 1e-13]).unwrap();
    // The inner tip 1e-13 m behind the outer one is the same tip (merged), not an error.
    robot.check(&act).unwrap();
    let sections = Sections::new(&robot, &act);
    assert_eq!(sections.len(), 2);
    check(&robot, &act);
}
