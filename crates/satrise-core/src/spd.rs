//! Symmetric positive definiteness of `M` (Assumption 1), checked without allocation.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, RealField};

use crate::error::Error;

/// Checks that `m` is symmetric (entries differ by at most `sqrt(eps)` times its largest
/// entry) and positive definite (a Cholesky factorisation succeeds). `work` is scratch of the
/// same size and is overwritten. `m` must be finite (checked before). Positive definiteness is
/// decided by the pivots of an `L D L^T` factorisation (Cholesky without square roots).
///
/// The factorisation runs on `m` itself when its largest entry lies in `[2^-200, 2^200]`
/// (`[2^-40, 2^40]` for `f32`-sized epsilons), and on `m / max|m_ij|` otherwise, so it never
/// overflows or underflows for any finite `m`.
///
/// # Errors
/// [`Error::NotSymmetric`] or [`Error::NotPositiveDefinite`].
pub fn check_spd<T: RealField + Copy, D: Dim>(
    m: &OMatrix<T, D, D>,
    work: &mut OMatrix<T, D, D>,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D, D>,
{
    let n = m.nrows();
    // On the contiguous column-major storage: nalgebra's strided iterator and `get((i, j))`
    // cost more than these comparisons.
    let a = m.as_slice();
    let max_abs = a.iter().fold(T::zero(), |acc, &b| acc.max(b.abs()));
    if max_abs <= T::zero() {
        return Err(Error::NotPositiveDefinite);
    }
    let tol = T::default_epsilon().sqrt() * max_abs;
    let mut symmetric = true;
    for j in 0..n {
        for i in (j + 1)..n {
            let lower = a.get(i + j * n).copied().unwrap_or(T::zero());
            let upper = a.get(j + i * n).copied().unwrap_or(T::zero());
            symmetric &= (lower - upper).abs() <= tol;
        }
    }
    if !symmetric {
        return Err(Error::NotSymmetric);
    }
    // A safe range for the unscaled factorisation: products of two entries neither overflow
    // nor underflow to denormals. f64 eps = 2^-52, f32 eps = 2^-23.
    let wide = T::default_epsilon() < nalgebra::convert(1e-10);
    // 2^200 (f64) or 2^40 (f32), exact; a constant rather than `powf` on every update.
    let hi: T = nalgebra::convert(if wide {
        1.606_938_044_258_990_3e60
    } else {
        1_099_511_627_776.0
    });
    let lo = T::one() / hi;
    if max_abs >= lo && max_abs <= hi {
        work.copy_from(m);
    } else {
        work.zip_apply(m, |w, x| *w = x / max_abs);
    }
    cholesky_in_place(work, n)
}

/// In-place `L D L^T` factorisation of the lower triangle of the column-major `work`
/// (n x n): `m` is positive definite exactly when every pivot `d_j` is positive (`d_j` is the
/// square of Cholesky's `l_jj`). It is Cholesky without the square roots: one division a
/// column instead of a square root and a division, both on the critical path.
///
/// On return the strict lower triangle holds the unit lower factor `L`, the diagonal holds
/// `D`, and the strict upper triangle holds `L_jk d_k` at `(k, j)` (scratch).
fn cholesky_in_place<T: RealField + Copy, D: Dim>(
    work: &mut OMatrix<T, D, D>,
    n: usize,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D, D>,
{
    let a = work.as_mut_slice();
    let at = |a: &[T], i: usize| a.get(i).copied().unwrap_or(T::zero());
    for j in 0..n {
        let mut d = at(a, j + j * n);
        for k in 0..j {
            let l = at(a, j + k * n);
            let w = l * at(a, k + k * n);
            if let Some(x) = a.get_mut(k + j * n) {
                *x = w;
            }
            d -= l * w;
        }
        if d <= T::zero() || !d.is_finite() {
            return Err(Error::NotPositiveDefinite);
        }
        if let Some(x) = a.get_mut(j + j * n) {
            *x = d;
        }
        let inv = T::one() / d;
        for i in (j + 1)..n {
            let mut v = at(a, i + j * n);
            for k in 0..j {
                v -= at(a, i + k * n) * at(a, k + j * n);
            }
            if let Some(x) = a.get_mut(i + j * n) {
                *x = v * inv;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Matrix3};

    #[test]
    fn accepts_spd_and_rejects_the_rest() {
        let mut w = Matrix2::zeros();
        assert_eq!(check_spd(&Matrix2::new(2.0, 0.5, 0.5, 1.0), &mut w), Ok(()));
        assert_eq!(
            check_spd(&Matrix2::new(1.0, 2.0, 2.0, 1.0), &mut w),
            Err(Error::NotPositiveDefinite)
        );
        assert_eq!(
            check_spd(&Matrix2::new(1.0, 0.3, 0.0, 1.0), &mut w),
            Err(Error::NotSymmetric)
        );
        assert_eq!(
            check_spd(&Matrix2::<f64>::zeros(), &mut w),
            Err(Error::NotPositiveDefinite)
        );
        assert_eq!(
            check_spd(&Matrix2::new(-1.0, 0.0, 0.0, -1.0), &mut w),
            Err(Error::NotPositiveDefinite)
        );
        // Huge and denormal scales are fine.
        assert_eq!(
            check_spd(&Matrix2::new(1.7e308, 1e308, 1e308, 1.7e308), &mut w),
            Ok(())
        );
        assert_eq!(
            check_spd(&Matrix2::new(1e-310, 0.0, 0.0, 1e-310), &mut w),
            Ok(())
        );
        // Rounding-level asymmetry (as from a CRBA that fills both triangles) is accepted.
        assert_eq!(
            check_spd(&Matrix2::new(2.0, 0.5, 0.5 + 1e-15, 1.0), &mut w),
            Ok(())
        );
        let mut w32 = Matrix2::<f32>::zeros();
        assert_eq!(
            check_spd(&Matrix2::new(3e38_f32, 1e38, 1e38, 3e38), &mut w32),
            Ok(())
        );
    }

    #[test]
    fn factor_is_the_ldlt_factor() {
        let m = Matrix3::new(4.0, 2.0, 0.4, 2.0, 5.0, 1.0, 0.4, 1.0, 3.0);
        let mut w = Matrix3::zeros();
        check_spd(&m, &mut w).unwrap();
        let mut l = w.lower_triangle();
        l.fill_diagonal(1.0);
        let d = Matrix3::from_diagonal(&w.diagonal());
        assert!((l * d * l.transpose() - m).amax() < 1e-14);
        // The pivots are the squares of Cholesky's diagonal.
        let c = m.cholesky().unwrap().l();
        for j in 0..3 {
            let cjj: f64 = c[(j, j)];
            assert!((w[(j, j)] - cjj * cjj).abs() < 1e-14);
        }
    }

    #[test]
    fn pivots_decide_as_cholesky_does_on_random_matrices() {
        // Symmetric matrices A = B B^T + s I with s from -2 to 2 around the smallest
        // eigenvalue's sign change: the verdict agrees with nalgebra's Cholesky wherever
        // the smallest eigenvalue is not within 1e-9 of zero.
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut checked = 0;
        for _ in 0..2000 {
            let b = nalgebra::Matrix5::from_fn(|_, _| next());
            let shift = 2.0 * next();
            let a = b * b.transpose() * 0.5 + nalgebra::Matrix5::identity() * shift
                - nalgebra::Matrix5::identity();
            let a = (a + a.transpose()) * 0.5;
            let lambda_min = a.symmetric_eigenvalues().min();
            if lambda_min.abs() < 1e-9 {
                continue;
            }
            let mut w = nalgebra::Matrix5::zeros();
            let ours = check_spd(&a, &mut w).is_ok();
            assert_eq!(ours, lambda_min > 0.0, "{a}");
            assert_eq!(ours, a.cholesky().is_some());
            checked += 1;
        }
        assert!(checked > 1900);
    }
}
