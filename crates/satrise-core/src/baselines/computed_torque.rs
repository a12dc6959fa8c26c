//! Computed torque with the controller's model and a clamped output:
//!
//! ```text
//! u = clamp( M(q) (qd'' + Kd e1' + Kp e1) + n(q, q') ),   n = Vm(q, q') q' + G(q) + F(q')
//! ```
//!
//! with `e1 = qd - q` and `M`, `n` supplied by the caller from its model. With an exact model
//! and no clamp the closed loop is `e1'' + Kd e1' + Kp e1 = 0` per joint (`Kp`, `Kd` in
//! 1/s^2 and 1/s); model errors and disturbances enter through `M^-1`. `M` is used as given
//! (only multiplied, never inverted), so it is checked for size and finiteness only. The law
//! is static; `dt` is validated (finite, `> 0`) so that every controller shares one interface.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OVector, RealField};

use super::pd::PdGains;
use super::sample::{BaselineSample, check_tracking, clamp_into, tracking_errors};
use crate::controller::Mode;
use crate::error::{Error, GainError, Input, Param, Signal};
use crate::gains::check_gains;
use crate::law::{all_finite, check_dt, check_matrix, check_vector};
use crate::lifecycle::Latch;

/// Every signal of one computed-torque update, for logging. The terms add up as
/// `u_commanded = inertial + bias`, and `u = clamp(u_commanded)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ComputedTorqueSignals<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Tracking error `e1 = qd - q`.
    pub e1: OVector<T, D>,
    /// Its derivative `e1' = qd' - q'`.
    pub e1_dot: OVector<T, D>,
    /// The commanded acceleration `qd'' + Kd e1' + Kp e1`.
    pub acceleration: OVector<T, D>,
    /// `M(q)` times the commanded acceleration.
    pub inertial: OVector<T, D>,
    /// The model's bias torque `n(q, q')`, as supplied.
    pub bias: OVector<T, D>,
    /// The commanded torque, before the clamp.
    pub u_commanded: OVector<T, D>,
    /// The applied torque, `u_commanded` clamped to `[-limit, limit]`.
    pub u: OVector<T, D>,
}

impl<T: RealField + Copy, D: Dim> ComputedTorqueSignals<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// Zeroed buffers for `dim` joints.
    pub fn zeros_generic(dim: D) -> Self {
        let z = || OVector::<T, D>::zeros_generic(dim, Const::<1>);
        Self {
            e1: z(),
            e1_dot: z(),
            acceleration: z(),
            inertial: z(),
            bias: z(),
            u_commanded: z(),
            u: z(),
        }
    }
}

/// Computed torque with a clamped output (see the [module docs](self)). Reads q, q', qd,
/// qd', qd'', `m` and `bias` of the sample.
///
/// State machine like [`SatRise`](crate::SatRise): [`Mode::Idle`] until the first successful
/// update, [`Mode::Running`] after, [`Mode::Faulted`] with zero torque after a refused update
/// until [`ComputedTorque::reset`].
#[derive(Debug, Clone)]
pub struct ComputedTorque<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    gains: PdGains<T, D>,
    limit: OVector<T, D>,
    signals: ComputedTorqueSignals<T, D>,
    latch: Latch<T, D>,
}

impl<T: RealField + Copy, D: Dim> ComputedTorque<T, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// A computed-torque controller in [`Mode::Idle`] with outer-loop gains `gains`
    /// (`Kp` in 1/s^2, `Kd` in 1/s) and the per-joint output `limit`.
    ///
    /// # Errors
    /// [`GainError::DimensionMismatch`], [`GainError::NonFinite`] or
    /// [`GainError::OutOfRange`] with [`Param::Limit`] unless `limit` has one finite,
    /// positive entry per joint of `gains`.
    ///
    /// # Example
    /// ```
    /// use satrise_core::{BaselineSample, ComputedTorque, PdGains};
    /// use satrise_core::nalgebra::{Matrix2, Vector2};
    /// let gains = PdGains::new(Vector2::new(100.0, 100.0), Vector2::new(20.0, 20.0)).unwrap();
    /// let mut ctrl = ComputedTorque::new(gains, Vector2::new(30.0, 8.0)).unwrap();
    /// let (q, z) = (Vector2::new(-0.1, 0.0), Vector2::zeros());
    /// let m = Matrix2::new(2.0, 0.5, 0.5, 1.0);
    /// let n = Vector2::new(0.0, 1.0);
    /// let sample = BaselineSample {
    ///     q: &q, q_dot: &z, qd: &z, qd_dot: &z, qd_ddot: &z,
    ///     m: &m, bias: &n, gravity: &z, feedforward: &z,
    /// };
    /// let out = ctrl.update(&sample, 1e-3).unwrap();
    /// // acceleration (10, 0): u = M (10, 0) + n = (20, 6).
    /// assert!((out.u - Vector2::new(20.0, 6.0)).amax() < 1e-12);
    /// ```
    pub fn new(gains: PdGains<T, D>, limit: OVector<T, D>) -> Result<Self, GainError> {
        check_gains(&limit, gains.dof(), Param::Limit)?;
        let dim = limit.shape_generic().0;
        Ok(Self {
            gains,
            limit,
            signals: ComputedTorqueSignals::zeros_generic(dim),
            latch: Latch::new(dim),
        })
    }

    /// One update of the static law.
    ///
    /// Checks, in order: sizes and finiteness of q, q', qd, qd', qd'', M, n; `dt` finite and
    /// positive. Other fields of the sample are not read.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`], [`Error::NonFinite`], [`Error::NonPositiveTimeStep`],
    /// or [`Error::Overflow`] ([`Signal::Torque`]) for finite inputs out of range. The
    /// controller then latches [`Mode::Faulted`] and [`ComputedTorque::torque`] is zero until
    /// [`ComputedTorque::reset`]; while faulted, every update returns [`Error::Faulted`].
    pub fn update(
        &mut self,
        sample: &BaselineSample<'_, T, D>,
        dt: T,
    ) -> Result<&ComputedTorqueSignals<T, D>, Error> {
        self.latch.guard()?;
        let stepped = self.step(sample, dt);
        self.latch.latch(stepped)?;
        self.latch.running();
        Ok(&self.signals)
    }

    fn step(&mut self, sample: &BaselineSample<'_, T, D>, dt: T) -> Result<(), Error> {
        let n = self.dof();
        check_tracking(sample, n)?;
        check_vector(sample.qd_ddot, n, Input::QdDDot)?;
        check_matrix(sample.m, n, Input::M)?;
        check_vector(sample.bias, n, Input::Bias)?;
        check_dt(dt)?;
        let out = &mut self.signals;
        tracking_errors(sample, &mut out.e1, &mut out.e1_dot);
        for ((((a, &qdd), &e), &ed), (&kp, &kd)) in out
            .acceleration
            .iter_mut()
            .zip(sample.qd_ddot.iter())
            .zip(out.e1.iter())
            .zip(out.e1_dot.iter())
            .zip(self.gains.kp().iter().zip(self.gains.kd().iter()))
        {
            *a = qdd + kd * ed + kp * e;
        }
        out.inertial
            .gemv(T::one(), sample.m, &out.acceleration, T::zero());
        out.bias.copy_from(sample.bias);
        out.u_commanded
            .zip_zip_apply(&out.inertial, &out.bias, |u, i, b| *u = i + b);
        if !all_finite(&out.u_commanded) {
            return Err(Error::Overflow {
                signal: Signal::Torque,
            });
        }
        clamp_into(&mut out.u, &out.u_commanded, &self.limit);
        Ok(())
    }

    /// Back to [`Mode::Idle`], clearing any fault.
    pub fn reset(&mut self) {
        self.signals.u.fill(T::zero());
        self.signals.u_commanded.fill(T::zero());
        self.latch.reset();
    }

    /// The torque to apply now: the last update's applied (clamped) `u` while running, zero
    /// when idle or faulted (the safe output).
    pub fn torque(&self) -> &OVector<T, D> {
        self.latch.torque(&self.signals.u)
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.latch.mode()
    }

    /// The error that faulted the controller, if faulted.
    pub fn fault(&self) -> Option<Error> {
        self.latch.fault()
    }

    /// The signals of the last successful update (unspecified after an error).
    pub fn signals(&self) -> &ComputedTorqueSignals<T, D> {
        &self.signals
    }

    /// The outer-loop gains `Kp`, `Kd`.
    pub fn gains(&self) -> &PdGains<T, D> {
        &self.gains
    }

    /// The per-joint output limit.
    pub fn limit(&self) -> &OVector<T, D> {
        &self.limit
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.gains.dof()
    }
}
