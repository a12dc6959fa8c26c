//! Validated controller gains (eqs. 7-9, 14-15).

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OVector, RealField};

use crate::error::{GainError, Param};

/// The gains of the saturated RISE controller. Validated once, at construction: a controller
/// can never hold a NaN, infinite, zero or negative gain.
///
/// `D` is the number of joints, `Const<N>` (`nalgebra::U2`, `U7`, ...) for fixed sizes or
/// `nalgebra::Dyn` (feature `alloc`).
///
/// Typical ranges below are for a direct-drive arm with torque limits of 1-100 N m.
#[derive(Debug, Clone, PartialEq)]
pub struct Gains<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    alpha1: T,
    alpha2: T,
    /// One alpha3 per joint (`A3 = diag(alpha3_i)` in (8); docs/lyapunov.md, "Per-joint
    /// conditions"): the scalar constructors broadcast one value.
    alpha3: OVector<T, D>,
    gamma1: OVector<T, D>,
    /// One gamma2 per joint (`G2 = diag(gamma2_i)` in (9); docs/reproduction.md, "A per-joint
    /// gamma2"): the scalar constructors broadcast one value.
    gamma2: OVector<T, D>,
    beta: T,
}

/// A scalar gain or design parameter: finite and `> 0`.
pub(crate) fn check_gain<T: RealField + Copy>(value: T, param: Param) -> Result<T, GainError> {
    if !value.is_finite() {
        Err(GainError::NonFinite { param })
    } else if value <= T::zero() {
        Err(GainError::OutOfRange { param })
    } else {
        Ok(value)
    }
}

/// A per-joint gain vector: `expected` entries (at least one), each finite and `> 0`.
pub(crate) fn check_gains<T: RealField + Copy, D: Dim>(
    v: &OVector<T, D>,
    expected: usize,
    param: Param,
) -> Result<(), GainError>
where
    DefaultAllocator: Allocator<D>,
{
    if v.len() != expected || expected == 0 {
        return Err(GainError::DimensionMismatch {
            param,
            expected: expected.max(1),
            got: v.len(),
        });
    }
    for &x in v.iter() {
        check_gain(x, param)?;
    }
    Ok(())
}

impl<T: RealField + Copy, D: Dim> Gains<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// Gains with one torque bound per joint: `|u_i| <= gamma1[i]`.
    ///
    /// - `alpha1` (1/s, typically 1-20): weight of `Tanh(e1)` in `e2` (7); the proof needs > 1/2.
    /// - `alpha2` (1/s, typically 0.1-10): weight of `Tanh(e2)` in `r` (8).
    /// - `alpha3` (1/s, typically 1-100): weight of `e2` in `r` (8); see condition (25).
    /// - `gamma1` (N m or N per joint): the torque bound of each joint (14).
    /// - `gamma2` (1/s, typically 1-100): damping of the filter state `ef` (9); see (25).
    /// - `beta` (dimensionless rate, typically 0.1-10): weight of `sgn(e2)` (15); see (26).
    ///
    /// # Errors
    /// [`GainError::NonFinite`] or [`GainError::OutOfRange`] (for a value `<= 0`) naming the
    /// first offending gain, in the order of the arguments; for `gamma1`, any entry. An empty
    /// `gamma1` (zero joints) is [`GainError::DimensionMismatch`].
    ///
    /// # Example
    /// ```
    /// use satrise_core::{Gains, nalgebra::Vector2};
    /// let g = Gains::new(2.0, 1.0, 20.0, Vector2::new(40.0, 10.0), 20.0, 1.0).unwrap();
    /// assert_eq!(g.gamma1()[1], 10.0);
    /// assert!(Gains::new(2.0, 1.0, 20.0, Vector2::new(40.0, -1.0), 20.0, 1.0).is_err());
    /// ```
    pub fn new(
        alpha1: T,
        alpha2: T,
        alpha3: T,
        gamma1: OVector<T, D>,
        gamma2: T,
        beta: T,
    ) -> Result<Self, GainError> {
        let alpha1 = check_gain(alpha1, Param::Alpha1)?;
        let alpha2 = check_gain(alpha2, Param::Alpha2)?;
        let alpha3 = check_gain(alpha3, Param::Alpha3)?;
        check_gains(&gamma1, gamma1.len(), Param::Gamma1)?;
        let gamma2 = check_gain(gamma2, Param::Gamma2)?;
        let beta = check_gain(beta, Param::Beta)?;
        let alpha3 =
            OVector::<T, D>::from_element_generic(gamma1.shape_generic().0, Const::<1>, alpha3);
        let gamma2 =
            OVector::<T, D>::from_element_generic(gamma1.shape_generic().0, Const::<1>, gamma2);
        Ok(Self {
            alpha1,
            alpha2,
            alpha3,
            gamma1,
            gamma2,
            beta,
        })
    }

    /// The same gains with one torque bound for every joint, for a runtime dimension `dim`.
    ///
    /// # Errors
    /// As [`Gains::new`].
    pub fn uniform_generic(
        dim: D,
        alpha1: T,
        alpha2: T,
        alpha3: T,
        gamma1: T,
        gamma2: T,
        beta: T,
    ) -> Result<Self, GainError> {
        let g = OVector::<T, D>::from_element_generic(dim, Const::<1>, gamma1);
        Self::new(alpha1, alpha2, alpha3, g, gamma2, beta)
    }

    /// alpha1 (7).
    pub fn alpha1(&self) -> T {
        self.alpha1
    }
    /// alpha2 (8).
    pub fn alpha2(&self) -> T {
        self.alpha2
    }
    /// alpha3 (8), one per joint (all equal when built from one number).
    pub fn alpha3(&self) -> &OVector<T, D> {
        &self.alpha3
    }
    /// Smallest entry of alpha3.
    pub fn alpha3_min(&self) -> T {
        self.alpha3
            .iter()
            .copied()
            .fold(T::max_value().unwrap_or(T::one()), T::min)
    }
    /// Largest entry of alpha3.
    pub fn alpha3_max(&self) -> T {
        self.alpha3.iter().copied().fold(T::zero(), T::max)
    }

    /// The same gains with one alpha3 per joint, `A3 = diag(alpha3_i)` in (8) and (15).
    ///
    /// # Errors
    /// [`GainError::DimensionMismatch`] naming alpha3 when `alpha3` does not have one entry per
    /// joint; [`GainError::NonFinite`] or [`GainError::OutOfRange`] naming alpha3 for an entry
    /// that is not finite and `> 0`.
    ///
    /// # Example
    /// ```
    /// use satrise_core::{Gains, nalgebra::{DVector, Vector2}};
    /// let g = Gains::new(2.0, 1.0, 20.0, Vector2::new(40.0, 10.0), 20.0, 1.0).unwrap();
    /// let g = g.with_alpha3(Vector2::new(20.0, 3.0)).unwrap();
    /// assert_eq!(g.alpha3()[1], 3.0);
    /// let d = Gains::new(2.0, 1.0, 20.0, DVector::from_vec(vec![40.0, 10.0]), 20.0, 1.0).unwrap();
    /// assert!(d.with_alpha3(DVector::from_vec(vec![1.0])).is_err());
    /// ```
    pub fn with_alpha3(self, alpha3: OVector<T, D>) -> Result<Self, GainError> {
        check_gains(&alpha3, self.gamma1.len(), Param::Alpha3)?;
        Ok(Self { alpha3, ..self })
    }
    /// gamma1, the per-joint torque bound (14).
    pub fn gamma1(&self) -> &OVector<T, D> {
        &self.gamma1
    }
    /// gamma2 (9), one per joint (all equal when built from one number).
    pub fn gamma2(&self) -> &OVector<T, D> {
        &self.gamma2
    }
    /// Smallest entry of gamma2 (the joint that binds `gamma2_i > 1/zeta^2` (25)).
    pub fn gamma2_min(&self) -> T {
        self.gamma2
            .iter()
            .copied()
            .fold(T::max_value().unwrap_or(T::one()), T::min)
    }
    /// Largest entry of gamma2.
    pub fn gamma2_max(&self) -> T {
        self.gamma2.iter().copied().fold(T::zero(), T::max)
    }

    /// The same gains with one gamma2 per joint, `G2 = diag(gamma2_i)` in (9), and `M G2 e2`
    /// in the law's `h` (docs/reproduction.md, "A per-joint gamma2").
    ///
    /// # Errors
    /// [`GainError::DimensionMismatch`] naming gamma2 when `gamma2` does not have one entry per
    /// joint; [`GainError::NonFinite`] or [`GainError::OutOfRange`] naming gamma2 for an entry
    /// that is not finite and `> 0`.
    ///
    /// # Example
    /// ```
    /// use satrise_core::{Gains, nalgebra::{DVector, Vector2}};
    /// let g = Gains::new(2.0, 1.0, 20.0, Vector2::new(40.0, 10.0), 20.0, 1.0).unwrap();
    /// let g = g.with_gamma2(Vector2::new(20.0, 15.0)).unwrap();
    /// assert_eq!(g.gamma2()[1], 15.0);
    /// assert_eq!(g.gamma2_min(), 15.0);
    /// let d = Gains::new(2.0, 1.0, 20.0, DVector::from_vec(vec![40.0, 10.0]), 20.0, 1.0).unwrap();
    /// assert!(d.with_gamma2(DVector::from_vec(vec![1.0])).is_err());
    /// ```
    pub fn with_gamma2(self, gamma2: OVector<T, D>) -> Result<Self, GainError> {
        check_gains(&gamma2, self.gamma1.len(), Param::Gamma2)?;
        Ok(Self { gamma2, ..self })
    }
    /// beta (15).
    pub fn beta(&self) -> T {
        self.beta
    }
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.gamma1.len()
    }
    /// Smallest entry of gamma1.
    pub fn gamma1_min(&self) -> T {
        self.gamma1
            .iter()
            .copied()
            .fold(T::max_value().unwrap_or(T::one()), T::min)
    }
    /// Largest entry of gamma1.
    pub fn gamma1_max(&self) -> T {
        self.gamma1.iter().copied().fold(T::zero(), T::max)
    }
    /// Whether every joint has the same gamma1 (the case the paper's proof covers).
    pub fn is_uniform(&self) -> bool {
        self.gamma1_min() == self.gamma1_max()
    }
}

impl<T: RealField + Copy, const N: usize> Gains<T, Const<N>> {
    /// Gains with one torque bound `gamma1` for all `N` joints, as in the paper.
    ///
    /// # Errors
    /// As [`Gains::new`] (also `N = 0`).
    ///
    /// # Example
    /// ```
    /// use satrise_core::{Gains, nalgebra::U2};
    /// let g = Gains::<f64, U2>::uniform(2.0, 1.0, 20.0, 30.0, 20.0, 1.0).unwrap();
    /// assert!(g.is_uniform());
    /// ```
    pub fn uniform(
        alpha1: T,
        alpha2: T,
        alpha3: T,
        gamma1: T,
        gamma2: T,
        beta: T,
    ) -> Result<Self, GainError> {
        Self::uniform_generic(Const::<N>, alpha1, alpha2, alpha3, gamma1, gamma2, beta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{U2, Vector2};

    #[test]
    fn rejects_each_bad_gain_by_name() {
        let ok = Gains::<f64, U2>::uniform(1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
        assert!(ok.is_ok());
        let cases: [(Param, [f64; 6]); 6] = [
            (Param::Alpha1, [0.0, 1.0, 1.0, 1.0, 1.0, 1.0]),
            (Param::Alpha2, [1.0, -1.0, 1.0, 1.0, 1.0, 1.0]),
            (Param::Alpha3, [1.0, 1.0, -0.0, 1.0, 1.0, 1.0]),
            (Param::Gamma1, [1.0, 1.0, 1.0, -5.0, 1.0, 1.0]),
            (Param::Gamma2, [1.0, 1.0, 1.0, 1.0, 0.0, 1.0]),
            (Param::Beta, [1.0, 1.0, 1.0, 1.0, 1.0, -2.0]),
        ];
        for (param, [a1, a2, a3, g1, g2, b]) in cases {
            let e = Gains::<f64, U2>::uniform(a1, a2, a3, g1, g2, b).unwrap_err();
            assert_eq!(e, GainError::OutOfRange { param });
        }
        let e = Gains::<f64, U2>::uniform(f64::NAN, 1.0, 1.0, 1.0, 1.0, 1.0).unwrap_err();
        assert_eq!(
            e,
            GainError::NonFinite {
                param: Param::Alpha1
            }
        );
        let e = Gains::new(1.0, 1.0, 1.0, Vector2::new(1.0, f64::INFINITY), 1.0, 1.0).unwrap_err();
        assert_eq!(
            e,
            GainError::NonFinite {
                param: Param::Gamma1
            }
        );
    }

    #[test]
    fn per_joint_limits_and_extremes() {
        let g = Gains::new(1.0_f32, 1.0, 1.0, Vector2::new(3.0, 7.0), 1.0, 1.0).unwrap();
        assert_eq!(g.gamma1_min(), 3.0);
        assert_eq!(g.gamma1_max(), 7.0);
        assert!(!g.is_uniform());
        assert_eq!(g.dof(), 2);
    }
}
