//! The torsionally compliant model: self-convergence, invariants (property tests), an
//! independent forward integration of docs/models.md §3 from the base, and the multi-start
//! equilibrium search on a robot with several equilibria.
#![allow(clippy::unwrap_used, missing_docs)]

mod common;

use common::{Rng, random_actuation, random_three, spec_two_tube, three_tubes, tube};
use ctr_mechanics::{Actuation, Robot, TorsionModel, TorsionOptions, TubeVector, bending_tip};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn options(tolerance: f64) -> TorsionOptions {
    TorsionOptions {
        tolerance,
        ..TorsionOptions::default()
    }
}

#[test]
fn tip_is_self_convergent() {
    let mut rng = Rng::new(3);
    for _ in 0..12 {
        let (robot, act) = random_three(&mut rng);
        let coarse = TorsionModel::new(&robot, &act, TorsionOptions::default());
        let eq = coarse.solve(act.rotations()).unwrap().equilibrium;
        let fine = TorsionModel::new(&robot, &act, options(1e-2 * coarse.options().tolerance));
        let eq_fine = fine.solve_from(act.rotations(), &eq.tip_angles).unwrap();
        let d = (eq.tip.translation.vector - eq_fine.tip.translation.vector).norm();
        assert!(
            d < 1e-9,
            "tip moved {d} m when the tolerance was tightened 100×"
        );
        // Newton stops at its tolerance or, where the integration's noise is reached
        // first, below the integration tolerance.
        assert!(eq.residual <= coarse.options().tolerance, "{}", eq.residual);
        assert!(
            eq_fine.residual <= fine.options().tolerance,
            "{}",
            eq_fine.residual
        );
    }
}

/// Newton's polish below the integration tolerance stalls on the integrator's noise for a
/// few percent of actuations (a regression: those solves used to fail with a rotation
/// error of a few 1e-10 rad). Every seeded actuation of the fixture's robot must solve,
/// and to the tip of a 100× tighter integration.
#[test]
fn every_random_actuation_of_the_fixture_robot_solves() {
    let robot = three_tubes();
    let mut rng = Rng::new(17);
    let mut cases = vec![Actuation::new(&[1.0, -0.5, 2.5], &[-0.04, -0.06, -0.1]).unwrap()];
    while cases.len() < 150 {
        let act = random_actuation(&mut rng, [0.16, 0.04, 0.06]);
        if robot.check(&act).is_ok() {
            cases.push(act);
        }
    }
    for act in &cases {
        let model = TorsionModel::new(&robot, act, TorsionOptions::default());
        let eq = model
            .solve(act.rotations())
            .unwrap_or_else(|e| panic!("{act:?}: {e}"))
            .equilibrium;
        let fine = TorsionModel::new(&robot, act, options(1e-10));
        let eq_fine = fine.solve_from(act.rotations(), &eq.tip_angles).unwrap();
        let d = (eq.tip.translation.vector - eq_fine.tip.translation.vector).norm();
        assert!(
            d < 1e-8,
            "{act:?}: tip differs by {d} m from the fine solve"
        );
    }
}

/// docs/models.md §3 integrated forward from the base with a fixed-step RK4 written here:
/// state (ψ, u_z, p, R); returns each tube's u_z at its tip and the tip position.
fn forward(robot: &Robot, act: &Actuation, psi0: &[f64], u0: &[f64]) -> (Vec<f64>, Vector3<f64>) {
    let tubes = robot.tubes();
    let n = tubes.len();
    let tip: Vec<f64> = (0..n)
        .map(|i| act.translations()[i] + tubes[i].length())
        .collect();
    let end = tip.iter().cloned().fold(0.0, f64::max);
    let mut psi = psi0.to_vec();
    let mut u = u0.to_vec();
    let mut p: Vector3<f64> = Vector3::zeros();
    let mut r: Matrix3<f64> = Matrix3::identity();
    let mut tip_u = vec![0.0; n];
    // Breakpoints so that RK4 never steps across a discontinuity.
    let mut cuts = vec![0.0, end];
    for i in 0..n {
        cuts.push(act.translations()[i] + tubes[i].straight_length);
        cuts.push(tip[i]);
    }
    cuts.retain(|&s| s >= 0.0 && s <= end);
    cuts.sort_by(|a, b| a.partial_cmp(b).unwrap());
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let rhs = |s_mid: f64, psi: &[f64], u: &[f64]| {
        let present: Vec<bool> = (0..n).map(|i| tip[i] > s_mid).collect();
        let kappa: Vec<f64> = (0..n)
            .map(|i| {
                if present[i] && act.translations()[i] + tubes[i].straight_length < s_mid {
                    tubes[i].curvature
                } else {
                    0.0
                }
            })
            .collect();
        let k: Vec<f64> = tubes.iter().map(|t| t.bending_stiffness()).collect();
        let big_k: f64 = (0..n).filter(|&i| present[i]).map(|i| k[i]).sum();
        let mut du = vec![0.0; n];
        for i in 0..n {
            if !present[i] {
                continue;
            }
            let mut sum = 0.0;
            for j in 0..n {
                sum += k[j] * kappa[j] * (psi[i] - psi[j]).sin();
            }
            du[i] = k[i] * kappa[i] / (tubes[i].torsional_stiffness() * big_k) * sum;
        }
        let bx: f64 = (0..n).map(|j| k[j] * kappa[j] * psi[j].cos()).sum::<f64>() / big_k;
        let by: f64 = (0..n).map(|j| k[j] * kappa[j] * psi[j].sin()).sum::<f64>() / big_k;
        let dpsi: Vec<f64> = (0..n)
            .map(|i| if present[i] { u[i] } else { 0.0 })
            .collect();
        (dpsi, du, Vector3::new(-by, bx, 0.0))
    };
    for w in cuts.windows(2) {
        let steps = 4000;
        let h = (w[1] - w[0]) / steps as f64;
        let mid = 0.5 * (w[0] + w[1]);
        for _ in 0..steps {
            // RK4 on (ψ, u), and the frame with the midpoint curvature (exact rotation).
            let (a1, b1, w1) = rhs(mid, &psi, &u);
            let p2: Vec<f64> = (0..n).map(|i| psi[i] + 0.5 * h * a1[i]).collect();
            let u2: Vec<f64> = (0..n).map(|i| u[i] + 0.5 * h * b1[i]).collect();
            let (a2, b2, w2) = rhs(mid, &p2, &u2);
            let p3: Vec<f64> = (0..n).map(|i| psi[i] + 0.5 * h * a2[i]).collect();
            let u3: Vec<f64> = (0..n).map(|i| u[i] + 0.5 * h * b2[i]).collect();
            let (a3, b3, _) = rhs(mid, &p3, &u3);
            let p4: Vec<f64> = (0..n).map(|i| psi[i] + h * a3[i]).collect();
            let u4: Vec<f64> = (0..n).map(|i| u[i] + h * b3[i]).collect();
            let (a4, b4, w4) = rhs(mid, &p4, &u4);
            // Frame: R ← R·exp(h[ω]×) with a 4th-order Magnus-free estimate of ω (Simpson);
            // p by Simpson on R e_z.
            let omega = (w1 + 4.0 * w2 + w4) / 6.0;
            let e_z = Vector3::z();
            let r_half: Matrix3<f64> =
                r * UnitQuaternion::from_scaled_axis(0.5 * h * (w1 + w2) / 2.0)
                    .to_rotation_matrix()
                    .into_inner();
            let r_next: Matrix3<f64> = r * UnitQuaternion::from_scaled_axis(h * omega)
                .to_rotation_matrix()
                .into_inner();
            p += h / 6.0 * (r * e_z + 4.0 * r_half * e_z + r_next * e_z);
            r = r_next;
            for i in 0..n {
                psi[i] += h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
                u[i] += h / 6.0 * (b1[i] + 2.0 * b2[i] + 2.0 * b3[i] + b4[i]);
            }
        }
        for i in 0..n {
            if (tip[i] - w[1]).abs() < 1e-12 {
                tip_u[i] = u[i];
            }
        }
    }
    (tip_u, p)
}

#[test]
fn forward_integration_from_the_base_is_torque_free_at_every_tip() {
    let mut rng = Rng::new(11);
    for _ in 0..6 {
        let (robot, act) = random_three(&mut rng);
        let model = TorsionModel::new(&robot, &act, options(1e-11));
        let sol = model.solve(act.rotations()).unwrap();
        let eq = sol.equilibrium;
        let n = robot.len();
        let u0: Vec<f64> = (0..n).map(|i| eq.base_twist_rates[i]).collect();
        let psi0: Vec<f64> = (0..n)
            .map(|i| act.rotations()[i] - act.translations()[i] * u0[i])
            .collect();
        let (tip_u, tip_p) = forward(&robot, &act, &psi0, &u0);
        for (i, u) in tip_u.iter().enumerate() {
            let torque = robot.tubes()[i].torsional_stiffness() * u;
            assert!(
                torque.abs() < 1e-10,
                "tube {i}: tip torque {torque} N·m (u_z {u})"
            );
        }
        let d = (tip_p - eq.tip.translation.vector).norm();
        assert!(d < 1e-8, "forward tip differs by {d} m");
    }
}

fn spread_robot() -> (Robot, Actuation) {
    // Three strongly curved tubes with long transmissions, rotations spread over 2π.
    let lt = 0.3;
    let robot = Robot::new(vec![
        tube(2.2e-3, 1.9e-3, lt, 0.08, 20.0),
        tube(1.7e-3, 1.4e-3, lt + 0.01, 0.08, 20.0),
        tube(1.2e-3, 0.9e-3, lt + 0.02, 0.08, 20.0),
    ])
    .unwrap();
    let act = Actuation::new(&[0.3, 2.9, 5.5], &[-lt, -lt - 0.01, -lt - 0.02]).unwrap();
    robot.check(&act).unwrap();
    (robot, act)
}

#[test]
fn several_equilibria_least_energy_stable_one_is_returned() {
    let (robot, act) = spread_robot();
    let model = TorsionModel::new(&robot, &act, TorsionOptions::default());
    let sol = model.solve(act.rotations()).unwrap();
    assert!(sol.equilibria.len() >= 3, "found {}", sol.equilibria.len());
    let best = sol.equilibrium;
    assert!(best.is_stable());
    for eq in &sol.equilibria {
        assert!(eq.residual < 1e-10);
        assert!(eq.energy >= best.energy - 1e-15 || !eq.is_stable());
    }
    assert!(sol.equilibria.iter().any(|e| !e.is_stable()));
    // Newton from zero twist alone lands on a worse (higher-energy) or unstable one.
    let zero = model.solve_zero_twist(act.rotations()).unwrap();
    assert!(
        !zero.is_stable() || zero.energy > best.energy * 1.5,
        "zero twist found E = {} (S = {}), the search E = {}",
        zero.energy,
        zero.stability,
        best.energy
    );
    assert!((zero.tip_angles - best.tip_angles).amax() > 0.1);
}

#[test]
fn spec_example_has_one_stable_equilibrium() {
    let (robot, act) = spec_two_tube();
    let model = TorsionModel::new(&robot, &act, TorsionOptions::default());
    let sol = model.solve(act.rotations()).unwrap();
    assert_eq!(sol.equilibria.len(), 1);
    assert!(sol.equilibrium.stability > 0.0);
    // Equal rotations: no twist, the bending-only tip.
    assert!(sol.equilibrium.twist().amax() < 1e-12);
    let b = bending_tip(&robot, &act);
    assert!((b.translation.vector - sol.equilibrium.tip.translation.vector).norm() < 1e-9);
}

fn robot_strategy() -> impl Strategy<Value = (Robot, Actuation)> {
    any::<u64>().prop_map(|seed| random_three(&mut Rng::new(seed)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn torque_balance_holds_along_the_robot((robot, act) in robot_strategy()) {
        let model = TorsionModel::new(&robot, &act, TorsionOptions::default());
        let Ok(eq) = model.solve_zero_twist(act.rotations()) else { return Ok(()); };
        let gj: Vec<f64> = robot.tubes().iter().map(|t| t.torsional_stiffness()).collect();
        let scale = gj.iter().sum::<f64>() * 10.0;
        for sample in model.profile(&eq.tip_angles, 9).unwrap() {
            let total: f64 = (0..robot.len()).map(|i| gj[i] * sample.twist_rates[i]).sum();
            prop_assert!(total.abs() < 1e-12 * scale, "Σ GJ u_z = {} at s = {}", total, sample.s);
        }
    }

    #[test]
    fn equal_rotations_give_no_twist_and_the_bending_shape(
        (robot, act) in robot_strategy(), alpha in -3.0..3.0f64
    ) {
        let act = Actuation::new(&[alpha; 3], act.translations()).unwrap();
        // At a tolerance of 1e-10 the integration error of the tip is ~1e-11 m.
        let model = TorsionModel::new(&robot, &act, options(1e-10));
        let eq = model.solve(act.rotations()).unwrap().equilibrium;
        prop_assert!(eq.twist().amax() < 1e-12);
        let b = bending_tip(&robot, &act);
        let d = (b.translation.vector - eq.tip.translation.vector).norm();
        prop_assert!(d < 1e-10, "tip differs by {} m", d);
        prop_assert!(b.rotation.angle_to(&eq.tip.rotation) < 1e-9);
    }

    #[test]
    fn common_rotation_rotates_the_robot_about_z(
        (robot, act) in robot_strategy(), c in -3.0..3.0f64
    ) {
        let model = TorsionModel::new(&robot, &act, options(1e-10));
        let Ok(eq) = model.solve_zero_twist(act.rotations()) else { return Ok(()); };
        let shifted: Vec<f64> = act.rotations().iter().map(|a| a + c).collect();
        let mut guess = eq.tip_angles;
        for i in 0..robot.len() { guess[i] += c; }
        let eq2 = model.solve_from(&shifted, &guess).unwrap();
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), c);
        prop_assert!((rz * eq.tip.translation.vector - eq2.tip.translation.vector).norm() < 1e-10);
        // Same twist, same energy.
        prop_assert!((eq.twist() - eq2.twist()).amax() < 1e-9);
        prop_assert!(
            (eq.energy - eq2.energy).abs() < 1e-8 * eq.energy.abs() + 1e-12,
            "energy {} vs {}", eq.energy, eq2.energy
        );
    }

    #[test]
    fn stiff_torsion_approaches_the_bending_model((robot, act) in robot_strategy()) {
        // G → ∞ as ν → −1 (G = E / 2(1 + ν)): the twist and the tip difference vanish
        // in proportion to 1/G.
        let mut diffs = Vec::new();
        for nu_plus_one in [1e-3, 1e-5] {
            let tubes = robot.tubes().iter().map(|t| {
                let mut t = *t;
                t.poisson_ratio = nu_plus_one - 1.0;
                t
            }).collect();
            let stiff = Robot::new(tubes).unwrap();
            let model = TorsionModel::new(&stiff, &act, options(1e-10));
            let eq = model.solve_zero_twist(act.rotations()).unwrap();
            let b = bending_tip(&stiff, &act);
            diffs.push((b.translation.vector - eq.tip.translation.vector).norm());
        }
        prop_assert!(diffs[1] < 1e-6, "{:?}", diffs);
        // ... down to the integration error (~1e-10 m) of both.
        prop_assert!(diffs[1] < 0.05 * diffs[0] + 1e-9, "{:?}", diffs);
    }
}

#[test]
fn evaluation_jacobian_matches_central_differences() {
    let (robot, act) = spread_robot();
    let model = TorsionModel::new(&robot, &act, options(1e-12));
    let mut psi = TubeVector::zeros();
    psi[0] = 0.4;
    psi[1] = 2.0;
    psi[2] = -1.0;
    let e = model.evaluate(&psi).unwrap();
    for col in 0..3 {
        let h = 1e-6;
        let mut plus = psi;
        plus[col] += h;
        let mut minus = psi;
        minus[col] -= h;
        let d = (model.evaluate(&plus).unwrap().rotations
            - model.evaluate(&minus).unwrap().rotations)
            / (2.0 * h);
        for row in 0..3 {
            assert!(
                (d[row] - e.jacobian[(row, col)]).abs() < 1e-5 * (1.0 + d[row].abs()),
                "∂α{row}/∂ψ{col}: {} vs {}",
                e.jacobian[(row, col)],
                d[row]
            );
        }
    }
}
