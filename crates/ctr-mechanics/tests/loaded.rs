//! The externally loaded model: zero load against the torsion model, a straight cantilever
//! against the small-deflection formula and an independent elastica, global equilibrium
//! of force and moment, the compliance against central differences and its symmetry, the
//! buckling load, and the input errors.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{Rng, random_actuation, random_three, three_tubes, tube};
use ctr_mechanics::{
    Actuation, Load, LoadedModel, LoadedOptions, MAX_INTEGRATION_STEPS, MechanicsError, Options,
    Robot, TorsionModel, TorsionOptions,
};
use nalgebra::{Matrix3, Matrix6, Vector3};

fn options(tolerance: f64) -> Options {
    Options {
        torsion: TorsionOptions {
            tolerance,
            ..TorsionOptions::default()
        },
        loaded: LoadedOptions {
            tolerance,
            ..LoadedOptions::default()
        },
        ..Options::default()
    }
}

#[test]
fn zero_load_reproduces_the_torsion_model() {
    let mut rng = Rng::new(11);
    for _ in 0..8 {
        let (robot, act) = random_three(&mut rng);
        let torsion = TorsionModel::new(
            &robot,
            &act,
            TorsionOptions {
                tolerance: 1e-12,
                ..TorsionOptions::default()
            },
        );
        let sol = torsion.solve(act.rotations()).unwrap();
        let model = LoadedModel::new(&robot, &act, &Load::default(), &options(1e-12)).unwrap();
        let loaded = model.solve(act.rotations()).unwrap();
        let eq = loaded.equilibrium;
        let d = (eq.tip.translation.vector - sol.equilibrium.tip.translation.vector).norm();
        assert!(d < 1e-10, "tip differs by {d} m");
        assert!(
            (eq.tip_angles - sol.equilibrium.tip_angles).amax() < 1e-9,
            "tip angles"
        );
        assert!(
            (eq.stability - sol.equilibrium.stability).abs() < 1e-6 * eq.stability.abs().max(1.0)
        );
        assert!((eq.energy - sol.equilibrium.energy).abs() < 1e-9);
        assert!(eq.base_force.norm() == 0.0 && eq.base_moment.norm() < 1e-30);
        assert_eq!(loaded.equilibria.len(), sol.equilibria.len());
        let a = torsion.profile(&sol.equilibrium.tip_angles, 10).unwrap();
        let b = model.profile(&eq, 10).unwrap();
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert!((x.s - y.s).abs() < 1e-15);
            let d = (x.frame.translation.vector - y.frame.translation.vector).norm();
            assert!(d < 1e-10, "backbone differs by {d} m at s = {}", x.s);
            assert!(x.frame.rotation.angle_to(&y.frame.rotation) < 1e-9);
        }
    }
}

/// One straight tube, `exposed` m in front of the plate.
fn cantilever(exposed: f64) -> (Robot, Actuation) {
    let t = tube(1.2e-3, 0.9e-3, 0.3, 0.0, 0.0);
    let robot = Robot::new(vec![t]).unwrap();
    let act = Actuation::new(&[0.0], &[exposed - 0.3]).unwrap();
    (robot, act)
}

fn solve_with(robot: &Robot, act: &Actuation, load: Load) -> ctr_mechanics::LoadedEquilibrium {
    let model = LoadedModel::new(robot, act, &load, &options(1e-11)).unwrap();
    model.solve(act.rotations()).unwrap().equilibrium
}

#[test]
fn small_tip_force_matches_beam_theory() {
    let length = 0.1;
    let (robot, act) = cantilever(length);
    let ei = robot.tubes()[0].bending_stiffness();
    // Force in the y direction: δ = F L³ / (3 EI), here about 0.1 mm.
    let force = 1e-4 * 3.0 * ei / length.powi(3);
    let load = Load {
        tip_force: Vector3::new(0.0, force, 0.0),
        ..Load::default()
    };
    let eq = solve_with(&robot, &act, load);
    let delta = eq.tip.translation.vector.y;
    let expected = force * length.powi(3) / (3.0 * ei);
    let rel = (delta - expected).abs() / expected;
    assert!(rel < 1e-3, "δ = {delta}, beam theory {expected}, rel {rel}");
    assert!(eq.tip.translation.vector.x.abs() < 1e-15);
}

/// The planar elastica of a cantilever under a transverse dead force, by a separate method:
/// θ'' = −(F/EI) cos θ, θ(0) = 0, θ'(L) = 0, shot on θ'(0) by bisection and integrated by
/// fixed-step RK4 with x = ∫ sin θ, z = ∫ cos θ.
fn elastica(force: f64, ei: f64, length: f64) -> (f64, f64) {
    let steps = 20_000;
    let h = length / steps as f64;
    let shoot = |k0: f64| {
        // y = (θ, θ', x, z)
        let f = |y: [f64; 4]| [y[1], -(force / ei) * y[0].cos(), y[0].sin(), y[0].cos()];
        let mut y = [0.0, k0, 0.0, 0.0];
        for _ in 0..steps {
            let k1 = f(y);
            let a = |k: [f64; 4], c: f64| {
                [
                    y[0] + c * k[0],
                    y[1] + c * k[1],
                    y[2] + c * k[2],
                    y[3] + c * k[3],
                ]
            };
            let k2 = f(a(k1, 0.5 * h));
            let k3 = f(a(k2, 0.5 * h));
            let k4 = f(a(k3, h));
            for i in 0..4 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        y
    };
    // θ'(0) = F·z_L/EI lies in (0, F L / EI]; θ'(L) decreases with θ'(0) there.
    let (mut lo, mut hi) = (0.0, force * length / ei);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if shoot(mid)[1] > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let y = shoot(0.5 * (lo + hi));
    (y[2], y[3])
}

#[test]
fn large_tip_force_matches_the_elastica() {
    let length = 0.1;
    let (robot, act) = cantilever(length);
    let ei = robot.tubes()[0].bending_stiffness();
    let force = 3.0 * ei / (length * length); // F L² / EI = 3: tip turns by ~60°
    let (x, z) = elastica(force, ei, length);
    assert!(
        x > 0.5 * length,
        "the reference is a large deflection: x = {x}"
    );
    let load = Load {
        tip_force: Vector3::new(force, 0.0, 0.0),
        ..Load::default()
    };
    let eq = solve_with(&robot, &act, load);
    let p = eq.tip.translation.vector;
    assert!((p.x - x).abs() < 1e-6, "x {} vs elastica {x}", p.x);
    assert!((p.z - z).abs() < 1e-6, "z {} vs elastica {z}", p.z);
    assert!(p.y.abs() < 1e-12);
    assert!(eq.is_stable());
}

fn dense_robot() -> (Robot, Actuation) {
    let mut rng = Rng::new(5);
    let (robot, act) = random_three(&mut rng);
    let tubes = robot
        .tubes()
        .iter()
        .enumerate()
        .map(|(i, t)| ctr_mechanics::Tube {
            density: Some(6450.0 + 100.0 * i as f64),
            ..*t
        })
        .collect();
    (Robot::new(tubes).unwrap(), act)
}

/// Composite Simpson's rule over each section's samples (`per` intervals, even).
fn simpson(values: &[Vector3<f64>], s: &[f64], per: usize) -> Vector3<f64> {
    let mut total = Vector3::zeros();
    for start in (0..values.len() - 1).step_by(per) {
        let h = (s[start + per] - s[start]) / per as f64;
        for k in 0..=per {
            let w = if k == 0 || k == per {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            total += values[start + k] * (w * h / 3.0);
        }
    }
    total
}

#[test]
fn global_equilibrium_with_gravity_and_a_tip_wrench() {
    let (robot, act) = dense_robot();
    let load = Load {
        tip_force: Vector3::new(0.05, -0.03, 0.02),
        tip_moment: Vector3::new(1e-3, 2e-3, -1e-3),
        gravity: Vector3::new(0.0, -9.81, 0.0),
        distributed_force: Vector3::zeros(),
    };
    let model = LoadedModel::new(&robot, &act, &load, &options(1e-10)).unwrap();
    let eq = model.solve(act.rotations()).unwrap().equilibrium;
    // ∫ f ds = g Σ ρ_i A_i × (exposed length of tube i).
    let mut weight = Vector3::zeros();
    for (i, t) in robot.tubes().iter().enumerate() {
        let exposed = (act.translations()[i] + t.length()).max(0.0);
        let area =
            std::f64::consts::PI * (t.outer_diameter.powi(2) - t.inner_diameter.powi(2)) / 4.0;
        weight += load.gravity * (t.density.unwrap() * area * exposed);
    }
    let n0 = load.tip_force + weight;
    let rel = (eq.base_force - n0).norm() / n0.norm();
    assert!(rel < 1e-9, "n(0) {:?} vs {:?}: {rel}", eq.base_force, n0);
    // m(0) = M + p_tip × F + ∫ p × f ds (the loads' moments about the base).
    let per = 64;
    let samples = model.profile(&eq, per).unwrap();
    let s: Vec<f64> = samples.iter().map(|x| x.s).collect();
    let sections = model.sections().as_slice();
    // Section by section (the mass per length jumps at the breakpoints), Simpson's rule.
    let mut moment_of_weight = Vector3::zeros();
    for (j, section) in sections.iter().enumerate() {
        let mass: f64 = section
            .tubes
            .iter()
            .map(|i| {
                let t = &robot.tubes()[i];
                t.density.unwrap()
                    * std::f64::consts::PI
                    * (t.outer_diameter.powi(2) - t.inner_diameter.powi(2))
                    / 4.0
            })
            .sum();
        let lo = j * per;
        let values: Vec<Vector3<f64>> = samples[lo..=lo + per]
            .iter()
            .map(|x| x.frame.translation.vector.cross(&(load.gravity * mass)))
            .collect();
        moment_of_weight += simpson(&values, &s[lo..=lo + per], per);
    }
    let tip = eq.tip.translation.vector;
    let m0 = load.tip_moment + tip.cross(&load.tip_force) + moment_of_weight;
    let rel = (eq.base_moment - m0).norm() / m0.norm();
    assert!(rel < 1e-9, "m(0) {:?} vs {:?}: {rel}", eq.base_moment, m0);
    // The profile ends where the solve does and starts at the plate.
    assert!(samples[0].frame.translation.vector.norm() < 1e-15);
    assert!((samples.last().unwrap().frame.translation.vector - tip).norm() < 1e-9);
}

fn compliance_by_differences(
    robot: &Robot,
    act: &Actuation,
    load: Load,
    h: [f64; 2],
) -> Matrix6<f64> {
    let base = LoadedModel::new(robot, act, &load, &options(1e-11)).unwrap();
    let eq = base.solve(act.rotations()).unwrap().equilibrium;
    let mut c = Matrix6::zeros();
    for col in 0..6 {
        let mut tips = Vec::new();
        for sign in [1.0, -1.0] {
            let mut l = load;
            if col < 3 {
                l.tip_force[col] += sign * h[0];
            } else {
                l.tip_moment[col - 3] += sign * h[1];
            }
            let m = LoadedModel::new(robot, act, &l, &options(1e-11)).unwrap();
            let e = m.solve_near(act.rotations(), &eq).unwrap();
            tips.push(e.tool_frame());
        }
        let step = if col < 3 { h[0] } else { h[1] };
        let dp = (tips[0].translation.vector - tips[1].translation.vector) / (2.0 * step);
        // Base-frame rotation rate: the rotation vector of R₊ R₋ᵀ.
        let dr = (tips[0].rotation * tips[1].rotation.inverse()).scaled_axis() / (2.0 * step);
        for k in 0..3 {
            c[(k, col)] = dp[k];
            c[(3 + k, col)] = dr[k];
        }
    }
    c
}

#[test]
fn compliance_matches_central_differences_and_is_symmetric_without_tip_moment() {
    let (robot, act) = dense_robot();
    for (load, symmetric) in [
        (
            Load {
                tip_force: Vector3::new(0.1, 0.05, -0.05),
                gravity: Vector3::new(0.0, -9.81, 0.0),
                ..Load::default()
            },
            true,
        ),
        (
            Load {
                tip_force: Vector3::new(0.1, 0.05, -0.05),
                tip_moment: Vector3::new(3e-3, -2e-3, 1e-3),
                ..Load::default()
            },
            false,
        ),
    ] {
        let model = LoadedModel::new(&robot, &act, &load, &options(1e-11)).unwrap();
        let eq = model.solve(act.rotations()).unwrap().equilibrium;
        let c = model.compliance(&eq).unwrap();
        let fd = compliance_by_differences(&robot, &act, load, [1e-4, 1e-6]);
        let scale = c.amax();
        let err = (c - fd).amax();
        assert!(
            err < 1e-5 * scale,
            "compliance vs differences: {err} of {scale}\n{c}\n{fd}"
        );
        // Symmetry in (position, base-frame rotation vector) × (force, moment): mixed units,
        // so compare each entry with the geometric mean of its diagonal pair.
        let mut asym: f64 = 0.0;
        for i in 0..6 {
            for j in 0..6 {
                let s = (c[(i, i)] * c[(j, j)]).abs().sqrt();
                asym = asym.max((c[(i, j)] - c[(j, i)]).abs() / s);
            }
        }
        if symmetric {
            assert!(asym < 1e-7, "asymmetry {asym}\n{c}");
        } else {
            assert!(
                asym > 1e-4,
                "a dead tip moment should break the symmetry: {asym}"
            );
        }
    }
}

#[test]
fn axial_compression_loses_stability_at_the_euler_load() {
    let length = 0.1;
    let (robot, act) = cantilever(length);
    let ei = robot.tubes()[0].bending_stiffness();
    let critical = std::f64::consts::PI.powi(2) * ei / (4.0 * length * length);
    for (fraction, stable) in [(0.9, true), (1.1, false)] {
        let load = Load {
            tip_force: Vector3::new(0.0, 0.0, -fraction * critical),
            ..Load::default()
        };
        let model = LoadedModel::new(&robot, &act, &load, &options(1e-10)).unwrap();
        let torsion = model.torsion().solve(act.rotations()).unwrap().equilibrium;
        let eq = model.solve_from(act.rotations(), &torsion).unwrap();
        // Straight: cos(L √(P/EI)) per bending plane (linearised rod), 1 for the twist.
        let lambda = length * (fraction * critical / ei).sqrt();
        assert!(
            (eq.stability - lambda.cos().powi(2)).abs() < 1e-6,
            "S {} vs cos² λ {}",
            eq.stability,
            lambda.cos().powi(2)
        );
        assert_eq!(eq.is_stable(), stable);
    }
}

#[test]
fn bad_loads_are_rejected_by_name() {
    let (robot, act) = cantilever(0.1);
    let load = Load {
        tip_force: Vector3::new(f64::NAN, 0.0, 0.0),
        ..Load::default()
    };
    let err = LoadedModel::new(&robot, &act, &load, &Options::default()).unwrap_err();
    assert!(matches!(
        err,
        MechanicsError::InvalidLoad {
            field: "tip_force",
            ..
        }
    ));
    assert!(err.to_string().starts_with("tip_force:"));
    let load = Load {
        gravity: Vector3::new(0.0, 0.0, -9.81),
        ..Load::default()
    };
    let err = LoadedModel::new(&robot, &act, &load, &Options::default()).unwrap_err();
    assert_eq!(err, MechanicsError::MissingDensity { index: 0 });
    assert!(err.to_string().starts_with("tubes[0].density"));
}

#[test]
fn a_load_beyond_reach_reports_the_fraction_reached() {
    let (robot, act) = cantilever(0.1);
    let ei = robot.tubes()[0].bending_stiffness();
    // F L²/EI = 30 with at most 2 Newton iterations per step and steps ≥ 1/4 of the load.
    let load = Load {
        tip_force: Vector3::new(3000.0 * ei, 0.0, 0.0),
        ..Load::default()
    };
    let model = LoadedModel::new(
        &robot,
        &act,
        &load,
        &Options {
            loaded: LoadedOptions {
                min_load_step: 0.25,
                max_iterations: 2,
                ..LoadedOptions::default()
            },
            ..Options::default()
        },
    )
    .unwrap();
    let err = model.solve(act.rotations()).unwrap_err();
    let MechanicsError::LoadNotReached { fraction, .. } = err else {
        panic!("expected LoadNotReached, got {err}");
    };
    assert!((0.0..1.0).contains(&fraction));
    assert!(err.to_string().contains("% of the load"));
}

/// Issue 20: an absurd load (gravity 10¹² m/s²) is continued only until the budget of
/// integration steps is spent, and the error says how far it got; the budget is far above
/// what a feasible loaded solve spends.
#[test]
fn load_continuation_stops_at_its_integration_budget() {
    let (robot, act) = dense_robot();
    let solve = |gravity: f64, budget: usize| {
        let load = Load {
            gravity: Vector3::new(0.0, gravity, 0.0),
            ..Load::default()
        };
        let loaded = LoadedOptions {
            max_integration_steps: budget,
            ..LoadedOptions::default()
        };
        let options = Options {
            loaded,
            ..Options::default()
        };
        let model = LoadedModel::new(&robot, &act, &load, &options).unwrap();
        model.solve(act.rotations())
    };
    let feasible = solve(-9.81, MAX_INTEGRATION_STEPS).unwrap().equilibrium;
    assert!(feasible.integration_steps > 0);
    assert!(
        feasible.integration_steps * 20 < MAX_INTEGRATION_STEPS,
        "a feasible solve spent {} steps",
        feasible.integration_steps
    );
    // A budget below what the feasible solve needs fails it the same way.
    let err = solve(-9.81, feasible.integration_steps / 2).unwrap_err();
    assert!(
        matches!(
            err,
            MechanicsError::LoadNotReached {
                budget: Some(_),
                ..
            }
        ),
        "{err}"
    );
    let err = solve(-1e12, 20_000).unwrap_err();
    let MechanicsError::LoadNotReached {
        fraction,
        budget: Some(20_000),
        ..
    } = err
    else {
        panic!("expected the budget to stop continuation, got {err}");
    };
    assert!((0.0..1.0).contains(&fraction));
    let message = err.to_string();
    assert!(
        message.contains("budget of 20000 integration steps"),
        "{message}"
    );
    assert!(message.contains("try a smaller load"), "{message}");
}

#[test]
fn warm_starts_along_a_trajectory_agree_with_cold_solves() {
    let (robot, act) = dense_robot();
    let load = Load {
        tip_force: Vector3::new(0.1, -0.05, 0.05),
        gravity: Vector3::new(0.0, -9.81, 0.0),
        ..Load::default()
    };
    let model = LoadedModel::new(&robot, &act, &load, &Options::default()).unwrap();
    let mut previous = model.solve(act.rotations()).unwrap().equilibrium;
    for step in 1..=10 {
        let rotations: Vec<f64> = act
            .rotations()
            .iter()
            .enumerate()
            .map(|(i, r)| r + 0.02 * step as f64 * (i as f64 - 1.0))
            .collect();
        let warm = model.solve_near(&rotations, &previous).unwrap();
        let unloaded = model.torsion().solve_from(&rotations, &previous.tip_angles);
        let cold = model.solve_from(&rotations, &unloaded.unwrap()).unwrap();
        let d = (warm.tip.translation.vector - cold.tip.translation.vector).norm();
        assert!(d < 1e-9, "step {step}: warm and cold tips differ by {d} m");
        // Chord steps: J and S of the warm solve come from an iterate near the solution.
        let rel = (warm.stability - cold.stability).abs() / cold.stability.abs();
        assert!(
            rel < 1e-2,
            "step {step}: S {} vs {}",
            warm.stability,
            cold.stability
        );
        assert!(warm.residual <= 1e-10);
        previous = warm;
    }
}

#[test]
fn continuation_follows_the_branch_instead_of_jumping() {
    // A precurved tube under an axial compression beyond the straight Euler load: the direct
    // Newton from the unloaded shape converges to the tube bent backwards (unstable); the
    // continuation must stay on the branch it starts on, which bends further and is stable.
    let t = tube(1.2e-3, 0.9e-3, 0.10, 0.06, 16.0);
    let robot = Robot::new(vec![t]).unwrap();
    let act = Actuation::new(&[0.5], &[-0.05]).unwrap();
    let mut last: Option<Vector3<f64>> = None;
    for force in [1.3, 1.4, 1.5] {
        let load = Load {
            tip_force: Vector3::new(0.0, 0.0, -force),
            ..Load::default()
        };
        let eq = solve_with(&robot, &act, load);
        assert!(eq.is_stable(), "{force} N: unstable");
        let tip = eq.tip.translation.vector;
        // Bent toward its precurvature (rotation 0.5 rad: +x, +y), not backwards.
        assert!(tip.x > 0.05 && tip.y > 0.02, "{force} N: tip {tip:?}");
        if let Some(previous) = last {
            assert!(
                (tip - previous).norm() < 0.01,
                "{force} N: jumped from {previous:?}"
            );
        }
        last = Some(tip);
    }
}

/// The distal end of a forward integration: tip position, frame, n, m, and each tube's
/// u_z at its own tip.
type Distal = (
    Vector3<f64>,
    Matrix3<f64>,
    Vector3<f64>,
    Vector3<f64>,
    Vec<f64>,
);

/// docs/models.md §3b integrated forward from the base with a fixed-step RK4 written here, from
/// the solver's base values n(0), m(0), u_iz(0) and ψ_i(0) = α_i − β_i u_iz(0): returns the
/// tip position, frame, n and m at the distal end, and each tube's u_z at its tip.
fn forward_loaded(
    robot: &Robot,
    act: &Actuation,
    gravity: Vector3<f64>,
    base: (Vector3<f64>, Vector3<f64>, Vec<f64>),
) -> Distal {
    let tubes = robot.tubes();
    let n = tubes.len();
    let tip: Vec<f64> = (0..n)
        .map(|i| act.translations()[i] + tubes[i].length())
        .collect();
    let end = tip.iter().cloned().fold(0.0, f64::max);
    let k: Vec<f64> = tubes.iter().map(|t| t.bending_stiffness()).collect();
    let gj: Vec<f64> = tubes.iter().map(|t| t.torsional_stiffness()).collect();
    let mass: Vec<f64> = tubes
        .iter()
        .map(|t| {
            t.density.unwrap_or(0.0)
                * std::f64::consts::PI
                * (t.outer_diameter.powi(2) - t.inner_diameter.powi(2))
                / 4.0
        })
        .collect();
    let mut cuts = vec![0.0, end];
    for i in 0..n {
        cuts.push(act.translations()[i] + tubes[i].straight_length);
        cuts.push(tip[i]);
    }
    cuts.retain(|&s| s >= 0.0 && s <= end);
    cuts.sort_by(|a, b| a.partial_cmp(b).unwrap());
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    // State: p (3), R (9, row-major), m (3), n (3), ψ (n), u (n).
    let (n0, m0, u0) = base;
    let mut y = vec![0.0; 18 + 2 * n];
    for r in 0..3 {
        y[3 + 4 * r] = 1.0;
    }
    for c in 0..3 {
        y[12 + c] = m0[c];
        y[15 + c] = n0[c];
    }
    for i in 0..n {
        y[18 + n + i] = u0[i];
        y[18 + i] = act.rotations()[i] - act.translations()[i] * u0[i];
    }
    let rhs = |mid: f64, y: &[f64]| -> Vec<f64> {
        let present: Vec<bool> = (0..n).map(|i| tip[i] > mid).collect();
        let kappa: Vec<f64> = (0..n)
            .map(|i| {
                if present[i] && act.translations()[i] + tubes[i].straight_length < mid {
                    tubes[i].curvature
                } else {
                    0.0
                }
            })
            .collect();
        let big_k: f64 = (0..n).filter(|&i| present[i]).map(|i| k[i]).sum();
        let r = Matrix3::from_row_slice(&y[3..12]);
        let m = Vector3::new(y[12], y[13], y[14]);
        let force = Vector3::new(y[15], y[16], y[17]);
        let local = r.transpose() * m;
        let (mut ux, mut uy) = (local.x, local.y);
        for j in 0..n {
            ux -= k[j] * kappa[j] * y[18 + j].sin();
            uy += k[j] * kappa[j] * y[18 + j].cos();
        }
        ux /= big_k;
        uy /= big_k;
        let skew = Matrix3::new(0.0, 0.0, uy, 0.0, 0.0, -ux, -uy, ux, 0.0);
        let dr = r * skew;
        let t = r.column(2).into_owned();
        let f: Vector3<f64> =
            gravity * (0..n).filter(|&i| present[i]).map(|i| mass[i]).sum::<f64>();
        let dm = -t.cross(&force);
        let mut dy = vec![0.0; y.len()];
        for c in 0..3 {
            dy[c] = t[c];
            dy[12 + c] = dm[c];
            dy[15 + c] = -f[c];
        }
        for rr in 0..3 {
            for cc in 0..3 {
                dy[3 + 3 * rr + cc] = dr[(rr, cc)];
            }
        }
        for i in 0..n {
            if present[i] {
                let psi = y[18 + i];
                dy[18 + i] = y[18 + n + i];
                dy[18 + n + i] = k[i] * kappa[i] / gj[i] * (ux * psi.cos() + uy * psi.sin());
            }
        }
        dy
    };
    let mut tip_u = vec![0.0; n];
    for w in cuts.windows(2) {
        let steps = 4000;
        let h = (w[1] - w[0]) / steps as f64;
        let mid = 0.5 * (w[0] + w[1]);
        for _ in 0..steps {
            let add = |a: &[f64], b: &[f64], c: f64| -> Vec<f64> {
                a.iter().zip(b).map(|(x, d)| x + c * d).collect()
            };
            let k1 = rhs(mid, &y);
            let k2 = rhs(mid, &add(&y, &k1, 0.5 * h));
            let k3 = rhs(mid, &add(&y, &k2, 0.5 * h));
            let k4 = rhs(mid, &add(&y, &k3, h));
            for q in 0..y.len() {
                y[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
            }
        }
        for i in 0..n {
            if (tip[i] - w[1]).abs() < 1e-12 {
                tip_u[i] = y[18 + n + i];
            }
        }
    }
    (
        Vector3::new(y[0], y[1], y[2]),
        Matrix3::from_row_slice(&y[3..12]),
        Vector3::new(y[15], y[16], y[17]),
        Vector3::new(y[12], y[13], y[14]),
        tip_u,
    )
}

#[test]
fn forward_integration_from_the_base_meets_the_distal_conditions() {
    let (robot, act) = dense_robot();
    let n = robot.len();
    let load = Load {
        tip_force: Vector3::new(0.08, -0.04, 0.03),
        tip_moment: Vector3::new(2e-3, -1e-3, 1.5e-3),
        gravity: Vector3::new(0.0, -9.81, 0.0),
        distributed_force: Vector3::zeros(),
    };
    let model = LoadedModel::new(&robot, &act, &load, &options(1e-12)).unwrap();
    let eq = model.solve(act.rotations()).unwrap().equilibrium;
    let u0: Vec<f64> = (0..n).map(|i| eq.base_twist_rates[i]).collect();
    let (p, r, force, moment, tip_u) = forward_loaded(
        &robot,
        &act,
        load.gravity,
        (eq.base_force, eq.base_moment, u0),
    );
    let dp = (p - eq.tip.translation.vector).norm();
    assert!(dp < 1e-9, "tip differs by {dp} m");
    assert!((force - load.tip_force).norm() < 1e-12);
    let dm = (moment - load.tip_moment).norm();
    assert!(dm < 1e-9 * load.tip_moment.norm(), "tip moment off by {dm}");
    // Outer tubes torque-free at their tips; the innermost carries (Rᵀ M)_z.
    let scale = eq.base_twist_rates.amax();
    for (i, u) in tip_u.iter().enumerate().take(n - 1) {
        assert!(u.abs() < 1e-8 * scale, "u_z of tube {i} at its tip: {u}");
    }
    let inner = (r.transpose() * load.tip_moment).z / robot.tubes()[n - 1].torsional_stiffness();
    assert!(
        (tip_u[n - 1] - inner).abs() < 1e-8 * scale,
        "{} vs {inner}",
        tip_u[n - 1]
    );
    assert!(
        inner.abs() > 1e-2 * scale,
        "the test should exercise the tip torque"
    );
}

/// Every seeded actuation of a three-tube robot solves under gravity and a tip force, and
/// to the tip of a 100× tighter integration (Newton's polish may stall on the
/// integrator's noise; below the integration tolerance that is convergence).
#[test]
fn every_random_actuation_solves_under_gravity_and_a_tip_force() {
    let mut tubes = three_tubes().tubes().to_vec();
    for t in &mut tubes {
        t.density = Some(6450.0);
    }
    let robot = Robot::new(tubes).unwrap();
    let load = Load {
        tip_force: Vector3::new(0.02, -0.01, 0.0),
        gravity: Vector3::new(0.0, -9.81, 0.0),
        ..Load::default()
    };
    let mut rng = Rng::new(23);
    let mut solved = 0;
    while solved < 40 {
        let act = random_actuation(&mut rng, [0.16, 0.04, 0.06]);
        if robot.check(&act).is_err() {
            continue;
        }
        let model = LoadedModel::new(&robot, &act, &load, &Options::default()).unwrap();
        let eq = model
            .solve(act.rotations())
            .unwrap_or_else(|e| panic!("{act:?}: {e}"))
            .equilibrium;
        let fine = LoadedModel::new(&robot, &act, &load, &options(1e-10)).unwrap();
        let eq_fine = fine.solve(act.rotations()).unwrap().equilibrium;
        let d = (eq.tip.translation.vector - eq_fine.tip.translation.vector).norm();
        assert!(
            d < 1e-8,
            "{act:?}: tip differs by {d} m from the fine solve"
        );
        solved += 1;
    }
}
