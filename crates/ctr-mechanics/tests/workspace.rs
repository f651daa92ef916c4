//! The workspace sampler: the unit cube maps onto exactly the feasible translations, a
//! two-tube cloud at fixed rotations matches tips computed here from the planar arc
//! formulas, the voxel volume converges with N, the torsion model excludes snapping
//! configurations, and the loaded model's workspace reduces to the torsion model's.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use common::{Rng, tube};
use ctr_mechanics::{
    Actuation, ActuationSpace, Excluded, Extent, Load, MechanicsError, ModelKind, Options,
    PointSequence, Robot, Sequence, VoxelVolume, Workspace,
};
use nalgebra::{Point3, Vector3};

/// Outer tube: straight 0.05, curved 0.03 at κ = 10; inner: straight 0.07, curved 0.05 at
/// κ = 15 (lengths 0.08 and 0.12).
fn two_tube() -> Robot {
    Robot::new(vec![
        tube(1.2e-3, 1.0e-3, 0.05, 0.03, 10.0),
        tube(0.8e-3, 0.6e-3, 0.07, 0.05, 15.0),
    ])
    .unwrap()
}

/// Tip of a planar chain of arcs (signed curvature in the x–z plane, length), from the
/// arc formulas: each arc turns the tangent by κℓ, and moves the point by
/// ((1 − cos κℓ)/κ, sin κℓ/κ) in its start frame.
fn planar_tip(arcs: &[(f64, f64)]) -> Point3<f64> {
    let (mut x, mut z, mut theta) = (0.0, 0.0, 0.0f64);
    for &(kappa, length) in arcs {
        let (dx, dz) = if kappa == 0.0 {
            (0.0, length)
        } else {
            (
                (1.0 - (kappa * length).cos()) / kappa,
                (kappa * length).sin() / kappa,
            )
        };
        x += dx * theta.cos() + dz * theta.sin();
        z += -dx * theta.sin() + dz * theta.cos();
        theta += kappa * length;
    }
    Point3::new(x, 0.0, z)
}

/// The planar tip of `two_tube()` with the inner tube's rotation 0 or π (signs σ_i), from
/// independently collected breakpoints and the stiffness-weighted curvature.
fn expected_tip(robot: &Robot, signs: [f64; 2], beta: &[f64]) -> Point3<f64> {
    let t = robot.tubes();
    let k: Vec<f64> = t.iter().map(|t| t.bending_stiffness()).collect();
    let mut points: Vec<f64> = vec![0.0];
    for i in 0..2 {
        points.push(beta[i] + t[i].straight_length);
        points.push(beta[i] + t[i].length());
    }
    let mut points: Vec<f64> = points.into_iter().filter(|&s| s > 1e-12).collect();
    points.push(0.0);
    points.sort_by(f64::total_cmp);
    points.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let mut arcs = Vec::new();
    for w in points.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..2 {
            if mid < beta[i] + t[i].length() {
                den += k[i];
                if mid > beta[i] + t[i].straight_length {
                    num += signs[i] * k[i] * t[i].curvature;
                }
            }
        }
        if den > 0.0 {
            arcs.push((num / den, w[1] - w[0]));
        }
    }
    planar_tip(&arcs)
}

#[test]
fn the_unit_cube_covers_exactly_the_feasible_translations() {
    let robot = Robot::new(vec![
        tube(2.0e-3, 1.8e-3, 0.1, 0.05, 5.0),
        tube(1.6e-3, 1.4e-3, 0.15, 0.05, 8.0),
        tube(1.2e-3, 1.0e-3, 0.2, 0.08, 12.0),
    ])
    .unwrap();
    let lengths: Vec<f64> = robot.tubes().iter().map(|t| t.length()).collect();
    let space = ActuationSpace::new(&robot).unwrap();
    assert_eq!(space.dimension(), 6);
    // Corners: fully retracted, fully extended, inner tubes flush with the outer tip.
    let b = space.translations_at(&[0.0, 0.0, 0.0]);
    assert_eq!(b[..3], lengths.iter().map(|l| -l).collect::<Vec<_>>());
    assert_eq!(
        space.translations_at(&[1.0, 1.0, 1.0])[..3],
        [0.0, 0.0, 0.0]
    );
    let flush = space.translations_at(&[1.0, 0.0, 0.0]);
    for i in 0..3 {
        assert!((flush[i] + lengths[i] - lengths[0]).abs() < 1e-15);
    }
    let mut rng = Rng::new(3);
    let rotations = vec![0.0; 3];
    // Every cube point is feasible …
    for _ in 0..1000 {
        let u: Vec<f64> = (0..3).map(|_| rng.next_f64()).collect();
        let translations = space.translations_at(&u);
        let act = Actuation::new(&rotations, &translations[..3]).unwrap();
        robot.check(&act).unwrap();
    }
    // … and every feasible actuation (outer tip in front of the plate) is a cube point.
    let mut hits = 0;
    while hits < 500 {
        let beta: Vec<f64> = (0..3).map(|i| -rng.uniform(0.0, lengths[i])).collect();
        let act = Actuation::new(&rotations, &beta).unwrap();
        if robot.check(&act).is_err() || beta[0] + lengths[0] < 0.0 {
            continue;
        }
        hits += 1;
        let tips: Vec<f64> = (0..3).map(|i| beta[i] + lengths[i]).collect();
        let mut u = vec![tips[0] / lengths[0]];
        for i in 1..3 {
            u.push((tips[i] - tips[i - 1]) / (lengths[i] - lengths[i - 1]));
        }
        assert!(
            u.iter().all(|&x| (-1e-9..=1.0 + 1e-9).contains(&x)),
            "{u:?}"
        );
        let back = space.translations_at(&u);
        for i in 0..3 {
            assert!((back[i] - beta[i]).abs() < 1e-12);
        }
    }
}

#[test]
fn an_inner_tube_shorter_than_its_outer_has_no_feasible_translation() {
    let robot = Robot::new(vec![
        tube(1.2e-3, 1.0e-3, 0.1, 0.03, 10.0),
        tube(0.8e-3, 0.6e-3, 0.07, 0.05, 15.0),
    ])
    .unwrap();
    assert!(matches!(
        ActuationSpace::new(&robot),
        Err(MechanicsError::NoFeasibleTranslation { inner: 1, .. })
    ));
}

#[test]
fn two_tube_cloud_at_fixed_rotations_matches_the_arc_formulas() {
    let robot = two_tube();
    for (alpha, signs) in [(0.0, [1.0, 1.0]), (std::f64::consts::PI, [1.0, -1.0])] {
        let fixed = Actuation::new(&[0.0, alpha], &[0.0, 0.0]).unwrap();
        let space = ActuationSpace::new(&robot)
            .unwrap()
            .with_fixed_rotations(&fixed);
        assert_eq!(space.dimension(), 2);
        let workspace = Workspace::new(
            &robot,
            space.clone(),
            PointSequence::new(Sequence::Sobol, 2),
            &ModelKind::Bending,
            &Options::default(),
        );
        let samples: Vec<_> = (0..512).map(|i| workspace.evaluate(i).unwrap()).collect();
        for s in &samples {
            let expected = expected_tip(&robot, signs, s.actuation.translations());
            assert!((s.tip - expected).norm() < 1e-12, "{:?}", s.actuation);
        }
        // Sobol point 0 is the fully retracted corner: the tip at the plate.
        assert_eq!(samples[0].tip, Point3::origin());
        assert!(samples[0].depth.abs() < 1e-15);
        // The corners evaluated directly: fully extended, and inner tube flush.
        for u in [[1.0, 1.0], [1.0, 0.0]] {
            let act = Actuation::new(fixed.rotations(), &space.translations_at(&u)[..2]).unwrap();
            let tip = workspace.evaluate_actuation(0, act).unwrap();
            let expected = expected_tip(&robot, signs, act.translations());
            assert!((tip.tip - expected).norm() < 1e-12);
        }
        // The deepest sample lies near the fully extended corner.
        let deepest = samples.iter().map(|s| s.depth).fold(0.0, f64::max);
        assert!(deepest > 0.11 && deepest <= 0.12 + 1e-15);
    }
}

fn bending_volume(robot: &Robot, count: u64, h: f64) -> f64 {
    let space = ActuationSpace::new(robot).unwrap();
    let dim = space.dimension();
    let workspace = Workspace::new(
        robot,
        space,
        PointSequence::new(Sequence::Sobol, dim),
        &ModelKind::Bending,
        &Options::default(),
    );
    let tips: Vec<Point3<f64>> = (0..count)
        .map(|i| workspace.evaluate(i).unwrap().tip)
        .collect();
    VoxelVolume::of(&tips, h).volume
}

#[test]
fn the_voxel_volume_converges_as_samples_grow() {
    let robot = two_tube();
    // Voxels of 8 mm over a cloud about 0.2 m across. The tip density is far from uniform
    // (thin, rarely reached parts near full extension fill last), so the count converges
    // slowly from below: about −30 % at 2^12 samples and −8 % at 2^16 against 2^18.
    let h = 8e-3;
    let reference = bending_volume(&robot, 1 << 18, h);
    let coarse = bending_volume(&robot, 1 << 12, h);
    let fine = bending_volume(&robot, 1 << 16, h);
    let (e_coarse, e_fine) = (
        (coarse - reference).abs() / reference,
        (fine - reference).abs() / reference,
    );
    assert!(
        coarse <= fine && fine <= reference,
        "{coarse} {fine} {reference}"
    );
    assert!(e_fine < 0.5 * e_coarse, "{e_coarse} → {e_fine}");
    assert!(e_fine < 0.12, "{e_fine}");
}

#[test]
fn extent_and_voxels_of_known_points() {
    let points = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(0.0015, 0.0, 0.0),
        Point3::new(-0.0005, 0.002, 0.001),
    ];
    let e = Extent::of(&points).unwrap();
    assert_eq!(
        (e.x, e.y, e.z),
        ([-0.0005, 0.0015], [0.0, 0.002], [0.0, 0.001])
    );
    assert!((e.longest_side() - 0.002).abs() < 1e-18);
    let v = VoxelVolume::of(&points, 1e-3);
    assert_eq!(v.voxels, 3);
    assert!((v.volume - 3e-9).abs() < 1e-21);
    assert!(Extent::of(&[]).is_none());
}

#[test]
fn torsion_cloud_holds_only_stable_equilibria() {
    // Two fully overlapping curved tubes with λ = L√c well above π/2 (a snapping design).
    let robot = Robot::new(vec![
        tube(1.2e-3, 1.0e-3, 0.0, 0.2, 12.0),
        tube(0.9e-3, 0.7e-3, 0.0, 0.2, 12.0),
    ])
    .unwrap();
    let space = ActuationSpace::new(&robot)
        .unwrap()
        .with_fixed_translations(&Actuation::new(&[0.0, 0.0], &[0.0, 0.0]).unwrap());
    let workspace = Workspace::new(
        &robot,
        space,
        PointSequence::new(Sequence::Halton, 2),
        &ModelKind::Torsion,
        &Options::default(),
    );
    let mut stable = 0;
    let mut unstable = 0;
    let mut failed = 0;
    for i in 0..64 {
        match workspace.evaluate(i) {
            Ok(s) => {
                assert!(s.stability.unwrap() > 0.0);
                stable += 1;
            }
            Err(Excluded::Unstable) => unstable += 1,
            Err(Excluded::Failed(MechanicsError::NotConverged { residual, .. })) => {
                assert!(residual < 1e-6, "{residual}");
                failed += 1;
            }
            Err(Excluded::Failed(err)) => panic!("{err}"),
        }
    }
    // The full equilibrium search finds a stable branch for almost every rotation of a
    // snapping design; what it cannot resolve is excluded and counted, never in the cloud.
    assert_eq!(stable + unstable + failed, 64);
    assert!(
        stable >= 48,
        "{stable} stable, {unstable} unstable, {failed} failed"
    );
}

/// The loaded model's workspace: at zero load it is the torsion model's, sample by sample;
/// under a small tip force F every tip moves so that the force does positive work,
/// (p_F − p_0)·F > 0 (the compliance is positive definite for a conservative load).
#[test]
fn loaded_workspace_reduces_to_torsion_and_yields_to_a_tip_force() {
    let robot = two_tube();
    let sequence = || PointSequence::new(Sequence::Sobol, 4);
    let space = || ActuationSpace::new(&robot).unwrap();
    let torsion = Workspace::new(
        &robot,
        space(),
        sequence(),
        &ModelKind::Torsion,
        &Options::default(),
    );
    let zero = Workspace::new(
        &robot,
        space(),
        sequence(),
        &ModelKind::Loaded(Load::default()),
        &Options::default(),
    );
    let force = Vector3::new(0.02, -0.01, 0.005);
    let pushed = Workspace::new(
        &robot,
        space(),
        sequence(),
        &ModelKind::Loaded(Load {
            tip_force: force,
            ..Load::default()
        }),
        &Options::default(),
    );
    let mut compared = 0;
    for i in 1..48 {
        let (Ok(a), Ok(b), Ok(c)) = (torsion.evaluate(i), zero.evaluate(i), pushed.evaluate(i))
        else {
            continue;
        };
        assert!((a.tip - b.tip).norm() < 1e-9, "sample {i}");
        assert!(b.stability.unwrap() > 0.0 && c.stability.unwrap() > 0.0);
        let work = (c.tip - b.tip).dot(&force);
        assert!(work > 0.0, "sample {i}: the tip force does work {work} J");
        compared += 1;
    }
    assert!(compared >= 44, "only {compared} samples compared");
}
