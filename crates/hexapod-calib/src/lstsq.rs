//! Damped linear least squares on faer's Householder QR, with caller-owned storage.
//!
//! Solves `min ‖[J; √λ·I]·x − [b; 0]‖` for an `m × n` matrix `J` (`m ≥ 0`), which is the
//! Levenberg–Marquardt step on a column-scaled Jacobian. All storage (the augmented
//! matrix, the Householder factors, the right-hand side and faer's scratch) is allocated
//! once in [`DampedQr::new`]; [`DampedQr::solve`] does not touch the heap.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::qr::no_pivoting::{factor, solve};
use faer::{Mat, MatRef, Par};

pub(crate) struct DampedQr {
    augmented: Mat<f64>,
    householder: Mat<f64>,
    rhs: Mat<f64>,
    scratch: MemBuffer,
    rows: usize,
    cols: usize,
}

impl DampedQr {
    /// Storage for `rows × cols` problems (the augmented system has `rows + cols` rows).
    pub(crate) fn new(rows: usize, cols: usize) -> Self {
        let m = rows + cols;
        let block = factor::recommended_block_size::<f64>(m, cols);
        let req = StackReq::any_of(&[
            factor::qr_in_place_scratch::<f64>(m, cols, block, Par::Seq, Default::default()),
            solve::solve_lstsq_in_place_scratch::<f64>(m, cols, block, 1, Par::Seq),
        ]);
        Self {
            augmented: Mat::zeros(m, cols),
            householder: Mat::zeros(block, cols),
            rhs: Mat::zeros(m, 1),
            scratch: MemBuffer::new(req),
            rows,
            cols,
        }
    }

    /// Writes the minimiser of `‖[J; √λ·I]·x − [b; 0]‖` into `x`.
    ///
    /// `j` must be `rows × cols`, `b` of length `rows`, `x` of length `cols`, `λ > 0`
    /// (or `λ = 0` with `J` of full column rank).
    #[track_caller]
    pub(crate) fn solve(&mut self, j: MatRef<'_, f64>, b: &[f64], lambda: f64, x: &mut [f64]) {
        let (m, n) = (self.rows, self.cols);
        assert!(j.nrows() == m && j.ncols() == n && b.len() == m && x.len() == n);
        let damping = lambda.max(0.0).sqrt();
        for c in 0..n {
            for r in 0..m {
                self.augmented[(r, c)] = j[(r, c)];
            }
            for r in 0..n {
                self.augmented[(m + r, c)] = if r == c { damping } else { 0.0 };
            }
        }
        for (r, &v) in b.iter().enumerate() {
            self.rhs[(r, 0)] = v;
        }
        for r in 0..n {
            self.rhs[(m + r, 0)] = 0.0;
        }
        let stack = MemStack::new(&mut self.scratch);
        factor::qr_in_place(
            self.augmented.as_mut(),
            self.householder.as_mut(),
            Par::Seq,
            stack,
            Default::default(),
        );
        let stack = MemStack::new(&mut self.scratch);
        solve::solve_lstsq_in_place(
            self.augmented.as_ref(),
            self.householder.as_ref(),
            self.augmented.as_ref(),
            self.rhs.as_mut(),
            Par::Seq,
            stack,
        );
        for (c, xc) in x.iter_mut().enumerate() {
            *xc = self.rhs[(c, 0)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_normal_equations() {
        // J (4×2), b; solution of (JᵀJ + λI)x = Jᵀb computed by hand for 2×2.
        let j = Mat::from_fn(4, 2, |r, c| {
            [[1.0, 2.0], [0.5, -1.0], [3.0, 0.1], [-2.0, 1.5]][r][c]
        });
        let b = [1.0, -2.0, 0.5, 3.0];
        let lambda = 0.7;
        let mut qr = DampedQr::new(4, 2);
        let mut x = [0.0; 2];
        qr.solve(j.as_ref(), &b, lambda, &mut x);
        let mut n = [[0.0; 2]; 2];
        let mut g = [0.0; 2];
        for r in 0..4 {
            for a in 0..2 {
                g[a] += j[(r, a)] * b[r];
                for c in 0..2 {
                    n[a][c] += j[(r, a)] * j[(r, c)];
                }
            }
        }
        n[0][0] += lambda;
        n[1][1] += lambda;
        let det = n[0][0] * n[1][1] - n[0][1] * n[1][0];
        let x0 = (n[1][1] * g[0] - n[0][1] * g[1]) / det;
        let x1 = (n[0][0] * g[1] - n[1][0] * g[0]) / det;
        assert!(
            (x[0] - x0).abs() < 1e-12 && (x[1] - x1).abs() < 1e-12,
            "{x:?} vs {x0} {x1}"
        );
        // Reuse: a second solve with λ = 0 gives the plain least-squares solution.
        qr.solve(j.as_ref(), &b, 0.0, &mut x);
        let mut again = [0.0; 2];
        qr.solve(j.as_ref(), &b, 0.0, &mut again);
        assert!(x.iter().zip(again).all(|(a, b)| (a - b).abs() < 1e-15));
    }
}
