//! The law of the authors' own simulation of the journal paper (Fischer, Kan, Kamalapurkar,
//! Dixon, IEEE TAC 59(4), 2014; Simulink model `sat_rise.mdl` in the group's
//! `publications-code` repository), block for block: a third law beside [`Law::Derived`] and
//! [`Law::AsPrinted`](crate::Law::AsPrinted), with its own parameters and its own state form.
//!
//! The model's `Controller` block computes, with `e1 = qd - q`, `e1' = qd' - q'` (6) and the
//! *saturated* integrator outputs `v_s = sat(v, v_limit)`, `ef_s = sat(ef, ef_limit)`:
//!
//! ```text
//! e2  = e1' + a1 Tanh(e1) + Tanh(ef_s)                                          (7)
//! h   = M a2 Tanh(e2) + beta sgn(e2) + M a3 e2 - a1 Sech2(e1) e2 - Mdot e2 + G2 e2
//! v'  = ks Cosh^2(v_s) h                                                         (14)
//! ef' = ks Cosh^2(ef_s) (-G1 e2 + Tanh(e1) - G2 Tanh(ef_s))                      (9)
//! u   = G1 Tanh(v_s)                                                             (14)
//! ```
//!
//! with `G1 = diag(gamma1)`, `G2 = diag(gamma2)` per joint and one integrator gain `ks` on
//! both integrators. Compared with the paper's (15): `h` is neither the derived law (its
//! `a1` term lacks `M` and has the opposite sign, like the printed one) nor the printed one
//! (its `gamma2` term `G2 e2` lacks the `M` of the printed `g2 M e2`). `ks` scales both
//! right-hand sides (`ks = 1` is the paper). `v` and `ef` are integrated *without* limits;
//! the `Saturate` blocks at `+-v_limit` (3 in the model) and `+-ef_limit` (2) follow the
//! integrators, and the saturated values feed `e2`, `u` and both `Cosh^2` factors. So
//! `|u_i| <= gamma1_i Tanh(v_limit) < gamma1_i` always, and the `Cosh^2` factors stay
//! below `Cosh^2(3) ~ 101`: nothing overflows, although the raw integrators may wind up.
//!
//! The paper's proof covers none of this (per-joint `gamma2`, `ks`, the saturations, the sign
//! of the `a1` term): the gain conditions (25)-(26) do not apply to this law.
//!
//! [`Law::Derived`]: crate::Law::Derived

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OMatrix, OVector, RealField};

use crate::error::{Error, GainError, Input, Param, Signal};
use crate::gains::{check_gain, check_gains};
use crate::law::{self, Sample, State, all_finite, check_dt};
use crate::lifecycle::Latch;
use crate::math::{sech2_from_tanh, sgn, tanh};
use crate::spd::check_spd;

/// The parameters of the authors' law, validated once: every value finite and `> 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Authors2014Gains<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    alpha1: T,
    alpha2: T,
    alpha3: T,
    beta: T,
    ks: T,
    gamma1: OVector<T, D>,
    gamma2: OVector<T, D>,
    v_limit: T,
    ef_limit: T,
}

impl<T: RealField + Copy, D: Dim> Authors2014Gains<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// The parameters: `alpha1`, `alpha2`, `alpha3`, `beta` as in the paper, the integrator
    /// gain `ks`, per-joint `gamma1` (the torque scale of (14)) and `gamma2` (the filter
    /// damping of (9)), and the levels of the `Saturate` blocks after the `v` and `ef`
    /// integrators (3 and 2 in the authors' model).
    ///
    /// # Errors
    /// [`GainError::NonFinite`] or [`GainError::OutOfRange`] naming the first bad value in
    /// the order of the arguments (`v_limit` and `ef_limit` as [`Param::Limit`]);
    /// [`GainError::DimensionMismatch`] when `gamma2` has another length than `gamma1`, or
    /// `gamma1` is empty.
    ///
    /// # Example
    /// ```
    /// use satrise_core::{Authors2014Gains, nalgebra::Vector2};
    /// let g = Authors2014Gains::new(2.0, 1.0, 10.0, 3.0, 0.1,
    ///     Vector2::new(30.0, 10.0), Vector2::new(20.0, 15.0), 3.0, 2.0).unwrap();
    /// assert_eq!(g.gamma2()[1], 15.0);
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        alpha1: T,
        alpha2: T,
        alpha3: T,
        beta: T,
        ks: T,
        gamma1: OVector<T, D>,
        gamma2: OVector<T, D>,
        v_limit: T,
        ef_limit: T,
    ) -> Result<Self, GainError> {
        let alpha1 = check_gain(alpha1, Param::Alpha1)?;
        let alpha2 = check_gain(alpha2, Param::Alpha2)?;
        let alpha3 = check_gain(alpha3, Param::Alpha3)?;
        let beta = check_gain(beta, Param::Beta)?;
        let ks = check_gain(ks, Param::Ks)?;
        check_gains(&gamma1, gamma1.len(), Param::Gamma1)?;
        check_gains(&gamma2, gamma1.len(), Param::Gamma2)?;
        let v_limit = check_gain(v_limit, Param::Limit)?;
        let ef_limit = check_gain(ef_limit, Param::Limit)?;
        Ok(Self {
            alpha1,
            alpha2,
            alpha3,
            beta,
            ks,
            gamma1,
            gamma2,
            v_limit,
            ef_limit,
        })
    }

    /// alpha1 (7).
    pub fn alpha1(&self) -> T {
        self.alpha1
    }
    /// alpha2.
    pub fn alpha2(&self) -> T {
        self.alpha2
    }
    /// alpha3.
    pub fn alpha3(&self) -> T {
        self.alpha3
    }
    /// beta, the weight of `sgn(e2)`.
    pub fn beta(&self) -> T {
        self.beta
    }
    /// ks, the gain of both integrators.
    pub fn ks(&self) -> T {
        self.ks
    }
    /// gamma1 per joint: `u = G1 Tanh(v_s)` (14).
    pub fn gamma1(&self) -> &OVector<T, D> {
        &self.gamma1
    }
    /// gamma2 per joint (9).
    pub fn gamma2(&self) -> &OVector<T, D> {
        &self.gamma2
    }
    /// The level of the `Saturate` block after the `v` integrator.
    pub fn v_limit(&self) -> T {
        self.v_limit
    }
    /// The level of the `Saturate` block after the `ef` integrator.
    pub fn ef_limit(&self) -> T {
        self.ef_limit
    }
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.gamma1.len()
    }
    /// The torque bound `G1 Tanh(v_limit)`, which `|u_i|` never exceeds.
    pub fn bound(&self) -> OVector<T, D> {
        let t = tanh(self.v_limit);
        self.gamma1.map(|g| g * t)
    }
}

/// Every signal of one evaluation of the authors' law.
#[derive(Debug, Clone, PartialEq)]
pub struct Authors2014Signals<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// `e1 = qd - q` (6).
    pub e1: OVector<T, D>,
    /// `e1' = qd' - q'`.
    pub e1_dot: OVector<T, D>,
    /// `e2 = e1' + a1 Tanh(e1) + Tanh(ef_s)` (7).
    pub e2: OVector<T, D>,
    /// `h`, see the module docs.
    pub h: OVector<T, D>,
    /// `v' = ks Cosh^2(v_s) h`.
    pub v_dot: OVector<T, D>,
    /// `ef' = ks Cosh^2(ef_s) (-G1 e2 + Tanh(e1) - G2 Tanh(ef_s))`.
    pub ef_dot: OVector<T, D>,
    /// `Tanh(v_s)`: `u = G1 Tanh(v_s)`.
    pub tanh_v: OVector<T, D>,
    /// `Tanh(ef_s)`.
    pub tanh_ef: OVector<T, D>,
    /// The torque `u = G1 Tanh(v_s)` (14).
    pub u: OVector<T, D>,
    scratch: OVector<T, D>,
}

impl<T: RealField + Copy, D: Dim> Authors2014Signals<T, D>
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
            h: z(),
            v_dot: z(),
            ef_dot: z(),
            tanh_v: z(),
            tanh_ef: z(),
            u: z(),
            scratch: z(),
        }
    }
}

/// `x` limited to `[-l, l]`.
fn sat<T: RealField + Copy>(x: T, l: T) -> T {
    if x > l {
        l
    } else if x < -l {
        -l
    } else {
        x
    }
}

/// Evaluates the law at the raw integrator values `state = (v, ef)` (stored in
/// [`State::w`] and [`State::s`]) for validated inputs. Allocates nothing.
///
/// # Errors
/// [`Error::Overflow`] when `e2`, `h` or a right-hand side is not finite.
pub fn evaluate<T: RealField + Copy, D: Dim>(
    gains: &Authors2014Gains<T, D>,
    state: &State<T, D>,
    sample: &Sample<'_, T, D>,
    out: &mut Authors2014Signals<T, D>,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let (a1, a2, a3, beta, ks) = (
        gains.alpha1,
        gains.alpha2,
        gains.alpha3,
        gains.beta,
        gains.ks,
    );
    let (vl, el) = (gains.v_limit, gains.ef_limit);
    out.e1
        .zip_zip_apply(sample.qd, sample.q, |e, qd, q| *e = qd - q);
    out.e1_dot
        .zip_zip_apply(sample.qd_dot, sample.q_dot, |e, qd, q| *e = qd - q);
    out.tanh_v.zip_apply(&state.w, |t, v| *t = tanh(sat(v, vl)));
    out.tanh_ef
        .zip_apply(&state.s, |t, ef| *t = tanh(sat(ef, el)));
    // (7) with the saturated ef.
    for (((e2, &ed), &e1), &tf) in out
        .e2
        .iter_mut()
        .zip(out.e1_dot.iter())
        .zip(out.e1.iter())
        .zip(out.tanh_ef.iter())
    {
        *e2 = ed + a1 * tanh(e1) + tf;
    }
    if !all_finite(&out.e2) {
        return Err(Error::Overflow { signal: Signal::E2 });
    }
    // h = M (a2 Tanh(e2)) + beta sgn(e2) + M (a3 e2) - a1 Sech2(e1) e2 - Mdot e2 + G2 e2.
    out.scratch.zip_apply(&out.e2, |x, e2| *x = a2 * tanh(e2));
    out.h.gemv(T::one(), sample.m, &out.scratch, T::zero());
    out.scratch.zip_apply(&out.e2, |x, e2| *x = a3 * e2);
    out.h.gemv(T::one(), sample.m, &out.scratch, T::one());
    out.h.gemv(-T::one(), sample.m_dot, &out.e2, T::one());
    for (((h, &e2), &e1), &g2) in out
        .h
        .iter_mut()
        .zip(out.e2.iter())
        .zip(out.e1.iter())
        .zip(gains.gamma2.iter())
    {
        *h = *h + beta * sgn(e2) - a1 * sech2_from_tanh(tanh(e1)) * e2 + g2 * e2;
    }
    if !all_finite(&out.h) {
        return Err(Error::Overflow { signal: Signal::H });
    }
    // v' = ks Cosh^2(v_s) h.
    for ((vd, &h), &v) in out.v_dot.iter_mut().zip(out.h.iter()).zip(state.w.iter()) {
        let c = sat(v, vl).cosh();
        *vd = ks * (c * c) * h;
    }
    // ef' = ks Cosh^2(ef_s) (-G1 e2 + Tanh(e1) - G2 Tanh(ef_s)).
    for (((((fd, &e2), &e1), &ef), &g1), &g2) in out
        .ef_dot
        .iter_mut()
        .zip(out.e2.iter())
        .zip(out.e1.iter())
        .zip(state.s.iter())
        .zip(gains.gamma1.iter())
        .zip(gains.gamma2.iter())
    {
        let efs = sat(ef, el);
        let c = efs.cosh();
        *fd = ks * (c * c) * (-(g1 * e2) + tanh(e1) - g2 * tanh(efs));
    }
    if !all_finite(&out.v_dot) {
        return Err(Error::Overflow { signal: Signal::H });
    }
    if !all_finite(&out.ef_dot) {
        return Err(Error::Overflow {
            signal: Signal::SDot,
        });
    }
    // (14): u = G1 Tanh(v_s).
    out.u
        .zip_zip_apply(&gains.gamma1, &out.tanh_v, |u, g, t| *u = g * t);
    Ok(())
}

/// The authors' controller: the state `(v, ef)` (the raw integrator outputs, held in
/// [`State::w`] and [`State::s`]: for this law they are *not* `Tanh(v)`, `Tanh(ef)`), the
/// same [`Mode`](crate::Mode) state machine as [`SatRise`](crate::SatRise).
#[derive(Debug, Clone)]
pub struct Authors2014<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    gains: Authors2014Gains<T, D>,
    state: State<T, D>,
    signals: Authors2014Signals<T, D>,
    work: OMatrix<T, D, D>,
    latch: Latch<T, D>,
}

impl<T: RealField + Copy, D: Dim> Authors2014<T, D>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// A controller in [`Mode::Idle`](crate::Mode::Idle) with `v(0) = ef(0) = 0`.
    pub fn new(gains: Authors2014Gains<T, D>) -> Self {
        let dim = gains.gamma1.shape_generic().0;
        Self {
            state: State::zeros_generic(dim),
            signals: Authors2014Signals::zeros_generic(dim),
            work: OMatrix::zeros_generic(dim, dim),
            latch: Latch::new(dim),
            gains,
        }
    }

    fn evaluate_checked(
        &mut self,
        state: Option<&State<T, D>>,
        sample: &Sample<'_, T, D>,
        dt: Option<T>,
    ) -> Result<(), Error> {
        let n = self.gains.dof();
        law::validate(sample, n)?;
        if let Some(dt) = dt {
            check_dt(dt)?;
        }
        check_spd(sample.m, &mut self.work)?;
        let state = state.unwrap_or(&self.state);
        evaluate(&self.gains, state, sample, &mut self.signals)
    }

    /// One sampled update, forward Euler on the raw integrators: `v <- v + dt v'`,
    /// `ef <- ef + dt ef'` (right-hand sides at the state before the update); the returned
    /// torque is `G1 Tanh(sat(v))` with the updated `v`.
    ///
    /// # Errors
    /// As [`SatRise::update`](crate::SatRise::update): the state is then unchanged and the
    /// controller latches `Faulted`.
    pub fn update(
        &mut self,
        sample: &Sample<'_, T, D>,
        dt: T,
    ) -> Result<&Authors2014Signals<T, D>, Error> {
        self.latch.guard()?;
        let checked = self.evaluate_checked(None, sample, Some(dt));
        self.latch.latch(checked)?;
        let State { w, s } = &mut self.state;
        w.zip_apply(&self.signals.v_dot, |v, d| *v += dt * d);
        s.zip_apply(&self.signals.ef_dot, |e, d| *e += dt * d);
        let vl = self.gains.v_limit;
        let (u, tv) = (&mut self.signals.u, &mut self.signals.tanh_v);
        tv.zip_apply(w, |t, v| *t = tanh(sat(v, vl)));
        u.zip_zip_apply(&self.gains.gamma1, tv, |u, g, t| *u = g * t);
        self.latch.running();
        Ok(&self.signals)
    }

    /// The right-hand side `d/dt (v, ef)` at `state` (raw integrator values) into `out`, for
    /// simulators that integrate the controller with the plant (the authors' `ode4`). Does
    /// not change the mode or the state.
    ///
    /// # Errors
    /// As [`SatRise::derivative`](crate::SatRise::derivative).
    pub fn derivative(
        &mut self,
        state: &State<T, D>,
        sample: &Sample<'_, T, D>,
        out: &mut State<T, D>,
    ) -> Result<&Authors2014Signals<T, D>, Error> {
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
        self.evaluate_checked(Some(state), sample, None)?;
        out.w.copy_from(&self.signals.v_dot);
        out.s.copy_from(&self.signals.ef_dot);
        Ok(&self.signals)
    }

    /// Replaces the state `(v, ef)` (no clamp: the integrators are not limited). Moves
    /// `Idle` to `Running`.
    ///
    /// # Errors
    /// [`Error::Faulted`] while faulted; [`Error::NonFinite`] or [`Error::DimensionMismatch`]
    /// with [`Input::State`].
    pub fn set_state(&mut self, state: &State<T, D>) -> Result<(), Error> {
        self.latch.guard()?;
        law::validate_state(state, self.gains.dof())?;
        self.state.w.copy_from(&state.w);
        self.state.s.copy_from(&state.s);
        let vl = self.gains.v_limit;
        let (u, tv) = (&mut self.signals.u, &mut self.signals.tanh_v);
        tv.zip_apply(&self.state.w, |t, v| *t = tanh(sat(v, vl)));
        u.zip_zip_apply(&self.gains.gamma1, tv, |u, g, t| *u = g * t);
        self.latch.running();
        Ok(())
    }

    /// Back to `Idle` with `v = ef = 0`, clearing any fault.
    pub fn reset(&mut self) {
        self.state.w.fill(T::zero());
        self.state.s.fill(T::zero());
        self.signals.u.fill(T::zero());
        self.signals.tanh_v.fill(T::zero());
        self.signals.tanh_ef.fill(T::zero());
        self.signals.e2.fill(T::zero());
        self.latch.reset();
    }

    /// The torque to apply now (zero when idle or faulted).
    pub fn torque(&self) -> &OVector<T, D> {
        self.latch.torque(&self.signals.u)
    }

    /// The current mode.
    pub fn mode(&self) -> crate::Mode {
        self.latch.mode()
    }

    /// The state `(v, ef)`: raw integrator values in [`State::w`], [`State::s`].
    pub fn state(&self) -> &State<T, D> {
        &self.state
    }

    /// The signals of the last successful evaluation.
    pub fn signals(&self) -> &Authors2014Signals<T, D> {
        &self.signals
    }

    /// The parameters.
    pub fn gains(&self) -> &Authors2014Gains<T, D> {
        &self.gains
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.gains.dof()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, U2, Vector2};

    fn gains() -> Authors2014Gains<f64, U2> {
        Authors2014Gains::new(
            2.0,
            1.0,
            10.0,
            3.0,
            0.1,
            Vector2::new(30.0, 10.0),
            Vector2::new(20.0, 15.0),
            3.0,
            2.0,
        )
        .unwrap()
    }

    #[test]
    fn matches_the_model_blocks_by_hand() {
        let (q, qdot) = (Vector2::new(0.3, -0.2), Vector2::new(0.1, 0.4));
        let (qd, qd_dot) = (Vector2::new(0.5, 0.1), Vector2::new(-0.2, 0.3));
        let m = Matrix2::new(3.9, 0.4, 0.4, 0.2);
        let md = Matrix2::new(0.1, -0.05, -0.05, 0.0);
        let sample = Sample {
            q: &q,
            q_dot: &qdot,
            qd: &qd,
            qd_dot: &qd_dot,
            m: &m,
            m_dot: &md,
        };
        // v beyond its Saturate level, ef inside.
        let state = State {
            w: Vector2::new(4.0, -0.5),
            s: Vector2::new(0.3, -2.5),
        };
        let g = gains();
        let mut out = Authors2014Signals::zeros_generic(U2);
        evaluate(&g, &state, &sample, &mut out).unwrap();
        let e = qd - q;
        let ed = qd_dot - qdot;
        let vs = Vector2::<f64>::new(3.0, -0.5);
        let efs = Vector2::<f64>::new(0.3, -2.0);
        let e2 = ed + 2.0 * e.map(f64::tanh) + efs.map(f64::tanh);
        let g2 = Matrix2::new(20.0, 0.0, 0.0, 15.0);
        let g1 = Matrix2::new(30.0, 0.0, 0.0, 10.0);
        let sech2 = Matrix2::from_diagonal(&e.map(|x| 1.0 / x.cosh().powi(2)));
        let h = m * 1.0 * e2.map(f64::tanh) + 3.0 * e2.map(f64::signum) + m * 10.0 * e2
            - 2.0 * sech2 * e2
            - md * e2
            + g2 * e2;
        let cv = Matrix2::from_diagonal(&vs.map(|x| x.cosh().powi(2)));
        let ce = Matrix2::from_diagonal(&efs.map(|x| x.cosh().powi(2)));
        let v_dot = 0.1 * cv * h;
        let ef_dot = 0.1 * ce * (-g1 * e2 + e.map(f64::tanh) - g2 * efs.map(f64::tanh));
        let u = g1 * vs.map(f64::tanh);
        for (a, b) in [
            (out.e2, e2),
            (out.h, h),
            (out.v_dot, v_dot),
            (out.ef_dot, ef_dot),
            (out.u, u),
        ] {
            assert!((a - b).amax() <= 1e-12 * (1.0 + b.amax()), "{a} vs {b}");
        }
    }

    #[test]
    fn the_torque_stays_below_gamma1_tanh_v_limit() {
        let mut c = Authors2014::new(gains());
        let big = State {
            w: Vector2::new(1e300, -1e300),
            s: Vector2::new(0.0, 0.0),
        };
        c.set_state(&big).unwrap();
        let b = c.gains().bound();
        assert!(c.torque()[0] <= b[0] && c.torque()[1] >= -b[1]);
        assert!(b[0] < 30.0);
    }

    #[test]
    fn bad_parameters_are_typed() {
        let v = Vector2::new(30.0, 10.0);
        let bad = Authors2014Gains::new(2.0, 1.0, 10.0, 3.0, -0.1, v, v, 3.0, 2.0);
        assert_eq!(bad, Err(GainError::OutOfRange { param: Param::Ks }));
        let nan = Vector2::new(20.0, f64::NAN);
        let bad = Authors2014Gains::new(2.0, 1.0, 10.0, 3.0, 0.1, v, nan, 3.0, 2.0);
        assert_eq!(
            bad,
            Err(GainError::NonFinite {
                param: Param::Gamma2
            })
        );
        let bad = Authors2014Gains::new(2.0, 1.0, 10.0, 3.0, 0.1, v, v, 0.0, 2.0);
        assert_eq!(
            bad,
            Err(GainError::OutOfRange {
                param: Param::Limit
            })
        );
    }
}
