//! Two PD baselines with a clamped output:
//!
//! - [`PdFeedforward`], PD plus the caller's feedforward (typically the model's inverse
//!   dynamics along the desired trajectory):
//!
//!   ```text
//!   u = clamp(Kp e1 + Kd e1' + ff)
//!   ```
//!
//! - [`SaturatedPd`], a saturated PD plus the model's gravity, in the bounded form of
//!   Zavala-Rio and Santibanez (IEEE TAC 52(2), 2007; with `tanh` as the saturation
//!   function), written here for tracking with `e1 = qd - q`:
//!
//!   ```text
//!   u_i = clamp_i( s_p,i tanh(kp_i e1_i / s_p,i) + s_d,i tanh(kd_i e1'_i / s_d,i) + G_i(q) )
//!   ```
//!
//!   Each PD term is bounded by its level (`|.| < s_p,i`, `< s_d,i`) with slope `kp_i`,
//!   `kd_i` at zero error, so `|u_cmd_i| < s_p,i + s_d,i + |G_i(q)|`; choosing
//!   `s_p,i + s_d,i + max |G_i| <= limit_i` keeps the clamp inactive, which is the setting of
//!   the global regulation result (constant `qd`). For a moving `qd` it tracks only
//!   approximately (it has no feedforward of the desired motion).
//!
//! `clamp_i(x) = min(max(x, -limit_i), limit_i)`, so `|u_i| <= limit_i` holds exactly.
//! Both laws are static; `dt` is validated (finite, `> 0`) so that every controller shares
//! one interface and a broken clock is caught.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OVector, RealField};

use super::sample::{BaselineSample, check_tracking, clamp_into, tracking_errors};
use crate::controller::Mode;
use crate::error::{Error, GainError, Input, Param, Signal};
use crate::gains::check_gains;
use crate::law::{all_finite, check_dt, check_vector};
use crate::lifecycle::Latch;
use crate::math::tanh;

/// Per-joint proportional and derivative gains `Kp`, `Kd` (each finite and `> 0`), shared by
/// the PD and computed-torque baselines.
#[derive(Debug, Clone, PartialEq)]
pub struct PdGains<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    kp: OVector<T, D>,
    kd: OVector<T, D>,
}

impl<T: RealField + Copy, D: Dim> PdGains<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// Gains from per-joint `kp` and `kd` (for the PD baselines in N m/rad and N m s/rad; for
    /// computed torque in 1/s^2 and 1/s, as they act on acceleration).
    ///
    /// # Errors
    /// [`GainError::DimensionMismatch`] with [`Param::Kp`] for zero joints or with
    /// [`Param::Kd`] when `kd` has a different length; [`GainError::NonFinite`] or
    /// [`GainError::OutOfRange`] naming the first offending vector, `kp` then `kd`.
    ///
    /// # Example
    /// ```
    /// use satrise_core::{GainError, Param, PdGains, nalgebra::Vector2};
    /// let g = PdGains::new(Vector2::new(400.0, 100.0), Vector2::new(40.0, 10.0)).unwrap();
    /// assert_eq!(g.kd()[1], 10.0);
    /// let e = PdGains::new(Vector2::new(400.0, 100.0), Vector2::new(40.0, -1.0));
    /// assert_eq!(e.unwrap_err(), GainError::OutOfRange { param: Param::Kd });
    /// ```
    pub fn new(kp: OVector<T, D>, kd: OVector<T, D>) -> Result<Self, GainError> {
        let n = kp.len();
        check_gains(&kp, n, Param::Kp)?;
        check_gains(&kd, n, Param::Kd)?;
        Ok(Self { kp, kd })
    }

    /// The same `kp` and `kd` for every one of `dim` joints.
    ///
    /// # Errors
    /// As [`PdGains::new`].
    pub fn uniform_generic(dim: D, kp: T, kd: T) -> Result<Self, GainError> {
        Self::new(
            OVector::from_element_generic(dim, Const::<1>, kp),
            OVector::from_element_generic(dim, Const::<1>, kd),
        )
    }

    /// The proportional gains `Kp`.
    pub fn kp(&self) -> &OVector<T, D> {
        &self.kp
    }
    /// The derivative gains `Kd`.
    pub fn kd(&self) -> &OVector<T, D> {
        &self.kd
    }
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.kp.len()
    }
}

/// Every signal of one PD update, for logging. The terms add up as
/// `u_commanded = proportional + derivative + model`, and `u = clamp(u_commanded)`.
#[derive(Debug, Clone, PartialEq)]
pub struct PdSignals<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Tracking error `e1 = qd - q`.
    pub e1: OVector<T, D>,
    /// Its derivative `e1' = qd' - q'`.
    pub e1_dot: OVector<T, D>,
    /// The proportional term: `Kp e1` ([`PdFeedforward`]) or `s_p tanh(Kp e1 / s_p)`
    /// ([`SaturatedPd`]).
    pub proportional: OVector<T, D>,
    /// The derivative term: `Kd e1'` ([`PdFeedforward`]) or `s_d tanh(Kd e1' / s_d)`
    /// ([`SaturatedPd`]).
    pub derivative: OVector<T, D>,
    /// The model term: the feedforward `ff` ([`PdFeedforward`]) or the gravity `G(q)`
    /// ([`SaturatedPd`]).
    pub model: OVector<T, D>,
    /// The commanded torque, before the clamp.
    pub u_commanded: OVector<T, D>,
    /// The applied torque, `u_commanded` clamped to `[-limit, limit]`.
    pub u: OVector<T, D>,
}

impl<T: RealField + Copy, D: Dim> PdSignals<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// Zeroed buffers for `dim` joints.
    pub fn zeros_generic(dim: D) -> Self {
        let z = || OVector::<T, D>::zeros_generic(dim, Const::<1>);
        Self {
            e1: z(),
            e1_dot: z(),
            proportional: z(),
            derivative: z(),
            model: z(),
            u_commanded: z(),
            u: z(),
        }
    }

    fn finish(&mut self, limit: &OVector<T, D>) -> Result<(), Error> {
        for (((u, &p), &d), &m) in self
            .u_commanded
            .iter_mut()
            .zip(self.proportional.iter())
            .zip(self.derivative.iter())
            .zip(self.model.iter())
        {
            *u = p + d + m;
        }
        if !all_finite(&self.u_commanded) {
            return Err(Error::Overflow {
                signal: Signal::Torque,
            });
        }
        clamp_into(&mut self.u, &self.u_commanded, limit);
        Ok(())
    }
}

/// PD plus feedforward with a clamped output, `u = clamp(Kp e1 + Kd e1' + ff)` (see the
/// [module docs](self)). Reads q, q', qd, qd' and `feedforward` of the sample.
///
/// State machine like [`SatRise`](crate::SatRise): [`Mode::Idle`] until the first successful
/// update, [`Mode::Running`] after, [`Mode::Faulted`] with zero torque after a refused update
/// until [`PdFeedforward::reset`].
#[derive(Debug, Clone)]
pub struct PdFeedforward<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    gains: PdGains<T, D>,
    limit: OVector<T, D>,
    signals: PdSignals<T, D>,
    latch: Latch<T, D>,
}

impl<T: RealField + Copy, D: Dim> PdFeedforward<T, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// A PD-plus-feedforward controller in [`Mode::Idle`] with the per-joint output `limit`.
    ///
    /// # Errors
    /// [`GainError::DimensionMismatch`], [`GainError::NonFinite`] or
    /// [`GainError::OutOfRange`] with [`Param::Limit`] unless `limit` has one finite,
    /// positive entry per joint of `gains`.
    ///
    /// # Example
    /// ```
    /// use satrise_core::{BaselineSample, PdFeedforward, PdGains};
    /// use satrise_core::nalgebra::{Matrix2, Vector2};
    /// let gains = PdGains::new(Vector2::new(400.0, 100.0), Vector2::new(40.0, 10.0)).unwrap();
    /// let mut ctrl = PdFeedforward::new(gains, Vector2::new(30.0, 8.0)).unwrap();
    /// let (q, z) = (Vector2::new(0.01, -0.5), Vector2::zeros());
    /// let ff = Vector2::new(1.0, 0.5);
    /// let m = Matrix2::zeros(); // not read by this controller
    /// let sample = BaselineSample {
    ///     q: &q, q_dot: &z, qd: &z, qd_dot: &z, qd_ddot: &z,
    ///     m: &m, bias: &z, gravity: &z, feedforward: &ff,
    /// };
    /// let out = ctrl.update(&sample, 1e-3).unwrap();
    /// assert_eq!(out.u_commanded, Vector2::new(-3.0, 50.5));
    /// assert_eq!(out.u, Vector2::new(-3.0, 8.0)); // joint 2 clamped
    /// ```
    pub fn new(gains: PdGains<T, D>, limit: OVector<T, D>) -> Result<Self, GainError> {
        check_gains(&limit, gains.dof(), Param::Limit)?;
        let dim = limit.shape_generic().0;
        Ok(Self {
            gains,
            limit,
            signals: PdSignals::zeros_generic(dim),
            latch: Latch::new(dim),
        })
    }

    /// One update of the static law.
    ///
    /// Checks, in order: sizes and finiteness of q, q', qd, qd', feedforward; `dt` finite and
    /// positive. Other fields of the sample are not read.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`], [`Error::NonFinite`], [`Error::NonPositiveTimeStep`],
    /// or [`Error::Overflow`] ([`Signal::Torque`]) for finite inputs out of range. The
    /// controller then latches [`Mode::Faulted`] and [`PdFeedforward::torque`] is zero until
    /// [`PdFeedforward::reset`]; while faulted, every update returns [`Error::Faulted`].
    pub fn update(
        &mut self,
        sample: &BaselineSample<'_, T, D>,
        dt: T,
    ) -> Result<&PdSignals<T, D>, Error> {
        self.latch.guard()?;
        let stepped = self.step(sample, dt);
        self.latch.latch(stepped)?;
        self.latch.running();
        Ok(&self.signals)
    }

    fn step(&mut self, sample: &BaselineSample<'_, T, D>, dt: T) -> Result<(), Error> {
        let n = self.dof();
        check_tracking(sample, n)?;
        check_vector(sample.feedforward, n, Input::Feedforward)?;
        check_dt(dt)?;
        let out = &mut self.signals;
        tracking_errors(sample, &mut out.e1, &mut out.e1_dot);
        out.proportional
            .zip_zip_apply(self.gains.kp(), &out.e1, |p, k, e| *p = k * e);
        out.derivative
            .zip_zip_apply(self.gains.kd(), &out.e1_dot, |p, k, e| *p = k * e);
        out.model.copy_from(sample.feedforward);
        out.finish(&self.limit)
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
    pub fn signals(&self) -> &PdSignals<T, D> {
        &self.signals
    }

    /// The gains.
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

/// Saturated PD plus gravity with a clamped output,
/// `u_i = clamp_i(s_p,i tanh(kp_i e1_i / s_p,i) + s_d,i tanh(kd_i e1'_i / s_d,i) + G_i(q))`
/// (see the [module docs](self)). Reads q, q', qd, qd' and `gravity` of the sample.
///
/// State machine like [`SatRise`](crate::SatRise): [`Mode::Idle`] until the first successful
/// update, [`Mode::Running`] after, [`Mode::Faulted`] with zero torque after a refused update
/// until [`SaturatedPd::reset`].
#[derive(Debug, Clone)]
pub struct SaturatedPd<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    gains: PdGains<T, D>,
    s_p: OVector<T, D>,
    s_d: OVector<T, D>,
    limit: OVector<T, D>,
    signals: PdSignals<T, D>,
    latch: Latch<T, D>,
}

impl<T: RealField + Copy, D: Dim> SaturatedPd<T, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// A saturated PD-plus-gravity controller in [`Mode::Idle`]: slopes `gains`, saturation
    /// levels `s_p` and `s_d` (N m per joint) and the per-joint output `limit`.
    ///
    /// # Errors
    /// [`GainError::DimensionMismatch`], [`GainError::NonFinite`] or
    /// [`GainError::OutOfRange`] naming [`Param::SatP`], [`Param::SatD`] or [`Param::Limit`]
    /// (checked in this order) unless each has one finite, positive entry per joint of
    /// `gains`.
    ///
    /// # Example
    /// ```
    /// use satrise_core::{BaselineSample, PdGains, SaturatedPd};
    /// use satrise_core::nalgebra::{Matrix2, Vector2};
    /// let gains = PdGains::new(Vector2::new(400.0, 100.0), Vector2::new(40.0, 10.0)).unwrap();
    /// let (s_p, s_d) = (Vector2::new(20.0_f64, 5.0), Vector2::new(10.0, 3.0));
    /// let mut ctrl = SaturatedPd::new(gains, s_p, s_d, Vector2::new(30.0, 8.0)).unwrap();
    /// let (q, z) = (Vector2::new(0.5, -0.5), Vector2::zeros());
    /// let m = Matrix2::zeros(); // not read by this controller
    /// let sample = BaselineSample {
    ///     q: &q, q_dot: &z, qd: &z, qd_dot: &z, qd_ddot: &z,
    ///     m: &m, bias: &z, gravity: &z, feedforward: &z,
    /// };
    /// let out = ctrl.update(&sample, 1e-3).unwrap();
    /// // |s_p tanh(kp e1 / s_p)| < s_p: the PD term stays below its level.
    /// assert!(out.proportional[0] > -20.0 && out.proportional[0] < -19.9);
    /// assert!(out.u.iter().zip([30.0_f64, 8.0]).all(|(u, l)| u.abs() <= l));
    /// ```
    pub fn new(
        gains: PdGains<T, D>,
        s_p: OVector<T, D>,
        s_d: OVector<T, D>,
        limit: OVector<T, D>,
    ) -> Result<Self, GainError> {
        let n = gains.dof();
        check_gains(&s_p, n, Param::SatP)?;
        check_gains(&s_d, n, Param::SatD)?;
        check_gains(&limit, n, Param::Limit)?;
        let dim = limit.shape_generic().0;
        Ok(Self {
            gains,
            s_p,
            s_d,
            limit,
            signals: PdSignals::zeros_generic(dim),
            latch: Latch::new(dim),
        })
    }

    /// One update of the static law.
    ///
    /// Checks, in order: sizes and finiteness of q, q', qd, qd', gravity; `dt` finite and
    /// positive. Other fields of the sample are not read.
    ///
    /// # Errors
    /// As [`PdFeedforward::update`], with [`Input::Gravity`] in place of
    /// [`Input::Feedforward`].
    pub fn update(
        &mut self,
        sample: &BaselineSample<'_, T, D>,
        dt: T,
    ) -> Result<&PdSignals<T, D>, Error> {
        self.latch.guard()?;
        let stepped = self.step(sample, dt);
        self.latch.latch(stepped)?;
        self.latch.running();
        Ok(&self.signals)
    }

    fn step(&mut self, sample: &BaselineSample<'_, T, D>, dt: T) -> Result<(), Error> {
        let n = self.dof();
        check_tracking(sample, n)?;
        check_vector(sample.gravity, n, Input::Gravity)?;
        check_dt(dt)?;
        let out = &mut self.signals;
        tracking_errors(sample, &mut out.e1, &mut out.e1_dot);
        // s tanh(k e / s): tanh of an overflowed argument is +-1, so this term stays finite.
        let bounded = |y: &mut T, (k, s): (T, T), e: T| *y = s * tanh(k * e / s);
        for ((y, (&k, &s)), &e) in out
            .proportional
            .iter_mut()
            .zip(self.gains.kp().iter().zip(self.s_p.iter()))
            .zip(out.e1.iter())
        {
            bounded(y, (k, s), e);
        }
        for ((y, (&k, &s)), &e) in out
            .derivative
            .iter_mut()
            .zip(self.gains.kd().iter().zip(self.s_d.iter()))
            .zip(out.e1_dot.iter())
        {
            bounded(y, (k, s), e);
        }
        out.model.copy_from(sample.gravity);
        out.finish(&self.limit)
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
    pub fn signals(&self) -> &PdSignals<T, D> {
        &self.signals
    }

    /// The slopes `Kp`, `Kd` at zero error.
    pub fn gains(&self) -> &PdGains<T, D> {
        &self.gains
    }

    /// The proportional saturation levels `s_p`.
    pub fn s_p(&self) -> &OVector<T, D> {
        &self.s_p
    }

    /// The derivative saturation levels `s_d`.
    pub fn s_d(&self) -> &OVector<T, D> {
        &self.s_d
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
