//! Tube meshes: closed, consistently oriented, the right volume, and written faithfully.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::collections::HashMap;
use std::f64::consts::{PI, TAU};

use ctr_kinematics::{Arc, ArcChain, Directions, TriMesh, sweep_tube};
use nalgebra::{Isometry3, Point3, Vector3};
use proptest::prelude::*;

/// Every undirected edge is used by exactly two triangles, once in each direction (a
/// closed, consistently oriented surface); returns the first violation.
fn closure_defect(triangles: &[[u32; 3]]) -> Option<String> {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in triangles {
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return Some(format!("triangle {t:?} repeats a vertex"));
        }
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        let back = directed.get(&(b, a)).copied().unwrap_or(0);
        if n != 1 || back != 1 {
            return Some(format!("edge {a}–{b} used {n} times forward, {back} back"));
        }
    }
    None
}

fn random_arcs() -> impl Strategy<Value = Vec<Arc>> {
    prop::collection::vec(
        (
            prop_oneof![Just(0.0), -1e-8..1e-8, -30.0..30.0],
            -PI..PI,
            0.0..0.08,
        )
            .prop_map(|(k, phi, l)| Arc::new(k, phi, l)),
        1..5,
    )
}

proptest! {
    #[test]
    fn chain_meshes_are_closed(
        arcs in random_arcs(),
        outer in 1e-4..1e-2,
        hollow in 0.0..0.9,
        solid in any::<bool>(),
        radial in 3usize..20,
        segments in 20usize..60,
        a in 0.0..1.0,
        b in 0.0..1.0,
    ) {
        let chain = ArcChain::new(&arcs, Directions::Relative).unwrap();
        let inner = if solid { 0.0 } else { hollow * outer };
        let total = chain.total_length();
        let (s0, s1) = (a * total, b * total);
        let mesh = chain.tube_mesh((s0, s1), segments, outer, inner, radial);
        if (s1 - s0).abs() > 1e-12 * total {
            prop_assert!(!mesh.is_empty());
            prop_assert_eq!(closure_defect(&mesh.triangles), None);
            // Pappus: volume ≈ annulus area × swept length, from the polygonal rings (the
            // segments turn by at most 0.5 rad, so the chords are within 1 % of the arcs).
            let polygon = 0.5 * radial as f64 * (TAU / radial as f64).sin();
            let expected = polygon * (outer * outer - inner * inner) * (s1 - s0).abs();
            prop_assert!(mesh.signed_volume() > 0.0);
            prop_assert!((mesh.signed_volume() / expected - 1.0).abs() < 0.03,
                "volume {} vs {expected}", mesh.signed_volume());
        }
    }
}

#[test]
fn straight_tube_has_the_exact_prism_volume() {
    let frames: Vec<Isometry3<f64>> = (0..=5)
        .map(|k| Isometry3::translation(0.0, 0.0, 0.01 * k as f64))
        .collect();
    for (inner, caps) in [(0.0, 2 * 12), (0.3e-3, 4 * 12)] {
        let mesh = sweep_tube(&frames, 0.5e-3, inner, 12);
        assert_eq!(closure_defect(&mesh.triangles), None);
        assert_eq!(
            mesh.triangles.len(),
            caps + 5 * 2 * 12 * if inner > 0.0 { 2 } else { 1 }
        );
        let polygon = 0.5 * 12.0 * (TAU / 12.0).sin();
        let expected = polygon * (0.5e-3f64.powi(2) - inner * inner) * 0.05;
        assert!((mesh.signed_volume() / expected - 1.0).abs() < 1e-12);
    }
}

/// Rings sit at the right radius in the plane normal to the backbone and do not rotate
/// about it (Bishop frames): vertex k of every ring lies on one helix-free line for a
/// planar arc, i.e. stays in the same position relative to the bending plane.
#[test]
fn rings_are_normal_to_the_backbone_and_untwisted() {
    let chain = ArcChain::new(
        &[Arc::new(15.0, 0.7, 0.1), Arc::new(15.0, 0.0, 0.05)],
        Directions::Relative,
    )
    .unwrap();
    let mut frames = Vec::new();
    chain.frames_between(0.0, 0.15, 30, &mut frames);
    let m = 10;
    let mesh = sweep_tube(&frames, 1e-3, 0.0, m);
    // The whole chain is one planar arc (same curvature, relative φ = 0 for the second
    // arc), so the bending plane is fixed: vertex 0 of every ring must be the frame's
    // point plus 1 mm along a fixed-angle direction in the bending plane.
    let n = Vector3::new(0.7f64.cos(), 0.7f64.sin(), 0.0);
    for (i, frame) in frames.iter().enumerate() {
        let centre = Point3::from(frame.translation.vector);
        let tangent = frame.rotation * Vector3::z();
        for k in 0..m {
            let v = mesh.vertices[i * m + k];
            assert!(((v - centre).norm() - 1e-3).abs() < 1e-15);
            assert!((v - centre).dot(&tangent).abs() < 1e-15);
        }
        // Component of ring vertex 0's offset out of the bending plane (spanned by n and
        // z in the base frame) is the same for all rings: no twist.
        let out_of_plane = n.cross(&Vector3::z()).normalize();
        let first = (mesh.vertices[i * m] - centre).dot(&out_of_plane);
        let expected = (frames[0].rotation * Vector3::x()).dot(&out_of_plane) * 1e-3;
        assert!(
            (first - expected).abs() < 1e-15,
            "ring {i}: {first} vs {expected}"
        );
    }
}

#[test]
fn appending_meshes_keeps_both_closed() {
    let chain = ArcChain::new(&[Arc::new(20.0, 0.0, 0.1)], Directions::Relative).unwrap();
    let mut both = chain.tube_mesh((0.0, 0.06), 10, 1e-3, 0.6e-3, 12);
    let inner = chain.tube_mesh((0.0, 0.1), 10, 0.5e-3, 0.2e-3, 12);
    let volume = both.signed_volume() + inner.signed_volume();
    let n = both.triangles.len();
    both.append(&inner);
    assert_eq!(both.triangles.len(), n + inner.triangles.len());
    assert_eq!(closure_defect(&both.triangles), None);
    assert!((both.signed_volume() - volume).abs() < 1e-18);
}

#[test]
fn fewer_than_two_frames_give_an_empty_mesh() {
    assert!(sweep_tube(&[], 1.0, 0.0, 8).is_empty());
    assert!(sweep_tube(&[Isometry3::identity()], 1.0, 0.0, 8).is_empty());
}

fn sample_mesh() -> TriMesh {
    let chain = ArcChain::new(
        &[Arc::new(0.0, 0.0, 0.02), Arc::new(30.0, 1.0, 0.05)],
        Directions::Relative,
    )
    .unwrap();
    chain.tube_mesh((0.0, 0.07), 20, 1e-3, 0.5e-3, 16)
}

#[test]
fn obj_reads_back_to_the_same_mesh() {
    let mesh = sample_mesh();
    let mut bytes = Vec::new();
    mesh.write_obj(&mut bytes).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let v: Vec<f64> = words.map(|w| w.parse().unwrap()).collect();
                vertices.push(Point3::new(v[0], v[1], v[2]));
            }
            Some("f") => {
                let f: Vec<u32> = words.map(|w| w.parse::<u32>().unwrap() - 1).collect();
                triangles.push([f[0], f[1], f[2]]);
            }
            _ => {}
        }
    }
    assert_eq!(vertices, mesh.vertices);
    assert_eq!(triangles, mesh.triangles);
}

#[test]
fn binary_stl_has_the_triangles_and_unit_normals() {
    let mesh = sample_mesh();
    let mut bytes = Vec::new();
    mesh.write_stl_binary(&mut bytes).unwrap();
    let count = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(count, mesh.triangles.len());
    assert_eq!(bytes.len(), 84 + 50 * count);
    let f = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as f64;
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let at = 84 + 50 * t;
        let normal = Vector3::new(f(at), f(at + 4), f(at + 8));
        assert!((normal.norm() - 1.0).abs() < 1e-6);
        let a = mesh.vertices[tri[0] as usize];
        assert!((f(at + 12) - a.x).abs() < 1e-8 && (f(at + 20) - a.z).abs() < 1e-8);
        assert_eq!(&bytes[at + 48..at + 50], &[0, 0]);
    }
}
