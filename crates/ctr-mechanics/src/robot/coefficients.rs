//! Per-section coefficients shared by the torsion model ([`crate::TorsionModel`]) and the
//! loaded model ([`crate::LoadedModel`]): over the tubes present in a section, with
//! k_i = E_i I_i, G_iJ_i = k_i/(1 + ν_i), K = Σ k_i and κ_i the precurvature where tube i
//! is curved (0 where straight), the products k_i κ_i and the constants the right-hand
//! sides of both models need. Tubes absent from a section have every coefficient 0, so
//! their angle and twist rate stay constant there.

use crate::{MAX_SECTIONS, MAX_TUBES, Robot, Sections};

/// The ODE coefficients of one section.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Coefficients {
    /// k_i κ_i / (G_iJ_i K) (torsion model's u_iz' factor).
    pub(crate) a: [f64; MAX_TUBES],
    /// k_i κ_i / G_iJ_i (loaded model's u_iz' factor).
    pub(crate) b: [f64; MAX_TUBES],
    /// k_i κ_i.
    pub(crate) m: [f64; MAX_TUBES],
    /// K = Σ k_i over the tubes present.
    pub(crate) stiffness: f64,
    /// 1 / K.
    pub(crate) inverse_stiffness: f64,
    /// Σ k_i κ_i².
    pub(crate) bending_constant: f64,
    /// G_iJ_i of the tubes present, 0 for the others.
    pub(crate) torsional: [f64; MAX_TUBES],
}

/// G_iJ_i of the first `n` tubes (0 beyond).
pub(crate) fn torsional_stiffnesses(robot: &Robot, n: usize) -> [f64; MAX_TUBES] {
    let mut torsional = [0.0; MAX_TUBES];
    for (t, tube) in torsional.iter_mut().zip(robot.tubes()).take(n) {
        *t = tube.torsional_stiffness();
    }
    torsional
}

/// The coefficients of every section of `sections` (default beyond their count).
pub(crate) fn section_coefficients(
    robot: &Robot,
    sections: &Sections,
    n: usize,
) -> [Coefficients; MAX_SECTIONS] {
    let tubes = robot.tubes();
    let torsional = torsional_stiffnesses(robot, n);
    let mut coefficients = [Coefficients::default(); MAX_SECTIONS];
    for (c, section) in coefficients.iter_mut().zip(sections.as_slice()) {
        let stiffness = section.stiffness;
        c.stiffness = stiffness;
        c.inverse_stiffness = if stiffness > 0.0 {
            1.0 / stiffness
        } else {
            0.0
        };
        for i in section.tubes.iter().filter(|&i| i < n) {
            c.torsional[i] = torsional[i];
            if section.is_curved(i) {
                let k = tubes[i].bending_stiffness();
                let kappa = tubes[i].curvature;
                c.m[i] = k * kappa;
                c.b[i] = k * kappa / torsional[i];
                c.a[i] = c.b[i] * c.inverse_stiffness;
                c.bending_constant += k * kappa * kappa;
            }
        }
    }
    coefficients
}

/// The relative frame's rate in the tip-form IVPs of both models: with u = (u_x, u_y, 0) in
/// the backbone frame, Q' = Q [u]× and q' = Q e_z, for Q (row-major) at `y[at..at + 9]`
/// and q at `y[at + 9..at + 12]`, written into `dy` at the same places.
#[inline(always)]
pub(crate) fn relative_frame_rate(y: &[f64], dy: &mut [f64], at: usize, ux: f64, uy: f64) {
    for r in 0..3 {
        let (q0, q1, q2) = (y[at + 3 * r], y[at + 3 * r + 1], y[at + 3 * r + 2]);
        dy[at + 3 * r] = -q2 * uy;
        dy[at + 3 * r + 1] = q2 * ux;
        dy[at + 3 * r + 2] = q0 * uy - q1 * ux;
        dy[at + 9 + r] = q2;
    }
}
