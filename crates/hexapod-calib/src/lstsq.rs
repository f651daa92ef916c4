//! Damped linear least squares: faer's Householder QR of the Jacobian, then the damping
//! on the small triangular factor (Moré 1978, the MINPACK `lmpar` structure).
//!
//! For an `m × n` matrix `J` (`m ≥ n`) and right-hand side `b`, [`DampedQr::factor`]
//! computes `J = Q·R` with faer and keeps `R` and `c = (Qᵀb)_{1..n}`; then for any
//! `λ ≥ 0`, [`DampedQr::solve`] returns the minimiser of `‖[J; √λ·I]·x − [b; 0]‖`, which
//! equals that of `‖[R; √λ·I]·x − [c; 0]‖`, by a fixed-size QR of the `2n × n` stacked
//! matrix on the stack. One factorisation serves every λ tried at the same Jacobian. All
//! storage is allocated once in [`DampedQr::new`]; `factor` and `solve` do not touch the
//! heap.

use crate::measurement::LEG_UNKNOWNS;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::householder;
use faer::linalg::qr::no_pivoting::factor;
use faer::{Conj, Mat, MatRef, Par};
use nalgebra::{SMatrix, SVector};

const N: usize = LEG_UNKNOWNS;

pub(crate) struct DampedQr {
    factors: Mat<f64>,
    householder: Mat<f64>,
    rhs: Mat<f64>,
    scratch: MemBuffer,
    r: SMatrix<f64, N, N>,
    c: SVector<f64, N>,
}

impl DampedQr {
    /// Storage for `rows × 7` problems, `rows ≥ 7`.
    #[track_caller]
    pub(crate) fn new(rows: usize) -> Self {
        assert!(
            rows >= N,
            "least squares needs at least {N} rows, got {rows}"
        );
        let block = factor::recommended_block_size::<f64>(rows, N);
        let req = StackReq::any_of(&[
            factor::qr_in_place_scratch::<f64>(rows, N, block, Par::Seq, Default::default()),
            householder::apply_block_householder_sequence_transpose_on_the_left_in_place_scratch::<
                f64,
            >(rows, block, 1),
        ]);
        Self {
            factors: Mat::zeros(rows, N),
            householder: Mat::zeros(block, N),
            rhs: Mat::zeros(rows, 1),
            scratch: MemBuffer::new(req),
            r: SMatrix::zeros(),
            c: SVector::zeros(),
        }
    }

    /// Factors `j` (`rows × 7`) and projects `b` (length `rows`).
    #[track_caller]
    pub(crate) fn factor(&mut self, j: MatRef<'_, f64>, b: &[f64]) {
        let m = self.factors.nrows();
        assert!(j.nrows() == m && j.ncols() == N && b.len() == m);
        self.factors.copy_from(j);
        for (r, &v) in b.iter().enumerate() {
            self.rhs[(r, 0)] = v;
        }
        factor::qr_in_place(
            self.factors.as_mut(),
            self.householder.as_mut(),
            Par::Seq,
            MemStack::new(&mut self.scratch),
            Default::default(),
        );
        householder::apply_block_householder_sequence_transpose_on_the_left_in_place_with_conj(
            self.factors.as_ref(),
            self.householder.as_ref(),
            Conj::No,
            self.rhs.as_mut(),
            Par::Seq,
            MemStack::new(&mut self.scratch),
        );
        for row in 0..N {
            self.c[row] = self.rhs[(row, 0)];
            for col in 0..N {
                self.r[(row, col)] = if col >= row {
                    self.factors[(row, col)]
                } else {
                    0.0
                };
            }
        }
    }

    /// The minimiser of `‖[J; √λ·I]·x − [b; 0]‖` for the last factored `J`, `b`; `None`
    /// if the damped triangular factor is singular (`λ = 0` and `J` rank deficient).
    pub(crate) fn solve(&self, lambda: f64) -> Option<SVector<f64, N>> {
        let damping = lambda.max(0.0).sqrt();
        let mut stacked = SMatrix::<f64, { 2 * N }, N>::zeros();
        stacked.fixed_view_mut::<N, N>(0, 0).copy_from(&self.r);
        for i in 0..N {
            stacked[(N + i, i)] = damping;
        }
        let mut rhs = SVector::<f64, { 2 * N }>::zeros();
        rhs.fixed_rows_mut::<N>(0).copy_from(&self.c);
        let qr = stacked.qr();
        qr.q_tr_mul(&mut rhs);
        let top: SVector<f64, N> = rhs.fixed_rows::<N>(0).into_owned();
        qr.r().solve_upper_triangular(&top)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_damped_normal_equations() {
        let m = 12;
        let j = Mat::from_fn(m, N, |r, c| {
            ((r * N + c) as f64 * 0.37).sin() + if r == c { 2.0 } else { 0.0 }
        });
        let b: Vec<f64> = (0..m).map(|r| (r as f64 * 1.3).cos()).collect();
        let mut qr = DampedQr::new(m);
        qr.factor(j.as_ref(), &b);
        for lambda in [0.0, 1e-3, 0.7, 50.0] {
            let x = qr.solve(lambda).unwrap();
            let jn = nalgebra::DMatrix::from_fn(m, N, |r, c| j[(r, c)]);
            let bn = nalgebra::DVector::from_column_slice(&b);
            let normal = jn.transpose() * &jn + nalgebra::DMatrix::identity(N, N) * lambda;
            let expected = normal.cholesky().unwrap().solve(&(jn.transpose() * bn));
            for i in 0..N {
                assert!(
                    (x[i] - expected[i]).abs() < 1e-10,
                    "λ = {lambda}: {x} vs {expected}"
                );
            }
        }
    }
}
