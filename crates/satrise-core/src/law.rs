//! The control law: errors (6)-(9), `h` of (15) in its derived and printed forms, and the
//! continuous-time right-hand side of the controller state `(w, s) = (Tanh(v), Tanh(ef))`.
//!
//! One evaluation, [`evaluate`], serves the sampled update and the continuous right-hand side.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DefaultAllocator, Dim, OMatrix, OVector, RealField};

use crate::error::{Error, Input, Signal};
use crate::gains::Gains;
use crate::math::{clamp_unit, sech2_from_tanh, sgn, tanh};

/// Which form of `h` in `v' = Cosh^2(v) h` (15) the controller uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Law {
    /// The proof-consistent law (default), from redoing the step (10) -> (17):
    /// `h = M (a2 Tanh(e2) + a3 e2 + a1 Sech2(e1) e2 + g2 e2) - Mdot e2 + beta sgn(e2)`.
    ///
    /// With per-joint torque bounds `G1 = diag(gamma1)` it generalises to
    /// `h = G1^-1 [M G1 x - Mdot G1 e2] + beta sgn(e2)`, which cancels the same `G1` terms
    /// of `S'` and reduces to the line above when all `gamma1_i` are equal.
    #[default]
    Derived,
    /// The law as printed in the paper's eq. (15):
    /// `h = M a2 Tanh(e2) + M a3 e2 + beta sgn(e2) - a1 Sech2(e1) e2 - Mdot e2 + g2 M e2`.
    /// Its `a1` term lacks `M` and has the opposite sign of what the proof needs; offered to
    /// reproduce the paper as written.
    AsPrinted,
}

/// One sample of measurements, references and the inertia model.
///
/// All vectors have `n` entries and the matrices are `n x n`, in consistent units (rad or m,
/// rad/s or m/s, kg m^2 or kg).
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a, T: RealField + Copy, D: Dim>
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
    /// Inertia matrix `M(q)`, symmetric positive definite (Assumption 1).
    pub m: &'a OMatrix<T, D, D>,
    /// Its time derivative `Mdot(q, q')`.
    pub m_dot: &'a OMatrix<T, D, D>,
}

/// The controller state: `w = Tanh(v)` and `s = Tanh(ef)`, each entry in `[-1, 1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct State<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// `w = Tanh(v)`; the torque is `u = gamma1 w` (14).
    pub w: OVector<T, D>,
    /// `s = Tanh(ef)`, the filter state of (7) and (9).
    pub s: OVector<T, D>,
}

impl<T: RealField + Copy, D: Dim> State<T, D>
where
    DefaultAllocator: Allocator<D>,
{
    /// The initial state `v(0) = 0`, `ef(0) = 0` for `dim` joints.
    pub fn zeros_generic(dim: D) -> Self {
        Self {
            w: OVector::zeros_generic(dim, Const::<1>),
            s: OVector::zeros_generic(dim, Const::<1>),
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.w.len()
    }

    /// Both vectors clamped into `[-1, 1]`.
    pub fn clamp(&mut self) {
        self.w.apply(|x| *x = clamp_unit(*x));
        self.s.apply(|x| *x = clamp_unit(*x));
    }
}

/// Every signal of one evaluation, for logging. The terms add up as
/// `h = h_inertial + h_damping + h_sign + h_direct`.
#[derive(Debug, Clone, PartialEq)]
pub struct Signals<T: RealField + Copy, D: Dim>
where
    DefaultAllocator: Allocator<D>,
{
    /// Tracking error `e1 = qd - q` (6).
    pub e1: OVector<T, D>,
    /// Its derivative `e1' = qd' - q'`.
    pub e1_dot: OVector<T, D>,
    /// Filtered error `e2 = e1' + a1 Tanh(e1) + Tanh(ef)` (7).
    pub e2: OVector<T, D>,
    /// `Tanh(e1)`.
    pub tanh_e1: OVector<T, D>,
    /// `Tanh(e2)`.
    pub tanh_e2: OVector<T, D>,
    /// The inertia-weighted term of `h`: `M (...)` (with per-joint gamma1,
    /// `G1^-1 M G1 (...)`).
    pub h_inertial: OVector<T, D>,
    /// The `-Mdot e2` term of `h` (with per-joint gamma1, `-G1^-1 Mdot G1 e2`).
    pub h_damping: OVector<T, D>,
    /// The `beta sgn(e2)` term of `h`.
    pub h_sign: OVector<T, D>,
    /// The printed law's `-a1 Sech2(e1) e2` term outside `M`; zero for [`Law::Derived`].
    pub h_direct: OVector<T, D>,
    /// `h`, the right-hand side of `w' = h`.
    pub h: OVector<T, D>,
    /// The right-hand side of `s' = -gamma1 e2 + Tanh(e1) - gamma2 s` (9).
    pub s_dot: OVector<T, D>,
    /// Torque `u = gamma1 w` (14), `|u_i| <= gamma1_i` exactly.
    pub u: OVector<T, D>,
    scratch: OVector<T, D>,
}

impl<T: RealField + Copy, D: Dim> Signals<T, D>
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
            tanh_e1: z(),
            tanh_e2: z(),
            h_inertial: z(),
            h_damping: z(),
            h_sign: z(),
            h_direct: z(),
            h: z(),
            s_dot: z(),
            u: z(),
            scratch: z(),
        }
    }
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
    if finite_slice(m.as_slice()) {
        Ok(())
    } else {
        Err(Error::NonFinite { input })
    }
}

/// Checks sizes and finiteness of every input, in the order q, q', qd, qd', M, Mdot.
///
/// # Errors
/// The first [`Error::DimensionMismatch`] or [`Error::NonFinite`] found.
pub fn validate<T: RealField + Copy, D: Dim>(
    sample: &Sample<'_, T, D>,
    n: usize,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    check_vector(sample.q, n, Input::Q)?;
    check_vector(sample.q_dot, n, Input::QDot)?;
    check_vector(sample.qd, n, Input::Qd)?;
    check_vector(sample.qd_dot, n, Input::QdDot)?;
    check_matrix(sample.m, n, Input::M)?;
    check_matrix(sample.m_dot, n, Input::MDot)
}

/// Checks a caller-supplied state: sizes and finiteness (entries outside `[-1, 1]` are
/// allowed and clamped by the users of the state).
///
/// # Errors
/// [`Error::DimensionMismatch`] or [`Error::NonFinite`] with [`Input::State`].
pub fn validate_state<T: RealField + Copy, D: Dim>(
    state: &State<T, D>,
    n: usize,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D>,
{
    check_vector(&state.w, n, Input::State)?;
    check_vector(&state.s, n, Input::State)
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
    finite_slice(v.as_slice())
}

/// Whether every entry is finite, without an early exit: the sensor data are finite in
/// every update that matters, and a fold over the contiguous storage vectorises where
/// `Iterator::all`'s short-circuit over nalgebra's strided iterator did not (at n = 7 the
/// six inputs hold 126 numbers: it was 30 % of a checked update).
#[inline]
pub(crate) fn finite_slice<T: RealField + Copy>(v: &[T]) -> bool {
    v.iter().fold(true, |ok, x| ok & x.is_finite())
}

/// Evaluates every signal of the law at `state` for already validated inputs
/// (see [`validate`]); `state` entries are read through a clamp to `[-1, 1]`.
///
/// Allocates nothing: it writes only into `out`.
///
/// # Errors
/// [`Error::Overflow`] when an intermediate signal is not finite although the inputs were.
/// `out` is then partly overwritten; nothing else is changed.
pub fn evaluate<T: RealField + Copy, D: Dim>(
    gains: &Gains<T, D>,
    law: Law,
    state: &State<T, D>,
    sample: &Sample<'_, T, D>,
    out: &mut Signals<T, D>,
) -> Result<(), Error>
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    let a1 = gains.alpha1();
    let a2 = gains.alpha2();
    let a3 = gains.alpha3();
    let g2 = gains.gamma2();
    let beta = gains.beta();
    let g1 = gains.gamma1();

    // (6): e1 = qd - q, e1' = qd' - q'. Only Tanh(e1) enters the law, so an overflow of e1
    // to +-inf is harmless.
    out.e1
        .zip_zip_apply(sample.qd, sample.q, |e, qd, q| *e = qd - q);
    out.e1_dot
        .zip_zip_apply(sample.qd_dot, sample.q_dot, |e, qd, q| *e = qd - q);
    out.tanh_e1.zip_apply(&out.e1, |t, e| *t = tanh(e));
    // (7): e2 = e1' + a1 Tanh(e1) + s.
    for (((e2, &ed), &t1), &s) in out
        .e2
        .iter_mut()
        .zip(out.e1_dot.iter())
        .zip(out.tanh_e1.iter())
        .zip(state.s.iter())
    {
        *e2 = ed + a1 * t1 + clamp_unit(s);
    }
    if !all_finite(&out.e2) {
        return Err(Error::Overflow { signal: Signal::E2 });
    }
    out.tanh_e2.zip_apply(&out.e2, |t, e| *t = tanh(e));

    // The bracket x multiplied by M. Derived: x = a2 Tanh(e2) + (a3 + g2) e2 + a1 Sech2(e1) e2,
    // weighted by G1 before M and unweighted after. Printed: x = a2 Tanh(e2) + (a3 + g2) e2.
    // alpha3 is per joint, `M A3 e2` with `A3 = diag(alpha3_i)` in (15) (docs/lyapunov.md,
    // "Per-joint conditions"); one alpha3 broadcast gives the paper's `M a3 e2` exactly.
    // gamma2 likewise, `M G2 e2` with `G2 = diag(gamma2_i)` from (9) (docs/reproduction.md,
    // "A per-joint gamma2"); the printed law's `g2 M e2` is read as `M G2 e2`.
    let derived = law == Law::Derived;
    for ((((((x, &t2), &e2), &t1), &g), &a3), &g2) in out
        .scratch
        .iter_mut()
        .zip(out.tanh_e2.iter())
        .zip(out.e2.iter())
        .zip(out.tanh_e1.iter())
        .zip(g1.iter())
        .zip(a3.iter())
        .zip(g2.iter())
    {
        let base = a2 * t2 + (a3 + g2) * e2;
        *x = if derived {
            g * (base + a1 * sech2_from_tanh(t1) * e2)
        } else {
            base
        };
    }
    out.h_inertial
        .gemv(T::one(), sample.m, &out.scratch, T::zero());
    if derived {
        out.scratch
            .zip_zip_apply(&out.e2, g1, |z, e2, g| *z = g * e2);
    } else {
        out.scratch.copy_from(&out.e2);
    }
    out.h_damping
        .gemv(-T::one(), sample.m_dot, &out.scratch, T::zero());
    if derived {
        out.h_inertial.zip_apply(g1, |h, g| *h /= g);
        out.h_damping.zip_apply(g1, |h, g| *h /= g);
        out.h_direct.fill(T::zero());
    } else {
        out.h_direct
            .zip_zip_apply(&out.tanh_e1, &out.e2, |h, t1, e2| {
                *h = -(a1 * sech2_from_tanh(t1) * e2);
            });
    }
    out.h_sign.zip_apply(&out.e2, |h, e2| *h = beta * sgn(e2));
    for ((((h, &hi), &hd), &hs), &hx) in out
        .h
        .iter_mut()
        .zip(out.h_inertial.iter())
        .zip(out.h_damping.iter())
        .zip(out.h_sign.iter())
        .zip(out.h_direct.iter())
    {
        *h = hi + hd + hs + hx;
    }
    if !all_finite(&out.h) {
        return Err(Error::Overflow { signal: Signal::H });
    }
    // (9) in s = Tanh(ef): s' = -G1 e2 + Tanh(e1) - G2 s.
    for (((((sd, &e2), &t1), &s), &g), &g2) in out
        .s_dot
        .iter_mut()
        .zip(out.e2.iter())
        .zip(out.tanh_e1.iter())
        .zip(state.s.iter())
        .zip(g1.iter())
        .zip(g2.iter())
    {
        *sd = -(g * e2) + t1 - g2 * clamp_unit(s);
    }
    if !all_finite(&out.s_dot) {
        return Err(Error::Overflow {
            signal: Signal::SDot,
        });
    }
    // (14): u = G1 w, |u_i| <= gamma1_i because |w_i| <= 1 and rounding is monotone.
    out.u
        .zip_zip_apply(g1, &state.w, |u, g, w| *u = g * clamp_unit(w));
    Ok(())
}

/// The projected right-hand side of the state: `w' = h`, `s' = s_dot`, except that a
/// component at its bound (`|.| >= 1`) pushing outward has derivative zero. This is the
/// continuous-time limit of the clamped update and keeps `|w_i|, |s_i| <= 1`.
pub fn projected_derivative<T: RealField + Copy, D: Dim>(
    state: &State<T, D>,
    signals: &Signals<T, D>,
    out: &mut State<T, D>,
) where
    DefaultAllocator: Allocator<D>,
{
    let project = |d: &mut T, x: T, rate: T| {
        *d = if (x >= T::one() && rate > T::zero()) || (x <= -T::one() && rate < T::zero()) {
            T::zero()
        } else {
            rate
        };
    };
    out.w.zip_zip_apply(&state.w, &signals.h, project);
    out.s.zip_zip_apply(&state.s, &signals.s_dot, project);
}
