//! Algebraic circle fits (Chernov 2010, ch. 5–7; Al-Sharadqah & Chernov 2009).
//!
//! In the conditioned local frame, with `Z = x² + y²` and the moment matrix
//! `M = mean(v vᵀ)`, `v = (Z, x, y, 1)`, the fits minimise `AᵀMA` for the coefficients
//! `A = (A, B, C, D)` of `A·Z + Bx + Cy + D = 0` under a constraint `AᵀNA = 1`:
//!
//! - **Kåsa**: `A = 1`, the 3×3 normal equations for (B, C, D); biased toward small
//!   radii on short arcs.
//! - **Pratt**: `N = [[0,0,0,−2],[0,1,0,0],[0,0,1,0],[−2,0,0,0]]` (`B² + C² − 4AD = 1`).
//! - **Taubin**: `N = [[4Z̄,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,0]]`.
//! - **Hyper**: `N = [[8Z̄,0,0,2],[0,1,0,0],[0,0,1,0],[2,0,0,0]] = 2N_Taubin − N_Pratt`,
//!   free of essential bias.
//!
//! The constrained minimum is the generalised eigenvector `MA = ηNA` of the smallest
//! non-negative η. It is found as Chernov does, by Newton's method on `det(M − ηN) = 0`
//! from η = 0, whose step `−det/det′` is `1 / tr((M − ηN)⁻¹N)` by Jacobi's formula; the
//! eigenvector is the null vector of `M − ηN` (a 4×4 SVD). All matrices are fixed-size.

use nalgebra::{Matrix3, Matrix4, Point2, Vector3};

use crate::frame::Frame;

/// Moments of the local coordinates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Moments {
    m: Matrix4<f64>,
}

impl Moments {
    pub(crate) fn of(points: &[Point2<f64>], frame: &Frame) -> Self {
        let mut sums = [0.0; 9];
        for p in points {
            add_terms(&mut sums, &frame.local(p));
        }
        Self::from_sums(&sums, points.len() as f64)
    }

    /// The moments of `n` points from their raw sums (see [`add_terms`]).
    pub(crate) fn from_sums(sums: &[f64; 9], n: f64) -> Self {
        let [zz, zx, zy, z, xx, xy, yy, x, y] = *sums;
        #[rustfmt::skip]
        let m = Matrix4::new(
            zz, zx, zy, z,
            zx, xx, xy, x,
            zy, xy, yy, y,
            z,  x,  y,  n,
        );
        Self { m: m / n }
    }

    fn mean_z(&self) -> f64 {
        self.m[(0, 3)]
    }
}

/// Adds the point `q`'s terms to the nine raw sums of the moment matrix of (Z, x, y, 1),
/// `Z = x² + y²`: `ZZ, Zx, Zy, Z, xx, xy, yy, x, y` (the count is the tenth).
#[inline]
pub(crate) fn add_terms(sums: &mut [f64; 9], q: &Point2<f64>) {
    let z = q.x * q.x + q.y * q.y;
    sums[0] += z * z;
    sums[1] += z * q.x;
    sums[2] += z * q.y;
    sums[3] += z;
    sums[4] += q.x * q.x;
    sums[5] += q.x * q.y;
    sums[6] += q.y * q.y;
    sums[7] += q.x;
    sums[8] += q.y;
}

/// Kåsa's fit: `Z + Bx + Cy + D = 0` by linear least squares. `None` when the normal
/// equations are singular (collinear points).
pub(crate) fn kasa(moments: &Moments) -> Option<[f64; 4]> {
    let m = &moments.m;
    let normal = Matrix3::new(
        m[(1, 1)],
        m[(1, 2)],
        m[(1, 3)],
        m[(2, 1)],
        m[(2, 2)],
        m[(2, 3)],
        m[(3, 1)],
        m[(3, 2)],
        m[(3, 3)],
    );
    let rhs = -Vector3::new(m[(1, 0)], m[(2, 0)], m[(3, 0)]);
    // The local frame has unit spread, so the determinant measures the conditioning.
    if normal.determinant().is_nan() || normal.determinant() <= 1e-12 {
        return None;
    }
    let solution = normal.cholesky()?.solve(&rhs);
    Some([1.0, solution.x, solution.y, solution.z])
}

/// The constraint matrices.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Constraint {
    Pratt,
    Taubin,
    Hyper,
}

impl Constraint {
    fn matrix(self, mean_z: f64) -> Matrix4<f64> {
        let (zz, zd) = match self {
            Self::Pratt => (0.0, -2.0),
            Self::Taubin => (4.0 * mean_z, 0.0),
            Self::Hyper => (8.0 * mean_z, 2.0),
        };
        Matrix4::new(
            zz, 0.0, 0.0, zd, //
            0.0, 1.0, 0.0, 0.0, //
            0.0, 0.0, 1.0, 0.0, //
            zd, 0.0, 0.0, 0.0,
        )
    }
}

/// The smallest non-negative generalised eigenvalue η of `MA = ηNA`: Newton's method on
/// `det(M − ηN) = 0` from η = 0. Under the Pratt constraint it is the mean squared
/// algebraic distance of the best circle, ≈ the mean squared orthogonal distance.
pub(crate) fn smallest_eta(moments: &Moments, constraint: Constraint) -> f64 {
    let m = moments.m;
    let n = constraint.matrix(moments.mean_z());
    let mut eta = 0.0_f64;
    for _ in 0..100 {
        let Some(inverse) = (m - eta * n).try_inverse() else {
            break;
        };
        let trace = (inverse * n).trace();
        let step = 1.0 / trace;
        if !step.is_finite() || step < 0.0 {
            break;
        }
        let next = eta + step;
        if step <= 1e-15 * next.max(1e-300) {
            eta = next;
            break;
        }
        eta = next;
    }
    eta
}

/// The constrained algebraic fit: coefficients (A, B, C, D) in the local frame.
pub(crate) fn constrained(moments: &Moments, constraint: Constraint) -> Option<[f64; 4]> {
    let m = moments.m;
    let n = constraint.matrix(moments.mean_z());
    let eta = smallest_eta(moments, constraint);
    // The null vector of K = M − ηN: two steps of inverse iteration from the dominant
    // column of K⁻¹ (whose columns all lean toward it), or the SVD when K is singular.
    let k = m - eta * n;
    let a = match k.try_inverse() {
        Some(inverse) => {
            let column = (0..4)
                .max_by(|&i, &j| {
                    inverse
                        .column(i)
                        .norm()
                        .total_cmp(&inverse.column(j).norm())
                })
                .unwrap_or(0);
            let mut v = inverse.column(column).normalize();
            for _ in 0..2 {
                v = (inverse * v).normalize();
            }
            v
        }
        None => {
            let svd = k.svd(false, true);
            let v_t = svd.v_t?;
            let (i, _) = svd.singular_values.iter().enumerate().fold(
                (0, f64::INFINITY),
                |(ib, vb), (i, &v)| if v < vb { (i, v) } else { (ib, vb) },
            );
            v_t.row(i).transpose()
        }
    };
    let coefficients = [a[0], a[1], a[2], a[3]];
    coefficients
        .iter()
        .all(|c| c.is_finite())
        .then_some(coefficients)
}
