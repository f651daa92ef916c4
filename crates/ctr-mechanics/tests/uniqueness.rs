//! The uniqueness certificate: for two tubes it is exactly λ < λ* (with the effective
//! transmission); its conjugate-point test matches closed forms and an independent
//! finite-element eigenvalue; and it is never wrong: where it says unique, the full
//! multi-start search finds exactly one equilibrium, on every fixture robot and on the
//! Khadem set.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    missing_docs
)]

mod common;

use common::{Rng, fixture_robots, khadem, tube};
use ctr_mechanics::{
    Actuation, ActuationSpace, Robot, TorsionModel, TorsionOptions, UniquenessTest,
    lambda_critical, pair_stability, uniqueness_certificate,
};
use nalgebra::DMatrix;
use std::f64::consts::{FRAC_PI_2, PI};

/// Two tubes of stiffnesses chosen freely, curved with `kappa` over `curved` after a
/// straight part `straight`, both bases at −`transmission`.
fn pair(kappa: f64, straight: f64, curved: f64, transmission: f64) -> (Robot, Actuation) {
    let outer = tube(2.0e-3, 1.6e-3, straight, curved, kappa);
    let inner = tube(1.5e-3, 1.1e-3, straight, curved, kappa);
    let robot = Robot::new(vec![outer, inner]).unwrap();
    let act = Actuation::new(&[0.0, 0.0], &[-transmission, -transmission]).unwrap();
    robot.check(&act).unwrap();
    (robot, act)
}

/// λ and λ* of the pair's design test, whose transmission counts every uncoupled length
/// in front of the overlap (each tube's −β plus the straight exposure up to the overlap's
/// start), and that start.
fn effective_lambda_critical(robot: &Robot, act: &Actuation) -> Option<(f64, f64, f64)> {
    let pairs = pair_stability(robot, act);
    let p = pairs.first()?;
    let tubes = robot.tubes();
    let start = (0..2)
        .map(|i| act.translations()[i] + tubes[i].straight_length)
        .fold(0.0, f64::max);
    // The design test counts the exposure itself (it once counted only −β).
    assert!((p.lambda_critical - lambda_critical(p.transmission / p.overlap)).abs() < 1e-15);
    Some((p.lambda, p.lambda_critical, start))
}

#[test]
fn two_tubes_certificate_is_lambda_below_lambda_star_with_transmission() {
    let mut rng = Rng::new(19);
    let (mut compared, mut flush, mut certified) = (0, 0, 0);
    for _ in 0..1000 {
        let mut outer = tube(2.2e-3, 1.9e-3, 0.0, 0.0, 0.0);
        let mut inner = tube(1.7e-3, 1.2e-3, 0.0, 0.0, 0.0);
        for t in [&mut outer, &mut inner] {
            t.straight_length = rng.uniform(0.01, 0.15);
            t.curved_length = rng.uniform(0.02, 0.2);
            t.curvature = rng.uniform(1.0, 25.0);
            t.poisson_ratio = rng.uniform(0.2, 0.4);
            t.youngs_modulus = rng.uniform(40e9, 80e9);
        }
        let robot = Robot::new(vec![outer, inner]).unwrap();
        let Ok(space) = ActuationSpace::new(&robot) else {
            continue;
        };
        let unit: Vec<f64> = (0..4).map(|_| rng.next_f64()).collect();
        let act = space.actuation(&unit);
        robot.check(&act).unwrap();
        let cert = uniqueness_certificate(&robot, &act);
        match effective_lambda_critical(&robot, &act) {
            None => {
                // No curved overlap: nothing couples the tubes.
                assert_eq!(cert.every_rotation_margin, 1.0);
                assert!(cert.unique_for_every_rotation());
            }
            Some((lambda, critical, start)) => {
                compared += 1;
                let want = 1.0 - (lambda / critical).powi(2);
                assert!(
                    (cert.every_rotation_margin - want).abs() < 1e-7 * (1.0 + want.abs()),
                    "λ {lambda} λ* {critical}: margin {} want {want}",
                    cert.every_rotation_margin
                );
                if (lambda / critical - 1.0).abs() > 1e-6 {
                    assert_eq!(cert.unique_for_every_rotation(), lambda < critical);
                }
                certified += usize::from(cert.unique_for_every_rotation());
                flush += usize::from(start == 0.0);
                if (lambda / critical - 1.0).abs() > 1e-6 {
                    let snap_free = pair_stability(&robot, &act)[0].snap_free();
                    assert_eq!(cert.unique_for_every_rotation(), snap_free);
                }
            }
        }
    }
    println!(
        "{compared} two-tube designs with a curved overlap ({flush} flush with the plate), \
         {certified} certified for every rotation"
    );
    assert!(compared > 400 && flush > 200, "{compared} {flush}");
    assert!(
        certified > 50 && certified < compared - 50,
        "{certified}/{compared}"
    );
}

#[test]
fn conjugate_point_test_matches_closed_forms() {
    // Two tubes curved from the plate over L, no transmission: unique iff λ < π/2, and
    // margin 1 − (2λ/π)².
    for overlap in [0.03, 0.08, 0.13, 0.2] {
        let (robot, act) = pair(10.0, 0.0, overlap, 0.0);
        let lambda = pair_stability(&robot, &act)[0].lambda;
        let cert = uniqueness_certificate(&robot, &act);
        let want = 1.0 - (lambda / FRAC_PI_2).powi(2);
        assert!(
            (cert.every_rotation_margin - want).abs() < 1e-9,
            "{cert:?} {want}"
        );
        assert_eq!(cert.unique_for_every_rotation(), lambda < FRAC_PI_2);
    }
    // With transmissions L_t = 0.05 (straight parts exactly behind the plate):
    // λ* tan λ* = L/L_t.
    let (robot, act) = pair(10.0, 0.05, 0.1, 0.05);
    let lambda = pair_stability(&robot, &act)[0].lambda;
    let critical = lambda_critical(0.5);
    let cert = uniqueness_certificate(&robot, &act);
    assert!((cert.every_rotation_margin - (1.0 - (lambda / critical).powi(2))).abs() < 1e-9);
    // Three tubes with equal G·J = g, equal k·κ = m (stiffness made equal through E) and
    // equal transmission L_t, all curved over [0, L]: the bound's coupling is
    // m²/K·(3I − 11ᵀ), whose difference modes obey w'' = −ω²w, ω² = 3m²/(gK), with
    // w'(0) = w(0)/L_t and w'(L) = 0; the common mode is free. So the test holds iff
    // ωL·tan(ωL) < L/L_t, and the margin is 1 − (ωL/λ*)².
    let k = 0.01;
    let equal = |od: f64, id: f64, straight: f64, length: f64| {
        let mut t = tube(od, id, straight, length, 8.0);
        t.youngs_modulus = k / t.second_moment();
        t.poisson_ratio = 0.3;
        t
    };
    for (length, transmission) in [(0.05, 0.0), (0.1, 0.02), (0.15, 0.1)] {
        let robot = Robot::new(vec![
            equal(2.2e-3, 1.9e-3, transmission, length),
            equal(1.7e-3, 1.4e-3, transmission, length),
            equal(1.2e-3, 0.9e-3, transmission, length),
        ])
        .unwrap();
        let act = Actuation::new(&[0.0; 3], &[-transmission; 3]).unwrap();
        robot.check(&act).unwrap();
        let (g, m, big_k) = (k / 1.3, k * 8.0, 3.0 * k);
        let omega_l = (3.0 * m * m / (g * big_k)).sqrt() * length;
        let critical = lambda_critical(transmission / length);
        let cert = uniqueness_certificate(&robot, &act);
        let want = 1.0 - (omega_l / critical).powi(2);
        assert!(
            (cert.every_rotation_margin - want).abs() < 1e-9,
            "L {length}: {cert:?} want {want}"
        );
    }
}

/// The generalised eigenvalue min Q_{−1}[δ]/R[δ] by linear finite elements
/// (independent of the Riccati sweep): `per_interval` elements between consecutive
/// breakpoints (0, the curved parts' starts and the tips, found here from the tubes), so
/// the coefficients are constant on each element; an upper bound converging as h².
fn finite_element_margin(robot: &Robot, act: &Actuation, per_interval: usize) -> f64 {
    let tubes = robot.tubes();
    let n = tubes.len();
    let beta = act.translations();
    let tips: Vec<f64> = (0..n).map(|i| beta[i] + tubes[i].length()).collect();
    let mut breaks: Vec<f64> = vec![0.0];
    for i in 0..n {
        breaks.extend(
            [beta[i] + tubes[i].straight_length, tips[i]]
                .iter()
                .filter(|&&s| s > 0.0),
        );
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut nodes = vec![0.0];
    for w in breaks.windows(2) {
        for k in 1..=per_interval {
            nodes.push(w[0] + (w[1] - w[0]) * k as f64 / per_interval as f64);
        }
    }
    let elements = nodes.len() - 1;
    let dim = n * (elements + 1);
    let index = |i: usize, node: usize| i * (elements + 1) + node;
    let mut q = DMatrix::<f64>::zeros(dim, dim);
    let mut r = DMatrix::<f64>::zeros(dim, dim);
    let g: Vec<f64> = tubes.iter().map(|t| t.torsional_stiffness()).collect();
    for i in 0..n {
        // The transmission's spring g/L_t at the plate (a stiff one for L_t = 0).
        let spring = if -beta[i] > 0.0 {
            g[i] / -beta[i]
        } else {
            1e12 * g[i]
        };
        for m in [&mut q, &mut r] {
            m[(index(i, 0), index(i, 0))] += spring;
        }
    }
    for e in 0..elements {
        let h = nodes[e + 1] - nodes[e];
        let mid = 0.5 * (nodes[e] + nodes[e + 1]);
        let present: Vec<bool> = (0..n).map(|i| tips[i] > mid).collect();
        let big_k: f64 = (0..n)
            .filter(|&i| present[i])
            .map(|i| tubes[i].bending_stiffness())
            .sum();
        let moment = |i: usize| {
            let curved = present[i] && beta[i] + tubes[i].straight_length < mid;
            if curved {
                tubes[i].bending_stiffness() * tubes[i].curvature
            } else {
                0.0
            }
        };
        for i in 0..n {
            if !present[i] {
                // Beyond its tip a tube's variable is free: a tiny stiffness keeps R
                // definite without changing the form.
                for m in [&mut q, &mut r] {
                    m[(index(i, e + 1), index(i, e + 1))] += 1e-9 * g[i];
                }
                continue;
            }
            let (a, b) = (index(i, e), index(i, e + 1));
            for m in [&mut q, &mut r] {
                m[(a, a)] += g[i] / h;
                m[(b, b)] += g[i] / h;
                m[(a, b)] -= g[i] / h;
                m[(b, a)] -= g[i] / h;
            }
            for j in i + 1..n {
                let c = moment(i) * moment(j) / big_k;
                if c == 0.0 {
                    continue;
                }
                // −c ∫ (δ_i − δ_j)² with the consistent mass matrix h/6 [[2, 1], [1, 2]].
                for (x, y, w) in [(0, 0, 2.0), (1, 1, 2.0), (0, 1, 1.0), (1, 0, 1.0)] {
                    let mass = -c * h / 6.0 * w;
                    let (ix, iy) = (index(i, e + x), index(i, e + y));
                    let (jx, jy) = (index(j, e + x), index(j, e + y));
                    q[(ix, iy)] += mass;
                    q[(jx, jy)] += mass;
                    q[(ix, jy)] -= mass;
                    q[(jx, iy)] -= mass;
                }
            }
        }
    }
    let l_inv = r.cholesky().unwrap().l().try_inverse().unwrap();
    let reduced = &l_inv * q * l_inv.transpose();
    let reduced = (&reduced + reduced.transpose()) * 0.5;
    reduced.symmetric_eigenvalues().min()
}

#[test]
fn margin_matches_an_independent_finite_element_eigenvalue() {
    let mut rng = Rng::new(7);
    let mut checked = 0;
    while checked < 6 {
        let (robot, act) = common::random_three(&mut rng);
        let cert = uniqueness_certificate(&robot, &act);
        if cert.every_rotation_margin < -5.0 || cert.every_rotation_margin > 0.999 {
            continue;
        }
        checked += 1;
        let coarse = finite_element_margin(&robot, &act, 12);
        let fine = finite_element_margin(&robot, &act, 24);
        // FE is an upper bound converging as h²: Richardson-extrapolated it agrees with the
        // sweep to about 2e-9.
        let extrapolated = fine + (fine - coarse) / 3.0;
        assert!(fine >= cert.every_rotation_margin - 1e-9, "{fine} {cert:?}");
        assert!(
            (extrapolated - cert.every_rotation_margin).abs() < 1e-7 * (1.0 + fine.abs()),
            "FE {coarse} {fine} → {extrapolated}, sweep {cert:?}"
        );
    }
}

#[test]
fn straight_exposure_before_the_overlap_is_transmission() {
    // Curved parts start 0.04 m in front of the plate: the difference mode's transmission
    // is 0.01 + 0.04 m, not 0.01 m. With λ between λ*(0.05/L) and λ*(0.01/L) the design
    // snaps, although λ < λ* for the bases' transmissions alone.
    let (overlap, straight, transmission) = (0.1, 0.05, 0.01);
    let start = straight - transmission;
    let (lo, hi) = (
        lambda_critical((transmission + start) / overlap),
        lambda_critical(transmission / overlap),
    );
    let lambda = 0.5 * (lo + hi);
    // λ = L√c with c = (1 + ν)κ² for one material (ν = 0.33 in `tube`).
    let kappa = lambda / overlap / 1.33_f64.sqrt();
    let (robot, mut act) = pair(kappa, straight, overlap, transmission);
    let p = pair_stability(&robot, &act)[0];
    assert!((p.lambda - lambda).abs() < 1e-9 && (p.overlap - overlap).abs() < 1e-12);
    assert!(!p.snap_free(), "{p:?}");
    let test = UniquenessTest::new(&robot, &act);
    assert!(!test.every_rotation());
    // Near anti-alignment the full search finds several equilibria.
    act.rotations_mut().copy_from_slice(&[0.0, PI]);
    let model = TorsionModel::new(&robot, &act, TorsionOptions::default());
    let found = model.solve(act.rotations()).unwrap().equilibria.len();
    assert!(found >= 3, "{found}");
    assert!(!test.at(act.rotations()));
}

#[test]
fn rotation_aware_test_certifies_more_and_margins_are_ordered() {
    let mut rng = Rng::new(3);
    let (mut every, mut these) = (0, 0);
    for _ in 0..300 {
        let (robot, act) = common::random_three(&mut rng);
        let test = UniquenessTest::new(&robot, &act);
        let cert = test.certificate(act.rotations());
        assert!(cert.margin >= cert.every_rotation_margin && cert.margin <= 1.0);
        assert_eq!(test.every_rotation(), cert.unique_for_every_rotation());
        assert_eq!(test.at(act.rotations()), cert.unique);
        assert!(!cert.unique_for_every_rotation() || cert.unique);
        every += usize::from(cert.unique_for_every_rotation());
        these += usize::from(cert.unique);
    }
    assert!(these > every, "{every} {these}");
}

#[test]
fn degenerate_inputs_are_certified_or_refused_without_panic() {
    let one = Robot::new(vec![tube(1e-3, 0.5e-3, 0.05, 0.05, 10.0)]).unwrap();
    let act = Actuation::new(&[1.0], &[-0.02]).unwrap();
    let cert = uniqueness_certificate(&one, &act);
    assert!(cert.unique && cert.margin == 1.0);
    // Every tube behind the plate: nothing to couple.
    let (robot, mut act) = pair(10.0, 0.05, 0.1, 0.0);
    act.translations_mut().copy_from_slice(&[-0.15, -0.15]);
    assert!(uniqueness_certificate(&robot, &act).unique);
    // Non-finite rotations fall back to the every-rotation bound.
    let (robot, mut act) = pair(20.0, 0.0, 0.15, 0.05);
    act.rotations_mut()
        .copy_from_slice(&[f64::NAN, f64::INFINITY]);
    let test = UniquenessTest::new(&robot, &act);
    assert_eq!(test.at(act.rotations()), test.every_rotation());
}

/// How often each test certifies on `samples` random actuations of `robot` (uniform over
/// the actuation space, seeded), and whether the full search agrees: where the
/// certificate says unique, the search must find exactly one equilibrium. Returns
/// (certified for every rotation, certified at the rotations, samples where the search
/// found exactly one, searched).
fn never_wrong(name: &str, robot: &Robot, samples: usize, search_all: bool) -> [usize; 4] {
    let space = ActuationSpace::new(robot).unwrap();
    let mut rng = Rng::new(2019);
    let mut counts = [0; 4];
    for sample in 0..samples {
        let unit: Vec<f64> = (0..space.dimension()).map(|_| rng.next_f64()).collect();
        let act = space.actuation(&unit);
        robot.check(&act).unwrap();
        let test = UniquenessTest::new(robot, &act);
        let (every, these) = (test.every_rotation(), test.at(act.rotations()));
        assert!(!every || these, "{name} #{sample}");
        counts[0] += usize::from(every);
        counts[1] += usize::from(these);
        if !(these || search_all) {
            continue;
        }
        let model = TorsionModel::new(robot, &act, TorsionOptions::default());
        let solution = model.solve(act.rotations());
        counts[3] += 1;
        let found = solution.as_ref().map_or(0, |s| s.equilibria.len());
        counts[2] += usize::from(found == 1);
        if these {
            assert_eq!(
                found,
                1,
                "{name} #{sample}: certified unique (margin {:?}) but the search found \
                 {found}: {act:?}",
                test.certificate(act.rotations())
            );
        }
    }
    counts
}

/// [`never_wrong`] on every fixture robot and the Khadem set, with the counts printed.
fn every_robot(samples: usize, search_all: bool) {
    let mut robots = fixture_robots();
    robots.push(("khadem".into(), khadem()));
    for (name, robot) in &robots {
        let c = never_wrong(name, robot, samples, search_all);
        println!(
            "{name}: {samples} actuations, certified for every rotation {} ({:.1} %), at the \
             rotations {} ({:.1} %); search found exactly one in {} of {} searched",
            c[0],
            100.0 * c[0] as f64 / samples as f64,
            c[1],
            100.0 * c[1] as f64 / samples as f64,
            c[2],
            c[3]
        );
    }
}

#[test]
fn certificate_is_never_wrong_on_fixture_robots_and_the_khadem_set() {
    // 150 actuations per robot by default (the full 2 000 are `--ignored` below).
    every_robot(150, false);
}

#[test]
#[ignore = "the acceptance run: 2 000 actuations per robot, every one searched (minutes)"]
fn certificate_is_never_wrong_on_2000_actuations_of_each_robot() {
    every_robot(2000, true);
}
