//! Property tests of the arc-parameter model (proptest).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::f64::consts::{PI, TAU};

use ctr_kinematics::{Arc, ArcChain, Directions, chain_tip};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn close(a: &Isometry3<f64>, b: &Isometry3<f64>, tol: f64) -> bool {
    (a.translation.vector - b.translation.vector).norm() <= tol
        && a.rotation.angle_to(&b.rotation) <= tol
}

fn curvature() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), -1e-8..1e-8, -60.0..60.0,]
}

fn arc() -> impl Strategy<Value = Arc> {
    (curvature(), -PI..PI, 0.0..0.1).prop_map(|(k, phi, l)| Arc::new(k, phi, l))
}

fn arcs() -> impl Strategy<Value = Vec<Arc>> {
    prop::collection::vec(arc(), 1..6)
}

proptest! {
    /// Splitting arc j at a fraction f into (κ, φ, fℓ) and (κ, 0, (1 − f)ℓ) leaves
    /// every later frame and the tip unchanged (relative directions).
    #[test]
    fn splitting_an_arc_keeps_the_transform(arcs in arcs(), pick in 0usize..6, f in 0.0..1.0) {
        let j = pick % arcs.len();
        let a = arcs[j];
        let mut split = arcs.clone();
        split[j] = Arc::new(a.curvature, a.bending_direction, f * a.length);
        split.insert(j + 1, Arc::new(a.curvature, 0.0, (1.0 - f) * a.length));
        let whole = chain_tip(&arcs, Directions::Relative);
        let parts = chain_tip(&split, Directions::Relative);
        prop_assert!(close(&whole, &parts, 1e-12), "{whole} vs {parts}");
        // Absolute directions: both halves keep the same φ.
        let chain = ArcChain::new(&arcs, Directions::Relative).unwrap();
        let phi = chain.absolute_direction(j);
        let absolute: Vec<Arc> = (0..arcs.len())
            .map(|i| Arc::new(arcs[i].curvature, chain.absolute_direction(i), arcs[i].length))
            .collect();
        let mut abs_split = absolute.clone();
        abs_split[j] = Arc::new(a.curvature, phi, f * a.length);
        abs_split.insert(j + 1, Arc::new(a.curvature, phi, (1.0 - f) * a.length));
        let whole = chain_tip(&absolute, Directions::Absolute);
        let parts = chain_tip(&abs_split, Directions::Absolute);
        prop_assert!(close(&whole, &parts, 1e-12));
        prop_assert!(close(&whole, &chain.bishop_tip(), 1e-12));
    }

    /// Adding c to the first bending direction rotates the whole chain (every arc end
    /// frame, backbone point and tangent) by Rz(c) about the base.
    #[test]
    fn first_direction_rotates_the_chain(arcs in arcs(), c in -TAU..TAU) {
        let mut turned = arcs.clone();
        turned[0].bending_direction += c;
        let rz = Isometry3::from_parts(
            nalgebra::Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), c),
        );
        let a = ArcChain::new(&arcs, Directions::Relative).unwrap();
        let b = ArcChain::new(&turned, Directions::Relative).unwrap();
        for (fa, fb) in a.end_frames().zip(b.end_frames()) {
            prop_assert!(close(&(rz * fa), &fb, 1e-12), "{} vs {fb}", rz * fa);
        }
        // Points and tangents rotate; twist-free frames start from the unturned base
        // frame, so they are conjugated: Rz(c)·F·Rz(−c).
        for (sa, sb) in a.sample(9).iter().zip(&b.sample(9)) {
            prop_assert!((rz * sa.position - sb.position).norm() <= 1e-12);
            prop_assert!((rz * sa.tangent - sb.tangent).norm() <= 1e-12);
            prop_assert!(close(&(rz * sa.frame() * rz.inverse()), &sb.frame(), 1e-12));
        }
    }

    /// A full circle, κℓ = 2π, returns to its start: same point and tangent, the Bishop
    /// frame unchanged, and Webster & Jones' frame turned by Rz(φ) only.
    #[test]
    fn full_circle_returns_to_start(kappa in prop_oneof![-200.0..-0.5, 0.5..200.0], phi in -PI..PI) {
        let arc = Arc::new(kappa, phi, TAU / kappa.abs());
        let tol = 1e-12 * arc.length.max(1.0);
        prop_assert!(close(&arc.bishop_transform(), &Isometry3::identity(), tol));
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), phi);
        prop_assert!(close(&arc.transform(), &Isometry3::from_parts(Default::default(), rz), tol));
        let chain = ArcChain::new(&[arc], Directions::Relative).unwrap();
        let samples = chain.sample(64);
        let last = samples.last().unwrap();
        prop_assert!(last.position.coords.norm() <= tol);
        prop_assert!((last.tangent - Vector3::z()).norm() <= tol);
        // Halfway round, the point is the diameter 2/|κ| away from the start.
        let half = chain.point_at(0.5 * arc.length);
        prop_assert!((half.coords.norm() - 2.0 / kappa.abs()).abs() <= tol);
    }
}
