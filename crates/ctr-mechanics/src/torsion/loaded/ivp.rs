//! The loaded model's right-hand side on one section, with its variational equations
//! (module docs of [`super`]).

use nalgebra::Vector3;

use super::state::{
    ENERGY, FIXED, M0, MAX_COLUMNS, N0, P0, R0, WORK, cross, mat, state_size, times_skew, var, vec3,
};
use crate::System;
use crate::robot::coefficients::Coefficients;

/// Absolute scale of the variational entries in the error norm, relative to their states'.
pub(super) const VARIATION_WEIGHT: f64 = 10.0;

/// The loaded IVP restricted to one section.
pub(super) struct Ivp<'a, const T: usize, const C: usize> {
    pub(super) c: &'a Coefficients,
    /// Distributed force per length here (scaled by the load fraction).
    pub(super) f: Vector3<f64>,
    /// dn of each column, by axis (constant along s: n' = −f does not depend on the
    /// unknowns).
    pub(super) dn: &'a [[f64; MAX_COLUMNS]; 3],
    pub(super) scales: [f64; 3],
}

impl<const T: usize, const C: usize, const N: usize> System<N> for Ivp<'_, T, C> {
    fn dim(&self) -> usize {
        state_size(T, C)
    }

    #[inline]
    fn derivative(&self, _s: f64, y: &[f64; N], dy: &mut [f64; N]) {
        let n = T;
        let c = self.c;
        let r = mat(y, R0);
        let p = vec3(y, P0);
        let m = vec3(y, M0);
        let force = vec3(y, N0);
        let (ps, us, cs, ss) = (FIXED, FIXED + n, FIXED + 2 * n, FIXED + 3 * n);
        // m in the backbone frame (x, y), and the precurvature moment Σ k κ (−sin, cos).
        let mlx = r[0][0] * m[0] + r[1][0] * m[1] + r[2][0] * m[2];
        let mly = r[0][1] * m[0] + r[1][1] * m[1] + r[2][1] * m[2];
        let (mut cvx, mut cvy) = (0.0, 0.0);
        for j in 0..n {
            cvx -= c.m[j] * y[ss + j];
            cvy += c.m[j] * y[cs + j];
        }
        let ux = c.inverse_stiffness * (mlx + cvx);
        let uy = c.inverse_stiffness * (mly + cvy);
        for k in 0..9 {
            dy[R0 + k] = 0.0;
        }
        times_skew(&r, ux, uy, dy, R0);
        let t = [r[0][2], r[1][2], r[2][2]];
        let txn = cross(t, force);
        for k in 0..3 {
            dy[P0 + k] = t[k];
            dy[M0 + k] = -txn[k];
            dy[N0 + k] = -self.f[k];
        }
        let mut twist = 0.0;
        for i in 0..n {
            let u = y[us + i];
            let (ci, si) = (y[cs + i], y[ss + i]);
            dy[ps + i] = u;
            dy[us + i] = c.b[i] * (ux * ci + uy * si);
            dy[cs + i] = -si * u;
            dy[ss + i] = ci * u;
            twist += c.torsional[i] * u * u;
        }
        dy[ENERGY] = 0.5 * (c.stiffness * (ux * ux + uy * uy) + c.bending_constant + twist)
            - (ux * cvx + uy * cvy);
        dy[WORK] = self.f[0] * p[0] + self.f[1] * p[1] + self.f[2] * p[2];
        if C == 0 {
            return;
        }
        let at = |entry: usize, col: usize| var(T, C, entry, col);
        let mut mc = [0.0; T];
        let mut ms = [0.0; T];
        for j in 0..T {
            mc[j] = c.m[j] * y[cs + j];
            ms[j] = c.m[j] * y[ss + j];
        }
        // Curvature variations of every column.
        let mut dux = [0.0; C];
        let mut duy = [0.0; C];
        for k in 0..C {
            let dm = [y[at(12, k)], y[at(13, k)], y[at(14, k)]];
            let dmlx = y[at(0, k)] * m[0]
                + y[at(3, k)] * m[1]
                + y[at(6, k)] * m[2]
                + r[0][0] * dm[0]
                + r[1][0] * dm[1]
                + r[2][0] * dm[2];
            let dmly = y[at(1, k)] * m[0]
                + y[at(4, k)] * m[1]
                + y[at(7, k)] * m[2]
                + r[0][1] * dm[0]
                + r[1][1] * dm[1]
                + r[2][1] * dm[2];
            let (mut dcx, mut dcy) = (0.0, 0.0);
            for j in 0..T {
                let d = y[at(15 + j, k)];
                dcx -= mc[j] * d;
                dcy -= ms[j] * d;
            }
            dux[k] = c.inverse_stiffness * (dmlx + dcx);
            duy[k] = c.inverse_stiffness * (dmly + dcy);
        }
        // dR' = dR [u]× + R [du]×.
        for row in 0..3 {
            let (r0, r1, r2) = (r[row][0], r[row][1], r[row][2]);
            for k in 0..C {
                let (d0, d1, d2) = (
                    y[at(3 * row, k)],
                    y[at(3 * row + 1, k)],
                    y[at(3 * row + 2, k)],
                );
                dy[at(3 * row, k)] = -d2 * uy - r2 * duy[k];
                dy[at(3 * row + 1, k)] = d2 * ux + r2 * dux[k];
                dy[at(3 * row + 2, k)] = d0 * uy - d1 * ux + r0 * duy[k] - r1 * dux[k];
            }
        }
        // dp' = dR e_z, dm' = −dt × n − t × dn.
        for k in 0..C {
            let dt = [y[at(2, k)], y[at(5, k)], y[at(8, k)]];
            let dn = [self.dn[0][k], self.dn[1][k], self.dn[2][k]];
            let a = cross(dt, force);
            let e = cross(t, dn);
            for q in 0..3 {
                dy[at(9 + q, k)] = dt[q];
                dy[at(12 + q, k)] = -a[q] - e[q];
            }
        }
        for i in 0..T {
            let (ci, si) = (y[cs + i], y[ss + i]);
            let (bc, bs, bd) = (c.b[i] * ci, c.b[i] * si, c.b[i] * (uy * ci - ux * si));
            for k in 0..C {
                let d = y[at(15 + i, k)];
                dy[at(15 + i, k)] = y[at(15 + T + i, k)];
                dy[at(15 + T + i, k)] = bc * dux[k] + bs * duy[k] + bd * d;
            }
        }
    }

    fn weight(&self, k: usize) -> f64 {
        let n = T;
        let [length, moment, force] = self.scales;
        if k < P0 {
            1.0
        } else if k < M0 {
            length
        } else if k < N0 {
            moment
        } else if k < ENERGY {
            force
        } else if k < FIXED {
            f64::INFINITY
        } else if k < FIXED + n {
            1.0
        } else if k < FIXED + 2 * n {
            1.0 / length
        } else if k < FIXED + 4 * n {
            1.0
        } else {
            // Variational entries are controlled 10× more loosely (absolute part), the
            // position variations not at all.
            let entry = (k - FIXED - 4 * n) / C.max(1);
            if entry < 9 {
                VARIATION_WEIGHT
            } else if entry < 12 {
                f64::INFINITY
            } else if entry < 15 {
                VARIATION_WEIGHT * moment
            } else if entry < 15 + n {
                VARIATION_WEIGHT
            } else {
                VARIATION_WEIGHT / length
            }
        }
    }
}
