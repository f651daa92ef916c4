//! Independent evaluation of chained arc transforms: docs/models.md §1 written out with plain 4×4
//! arrays (no nalgebra, no code from the crate), compared on seeded random chains that
//! include κ = 0 and |κ| < 1e-8 arcs, to 1e-12.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use ctr_kinematics::{Arc, ArcChain, Directions, chain_tip};
use nalgebra::Isometry3;

type M4 = [[f64; 4]; 4];

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn identity() -> M4 {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

fn rz(a: f64) -> M4 {
    let mut m = identity();
    m[0] = [a.cos(), -a.sin(), 0.0, 0.0];
    m[1] = [a.sin(), a.cos(), 0.0, 0.0];
    m
}

/// T(κ, φ, ℓ) = [Rz(φ)·Ry(κℓ), Rz(φ)·p], p = [(1 − cos κℓ)/κ, 0, sin κℓ/κ], with the
/// docs/models.md series p_x = κℓ²/2·(1 − (κℓ)²/12), p_z = ℓ·(1 − (κℓ)²/6) for small κℓ.
fn webster_jones(kappa: f64, phi: f64, length: f64) -> M4 {
    let t = kappa * length;
    let (px, pz) = if kappa == 0.0 {
        (0.0, length)
    } else if t.abs() < 1e-3 {
        (
            kappa * length * length / 2.0 * (1.0 - t * t / 12.0),
            length * (1.0 - t * t / 6.0),
        )
    } else {
        ((1.0 - t.cos()) / kappa, t.sin() / kappa)
    };
    let a: M4 = [
        [t.cos(), 0.0, t.sin(), px],
        [0.0, 1.0, 0.0, 0.0],
        [-t.sin(), 0.0, t.cos(), pz],
        [0.0, 0.0, 0.0, 1.0],
    ];
    mul(&rz(phi), &a)
}

fn assert_close(m: &M4, iso: &Isometry3<f64>, tol: f64, what: &str) {
    let h = iso.to_homogeneous();
    for i in 0..3 {
        for j in 0..4 {
            let d = (m[i][j] - h[(i, j)]).abs();
            assert!(
                d <= tol,
                "{what}: entry ({i},{j}) differs by {d:e}: {m:?} vs {h}"
            );
        }
    }
}

use microkin_rng::SplitMix64 as Rng;

/// A random arc: a quarter each straight, |κ| < 1e-8, moderate and strongly curved.
fn random_arc(rng: &mut Rng) -> Arc {
    let kappa = match (rng.next_f64() * 4.0) as u32 {
        0 => 0.0,
        1 => rng.uniform(-1e-8, 1e-8),
        2 => rng.uniform(-5.0, 5.0),
        _ => rng.uniform(-60.0, 60.0),
    };
    let length = if rng.next_f64() < 0.05 {
        0.0
    } else {
        rng.uniform(0.0, 0.1)
    };
    Arc::new(kappa, rng.uniform(-7.0, 7.0), length)
}

#[test]
fn models_test_value() {
    // docs/models.md §1: T(10, 0, 0.1) has p = (0.0459698, 0, 0.0841471), R = Ry(1 rad).
    let t = Arc::new(10.0, 0.0, 0.1).transform();
    let p = t.translation.vector;
    assert!((p.x - 0.045_969_8).abs() < 5e-8 && p.y.abs() < 1e-15);
    assert!((p.z - 0.084_147_1).abs() < 5e-8);
    let reference = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::y_axis(), 1.0);
    assert!(t.rotation.to_rotation_matrix().angle_to(&reference) < 1e-15);
    assert_close(&webster_jones(10.0, 0.0, 0.1), &t, 1e-15, "T(10, 0, 0.1)");
}

#[test]
fn chained_transforms_match_plain_matrices() {
    let mut rng = Rng::new(2026);
    for case in 0..2000 {
        let n = 1 + (rng.next_f64() * 8.0) as usize;
        let arcs: Vec<Arc> = (0..n).map(|_| random_arc(&mut rng)).collect();
        let chain = ArcChain::new(&arcs, Directions::Relative).unwrap();
        let mut reference = identity();
        for (j, arc) in arcs.iter().enumerate() {
            reference = mul(
                &reference,
                &webster_jones(arc.curvature, arc.bending_direction, arc.length),
            );
            assert_close(
                &reference,
                &chain.end_frame(j),
                1e-12,
                &format!("case {case} arc {j}"),
            );
        }
        assert_close(&reference, &chain.tip(), 1e-12, &format!("case {case} tip"));
        let direct = chain_tip(&arcs, Directions::Relative);
        assert_close(
            &reference,
            &direct,
            1e-12,
            &format!("case {case} chain_tip"),
        );
    }
}

/// The twist-free form Π Rz(Φ_j)·A_j·Rz(−Φ_j) with absolute Φ_j = φ_0 + … + φ_j equals
/// the relative product times Rz(−Φ_last) (docs/models.md §1).
#[test]
fn bishop_form_differs_by_the_accumulated_direction() {
    let mut rng = Rng::new(99);
    for case in 0..500 {
        let n = 1 + (rng.next_f64() * 6.0) as usize;
        let arcs: Vec<Arc> = (0..n).map(|_| random_arc(&mut rng)).collect();
        let mut reference = identity();
        let mut total = 0.0;
        for arc in &arcs {
            reference = mul(
                &reference,
                &webster_jones(arc.curvature, arc.bending_direction, arc.length),
            );
            total += arc.bending_direction;
        }
        let absolute: Vec<Arc> = arcs
            .iter()
            .scan(0.0, |phi, arc| {
                *phi += arc.bending_direction;
                Some(Arc::new(arc.curvature, *phi, arc.length))
            })
            .collect();
        let reference = mul(&reference, &rz(-total));
        let bishop = chain_tip(&absolute, Directions::Absolute);
        assert_close(&reference, &bishop, 1e-12, &format!("case {case} absolute"));
        let chain = ArcChain::new(&arcs, Directions::Relative).unwrap();
        assert_close(
            &reference,
            &chain.bishop_tip(),
            1e-12,
            &format!("case {case} bishop tip"),
        );
    }
}
