//! Symmetric positive definiteness of `M` (Assumption 1), checked without allocation.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, RealField};

use crate::error::Error;

/// Checks that `m` is symmetric (entries differ by at most `sqrt(eps)` times its largest
/// entry) and positive definite (a Cholesky factorisation succeeds). `work` is scratch of the
/// same size and is overwritten. `m` must be finite (checked before).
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
    let max_abs = m.iter().fold(T::zero(), |a, &b| a.max(b.abs()));
    if max_abs <= T::zero() {
        return Err(Error::NotPositiveDefinite);
    }
    let tol = T::default_epsilon().sqrt() * max_abs;
    for j in 0..n {
        for i in (j + 1)..n {
            let a = m.get((i, j)).copied().unwrap_or(T::zero());
            let b = m.get((j, i)).copied().unwrap_or(T::zero());
            if (a - b).abs() > tol {
                return Err(Error::NotSymmetric);
            }
        }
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

/// In-place Cholesky on the lower triangle of the column-major `work` (n x n).
fn cholesky_in_place<T: RealField + Copy, D: Dim>(
    work: &mut OMatrix<T, D, D>,
    n: usize,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D, D>,
{
    let a = work.as_mut_slice();
    for j in 0..n {
        let mut d = a.get(j + j * n).copied().unwrap_or(T::zero());
        for k in 0..j {
            let l = a.get(j + k * n).copied().unwrap_or(T::zero());
            d -= l * l;
        }
        if d <= T::zero() || !d.is_finite() {
            return Err(Error::NotPositiveDefinite);
        }
        let ljj = d.sqrt();
        let inv = T::one() / ljj;
        if let Some(x) = a.get_mut(j + j * n) {
            *x = ljj;
        }
        for i in (j + 1)..n {
            let mut v = a.get(i + j * n).copied().unwrap_or(T::zero());
            for k in 0..j {
                let lik = a.get(i + k * n).copied().unwrap_or(T::zero());
                let ljk = a.get(j + k * n).copied().unwrap_or(T::zero());
                v -= lik * ljk;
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
    fn factor_is_the_cholesky_factor() {
        let m = Matrix3::new(4.0, 2.0, 0.4, 2.0, 5.0, 1.0, 0.4, 1.0, 3.0);
        let mut w = Matrix3::zeros();
        check_spd(&m, &mut w).unwrap();
        let l = w.lower_triangle();
        assert!((l * l.transpose() - m).amax() < 1e-14);
    }
}
