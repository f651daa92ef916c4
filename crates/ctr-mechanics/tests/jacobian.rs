//! The tip-pose Jacobians against central finite differences of the models, on seeded
//! random configurations away from the kinks where breakpoints cross.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{Rng, random_actuation, three_tubes, tube};
use ctr_mechanics::{
    Actuation, Robot, TipJacobian, TorsionModel, TorsionOptions, bending_jacobian, bending_tip,
    torsion_jacobian,
};
use nalgebra::{Isometry3, SMatrix, Vector6};

/// A random feasible actuation whose breakpoints are all at least `gap` apart and from
/// the plate.
fn actuation(robot: &Robot, rng: &mut Rng, gap: f64) -> Actuation {
    loop {
        let a = random_actuation(rng, [0.09, 0.06, 0.08]);
        if robot.check(&a).is_err() {
            continue;
        }
        let mut features: Vec<f64> = robot
            .tubes()
            .iter()
            .zip(a.translations())
            .flat_map(|(t, b)| [b + t.straight_length, b + t.length()])
            .collect();
        features.push(0.0);
        features.sort_by(f64::total_cmp);
        if features.windows(2).all(|w| w[1] - w[0] > gap) {
            return a;
        }
    }
}

/// (δp, ω) between two frames, per 2h (central difference).
fn pose_difference(plus: &Isometry3<f64>, minus: &Isometry3<f64>, h: f64) -> Vector6<f64> {
    let dp = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
    let w = (plus.rotation * minus.rotation.inverse()).scaled_axis() / (2.0 * h);
    Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z)
}

fn relative_error<const C: usize>(j: &SMatrix<f64, 6, C>, fd: &SMatrix<f64, 6, C>) -> f64 {
    (j - fd).norm() / j.norm()
}

fn fd_actuation(
    n: usize,
    base: &Actuation,
    h: f64,
    mut tip: impl FnMut(&Actuation) -> Isometry3<f64>,
) -> SMatrix<f64, 6, 12> {
    let mut fd = SMatrix::<f64, 6, 12>::zeros();
    for k in 0..2 * n {
        let mut plus = *base;
        let mut minus = *base;
        if k < n {
            plus.rotations_mut()[k] += h;
            minus.rotations_mut()[k] -= h;
        } else {
            plus.translations_mut()[k - n] += h;
            minus.translations_mut()[k - n] -= h;
        }
        fd.set_column(k, &pose_difference(&tip(&plus), &tip(&minus), h));
    }
    fd
}

fn with_curvature(robot: &Robot, i: usize, delta: f64) -> Robot {
    let mut tubes = robot.tubes().to_vec();
    tubes[i].curvature += delta;
    Robot::new(tubes).unwrap()
}

#[test]
fn bending_jacobian_matches_central_differences() {
    let robot = three_tubes();
    let mut rng = Rng::new(7);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let a = actuation(&robot, &mut rng, 1e-4);
        let j = bending_jacobian(&robot, &a);
        let tip = bending_tip(&robot, &a);
        assert!((j.tip.translation.vector - tip.translation.vector).norm() < 1e-15);
        let fd = fd_actuation(3, &a, 1e-6, |x| bending_tip(&robot, x));
        worst = worst.max(relative_error(&j.actuation, &fd));
        let mut fdk = SMatrix::<f64, 6, 6>::zeros();
        for i in 0..3 {
            let h = 1e-6;
            let plus = bending_tip(&with_curvature(&robot, i, h), &a);
            let minus = bending_tip(&with_curvature(&robot, i, -h), &a);
            fdk.set_column(i, &pose_difference(&plus, &minus, h));
        }
        worst = worst.max(relative_error(&j.precurvature, &fdk));
    }
    eprintln!("worst relative error {worst:e}");
    assert!(worst < 1e-6, "worst relative error {worst:e}");
}

#[test]
fn bending_jacobian_of_straight_single_tube_is_closed_form() {
    // A straight tube (κ = 0): translating it moves the tip along z at unit rate, and the
    // precurvature column is the arc's first-order bending: δp = (ℓ²/2, 0, 0)·cos…
    let robot = Robot::new(vec![tube(1e-3, 0.8e-3, 0.1, 0.05, 0.0)]).unwrap();
    let a = Actuation::new(&[0.3], &[-0.08]).unwrap();
    let j = bending_jacobian(&robot, &a);
    let t = j.translation_column(0);
    assert!((t - Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0)).norm() < 1e-14);
    // Curved part exposed: [0.1 − 0.08, 0.15 − 0.08] = [0.02, 0.07], 0.05 m long, 0.05 m
    // short of the tip. δp_x per κ = ℓ²/2 + ℓ·0 (no straight part after it) at α = 0.3.
    let k = j.precurvature.column(0);
    let l: f64 = 0.05;
    assert!((k[0] - 0.3f64.cos() * l * l / 2.0).abs() < 1e-14);
    assert!((k[1] - 0.3f64.sin() * l * l / 2.0).abs() < 1e-14);
    assert!((k[4] - 0.3f64.cos() * l).abs() < 1e-14);
}

fn tight() -> TorsionOptions {
    TorsionOptions {
        tolerance: 1e-12,
        newton_tolerance: 1e-13,
        ..TorsionOptions::default()
    }
}

fn torsion_tip(robot: &Robot, a: &Actuation, guess: &ctr_mechanics::TubeVector) -> Isometry3<f64> {
    let model = TorsionModel::new(robot, a, tight());
    model.solve_from(a.rotations(), guess).unwrap().tip
}

fn torsion_case(
    robot: &Robot,
    a: &Actuation,
) -> Option<(TipJacobian, SMatrix<f64, 6, 12>, SMatrix<f64, 6, 6>)> {
    let model = TorsionModel::new(robot, a, tight());
    let eq = model.solve(a.rotations()).ok()?.equilibrium;
    // Stay away from folds, where the equilibrium is ill-conditioned.
    if eq.stability < 0.05 {
        return None;
    }
    let j = torsion_jacobian(robot, a, &eq.tip_angles, 1e-12).unwrap();
    assert!((j.tip.translation.vector - eq.tip.translation.vector).norm() < 1e-9);
    let h = 1e-5;
    let fd = fd_actuation(robot.len(), a, h, |x| torsion_tip(robot, x, &eq.tip_angles));
    let mut fdk = SMatrix::<f64, 6, 6>::zeros();
    for i in 0..robot.len() {
        let plus = torsion_tip(&with_curvature(robot, i, h), a, &eq.tip_angles);
        let minus = torsion_tip(&with_curvature(robot, i, -h), a, &eq.tip_angles);
        fdk.set_column(i, &pose_difference(&plus, &minus, h));
    }
    Some((j, fd, fdk))
}

#[test]
fn torsion_jacobian_matches_central_differences() {
    let robot = three_tubes();
    let mut rng = Rng::new(11);
    let (mut worst, mut cases): (f64, usize) = (0.0, 0);
    while cases < 12 {
        let a = actuation(&robot, &mut rng, 1e-3);
        let Some((j, fd, fdk)) = torsion_case(&robot, &a) else {
            continue;
        };
        cases += 1;
        let e = relative_error(&j.actuation, &fd).max(relative_error(&j.precurvature, &fdk));
        worst = worst.max(e);
    }
    eprintln!("worst relative error {worst:e}");
    assert!(worst < 1e-6, "worst relative error {worst:e}");
}

#[test]
fn stiff_torsion_recovers_the_bending_jacobian() {
    // G → ∞ (ν → −1) makes the tubes torsionally rigid: both Jacobians agree.
    let mut tubes = three_tubes().tubes().to_vec();
    for t in &mut tubes {
        t.poisson_ratio = -1.0 + 1e-7;
    }
    let robot = Robot::new(tubes).unwrap();
    let mut rng = Rng::new(3);
    for _ in 0..5 {
        let a = actuation(&robot, &mut rng, 1e-3);
        let model = TorsionModel::new(&robot, &a, tight());
        let eq = model.solve(a.rotations()).unwrap().equilibrium;
        let jt = torsion_jacobian(&robot, &a, &eq.tip_angles, 1e-12).unwrap();
        let jb = bending_jacobian(&robot, &a);
        let e = relative_error(&jb.actuation, &jt.actuation);
        assert!(e < 1e-5, "relative difference {e:e}");
    }
}

#[test]
fn at_a_breakpoint_kink_the_translation_columns_are_one_sided_for_extension() {
    // The fixture's actuation: tube 0's tip and tube 2's curved start coincide at s = 0.11.
    let robot = three_tubes();
    let a = Actuation::new(&[0.0, 2.0, 4.0], &[-0.05, -0.07, -0.09]).unwrap();
    let j = bending_jacobian(&robot, &a);
    let tip = bending_tip(&robot, &a);
    let h = 1e-8;
    let (mut forward_err, mut backward_err): (f64, f64) = (0.0, 0.0);
    for i in 0..3 {
        let mut plus = a;
        plus.translations_mut()[i] += h;
        let mut minus = a;
        minus.translations_mut()[i] -= h;
        let forward = pose_difference(&bending_tip(&robot, &plus), &tip, 0.5 * h);
        let backward = pose_difference(&tip, &bending_tip(&robot, &minus), 0.5 * h);
        let column = j.translation_column(i);
        forward_err = forward_err.max((column - forward).norm() / column.norm());
        backward_err = backward_err.max((column - backward).norm() / column.norm());
    }
    eprintln!("kink: forward {forward_err:e}, backward {backward_err:e}");
    assert!(forward_err < 1e-5, "forward difference {forward_err:e}");
    // … and the backward derivative differs there (it is a kink).
    assert!(backward_err > 1e-3, "backward difference {backward_err:e}");
}
