//! `assembly_modes` against an independent exhaustive search: plain (undamped) Newton in
//! Euler-angle coordinates with a finite-difference Jacobian, from a dense grid of
//! starting poses. Every mode the exhaustive search finds must be among the modes found,
//! and no mode may be reported twice.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use hexapod_model::{AssemblyOptions, Geometry, Pose};
use nalgebra::{Matrix6, Vector3, Vector6};
use rayon::prelude::*;

/// Platform joints in the base frame: a pose representation independent of angles.
fn joints(g: &Geometry, pose: &Pose) -> [Vector3<f64>; 6] {
    let iso = pose.to_isometry();
    g.platform_joints()
        .map(|b| iso * nalgebra::Point3::from(b))
        .map(|p| p.coords)
}

fn joints_distance(a: &[Vector3<f64>; 6], b: &[Vector3<f64>; 6]) -> f64 {
    (0..6).map(|i| (a[i] - b[i]).norm()).fold(0.0, f64::max)
}

/// Plain Newton on x = (tx, ty, tz, rx, ry, rz in degrees) with central differences.
fn plain_newton(g: &Geometry, lengths: &[f64; 6], start: [f64; 6]) -> Option<Pose> {
    let f = |x: &Vector6<f64>| {
        let rho = g.leg_lengths(&Pose::from_array((*x).into()).to_isometry());
        Vector6::from_fn(|i, _| rho[i] - lengths[i])
    };
    let mut x = Vector6::from(start);
    for _ in 0..60 {
        let fx = f(&x);
        if !fx.amax().is_finite() || x.amax() > 1e4 {
            return None;
        }
        if fx.amax() < 1e-10 {
            return Some(Pose::from_array(x.into()));
        }
        let mut j = Matrix6::zeros();
        for k in 0..6 {
            let mut e = Vector6::zeros();
            e[k] = 1e-6;
            j.set_column(k, &((f(&(x + e)) - f(&(x - e))) / 2e-6));
        }
        x -= j.lu().solve(&fx)?;
    }
    None
}

fn exhaustive(g: &Geometry, lengths: &[f64; 6]) -> Vec<[Vector3<f64>; 6]> {
    let mut starts = Vec::new();
    for rx in (0..12).map(|k| -165.0 + 30.0 * k as f64) {
        for ry in (0..7).map(|k| -75.0 + 25.0 * k as f64) {
            for rz in (0..12).map(|k| -165.0 + 30.0 * k as f64) {
                for tz in [-180.0, -88.0, 0.0, 88.0] {
                    for (tx, ty) in [(0.0, 0.0), (40.0, 0.0), (-20.0, 35.0), (-20.0, -35.0)] {
                        starts.push([tx, ty, tz, rx, ry, rz]);
                    }
                }
            }
        }
    }
    let found: Vec<Pose> = starts
        .par_iter()
        .filter_map(|&s| plain_newton(g, lengths, s))
        .collect();
    let mut modes: Vec<[Vector3<f64>; 6]> = Vec::new();
    for p in found {
        let j = joints(g, &p);
        if modes.iter().all(|m| joints_distance(m, &j) > 1e-5) {
            modes.push(j);
        }
    }
    modes
}

fn check(g: &Geometry, lengths: &[f64; 6]) -> (usize, usize) {
    let readings = std::array::from_fn(|i| lengths[i] - g.leg_offsets()[i]);
    let modes = g.assembly_modes(&readings, AssemblyOptions::default());
    let ours: Vec<_> = modes
        .iter()
        .map(|s| {
            assert!(s.residual < 1e-9, "residual {}", s.residual);
            joints(g, &Pose::from_isometry(&s.pose))
        })
        .collect();
    for i in 0..ours.len() {
        for j in i + 1..ours.len() {
            assert!(
                joints_distance(&ours[i], &ours[j]) > 1e-4,
                "modes {i} and {j} are duplicates"
            );
        }
    }
    let reference = exhaustive(g, lengths);
    for (k, m) in reference.iter().enumerate() {
        assert!(
            ours.iter().any(|o| joints_distance(o, m) < 1e-6),
            "exhaustive mode {k} of {} missed (found {} modes)",
            reference.len(),
            ours.len()
        );
    }
    (ours.len(), reference.len())
}

#[test]
fn generic_geometry_finds_every_mode_of_the_exhaustive_search() {
    let g = common::generic();
    assert!(g.planar_base_height().is_none());
    for pose in [
        Pose::new(2.0, 1.0, 3.0, 4.0, -3.0, 5.0),
        Pose::new(-10.0, 6.0, -4.0, -8.0, 6.0, 20.0),
    ] {
        let lengths = g.leg_lengths(&pose.to_isometry());
        let (ours, reference) = check(&g, &lengths);
        eprintln!("generic: {ours} modes, exhaustive search {reference}");
        assert!(reference >= 2 && ours >= reference);
    }
}

#[test]
fn planar_h811_modes_come_in_mirror_pairs() {
    let g = common::h811();
    let readings = [2.0, 1.0, 0.5, -1.0, 0.0, 1.0];
    let lengths = std::array::from_fn(|i| readings[i] + g.leg_offsets()[i]);
    let (ours, reference) = check(&g, &lengths);
    eprintln!("h811: {ours} modes, exhaustive search {reference}");
    assert_eq!(ours % 2, 0);
    let c = g.planar_base_height().unwrap();
    let modes = g.assembly_modes(&readings, AssemblyOptions::default());
    for s in &modes {
        let p = Pose::from_isometry(&s.pose);
        let mirrored = joints(&g, &p).map(|v| Vector3::new(v.x, v.y, 2.0 * c - v.z));
        assert!(
            modes.iter().any(|o| joints_distance(
                &joints(&g, &Pose::from_isometry(&o.pose)),
                &mirrored
            ) < 1e-6),
            "mirror of {p:?} missing"
        );
    }
}
