//! Allocation-free dense linear algebra used on the simulation hot path.
//!
//! nalgebra's [`nalgebra::Cholesky`] takes its matrix by value and drops it when the matrix is
//! not positive definite, which would force a reallocation of the workspace; the routine here
//! factorises in place in a caller-owned buffer instead.

use nalgebra::{DMatrix, DVector};

/// Solves `A x = b` for a symmetric positive-definite `A` (n x n) by an in-place Cholesky
/// factorisation `A = L L^T`, overwriting `b` (length n) with `x`.
///
/// Only the lower triangle of `a` is read; on return it holds `L` (the strict upper triangle is
/// left untouched). Allocates nothing.
///
/// Returns `false`, leaving `a` and `b` unspecified, when `a` is not square, the sizes do not
/// match, or `a` is not (numerically) positive definite or contains a non-finite entry.
///
/// # Example
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use satrise_sim::linalg::cholesky_solve_in_place;
/// let mut a = DMatrix::from_row_slice(2, 2, &[4.0, 2.0, 2.0, 3.0]);
/// let mut b = DVector::from_vec(vec![2.0, 1.0]);
/// assert!(cholesky_solve_in_place(&mut a, &mut b));
/// assert!((b[0] - 0.5).abs() < 1e-14 && b[1].abs() < 1e-14);
/// ```
#[allow(clippy::indexing_slicing)] // every index is below n, checked against both shapes on entry
pub fn cholesky_solve_in_place(a: &mut DMatrix<f64>, b: &mut DVector<f64>) -> bool {
    let n = a.nrows();
    if a.ncols() != n || b.len() != n {
        return false;
    }
    // Factorise column by column (left-looking): L[j][j] = sqrt(A[j][j] - sum_k L[j][k]^2),
    // L[i][j] = (A[i][j] - sum_k L[i][k] L[j][k]) / L[j][j] for i > j.
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        // `!(d > 0)` also rejects NaN.
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let ljj = d.sqrt();
        a[(j, j)] = ljj;
        for i in (j + 1)..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / ljj;
        }
    }
    // Forward substitution L y = b.
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[(i, k)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    // Back substitution L^T x = y.
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= a[(k, i)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    b.iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::cholesky_solve_in_place;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn solves_spd_system() {
        let a0 = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
        let x_true = DVector::from_vec(vec![1.0, -2.0, 0.5]);
        let mut b = &a0 * &x_true;
        let mut a = a0.clone();
        assert!(cholesky_solve_in_place(&mut a, &mut b));
        assert!((b - x_true).norm() < 1e-13);
    }

    #[test]
    fn rejects_indefinite_and_nan() {
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let mut b = DVector::from_vec(vec![1.0, 1.0]);
        assert!(!cholesky_solve_in_place(&mut a, &mut b));
        let mut a = DMatrix::from_row_slice(2, 2, &[f64::NAN, 0.0, 0.0, 1.0]);
        assert!(!cholesky_solve_in_place(&mut a, &mut b));
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]);
        let mut short = DVector::from_vec(vec![1.0]);
        assert!(!cholesky_solve_in_place(&mut a, &mut short));
    }
}
