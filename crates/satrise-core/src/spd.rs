//! Symmetric positive definiteness of `M` (Assumption 1), checked without allocation.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, RealField};

use crate::error::Error;

/// Checks that `m` is symmetric (entries differ by at most `sqrt(eps)` times its largest
/// entry) and positive definite (a Cholesky factorisation of `m / max|m_ij|` succeeds).
/// Scaling first keeps the test free of overflow for any finite `m`. `work` is scratch of the
/// same size and is overwritten. `m` must be finite (checked before).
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
    let scale = m.iter().fold(T::zero(), |a, &b| a.max(b.abs()));
    if scale <= T::zero() {
        return Err(Error::NotPositiveDefinite);
    }
    let tol = T::default_epsilon().sqrt();
    work.zip_apply(m, |w, x| *w = x / scale);
    let at = |w: &OMatrix<T, D, D>, i: usize, j: usize| w.get((i, j)).copied().unwrap_or(T::zero());
    for j in 0..n {
        for i in (j + 1)..n {
            if (at(work, i, j) - at(work, j, i)).abs() > tol {
                return Err(Error::NotSymmetric);
            }
        }
    }
    // In-place Cholesky on the lower triangle: work = L L^T.
    for j in 0..n {
        let mut d = at(work, j, j);
        for k in 0..j {
            let l = at(work, j, k);
            d -= l * l;
        }
        if d <= T::zero() || !d.is_finite() {
            return Err(Error::NotPositiveDefinite);
        }
        let ljj = d.sqrt();
        if let Some(x) = work.get_mut((j, j)) {
            *x = ljj;
        }
        for i in (j + 1)..n {
            let mut v = at(work, i, j);
            for k in 0..j {
                v -= at(work, i, k) * at(work, j, k);
            }
            if let Some(x) = work.get_mut((i, j)) {
                *x = v / ljj;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix2;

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
    }
}
