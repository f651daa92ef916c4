//! Damped linear least squares: faer's Householder QR of the Jacobian, then the damping
//! on the small triangular factor (Moré 1978, the MINPACK `lmpar` structure).
//!
//! For an `m × n` matrix `J` (`m ≥ n`) and right-hand side `b`, [`DampedQr::factor`]
//! computes `J = Q·R` with faer and keeps `R` and `c = (Qᵀb)_{1..n}`; then for any
//! `λ ≥ 0`, [`DampedQr::solve`] returns the minimiser of `‖[J; √λ·I]·x − [b; 0]‖`, which
//! equals that of `‖[R; √λ·I]·x − [c; 0]‖`: the damping rows are rotated into `R` one by
//! one with Givens rotations on the stack (MINPACK `qrsolv`). One factorisation serves every λ tried at the same Jacobian. All
//! storage is allocated once in [`DampedQr::new`]; `factor` and `solve` do not touch the
//! heap (for a compile-time dimension; a `Dyn` one allocates its small triangles).

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::householder;
use faer::linalg::qr::no_pivoting::factor;
use faer::{Conj, Mat, MatRef, Par};
use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, U1};

/// The factorisation for problems with `n` unknowns (`n` of the dimension `D`).
pub(crate) struct DampedQr<D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    dim: D,
    factors: Mat<f64>,
    householder: Mat<f64>,
    rhs: Mat<f64>,
    scratch: MemBuffer,
    r: OMatrix<f64, D, D>,
    c: OVector<f64, D>,
}

impl<D: Dim> DampedQr<D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Storage for `rows × n` problems, `rows ≥ n`.
    #[track_caller]
    pub(crate) fn new(rows: usize, dim: D) -> Self {
        let n = dim.value();
        assert!(
            rows >= n,
            "least squares needs at least {n} rows, got {rows}"
        );
        let block = factor::recommended_block_size::<f64>(rows, n);
        let req = StackReq::any_of(&[
            factor::qr_in_place_scratch::<f64>(rows, n, block, Par::Seq, Default::default()),
            householder::apply_block_householder_sequence_transpose_on_the_left_in_place_scratch::<
                f64,
            >(rows, block, 1),
        ]);
        Self {
            dim,
            factors: Mat::zeros(rows, n),
            householder: Mat::zeros(block, n),
            rhs: Mat::zeros(rows, 1),
            scratch: MemBuffer::new(req),
            r: OMatrix::zeros_generic(dim, dim),
            c: OVector::zeros_generic(dim, U1),
        }
    }

    /// Factors `j` (`rows × n`) and projects `b` (length `rows`).
    #[track_caller]
    pub(crate) fn factor(&mut self, j: MatRef<'_, f64>, b: &[f64]) {
        let m = self.factors.nrows();
        let n = self.dim.value();
        assert!(j.nrows() == m && j.ncols() == n && b.len() == m);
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
        for row in 0..n {
            self.c[row] = self.rhs[(row, 0)];
            for col in 0..n {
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
    pub(crate) fn solve(&self, lambda: f64) -> Option<OVector<f64, D>> {
        let n = self.dim.value();
        let damping = lambda.max(0.0).sqrt();
        let mut s = self.r.clone();
        let mut z = self.c.clone();
        let mut row = OVector::<f64, D>::zeros_generic(self.dim, U1);
        if damping > 0.0 {
            for j in 0..n {
                // Row √λ·e_jᵀ with right-hand side 0, rotated into the triangle.
                row.fill(0.0);
                row[j] = damping;
                let mut extra = 0.0;
                for k in j..n {
                    if row[k] == 0.0 {
                        continue;
                    }
                    let (a, b) = (s[(k, k)], row[k]);
                    let h = a.hypot(b);
                    let (c, sn) = (a / h, b / h);
                    for l in k..n {
                        let (x, y) = (s[(k, l)], row[l]);
                        s[(k, l)] = c * x + sn * y;
                        row[l] = c * y - sn * x;
                    }
                    let x = z[k];
                    z[k] = c * x + sn * extra;
                    extra = c * extra - sn * x;
                }
            }
        }
        if (0..n).any(|i| s[(i, i)].is_nan() || s[(i, i)] == 0.0) {
            return None;
        }
        s.solve_upper_triangular(&z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use nalgebra::Const;

    const N: usize = 7;

    #[test]
    fn matches_the_damped_normal_equations() {
        let m = 12;
        let j = Mat::from_fn(m, N, |r, c| {
            ((r * N + c) as f64 * 0.37).sin() + if r == c { 2.0 } else { 0.0 }
        });
        let b: Vec<f64> = (0..m).map(|r| (r as f64 * 1.3).cos()).collect();
        let mut qr = DampedQr::new(m, Const::<N>);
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
