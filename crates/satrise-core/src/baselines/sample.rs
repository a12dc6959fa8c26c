//! The input shared by the baseline controllers, and the checks and helpers they share
//! (the size, finiteness and gain checks themselves live in [`crate::law`] and
//! [`crate::gains`], shared with [`SatRise`](crate::SatRise)).

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, RealField};

use crate::error::{Error, Input};
use crate::law::check_vector;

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

/// The tracking errors `e1 = qd - q` and `e1' = qd' - q'`.
pub(crate) fn tracking_errors<T: RealField + Copy, D: Dim>(
    sample: &BaselineSample<'_, T, D>,
    e1: &mut OVector<T, D>,
    e1_dot: &mut OVector<T, D>,
) where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    e1.zip_zip_apply(sample.qd, sample.q, |e, qd, q| *e = qd - q);
    e1_dot.zip_zip_apply(sample.qd_dot, sample.q_dot, |e, qd, q| *e = qd - q);
}
