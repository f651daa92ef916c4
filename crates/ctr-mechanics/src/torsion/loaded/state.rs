//! The state layout of the loaded initial-value problem: the fixed states, the
//! variational columns (stored entry-major), and small fixed-size helpers of the
//! right-hand side.

use nalgebra::{Rotation3, SMatrix, Vector3};

use crate::MAX_TUBES;

/// The most unknowns of the loaded shooting problem: tip angles and tip orientation.
pub(super) const MAX_UNKNOWNS: usize = MAX_TUBES + 3;

/// A square matrix over the unknowns (ψ_0…ψ_{n−1}, θ_x, θ_y, θ_z); identity beyond.
pub(crate) type UnknownMatrix = SMatrix<f64, MAX_UNKNOWNS, MAX_UNKNOWNS>;

/// Variational columns: the unknowns, then the six tip-wrench components.
pub(super) const MAX_COLUMNS: usize = MAX_UNKNOWNS + 6;

/// Fixed states: R (9), p (3), m (3), n (3), energy (1), load work ∫ f·p (1).
pub(super) const FIXED: usize = 20;
pub(super) const R0: usize = 0;
pub(super) const P0: usize = 9;
pub(super) const M0: usize = 12;
pub(super) const N0: usize = 15;
pub(super) const ENERGY: usize = 18;
pub(super) const WORK: usize = 19;

/// Entries per variational column: dR (9), dp (3), dm (3), dψ (n), du (n).
pub(super) const fn column_size(n: usize) -> usize {
    15 + 2 * n
}

/// State entries for `n` tubes and `columns` variational columns.
pub(super) const fn state_size(n: usize, columns: usize) -> usize {
    FIXED + 4 * n + columns * column_size(n)
}

/// Where entry `entry` of variational column `col` is, of `columns` columns. The
/// variations are stored entry-major (all columns of one entry side by side) so that the
/// right-hand side runs over the columns in vectorisable loops.
pub(super) const fn var(n: usize, columns: usize, entry: usize, col: usize) -> usize {
    FIXED + 4 * n + entry * columns + col
}

/// Which variational columns an evaluation integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Columns {
    /// None: the backbone only.
    None,
    /// The unknowns (Newton).
    Unknowns,
    /// The unknowns and the six wrench components (compliance).
    Wrench,
}

#[inline(always)]
pub(super) fn mat<const N: usize>(y: &[f64; N], at: usize) -> [[f64; 3]; 3] {
    [
        [y[at], y[at + 1], y[at + 2]],
        [y[at + 3], y[at + 4], y[at + 5]],
        [y[at + 6], y[at + 7], y[at + 8]],
    ]
}

#[inline(always)]
pub(super) fn vec3<const N: usize>(y: &[f64; N], at: usize) -> [f64; 3] {
    [y[at], y[at + 1], y[at + 2]]
}

#[inline(always)]
pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Writes d(R)/ds = R [u]× (u = (ux, uy, 0)) plus, for a variation, dR[u]× is the same
/// formula; returns nothing, adds into `out` at `at`.
#[inline(always)]
pub(super) fn times_skew<const N: usize>(
    r: &[[f64; 3]; 3],
    ux: f64,
    uy: f64,
    out: &mut [f64; N],
    at: usize,
) {
    for row in 0..3 {
        out[at + 3 * row] += -r[row][2] * uy;
        out[at + 3 * row + 1] += r[row][2] * ux;
        out[at + 3 * row + 2] += r[row][0] * uy - r[row][1] * ux;
    }
}

/// Unit vectors.
pub(super) fn unit(k: usize) -> Vector3<f64> {
    let mut e = Vector3::zeros();
    e[k] = 1.0;
    e
}

/// The rotation vector of a rotation close to the identity or not.
pub(super) fn rotation_vector(r: &Rotation3<f64>) -> Vector3<f64> {
    r.scaled_axis()
}
