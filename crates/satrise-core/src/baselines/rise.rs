//! RISE, the unsaturated original (Xian, Dawson, de Queiroz, Chen, IEEE TAC 49(7), 2004),
//! with an optional output clamp and anti-windup.
//!
//! ```text
//! e1 = qd - q,   e2 = e1' + a1 e1
//! u(t) = (ks + 1) e2(t) - (ks + 1) e2(0) + integral_0^t [(ks + 1) a2 e2 + beta sgn(e2)]
//! ```
//!
//! with `sgn(0) = 0`. The integral is integrated by forward Euler: the torque at sample `k`
//! uses the integral `I_k` accumulated over the previous samples, and the update then
//! advances `I_{k+1} = I_k + dt (integrand at sample k)`, so the first torque after a reset
//! is exactly `u = 0` (as `u(0) = 0` in continuous time).

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OVector, RealField};

use super::sample::{BaselineSample, check_tracking, clamp_abs, tracking_errors};
use crate::controller::Mode;
use crate::error::{Error, GainError, Param, Signal};
use crate::gains::{check_gain, check_gains};
use crate::law::{all_finite, check_dt};
use crate::lifecycle::Latch;
use crate::math::sgn;

/// The gains of the RISE baseline, validated at construction (each finite and `> 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiseGains<T: RealField + Copy> {
    ks: T,
    alpha1: T,
    alpha2: T,
    beta: T,
}

impl<T: RealField + Copy> RiseGains<T> {
    /// Gains `ks` (feedback gain, the torque per unit `e2` is `ks + 1`), `alpha1` (weight of
    /// `e1` in `e2`, 1/s), `alpha2` (the integral's weight of `e2`, 1/s) and `beta` (weight
    /// of `sgn(e2)`, N m/s; it must dominate the derivative of the uncertainty for the
    /// paper's asymptotic result).
    ///
    /// # Errors
    /// [`GainError::NonFinite`] or [`GainError::OutOfRange`] (a value `<= 0`) naming the
    /// first offending gain in argument order ([`Param::Ks`], [`Param::Alpha1`],
    /// [`Param::Alpha2`], [`Param::Beta`]).
    ///
    /// # Example
    /// ```
    /// use satrise_core::{GainError, Param, RiseGains};
    /// let g = RiseGains::new(20.0, 5.0, 2.0, 1.0).unwrap();
    /// assert_eq!(g.ks(), 20.0);
    /// let e = RiseGains::new(20.0, 0.0, 2.0, 1.0).unwrap_err();
    /// assert_eq!(e, GainError::OutOfRange { param: Param::Alpha1 });
    /// ```
    pub fn new(ks: T, alpha1: T, alpha2: T, beta: T) -> Result<Self, GainError> {
        Ok(Self {
            ks: check_gain(ks, Param::Ks)?,
            alpha1: check_gain(alpha1, Param::Alpha1)?,
            alpha2: check_gain(alpha2, Param::Alpha2)?,
            beta: check_gain(beta, Param::Beta)?,
        })
    }

    /// ks.
    pub fn ks(&self) -> T {
        self.ks
    }
    /// alpha1, the weight of `e1` in `e2`.
    pub fn alpha1(&self) -> T {
        self.alpha1
    }
    /// alpha2, the integral's weight of `e2`.
    pub fn alpha2(&self) -> T {
        self.alpha2
    }
    /// beta, the weight of `sgn(e2)`.
    pub fn beta(&self) -> T {
        self.beta
    }
}

/// How the RISE integral behaves while the clamped output sits at its limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum AntiWindup {
    /// The integral always integrates (the original law; it winds up under a clamp).
    #[default]
    None,
    /// Conditional integration: on a joint whose commanded torque is at or beyond its limit
    /// (`u_cmd_i >= limit_i` or `u_cmd_i <= -limit_i`), the integrand is set to zero when it
    /// has the sign that would push the command further beyond the limit. Without a limit
    /// it has no effect.
    ConditionalIntegration,
}

/// Every signal of one RISE update, for logging. The terms add up as
/// `u_commanded = proportional + initial + integral`, and `u = clamp(u_commanded)`.
#[derive(Debug, Clone, PartialEq)]
pub struct RiseSignals<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Tracking error `e1 = qd - q`.
    pub e1: OVector<T, D>,
    /// Its derivative `e1' = qd' - q'`.
    pub e1_dot: OVector<T, D>,
    /// Filtered error `e2 = e1' + a1 e1`.
    pub e2: OVector<T, D>,
    /// `e2(0)`, captured at the first update after construction or reset.
    pub e2_initial: OVector<T, D>,
    /// `(ks + 1) e2(t)`.
    pub proportional: OVector<T, D>,
    /// `-(ks + 1) e2(0)`.
    pub initial: OVector<T, D>,
    /// The integral `I_k` accumulated before this sample, the value that enters `u`.
    pub integral: OVector<T, D>,
    /// The integrand's linear term `(ks + 1) a2 e2`.
    pub integrand_linear: OVector<T, D>,
    /// The integrand's sign term `beta sgn(e2)`.
    pub integrand_sign: OVector<T, D>,
    /// The rate actually integrated in this update: `integrand_linear + integrand_sign`, or
    /// zero on a joint where anti-windup held the integral.
    pub integrand: OVector<T, D>,
    /// The commanded torque, before the clamp.
    pub u_commanded: OVector<T, D>,
    /// The applied torque: `u_commanded` clamped to `[-limit, limit]` (equal to
    /// `u_commanded` without a limit).
    pub u: OVector<T, D>,
}

impl<T: RealField + Copy, D: Dim> RiseSignals<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// Zeroed buffers for `dim` joints.
    pub fn zeros_generic(dim: D) -> Self {
        let z = || OVector::<T, D>::zeros_generic(dim, Const::<1>);
        Self {
            e1: z(),
            e1_dot: z(),
            e2: z(),
            e2_initial: z(),
            proportional: z(),
            initial: z(),
            integral: z(),
            integrand_linear: z(),
            integrand_sign: z(),
            integrand: z(),
            u_commanded: z(),
            u: z(),
        }
    }
}

/// The RISE controller (the unsaturated original) as a state machine like
/// [`SatRise`](crate::SatRise): [`Mode::Idle`] until the first successful update (which
/// captures `e2(0)`), [`Mode::Running`] after, [`Mode::Faulted`] with zero torque after a
/// refused update until [`Rise::reset`].
///
/// Without a limit its torque is unbounded; with one, `|u_i| <= limit_i` holds exactly, but
/// the paper's stability result does not cover the clamp.
///
/// Allocation-free after construction for fixed sizes (`Const<N>`).
#[derive(Debug, Clone)]
pub struct Rise<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    gains: RiseGains<T>,
    limit: Option<OVector<T, D>>,
    anti_windup: AntiWindup,
    integral: OVector<T, D>,
    e2_initial: OVector<T, D>,
    signals: RiseSignals<T, D>,
    latch: Latch<T, D>,
}

impl<T: RealField + Copy, D: Dim> Rise<T, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// A RISE controller for `dim` joints in [`Mode::Idle`] with a zero integral; `limit`
    /// (per joint, N m or N) clamps the output, `anti_windup` chooses how the integral
    /// behaves at the limit.
    ///
    /// # Errors
    /// [`GainError::DimensionMismatch`] with [`Param::Dof`] for zero joints, or with
    /// [`Param::Limit`] when `limit` has a different length than `dim`;
    /// [`GainError::NonFinite`] or [`GainError::OutOfRange`] with [`Param::Limit`] for a
    /// limit entry that is not finite and `> 0`.
    ///
    /// # Example
    /// ```
    /// use satrise_core::{AntiWindup, BaselineSample, Rise, RiseGains};
    /// use satrise_core::nalgebra::{Matrix2, U2, Vector2};
    /// let gains = RiseGains::new(20.0, 5.0, 2.0, 1.0).unwrap();
    /// let limit = Vector2::new(30.0_f64, 8.0);
    /// let mut ctrl =
    ///     Rise::new(gains, U2, Some(limit), AntiWindup::ConditionalIntegration).unwrap();
    /// let (q, z) = (Vector2::new(0.1, -0.2), Vector2::zeros());
    /// let m = Matrix2::zeros(); // not read by RISE
    /// let sample = BaselineSample {
    ///     q: &q, q_dot: &z, qd: &z, qd_dot: &z, qd_ddot: &z,
    ///     m: &m, bias: &z, gravity: &z, feedforward: &z,
    /// };
    /// let first = ctrl.update(&sample, 1e-3).unwrap();
    /// assert_eq!(first.u, Vector2::zeros()); // u(0) = 0
    /// let q = Vector2::new(0.2, -0.4);
    /// let out = ctrl.update(&BaselineSample { q: &q, ..sample }, 1e-3).unwrap();
    /// assert!(out.u.iter().zip(limit.iter()).all(|(u, l)| u.abs() <= *l));
    /// ```
    pub fn new(
        gains: RiseGains<T>,
        dim: D,
        limit: Option<OVector<T, D>>,
        anti_windup: AntiWindup,
    ) -> Result<Self, GainError> {
        let n = dim.value();
        if n == 0 {
            return Err(GainError::DimensionMismatch {
                param: Param::Dof,
                expected: 1,
                got: 0,
            });
        }
        if let Some(l) = &limit {
            check_gains(l, n, Param::Limit)?;
        }
        let z = || OVector::<T, D>::zeros_generic(dim, Const::<1>);
        Ok(Self {
            gains,
            limit,
            anti_windup,
            integral: z(),
            e2_initial: z(),
            signals: RiseSignals::zeros_generic(dim),
            latch: Latch::new(dim),
        })
    }

    /// One sampled update: evaluates `u` at this sample with the integral `I_k`, clamps it,
    /// then advances the integral by forward Euler over `dt` (subject to anti-windup). The
    /// first successful update after construction or reset captures `e2(0)`.
    ///
    /// Checks, in order: sizes and finiteness of q, q', qd, qd'; `dt` finite and positive.
    /// Other fields of the sample are not read.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`], [`Error::NonFinite`], [`Error::NonPositiveTimeStep`],
    /// or [`Error::Overflow`] ([`Signal::E2`], [`Signal::Torque`], [`Signal::Integral`]) for
    /// finite inputs out of range. The integral and `e2(0)` are then unchanged, the controller
    /// latches [`Mode::Faulted`] and [`Rise::torque`] is zero until [`Rise::reset`]; while
    /// faulted, every update returns [`Error::Faulted`].
    pub fn update(
        &mut self,
        sample: &BaselineSample<'_, T, D>,
        dt: T,
    ) -> Result<&RiseSignals<T, D>, Error> {
        self.latch.guard()?;
        let stepped = self.step(sample, dt);
        self.latch.latch(stepped)?;
        self.latch.running();
        Ok(&self.signals)
    }

    fn step(&mut self, sample: &BaselineSample<'_, T, D>, dt: T) -> Result<(), Error> {
        let n = self.dof();
        check_tracking(sample, n)?;
        check_dt(dt)?;
        let a1 = self.gains.alpha1;
        let a2 = self.gains.alpha2;
        let beta = self.gains.beta;
        let k = self.gains.ks + T::one();
        let out = &mut self.signals;

        tracking_errors(sample, &mut out.e1, &mut out.e1_dot);
        out.e2
            .zip_zip_apply(&out.e1_dot, &out.e1, |e2, ed, e| *e2 = ed + a1 * e);
        if !all_finite(&out.e2) {
            return Err(Error::Overflow { signal: Signal::E2 });
        }
        if self.latch.mode() == Mode::Idle {
            out.e2_initial.copy_from(&out.e2);
        } else {
            out.e2_initial.copy_from(&self.e2_initial);
        }
        out.proportional.zip_apply(&out.e2, |p, e2| *p = k * e2);
        out.initial
            .zip_apply(&out.e2_initial, |p, e20| *p = -(k * e20));
        out.integral.copy_from(&self.integral);
        for (((u, &p), &i0), &i) in out
            .u_commanded
            .iter_mut()
            .zip(out.proportional.iter())
            .zip(out.initial.iter())
            .zip(out.integral.iter())
        {
            *u = p + i0 + i;
        }
        if !all_finite(&out.u_commanded) {
            return Err(Error::Overflow {
                signal: Signal::Torque,
            });
        }
        match &self.limit {
            Some(l) => out
                .u
                .zip_zip_apply(&out.u_commanded, l, |u, c, l| *u = clamp_abs(c, l)),
            None => out.u.copy_from(&out.u_commanded),
        }

        out.integrand_linear
            .zip_apply(&out.e2, |r, e2| *r = k * a2 * e2);
        out.integrand_sign
            .zip_apply(&out.e2, |r, e2| *r = beta * sgn(e2));
        out.integrand
            .zip_zip_apply(&out.integrand_linear, &out.integrand_sign, |r, a, b| {
                *r = a + b;
            });
        if let (AntiWindup::ConditionalIntegration, Some(l)) = (self.anti_windup, &self.limit) {
            for ((r, &c), &l) in out
                .integrand
                .iter_mut()
                .zip(out.u_commanded.iter())
                .zip(l.iter())
            {
                if (c >= l && *r > T::zero()) || (c <= -l && *r < T::zero()) {
                    *r = T::zero();
                }
            }
        }
        let advances = self
            .integral
            .iter()
            .zip(out.integrand.iter())
            .all(|(&i, &r)| (i + dt * r).is_finite());
        if !advances || !all_finite(&out.integrand) {
            return Err(Error::Overflow {
                signal: Signal::Integral,
            });
        }
        // Every check passed: commit the state.
        self.integral.zip_apply(&out.integrand, |i, r| *i += dt * r);
        if self.latch.mode() == Mode::Idle {
            self.e2_initial.copy_from(&out.e2);
        }
        Ok(())
    }

    /// Back to [`Mode::Idle`] with a zero integral, clearing any fault; the next update
    /// captures a new `e2(0)`.
    pub fn reset(&mut self) {
        self.integral.fill(T::zero());
        self.e2_initial.fill(T::zero());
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

    /// The integral `I_{k+1}` that the next update will use.
    pub fn integral(&self) -> &OVector<T, D> {
        &self.integral
    }

    /// `e2(0)`, as captured at the first update (zero while idle).
    pub fn e2_initial(&self) -> &OVector<T, D> {
        &self.e2_initial
    }

    /// The signals of the last successful update (unspecified after an [`Error::Overflow`]).
    pub fn signals(&self) -> &RiseSignals<T, D> {
        &self.signals
    }

    /// The gains.
    pub fn gains(&self) -> &RiseGains<T> {
        &self.gains
    }

    /// The per-joint output limit, if any.
    pub fn limit(&self) -> Option<&OVector<T, D>> {
        self.limit.as_ref()
    }

    /// The anti-windup mode.
    pub fn anti_windup(&self) -> AntiWindup {
        self.anti_windup
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.integral.len()
    }
}
