//! The course's method against microkin's, on one leg of the synthetic calibration set
//! (`fixtures/hexapod-calib-measurements.csv`, leg 1; docs/course.md §2.6).
//!
//! The course (TP 2, Q20) minimises the implicit cost F(p) = Σ_j r_j², r_j = (q_j + L)² −
//! ‖R_j·B + t_j − A‖², over the leg's p = (L, A, B) by gradient descent. Here the descent is
//! given every advantage the report's lacked: all 40 poses (the report's `etalonnage` uses the
//! first pose only), the exact gradient ∇F = 2 Jᵀr, and a backtracking (Armijo) line search
//! instead of a fixed step, so that F decreases at every iteration. Measured (the test prints
//! it): the explicit RMS falls from 47.7 µm to 3.5 µm in 1000 iterations and 2.2 µm in 10 000,
//! while Levenberg–Marquardt (`hexapod_calib::calibrate`) reaches 1.8 µm in 4; but the descent's
//! parameters are still 5.1 σ (1000 iterations) and 2.9 σ (10 000) from the least-squares
//! solution. J's columns (offset, joint heights) are nearly collinear (cond(JᵀJ) ≈ 1.2·10⁶ at
//! the start), steepest descent moves along the flattest direction at a rate of about
//! 1 − 1/cond(JᵀJ) per step, and the residual hardly changes along it: a stopping rule on the
//! residual, as the report's, stops with parameters that are not the solution.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use common::{params, symmetric_geometry};
use hexapod_calib::{CalibrationOptions, LegModel, Measurement, calibrate};
use nalgebra::{SMatrix, SVector, Vector3};

type Params = SVector<f64, 7>;

fn measurements() -> Vec<Measurement> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/hexapod-calib-measurements.csv");
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .map(|line| {
            // pose,tx,ty,tz,rx,ry,rz,q1..q6
            let fields: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
            Measurement::from_row(&std::array::from_fn(|i| fields[i + 1]))
        })
        .collect()
}

/// The leg's joint-to-joint vector d = R·B + t − A and reading q at each pose.
fn legs(p: &Params, data: &[Measurement], leg: usize) -> Vec<(Vector3<f64>, f64)> {
    let (a, b) = (
        Vector3::new(p[1], p[2], p[3]),
        Vector3::new(p[4], p[5], p[6]),
    );
    data.iter()
        .map(|m| {
            (
                m.pose.rotation * b + m.pose.translation.vector - a,
                m.readings[leg],
            )
        })
        .collect()
}

/// The course's implicit cost F and its gradient 2·Jᵀr.
fn cost_and_gradient(p: &Params, data: &[Measurement], leg: usize) -> (f64, Params) {
    let mut cost = 0.0;
    let mut gradient = Params::zeros();
    for (m, (d, q)) in data.iter().zip(legs(p, data, leg)) {
        let r = (q + p[0]).powi(2) - d.norm_squared();
        let rt_d = m.pose.rotation.inverse() * d;
        // ∂r/∂L = 2(q + L), ∂r/∂A = 2d, ∂r/∂B = −2Rᵀd
        let row = Params::from_column_slice(&[
            2.0 * (q + p[0]),
            2.0 * d.x,
            2.0 * d.y,
            2.0 * d.z,
            -2.0 * rt_d.x,
            -2.0 * rt_d.y,
            -2.0 * rt_d.z,
        ]);
        cost += r * r;
        gradient += 2.0 * r * row;
    }
    (cost, gradient)
}

/// RMS of the explicit residual ‖d‖ − (q + L) (length units), the number microkin reports.
fn explicit_rms(p: &Params, data: &[Measurement], leg: usize) -> f64 {
    let sum: f64 = legs(p, data, leg)
        .iter()
        .map(|(d, q)| (d.norm() - (q + p[0])).powi(2))
        .sum();
    (sum / data.len() as f64).sqrt()
}

/// Steepest descent with Armijo backtracking; returns the parameters after each count of
/// `checkpoints` iterations.
fn gradient_descent(
    start: Params,
    data: &[Measurement],
    leg: usize,
    checkpoints: &[usize],
) -> Vec<Params> {
    let mut p = start;
    let mut step = 1.0;
    let mut out = Vec::new();
    for k in 1..=*checkpoints.last().unwrap() {
        let (cost, g) = cost_and_gradient(&p, data, leg);
        step *= 2.0; // let the step grow again after a cut
        loop {
            let trial = p - step * g;
            if cost_and_gradient(&trial, data, leg).0 <= cost - 1e-4 * step * g.norm_squared() {
                p = trial;
                break;
            }
            step *= 0.5;
            assert!(step > 1e-300, "no descent step at iteration {k}");
        }
        if checkpoints.contains(&k) {
            out.push(p);
        }
    }
    out
}

#[test]
fn gradient_descent_crawls_where_levenberg_marquardt_converges() {
    let data = measurements();
    assert_eq!(data.len(), 40);
    let nominal = symmetric_geometry(80.0, 50.0);
    let leg = 0;
    let start = Params::from_column_slice(&params(&nominal.legs()[leg]));
    let before = explicit_rms(&start, &data, leg);

    let mut options = CalibrationOptions::default();
    options.model = LegModel::Classical;
    let lm = &calibrate(&data, &nominal, &options).unwrap().legs[leg];

    let checkpoints = [10, 100, 1_000, 10_000];
    let iterates = gradient_descent(start, &data, leg, &checkpoints);
    let gd: Vec<f64> = iterates
        .iter()
        .map(|p| explicit_rms(p, &data, leg))
        .collect();
    let solution = Params::from_column_slice(&params(&lm.leg));
    let sigma = Params::from_column_slice(&lm.parameter_std());
    // distance from LM's parameters in units of their σ, per parameter
    let off: Vec<f64> = iterates
        .iter()
        .map(|p| (p - solution).component_div(&sigma).abs().max())
        .collect();
    eprintln!("largest |p_gd − p_lm| / σ: {off:?}; σ {sigma:?}");
    eprintln!(
        "leg 1, explicit RMS (mm): nominal {before:.4}; Levenberg–Marquardt {:.6} after {} \
         iterations; gradient descent {:?} after {checkpoints:?} iterations",
        lm.rms_after, lm.iterations, gd
    );
    // the conditioning that makes it so, of the unscaled implicit regressor at the start
    let mut jtj = SMatrix::<f64, 7, 7>::zeros();
    for (m, (d, q)) in data.iter().zip(legs(&start, &data, leg)) {
        let rt_d = m.pose.rotation.inverse() * d;
        let row = Params::from_column_slice(&[
            2.0 * (q + start[0]),
            2.0 * d.x,
            2.0 * d.y,
            2.0 * d.z,
            -2.0 * rt_d.x,
            -2.0 * rt_d.y,
            -2.0 * rt_d.z,
        ]);
        jtj += row * row.transpose();
    }
    let eigen = jtj.symmetric_eigenvalues();
    let condition = eigen.max() / eigen.min();
    eprintln!("cond(JᵀJ) of the implicit regressor at the nominal start: {condition:.3e}");

    assert!(lm.iterations <= 10, "LM took {} iterations", lm.iterations);
    assert!(lm.rms_after < 3e-3, "LM left {} mm", lm.rms_after);
    // the descent does make progress, monotonically (Armijo) ...
    assert!(gd.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-9)), "{gd:?}");
    assert!(gd[0] < before, "{gd:?} from {before}");
    // ... and its residual soon looks converged (the report stopped on the residual) ...
    assert!(gd[2] < 2.5 * lm.rms_after, "{gd:?}");
    // ... while its parameters are not: along the nearly flat direction (offset against joint
    // heights) the residual hardly changes, and after the report's 1000 iterations, or ten
    // times as many, the parameters are still several σ from the least-squares solution
    assert!(off[2] > 4.0 && off[3] > 2.0, "{off:?}");
    assert!(condition > 1e6, "cond(JᵀJ) = {condition}");
}
