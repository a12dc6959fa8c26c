//! The saturated RISE controller as an explicit state machine.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, RealField};

use crate::error::{Error, Input};
use crate::gains::Gains;
use crate::law::{self, Law, Sample, Signals, State};
use crate::lifecycle::Latch;
use crate::math::{atanh_clamped, clamp_unit};
use crate::spd::check_spd;

/// The controller's mode.
///
/// ```text
///          update Ok              update Err
///   Idle ------------> Running ------------> Faulted
///    ^  \______________________________________/ |
///    |                update Err                  |
///    +---------------- reset() <------------------+
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Constructed or reset: `v = ef = 0`, output zero torque.
    Idle,
    /// At least one successful update since the last reset.
    Running,
    /// An update was refused; the output is zero torque until [`SatRise::reset`].
    Faulted,
}

/// The saturated RISE controller of eqs. (14)-(15), discretised on `w = Tanh(v)`,
/// `s = Tanh(ef)` (see the crate docs).
///
/// Allocation-free after construction for fixed sizes (`Const<N>`); with `Dyn` (feature
/// `alloc`) it allocates only in [`SatRise::new`].
#[derive(Debug, Clone)]
pub struct SatRise<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    gains: Gains<T, D>,
    law: Law,
    state: State<T, D>,
    signals: Signals<T, D>,
    work: OMatrix<T, D, D>,
    latch: Latch<T, D>,
}

impl<T: RealField + Copy, D: Dim> SatRise<T, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// A controller in [`Mode::Idle`] with `v(0) = ef(0) = 0`.
    ///
    /// # Example
    /// ```
    /// use satrise_core::{Gains, Law, Sample, SatRise, nalgebra::{Matrix2, U2, Vector2}};
    /// let gains = Gains::<f64, U2>::uniform(2.0, 1.0, 20.0, 10.0, 20.0, 1.0).unwrap();
    /// let mut ctrl = SatRise::new(gains, Law::Derived);
    /// let (q, qd) = (Vector2::new(0.1, -0.2), Vector2::zeros());
    /// let m = Matrix2::new(3.9, 0.4, 0.4, 0.2);
    /// let sample = Sample { q: &q, q_dot: &qd, qd: &qd, qd_dot: &qd, m: &m, m_dot: &Matrix2::zeros() };
    /// let out = ctrl.update(&sample, 1e-3).unwrap();
    /// assert!(out.u.iter().all(|u| u.abs() <= 10.0));
    /// ```
    pub fn new(gains: Gains<T, D>, law: Law) -> Self {
        let dim = gains.gamma1().shape_generic().0;
        Self {
            state: State::zeros_generic(dim),
            signals: Signals::zeros_generic(dim),
            work: OMatrix::zeros_generic(dim, dim),
            latch: Latch::new(dim),
            gains,
            law,
        }
    }

    /// One sampled update with forward Euler on `(w, s)`, then the clamp to `[-1, 1]`:
    ///
    /// `w <- clamp(w + dt h)`, `s <- clamp(s + dt s')`, and the returned torque is
    /// `u = gamma1 w` with the updated `w`, so `|u_i| <= gamma1_i` holds exactly.
    /// `h` and `s'` are evaluated at the state before the update.
    ///
    /// Checks, in order: sizes and finiteness of q, q', qd, qd', M, Mdot; `dt` finite and
    /// positive; `M` symmetric positive definite.
    ///
    /// # Errors
    /// Any [`Error`]: the state `(w, s)` is unchanged, the controller latches
    /// [`Mode::Faulted`] and [`SatRise::torque`] is zero until [`SatRise::reset`]. While
    /// faulted, every update returns [`Error::Faulted`].
    pub fn update(&mut self, sample: &Sample<'_, T, D>, dt: T) -> Result<&Signals<T, D>, Error> {
        self.step(sample, dt, true)
    }

    /// [`SatRise::update`] without the symmetric-positive-definite test of `M` (saves a
    /// Cholesky factorisation per sample). Every other check stays, and the torque bound
    /// holds whatever `M` is; only the stability guarantee needs `M` SPD.
    ///
    /// # Errors
    /// As [`SatRise::update`], except [`Error::NotSymmetric`] and
    /// [`Error::NotPositiveDefinite`].
    pub fn update_unchecked(
        &mut self,
        sample: &Sample<'_, T, D>,
        dt: T,
    ) -> Result<&Signals<T, D>, Error> {
        self.step(sample, dt, false)
    }

    fn step(
        &mut self,
        sample: &Sample<'_, T, D>,
        dt: T,
        check_m: bool,
    ) -> Result<&Signals<T, D>, Error> {
        self.latch.guard()?;
        let checked = self.evaluate_checked(None, sample, Some(dt), check_m);
        self.latch.latch(checked)?;
        let State { w, s } = &mut self.state;
        w.zip_apply(&self.signals.h, |w, h| *w = clamp_unit(*w + dt * h));
        s.zip_apply(&self.signals.s_dot, |s, sd| *s = clamp_unit(*s + dt * sd));
        self.signals
            .u
            .zip_zip_apply(self.gains.gamma1(), w, |u, g, w| *u = g * w);
        self.latch.running();
        Ok(&self.signals)
    }

    fn evaluate_checked(
        &mut self,
        state: Option<&State<T, D>>,
        sample: &Sample<'_, T, D>,
        dt: Option<T>,
        check_m: bool,
    ) -> Result<(), Error> {
        let n = self.gains.dof();
        law::validate(sample, n)?;
        if let Some(dt) = dt {
            law::check_dt(dt)?;
        }
        if check_m {
            check_spd(sample.m, &mut self.work)?;
        }
        let state = state.unwrap_or(&self.state);
        law::evaluate(&self.gains, self.law, state, sample, &mut self.signals)
    }

    /// The continuous-time right-hand side `d/dt (w, s)` at `state` (not the controller's
    /// own), projected so that the state cannot leave `[-1, 1]`; see
    /// [`law::projected_derivative`]. For simulators that integrate the controller together
    /// with the plant in one ODE. Does not change the mode or the state; the returned signals
    /// carry `u = gamma1 clamp(w)`.
    ///
    /// # Errors
    /// As [`SatRise::update`] (without `dt`), and [`Error::NonFinite`] or
    /// [`Error::DimensionMismatch`] for `state` ([`Input::State`]). Returns
    /// [`Error::Faulted`] while faulted.
    pub fn derivative(
        &mut self,
        state: &State<T, D>,
        sample: &Sample<'_, T, D>,
        out: &mut State<T, D>,
    ) -> Result<&Signals<T, D>, Error> {
        self.latch.guard()?;
        let n = self.gains.dof();
        law::validate_state(state, n)?;
        for got in [out.w.nrows(), out.s.nrows()] {
            if got != n {
                return Err(Error::DimensionMismatch {
                    input: Input::State,
                    expected: n,
                    got,
                });
            }
        }
        self.evaluate_checked(Some(state), sample, None, true)?;
        law::projected_derivative(state, &self.signals, out);
        Ok(&self.signals)
    }

    /// Replaces the state (clamped into `[-1, 1]`), e.g. after an ODE step of
    /// [`SatRise::derivative`]. Moves `Idle` to `Running`.
    ///
    /// # Errors
    /// [`Error::Faulted`] while faulted; [`Error::NonFinite`] or [`Error::DimensionMismatch`]
    /// with [`Input::State`] (the state is then unchanged).
    pub fn set_state(&mut self, state: &State<T, D>) -> Result<(), Error> {
        self.latch.guard()?;
        law::validate_state(state, self.gains.dof())?;
        self.state.w.copy_from(&state.w);
        self.state.s.copy_from(&state.s);
        self.state.clamp();
        let State { w, .. } = &self.state;
        self.signals
            .u
            .zip_zip_apply(self.gains.gamma1(), w, |u, g, w| *u = g * w);
        self.latch.running();
        Ok(())
    }

    /// Back to [`Mode::Idle`] with `v = ef = 0`, clearing any fault.
    pub fn reset(&mut self) {
        self.state.w.fill(T::zero());
        self.state.s.fill(T::zero());
        self.signals.u.fill(T::zero());
        self.latch.reset();
    }

    /// The torque to apply now: the last update's `u` while running, zero when idle or
    /// faulted (the safe output).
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

    /// The state `(w, s) = (Tanh(v), Tanh(ef))`.
    pub fn state(&self) -> &State<T, D> {
        &self.state
    }

    /// The signals of the last successful evaluation (unspecified after an
    /// [`Error::Overflow`]).
    pub fn signals(&self) -> &Signals<T, D> {
        &self.signals
    }

    /// `v = atanh(w)`, recovered for logging (finite: `w` is clamped to `1 - eps` first).
    pub fn v(&self) -> OVector<T, D> {
        self.state.w.map(atanh_clamped)
    }

    /// `ef = atanh(s)`, recovered for logging.
    pub fn ef(&self) -> OVector<T, D> {
        self.state.s.map(atanh_clamped)
    }

    /// The gains.
    pub fn gains(&self) -> &Gains<T, D> {
        &self.gains
    }

    /// The law in use.
    pub fn law(&self) -> Law {
        self.law
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.gains.dof()
    }
}
