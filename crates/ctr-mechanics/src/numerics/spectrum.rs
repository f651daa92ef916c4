//! Eigenvalues and singular values with a capped iteration count: nalgebra's default
//! decompositions iterate until they converge, which a matrix with NaN entries, or a
//! nearly defective one (an identity with a 1e-12 skew part), never does.
//!
//! The stability of a loaded equilibrium (Rucker, Jones & Webster 2010) is that of its
//! shooting Jacobian J: stable unless J has a real eigenvalue ≤ 0. Where every Gershgorin
//! disc of J (centre J_ii, radius Σ_{j≠i} |J_ij|), or of Jᵀ (radius Σ_{j≠i} |J_ji|), lies in
//! Re z > 0, every eigenvalue does, and J is stable without a decomposition; otherwise the
//! real Schur form decides (nalgebra's needs several thousand sweeps for some of these
//! 9 × 9 matrices).

use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DefaultAllocator, Dim, DimDiff, DimSub, OMatrix, SVD, Schur, U1};

use crate::MechanicsError;

/// QR sweeps the Schur and singular value decompositions get: a few thousand were seen
/// for 9 × 9 shooting Jacobians; 10⁵ sweeps of a 9 × 9 matrix take about 0.1 s.
const MAX_SWEEPS: usize = 100_000;

/// Whether the square matrix `m` has no real eigenvalue ≤ 0: eigenvalues with an
/// imaginary part above 1e-9·max(|Re|, 1) count as complex.
/// The matrix is decomposed where it is (a stack matrix stays on the stack: the loaded
/// solver's iterations allocate nothing).
pub(crate) fn no_real_nonpositive_eigenvalue<D>(
    m: &OMatrix<f64, D, D>,
    what: &'static str,
) -> Result<bool, MechanicsError>
where
    D: Dim + DimSub<U1>,
    DefaultAllocator:
        Allocator<D, D> + Allocator<D> + Allocator<D, DimDiff<D, U1>> + Allocator<DimDiff<D, U1>>,
{
    let n = m.nrows();
    if !m.iter().all(|x| x.is_finite()) {
        return Err(MechanicsError::NonFinite { quantity: what });
    }
    // Row discs, then column discs (those of Jᵀ, which has the same eigenvalues).
    let discs_right = |radius: &dyn Fn(usize) -> f64| (0..n).all(|i| m[(i, i)] - radius(i) > 0.0);
    let off = |i: usize, j: usize| if i == j { 0.0 } else { m[(i, j)].abs() };
    if discs_right(&|i| (0..n).map(|j| off(i, j)).sum())
        || discs_right(&|j| (0..n).map(|i| off(i, j)).sum())
    {
        return Ok(true);
    }
    let schur = Schur::try_new(m.clone(), f64::EPSILON, MAX_SWEEPS).ok_or(
        MechanicsError::IterationLimit {
            what,
            iterations: MAX_SWEEPS,
        },
    )?;
    Ok(schur
        .complex_eigenvalues()
        .iter()
        .all(|z| z.im.abs() > 1e-9 * z.re.abs().max(1.0) || z.re > 0.0))
}

/// The singular values of `m` (in no particular order).
pub(crate) fn singular_values(
    m: DMatrix<f64>,
    what: &'static str,
) -> Result<Vec<f64>, MechanicsError> {
    if !m.iter().all(|x| x.is_finite()) {
        return Err(MechanicsError::NonFinite { quantity: what });
    }
    let svd = SVD::try_new(m, false, false, f64::EPSILON, MAX_SWEEPS).ok_or(
        MechanicsError::IterationLimit {
            what,
            iterations: MAX_SWEEPS,
        },
    )?;
    Ok(svd.singular_values.iter().copied().collect())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use nalgebra::{DMatrix, Matrix3, SMatrix};

    use super::*;

    /// The near-identity Jacobian of a fully retracted loaded robot, on which the
    /// unbounded Schur iteration never stopped: stable (eigenvalues 1 ± 7e-12 i, 1).
    #[test]
    fn a_near_identity_with_a_tiny_skew_part_is_stable() {
        let mut m = SMatrix::<f64, 9, 9>::identity();
        m[(3, 4)] = 2.75e-16;
        m[(3, 5)] = -4.03e-12;
        m[(4, 3)] = -2.75e-16;
        m[(4, 5)] = 5.79e-12;
        m[(5, 3)] = 4.03e-12;
        m[(5, 4)] = -5.79e-12;
        assert!(no_real_nonpositive_eigenvalue(&m, "J").unwrap());
    }

    /// The unloaded three-tube Jacobian of fixtures/ctr-loaded.ron (a block lower
    /// triangle; its 9th unknown is padding): the row discs cross 0, the column discs do
    /// not, and nalgebra's Schur iteration takes thousands of sweeps on it.
    #[test]
    fn the_column_discs_decide_a_block_triangular_jacobian() {
        let rows: [[f64; 6]; 6] = [
            [0.986106, 0.013972, -0.000079, 0.0, 0.0, 0.0],
            [0.036444, 1.005929, -0.042373, 0.0, 0.0, 0.0],
            [0.0, -0.149721, 1.149721, 0.0, 0.0, 0.0],
            [
                0.297867,
                -0.076450,
                -0.689795,
                0.999999999,
                4.5e-11,
                -2.3e-10,
            ],
            [0.040087, 0.269304, -0.107284, 1.7e-10, 0.999999998, 2.1e-10],
            [
                -0.045644,
                -0.030730,
                -0.063524,
                2.3e-10,
                2.4e-10,
                0.999999999,
            ],
        ];
        let mut m = SMatrix::<f64, 9, 9>::identity();
        for (i, row) in rows.iter().enumerate() {
            for (j, &x) in row.iter().enumerate() {
                m[(i, j)] = x;
            }
        }
        assert!(no_real_nonpositive_eigenvalue(&m, "J").unwrap());
        // The same verdict as the (slow) Schur form.
        let schur = Schur::try_new(
            DMatrix::from_column_slice(9, 9, m.as_slice()),
            f64::EPSILON,
            MAX_SWEEPS,
        );
        assert!(
            schur
                .unwrap()
                .complex_eigenvalues()
                .iter()
                .all(|z| z.re > 0.0)
        );
    }

    /// A real negative eigenvalue is found through the Schur form (the discs cross 0);
    /// a rotation by 90° (eigenvalues ±i, 1) has none.
    #[test]
    fn the_schur_form_decides_where_the_discs_do_not() {
        let m = Matrix3::new(2.0, 3.0, 0.0, 3.0, 2.0, 0.0, 0.0, 0.0, 1.0); // eigenvalues 5, −1, 1
        assert!(!no_real_nonpositive_eigenvalue(&m, "J").unwrap());
        let r = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        assert!(no_real_nonpositive_eigenvalue(&r, "J").unwrap());
    }

    /// NaN entries are a failure, not an endless iteration.
    #[test]
    fn non_finite_entries_are_refused() {
        let mut m = Matrix3::<f64>::identity();
        m[(0, 1)] = f64::NAN;
        assert!(matches!(
            no_real_nonpositive_eigenvalue(&m, "J"),
            Err(MechanicsError::NonFinite { .. })
        ));
        let d = DMatrix::from_element(2, 3, f64::NAN);
        assert!(singular_values(d, "J").is_err());
    }

    /// Singular values of a diagonal matrix are its absolute diagonal.
    #[test]
    fn singular_values_of_a_diagonal_matrix() {
        let d = DMatrix::from_row_slice(2, 3, &[3.0, 0.0, 0.0, 0.0, -2.0, 0.0]);
        let mut v = singular_values(d, "J").unwrap();
        v.sort_by(f64::total_cmp);
        assert!((v[0] - 2.0).abs() < 1e-12 && (v[1] - 3.0).abs() < 1e-12);
    }
}
