//! The input shared by the baseline controllers, and the checks and helpers they share.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, RealField};

use crate::error::{Error, GainError, Input, Param};

/// One sample of measurements, references and model terms for the baseline controllers.
///
/// Every baseline reads `q`, `q'`, `qd` and `qd'`; each reads only the model terms its law
/// uses, and checks (size and finiteness) only the fields it reads. A field a controller
/// does not read may hold anything of the right type, e.g. a shared zero vector:
///
/// | field         | [`Rise`] | [`PdFeedforward`] | [`SaturatedPd`] | [`ComputedTorque`] |
/// |---------------|:--------:|:-----------------:|:---------------:|:------------------:|
/// | `qd_ddot`     |          |                   |                 | yes                |
/// | `m`           |          |                   |                 | yes                |
/// | `bias`        |          |                   |                 | yes                |
/// | `gravity`     |          |                   | yes             |                    |
/// | `feedforward` |          | yes               |                 |                    |
///
/// All vectors have `n` entries and `m` is `n x n`, in consistent units (rad or m, rad/s or
/// m/s, N m or N).
///
/// [`Rise`]: super::Rise
/// [`PdFeedforward`]: super::PdFeedforward
/// [`SaturatedPd`]: super::SaturatedPd
/// [`ComputedTorque`]: super::ComputedTorque
#[derive(Debug, Clone, Copy)]
pub struct BaselineSample<'a, T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Measured positions `q`.
    pub q: &'a OVector<T, D>,
    /// Measured velocities `q'`.
    pub q_dot: &'a OVector<T, D>,
    /// Desired positions `qd`.
    pub qd: &'a OVector<T, D>,
    /// Desired velocities `qd'`.
    pub qd_dot: &'a OVector<T, D>,
    /// Desired accelerations `qd''` (computed torque).
    pub qd_ddot: &'a OVector<T, D>,
    /// The model's inertia matrix `M(q)` at the measured `q` (computed torque).
    pub m: &'a OMatrix<T, D, D>,
    /// The model's bias torque `n(q, q') = Vm(q, q') q' + G(q) + F(q')` at the measured state
    /// (computed torque).
    pub bias: &'a OVector<T, D>,
    /// The model's gravity torque `G(q)` at the measured `q` (saturated PD).
    pub gravity: &'a OVector<T, D>,
    /// The feedforward torque, typically the model's inverse dynamics along the desired
    /// trajectory `M(qd) qd'' + Vm(qd, qd') qd' + G(qd) + F(qd')` (PD plus feedforward).
    pub feedforward: &'a OVector<T, D>,
}

/// Size and finiteness of one vector input.
pub(crate) fn check_vector<T: RealField + Copy, D: Dim>(
    v: &OVector<T, D>,
    n: usize,
    input: Input,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D>,
{
    if v.nrows() != n {
        return Err(Error::DimensionMismatch {
            input,
            expected: n,
            got: v.nrows(),
        });
    }
    if all_finite(v) {
        Ok(())
    } else {
        Err(Error::NonFinite { input })
    }
}

/// Size and finiteness of one square matrix input.
pub(crate) fn check_matrix<T: RealField + Copy, D: Dim>(
    m: &OMatrix<T, D, D>,
    n: usize,
    input: Input,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D, D>,
{
    if m.nrows() != n || m.ncols() != n {
        let got = if m.nrows() == n { m.ncols() } else { m.nrows() };
        return Err(Error::DimensionMismatch {
            input,
            expected: n,
            got,
        });
    }
    if m.iter().all(|x: &T| x.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite { input })
    }
}

/// The inputs every baseline reads, in the order q, q', qd, qd'.
pub(crate) fn check_tracking<T: RealField + Copy, D: Dim>(
    sample: &BaselineSample<'_, T, D>,
    n: usize,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    check_vector(sample.q, n, Input::Q)?;
    check_vector(sample.q_dot, n, Input::QDot)?;
    check_vector(sample.qd, n, Input::Qd)?;
    check_vector(sample.qd_dot, n, Input::QdDot)
}

/// `dt` finite and positive.
pub(crate) fn check_dt<T: RealField + Copy>(dt: T) -> Result<(), Error> {
    if !dt.is_finite() {
        Err(Error::NonFinite { input: Input::Dt })
    } else if dt <= T::zero() {
        Err(Error::NonPositiveTimeStep)
    } else {
        Ok(())
    }
}

/// Whether every entry is finite.
pub(crate) fn all_finite<T: RealField + Copy, D: Dim>(v: &OVector<T, D>) -> bool
where
    DefaultAllocator: Allocator<D>,
{
    v.iter().all(|x: &T| x.is_finite())
}

/// A scalar gain: finite and `> 0`.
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

/// `u = clamp(u_commanded, -limit, limit)` entry by entry. Total for finite inputs;
/// `|u_i| <= limit_i` holds exactly.
pub(crate) fn clamp_into<T: RealField + Copy, D: Dim>(
    u: &mut OVector<T, D>,
    commanded: &OVector<T, D>,
    limit: &OVector<T, D>,
) where
    DefaultAllocator: Allocator<D>,
{
    u.zip_zip_apply(commanded, limit, |u, c, l| *u = clamp_abs(c, l));
}

/// `x` limited to `[-l, l]` (`l > 0`).
pub(crate) fn clamp_abs<T: RealField + Copy>(x: T, l: T) -> T {
    if x > l {
        l
    } else if x < -l {
        -l
    } else {
        x
    }
}
