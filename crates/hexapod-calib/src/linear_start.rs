//! Closed-form start for one leg (docs/models.md §6, *derived*; tested below).
//!
//! Squaring `‖A − R·B − t‖ = q + L` and using `‖R·B‖ = ‖B‖` gives, per pose,
//!
//! ```text
//! q² − ‖t‖² = −2q·L + k − 2tᵀA + 2(Rᵀt)ᵀB − 2 Σ_ij R_ij M_ij,
//! k = ‖A‖² + ‖B‖² − L²,   M = A·Bᵀ,
//! ```
//!
//! linear in the 17 unknowns `(L, k, A, B, M)`. It is solved by column-pivoted QR of
//! the column-scaled `N × 17` matrix (rank checked on the diagonal of `R`). `M` is rank one, `k` is a function of
//! the rest, and noise breaks both, so three consistent candidates are formed — `(A, B)`
//! from the linear terms, `A = M·B/‖B‖²` with that `B`, `B = Mᵀ·A/‖A‖²` with that `A` —
//! each with the offset re-fitted as the mean of `‖R·B + t − A‖ − q`; the candidate with
//! the smallest explicit residual wins. `consistency` reports `‖M − A·Bᵀ‖_F / ‖M‖_F` of the
//! linear solution (≈ 0 on exact data).

use crate::measurement::{LEG_UNKNOWNS, Observation};
use crate::models::{Classical, LegModel};
use faer::Mat;
use faer::linalg::solvers::SolveLstsq;
use nalgebra::{Matrix3, Vector3};

/// Unknowns of the linearised equation.
pub(crate) const LINEAR_UNKNOWNS: usize = 17;

/// The closed-form estimate of one leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinearStart {
    pub(crate) params: [f64; LEG_UNKNOWNS],
    /// `‖M − A·Bᵀ‖_F / ‖M‖_F` of the raw linear solution.
    pub(crate) consistency: f64,
}

/// Estimated reciprocal condition number below which the linear system is declared
/// rank deficient.
const RCOND: f64 = 1e-12;

/// The closed-form start from the observations with `active[k]`, or `None` when fewer than
/// 17 are active or the 17 columns are (numerically) dependent.
pub(crate) fn linear_start(observations: &[Observation], active: &[bool]) -> Option<LinearStart> {
    let rows: Vec<&Observation> = observations
        .iter()
        .zip(active)
        .filter_map(|(o, &a)| a.then_some(o))
        .collect();
    let n = rows.len();
    if n < LINEAR_UNKNOWNS {
        return None;
    }
    let mut a = Mat::<f64>::zeros(n, LINEAR_UNKNOWNS);
    let mut b = vec![0.0; n];
    for (k, o) in rows.iter().enumerate() {
        let t = o.translation;
        let rt = o.rotation.transpose() * t;
        a[(k, 0)] = -2.0 * o.reading;
        a[(k, 1)] = 1.0;
        for i in 0..3 {
            a[(k, 2 + i)] = -2.0 * t[i];
            a[(k, 5 + i)] = 2.0 * rt[i];
            for j in 0..3 {
                a[(k, 8 + 3 * i + j)] = -2.0 * o.rotation[(i, j)];
            }
        }
        b[k] = o.reading * o.reading - t.norm_squared();
    }
    let mut scale = [0.0; LINEAR_UNKNOWNS];
    for (j, s) in scale.iter_mut().enumerate() {
        *s = (0..n).map(|k| a[(k, j)] * a[(k, j)]).sum::<f64>().sqrt();
        if !(*s > 0.0 && s.is_finite()) {
            return None;
        }
        for k in 0..n {
            a[(k, j)] /= *s;
        }
    }
    // Column-pivoted QR: |R_kk| decreases, so |R_last|/|R_00| estimates 1/cond.
    let qr = a.col_piv_qr();
    let r = qr.R();
    let rmax = r[(0, 0)].abs();
    let rmin = r[(LINEAR_UNKNOWNS - 1, LINEAR_UNKNOWNS - 1)].abs();
    if rmin.is_nan() || rmin <= RCOND * rmax {
        return None;
    }
    let mut rhs = Mat::from_fn(n, 1, |k, _| b[k]);
    qr.solve_lstsq_in_place(rhs.as_mut());
    let mut x: [f64; LINEAR_UNKNOWNS] = std::array::from_fn(|j| rhs[(j, 0)]);
    for (xj, sj) in x.iter_mut().zip(&scale) {
        *xj /= sj;
    }
    let a_lin = Vector3::new(x[2], x[3], x[4]);
    let b_lin = Vector3::new(x[5], x[6], x[7]);
    let m = Matrix3::from_fn(|i, j| x[8 + 3 * i + j]);
    let m_norm = m.norm();
    let consistency = if m_norm > 0.0 {
        (m - a_lin * b_lin.transpose()).norm() / m_norm
    } else {
        f64::INFINITY
    };
    let mut candidates = vec![(a_lin, b_lin)];
    if b_lin.norm_squared() > 0.0 {
        candidates.push((m * b_lin / b_lin.norm_squared(), b_lin));
    }
    if a_lin.norm_squared() > 0.0 {
        candidates.push((a_lin, m.transpose() * a_lin / a_lin.norm_squared()));
    }
    let mut best: Option<([f64; LEG_UNKNOWNS], f64)> = None;
    for (ca, cb) in candidates {
        let mut p = [0.0, ca.x, ca.y, ca.z, cb.x, cb.y, cb.z];
        // With L = 0 the explicit residual is ρ − q: its mean is the best offset.
        let offset = rows
            .iter()
            .map(|o| Classical.explicit(o, &p).0)
            .sum::<f64>()
            / n as f64;
        p[0] = offset;
        let rss: f64 = rows
            .iter()
            .map(|o| Classical.explicit(o, &p).0.powi(2))
            .sum();
        if rss.is_finite() && best.is_none_or(|(_, r)| rss < r) {
            best = Some((p, rss));
        }
    }
    best.map(|(params, _)| LinearStart {
        params,
        consistency,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, UnitQuaternion};

    fn poses(count: usize) -> Vec<Isometry3<f64>> {
        (0..count)
            .map(|k| {
                let a = k as f64;
                Isometry3::from_parts(
                    Vector3::new(
                        8.0 * (a * 0.7).sin(),
                        6.0 * (a * 1.3).cos(),
                        144.0 + 4.0 * (a * 2.1).sin(),
                    )
                    .into(),
                    UnitQuaternion::from_euler_angles(
                        0.15 * (a * 0.9).sin(),
                        0.15 * (a * 1.7).cos(),
                        0.25 * (a * 0.4).sin(),
                    ),
                )
            })
            .collect()
    }

    #[test]
    fn the_expanded_equation_holds_exactly() {
        // The derivation: q² − ‖t‖² equals the 17-term linear form at the true parameters.
        let p = [31.0, 78.0, 14.0, 0.5, 45.0, 20.0, -1.0];
        let a = Vector3::new(p[1], p[2], p[3]);
        let bb = Vector3::new(p[4], p[5], p[6]);
        let k = a.norm_squared() + bb.norm_squared() - p[0] * p[0];
        for pose in poses(5) {
            let mut o = Observation::new(&pose, 0.0);
            o.reading = Classical.explicit(&o, &p).0;
            let (q, t, r) = (o.reading, o.translation, o.rotation);
            let lhs = q * q - t.norm_squared();
            let m = a * bb.transpose();
            let bilinear: f64 = (0..3)
                .flat_map(|i| (0..3).map(move |j| (i, j)))
                .map(|(i, j)| r[(i, j)] * m[(i, j)])
                .sum();
            let rhs = -2.0 * q * p[0] + k - 2.0 * t.dot(&a) + 2.0 * (r.transpose() * t).dot(&bb)
                - 2.0 * bilinear;
            assert!((lhs - rhs).abs() < 1e-8 * lhs.abs(), "{lhs} vs {rhs}");
        }
    }

    #[test]
    fn exact_on_noise_free_data() {
        let p = [31.0, 78.0, 14.0, 0.5, 45.0, 20.0, -1.0];
        let obs: Vec<Observation> = poses(20)
            .iter()
            .map(|pose| {
                let mut o = Observation::new(pose, 0.0);
                o.reading = Classical.explicit(&o, &p).0;
                o
            })
            .collect();
        let start = linear_start(&obs, &vec![true; obs.len()]).unwrap();
        for (got, want) in start.params.iter().zip(p) {
            assert!((got - want).abs() < 1e-7, "{:?}", start.params);
        }
        assert!(start.consistency < 1e-8);
    }

    #[test]
    fn refuses_too_few_or_degenerate_poses() {
        let p = [31.0, 78.0, 14.0, 0.5, 45.0, 20.0, -1.0];
        let obs: Vec<Observation> = (0..30)
            .map(|k| {
                let pose =
                    Isometry3::translation(k as f64 * 0.3, (k % 7) as f64, 144.0 + (k % 3) as f64);
                let mut o = Observation::new(&pose, 0.0);
                o.reading = Classical.explicit(&o, &p).0;
                o
            })
            .collect();
        assert!(
            linear_start(&obs, &[true; 30]).is_none(),
            "translations only"
        );
        assert!(
            linear_start(&obs[..16], &[true; 16]).is_none(),
            "16 < 17 poses"
        );
    }
}
