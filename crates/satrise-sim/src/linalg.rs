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
pub fn cholesky_solve_in_place(a: &mut DMatrix<f64>, b: &mut DVector<f64>) -> bool {
    cholesky_solve_in_place_slice(a, b.as_mut_slice())
}

/// [`cholesky_solve_in_place`] with `b` a slice (the fixed-size simulation path passes its
/// `Const<N>` vectors' slices).
#[allow(clippy::indexing_slicing)] // every index is below n, checked against both shapes on entry
pub(crate) fn cholesky_solve_in_place_slice(a: &mut DMatrix<f64>, b: &mut [f64]) -> bool {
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

/// The smallest and largest eigenvalue of the symmetric matrix `a` (only its lower triangle
/// is read), by cyclic Jacobi rotations on `scratch`, a caller-owned buffer of the same size
/// that is overwritten. Allocates nothing.
///
/// Sweeps until the off-diagonal part is below `1e-15` of the matrix's norm (at most 50
/// sweeps; Jacobi converges quadratically, so a few suffice for the small matrices of
/// robot dynamics). Returns `None` when `a` is not square, `scratch` has another shape, or an
/// entry is not finite.
///
/// # Example
/// ```
/// use nalgebra::DMatrix;
/// use satrise_sim::linalg::symmetric_eigen_range;
/// let a = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
/// let mut scratch = DMatrix::zeros(2, 2);
/// let (lo, hi) = symmetric_eigen_range(&a, &mut scratch).unwrap();
/// assert!((lo - 1.0).abs() < 1e-14 && (hi - 3.0).abs() < 1e-14);
/// ```
#[allow(clippy::indexing_slicing, clippy::many_single_char_names)] // indices below n, checked on entry
pub fn symmetric_eigen_range(a: &DMatrix<f64>, scratch: &mut DMatrix<f64>) -> Option<(f64, f64)> {
    let n = a.nrows();
    if a.ncols() != n || scratch.shape() != (n, n) || n == 0 {
        return None;
    }
    if n == 2 {
        // Closed form, read straight from the lower triangle (the monitor calls this every
        // sample): (a + d)/2 -+ hypot((a - d)/2, b), what the sweep below gives in one step.
        let (a, b, d) = (a[(0, 0)], a[(1, 0)], a[(1, 1)]);
        if !(a.is_finite() && b.is_finite() && d.is_finite()) {
            return None;
        }
        let mid = 0.5 * (a + d);
        let r = (0.5 * (a - d)).hypot(b);
        return Some((mid - r, mid + r));
    }
    // Symmetrise from the lower triangle.
    for j in 0..n {
        for i in j..n {
            let v = a[(i, j)];
            if !v.is_finite() {
                return None;
            }
            scratch[(i, j)] = v;
            scratch[(j, i)] = v;
        }
    }
    let m = scratch;
    let norm = m.iter().map(|x| x * x).sum::<f64>().sqrt();
    let tol = 1e-15 * norm;
    for _ in 0..50 {
        let mut off = 0.0;
        for p in 0..n {
            for q in (p + 1)..n {
                off += m[(p, q)] * m[(p, q)];
            }
        }
        if off.sqrt() <= tol {
            break;
        }
        for p in 0..n {
            for q in (p + 1)..n {
                let apq = m[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                // The rotation that zeroes m[p][q] (Golub and Van Loan, Alg. 8.5.1).
                let theta = (m[(q, q)] - m[(p, p)]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + theta.hypot(1.0));
                let c = 1.0 / t.hypot(1.0);
                let s = t * c;
                for k in 0..n {
                    let (mkp, mkq) = (m[(k, p)], m[(k, q)]);
                    m[(k, p)] = c * mkp - s * mkq;
                    m[(k, q)] = s * mkp + c * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[(p, k)], m[(q, k)]);
                    m[(p, k)] = c * mpk - s * mqk;
                    m[(q, k)] = s * mpk + c * mqk;
                }
            }
        }
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        lo = lo.min(m[(i, i)]);
        hi = hi.max(m[(i, i)]);
    }
    Some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::{cholesky_solve_in_place, symmetric_eigen_range};
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn eigen_range_matches_nalgebra_on_random_symmetric_matrices() {
        let mut rng = crate::measurement::NoiseRng::new(42);
        let mut next = || rng.uniform_open0() - 0.5;
        for n in 1..=9 {
            for _ in 0..50 {
                let b = DMatrix::from_fn(n, n, |_, _| next());
                // Symmetric, indefinite in general, with entries of mixed scale.
                let a = &b + b.transpose() + DMatrix::from_diagonal_element(n, n, 1e-3);
                let want = a.clone().symmetric_eigenvalues();
                let mut scratch = DMatrix::zeros(n, n);
                let (lo, hi) = symmetric_eigen_range(&a, &mut scratch).unwrap_or((0.0, 0.0));
                let scale = a.norm();
                assert!(
                    (lo - want.min()).abs() <= 1e-13 * scale,
                    "n = {n}: {lo} vs {}",
                    want.min()
                );
                assert!(
                    (hi - want.max()).abs() <= 1e-13 * scale,
                    "n = {n}: {hi} vs {}",
                    want.max()
                );
            }
        }
    }

    #[test]
    fn eigen_range_rejects_bad_shapes_and_non_finite() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, f64::NAN, f64::NAN, 1.0]);
        assert!(symmetric_eigen_range(&a, &mut DMatrix::zeros(2, 2)).is_none());
        let a = DMatrix::identity(2, 2);
        assert!(symmetric_eigen_range(&a, &mut DMatrix::zeros(3, 3)).is_none());
        assert!(symmetric_eigen_range(&DMatrix::zeros(2, 3), &mut DMatrix::zeros(2, 3)).is_none());
        let diag = DMatrix::from_diagonal(&DVector::from_vec(vec![3.0, -1.0, 2.0]));
        assert_eq!(
            symmetric_eigen_range(&diag, &mut DMatrix::zeros(3, 3)),
            Some((-1.0, 3.0))
        );
    }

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
