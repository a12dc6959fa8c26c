//! The controller behind a C handle: one fixed-size `SatRise<T, Const<N>>` for each
//! `n = 1..=7` (no allocator needed), the fault latched at the boundary, and the operations
//! the `extern "C"` functions share between `f64` and `f32`.

use satrise_core::nalgebra::{Const, SMatrix, SVector};
use satrise_core::{
    Bounds, Check, ConditionReport, DesignSpec, Error, GainError, Gains, Law, Mode, SSatRise,
    Sample, SatRise, check_conditions, design_gains,
};

use crate::status::{FfiError, SatriseArg, SatriseParam, condition};
use crate::types::{
    CheckTuple, Real, SATRISE_CHECKS, SATRISE_MAX_DOF, SatriseF32, SatriseF64, SatriseMode,
};

/// A controller of one of the supported sizes.
#[derive(Debug, Clone)]
pub(crate) enum AnyN<T: Real> {
    N1(SSatRise<T, 1>),
    N2(SSatRise<T, 2>),
    N3(SSatRise<T, 3>),
    N4(SSatRise<T, 4>),
    N5(SSatRise<T, 5>),
    N6(SSatRise<T, 6>),
    N7(SSatRise<T, 7>),
}

/// Runs `$body` with `$c` bound to the fixed-size controller inside `$any`.
macro_rules! dispatch {
    ($any:expr, $c:ident => $body:expr) => {
        match $any {
            AnyN::N1($c) => $body,
            AnyN::N2($c) => $body,
            AnyN::N3($c) => $body,
            AnyN::N4($c) => $body,
            AnyN::N5($c) => $body,
            AnyN::N6($c) => $body,
            AnyN::N7($c) => $body,
        }
    };
}

/// Runs `$body` with the constant `$N` equal to `$n` (in `1..=SATRISE_MAX_DOF`), or `$else`.
macro_rules! with_dof {
    ($n:expr, $N:ident => $body:expr, else $other:expr) => {
        match $n {
            1 => {
                const $N: usize = 1;
                $body
            }
            2 => {
                const $N: usize = 2;
                $body
            }
            3 => {
                const $N: usize = 3;
                $body
            }
            4 => {
                const $N: usize = 4;
                $body
            }
            5 => {
                const $N: usize = 5;
                $body
            }
            6 => {
                const $N: usize = 6;
                $body
            }
            7 => {
                const $N: usize = 7;
                $body
            }
            _ => $other,
        }
    };
}

macro_rules! impl_from {
    ($($n:literal => $v:ident),*) => {$(
        impl<T: Real> From<SSatRise<T, $n>> for AnyN<T> {
            fn from(c: SSatRise<T, $n>) -> Self {
                Self::$v(c)
            }
        }
    )*};
}
impl_from!(1 => N1, 2 => N2, 3 => N3, 4 => N4, 5 => N5, 6 => N6, 7 => N7);

/// What a C controller storage holds once initialised. `magic` comes first so that it can
/// be read before the rest is trusted.
#[repr(C)]
#[derive(Debug, Clone)]
pub(crate) struct Handle<T: Real> {
    magic: u64,
    /// Allocated by `create` (only such handles may be destroyed).
    #[cfg_attr(not(feature = "alloc"), allow(dead_code))]
    heap: bool,
    ctrl: AnyN<T>,
    /// The error latched at the boundary (any refused update, including the ones the core
    /// never saw: NULL pointers and a wrong `n`).
    fault: Option<FfiError>,
}

// The storage types of the header are large and aligned enough for the handles.
const _: () = assert!(size_of::<Handle<f64>>() <= size_of::<SatriseF64>());
const _: () = assert!(align_of::<Handle<f64>>() <= align_of::<SatriseF64>());
const _: () = assert!(size_of::<Handle<f32>>() <= size_of::<SatriseF32>());
const _: () = assert!(align_of::<Handle<f32>>() <= align_of::<SatriseF32>());

/// The six input arrays of an update (caller-owned; lengths `n`, `n`, `n`, `n`, `n*n`,
/// `n*n`; matrices row-major; no alignment needed).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inputs<T> {
    pub(crate) q: *const T,
    pub(crate) q_dot: *const T,
    pub(crate) qd: *const T,
    pub(crate) qd_dot: *const T,
    pub(crate) m: *const T,
    pub(crate) m_dot: *const T,
}

/// The law of a `law` argument.
pub(crate) fn parse_law(law: u32) -> Result<Law, FfiError> {
    match law {
        0 => Ok(Law::Derived),
        1 => Ok(Law::AsPrinted),
        other => Err(FfiError::BadLaw(other)),
    }
}

/// Reads `N` values.
///
/// # Safety
/// `p` is valid for reads of `N` values of `T` (no alignment needed).
unsafe fn read_vec<T: Real, const N: usize>(p: *const T) -> SVector<T, N> {
    SVector::from_fn(|i, _| {
        // SAFETY: i < N and `p` is valid for N reads (the caller's contract).
        unsafe { p.add(i).read_unaligned() }
    })
}

/// Reads an `N x N` row-major matrix.
///
/// # Safety
/// `p` is valid for reads of `N * N` values of `T` (no alignment needed).
unsafe fn read_mat<T: Real, const N: usize>(p: *const T) -> SMatrix<T, N, N> {
    SMatrix::from_fn(|i, j| {
        // SAFETY: i, j < N so i * N + j < N * N, and `p` is valid for N * N reads.
        unsafe { p.add(i * N + j).read_unaligned() }
    })
}

/// Writes `values` to `out`.
///
/// # Safety
/// `out` is valid for writes of `values.len()` values of `T` (no alignment needed).
unsafe fn write_all<'a, T: Real>(out: *mut T, values: impl Iterator<Item = &'a T>) {
    for (i, &x) in values.enumerate() {
        // SAFETY: i < values.len() and `out` is valid for that many writes.
        unsafe { out.add(i).write_unaligned(x) };
    }
}

/// Writes `count` zeros to `out` unless it is NULL.
///
/// # Safety
/// `out` is NULL or valid for writes of `count` values of `T`.
unsafe fn write_zeros<T: Real>(out: *mut T, count: usize) {
    if out.is_null() {
        return;
    }
    for i in 0..count {
        // SAFETY: i < count and `out` is valid for `count` writes.
        unsafe { out.add(i).write_unaligned(T::zero()) };
    }
}

/// One checked update of a fixed-size controller; the torque is written on success only.
///
/// # Safety
/// The inputs are valid for their `N`-sized reads and `u` for `N` writes.
unsafe fn update_n<T: Real, const N: usize>(
    c: &mut SSatRise<T, N>,
    inp: &Inputs<T>,
    dt: T,
    u: *mut T,
) -> Result<(), Error> {
    // SAFETY: the caller guarantees each of the six pointers is valid for its reads.
    let q = unsafe { read_vec::<T, N>(inp.q) };
    // SAFETY: as above.
    let q_dot = unsafe { read_vec::<T, N>(inp.q_dot) };
    // SAFETY: as above.
    let qd = unsafe { read_vec::<T, N>(inp.qd) };
    // SAFETY: as above.
    let qd_dot = unsafe { read_vec::<T, N>(inp.qd_dot) };
    // SAFETY: as above (N * N values).
    let m = unsafe { read_mat::<T, N>(inp.m) };
    // SAFETY: as above (N * N values).
    let m_dot = unsafe { read_mat::<T, N>(inp.m_dot) };
    let sample = Sample {
        q: &q,
        q_dot: &q_dot,
        qd: &qd,
        qd_dot: &qd_dot,
        m: &m,
        m_dot: &m_dot,
    };
    c.update(&sample, dt)?;
    // SAFETY: `u` is valid for N writes; the torque has N entries. Every input was read
    // above, so `u` may alias them.
    unsafe { write_all(u, c.torque().iter()) };
    Ok(())
}

/// Core gains of `N` joints from the C struct (only its first `N` gamma1 entries).
fn core_gains<T: Real, const N: usize>(g: &T::CGains) -> Result<Gains<T, Const<N>>, GainError> {
    let (_, [a1, a2, a3], gamma1, [g2, beta]) = T::gains_fields(g);
    let v = SVector::<T, N>::from_fn(|i, _| gamma1.get(i).copied().unwrap_or_else(T::zero));
    Gains::new(a1, a2, a3, v, g2, beta)
}

/// [`core_gains`] with one alpha3 per joint (`Gains::with_alpha3`): the first `N` entries of
/// `alpha3`; the struct's own `alpha3` is not used.
fn core_gains_alpha3<T: Real, const N: usize>(
    g: &T::CGains,
    alpha3: &[T; SATRISE_MAX_DOF],
) -> Result<Gains<T, Const<N>>, GainError> {
    let (_, [a1, a2, _], gamma1, [g2, beta]) = T::gains_fields(g);
    let at = |v: &[T; SATRISE_MAX_DOF], i: usize| v.get(i).copied().unwrap_or_else(T::zero);
    let v = SVector::<T, N>::from_fn(|i, _| at(&gamma1, i));
    let a3 = SVector::<T, N>::from_fn(|i, _| at(alpha3, i));
    Gains::new(a1, a2, at(alpha3, 0), v, g2, beta)?.with_alpha3(a3)
}

/// The C struct of core gains.
fn c_gains<T: Real, const N: usize>(g: &Gains<T, Const<N>>) -> T::CGains {
    let mut gamma1 = [T::zero(); SATRISE_MAX_DOF];
    for (dst, &src) in gamma1.iter_mut().zip(g.gamma1().iter()) {
        *dst = src;
    }
    T::make_gains(
        N,
        // The C struct holds one alpha3; the gains the C ABI builds and designs have one
        // (`per_joint_alpha3 = false` in `design`), so every entry equals this one.
        [g.alpha1(), g.alpha2(), g.alpha3_max()],
        gamma1,
        // One gamma2 likewise: the ABI's gains are built from one number (broadcast).
        g.gamma2_max(),
        g.beta(),
    )
}

/// The C tuples of core checks (a shorter C array keeps the first ones).
fn c_checks<T: Real, const K: usize>(src: &[Check<T>]) -> [CheckTuple<T>; K] {
    let filler = (crate::SatriseCondition::Other, T::zero(), T::zero(), false);
    let mut out = [filler; K];
    for (dst, c) in out.iter_mut().zip(src.iter()) {
        *dst = (condition(c.condition), c.lhs, c.rhs, c.holds());
    }
    out
}

/// The C struct of a core report.
fn c_report<T: Real>(r: &ConditionReport<T>) -> T::CReport {
    let h = &r.hurwitz;
    T::make_report(
        c_checks::<T, SATRISE_CHECKS>(&r.checks),
        [r.lambda, r.gamma_a, r.gamma_b, r.gamma1_min, r.gamma1_max],
        [r.uniform_gamma1, r.all_hold(), r.all_hold_and_hurwitz()],
        (
            h.joint,
            h.gamma1,
            h.coefficients,
            c_checks::<T, 2>(&h.checks),
            h.holds(),
            h.relative_margin(),
        ),
    )
}

/// Does not compile unless the C report holds every check of the core's report (the core
/// adding one must extend the ABI, not be cut off silently).
#[allow(dead_code)]
fn c_report_holds_every_core_check<T: Real>(
    r: &ConditionReport<T>,
) -> [&[Check<T>; SATRISE_CHECKS]; 1] {
    let _: &[Check<T>; 2] = &r.hurwitz.checks;
    [&r.checks]
}

fn core_bounds<T: Real>(b: &T::CBounds) -> Bounds<T> {
    let [m_lower, zeta_nd1, zeta_nd2] = T::bounds_fields(b);
    Bounds {
        m_lower,
        zeta_nd1,
        zeta_nd2,
    }
}

fn gain_dof(got: usize) -> FfiError {
    FfiError::GainDof {
        param: SatriseParam::Dof,
        got,
    }
}

impl<T: Real> Handle<T> {
    /// A controller in Idle from the C gains.
    pub(crate) fn new(g: &T::CGains, law: u32, heap: bool) -> Result<Self, FfiError> {
        Self::with_alpha3(g, None, law, heap)
    }

    /// A controller in Idle from the C gains, with one alpha3 per joint when `alpha3` is
    /// given (its first `n` entries; the struct's `alpha3` is then not used).
    pub(crate) fn with_alpha3(
        g: &T::CGains,
        alpha3: Option<&[T; SATRISE_MAX_DOF]>,
        law: u32,
        heap: bool,
    ) -> Result<Self, FfiError> {
        let law = parse_law(law)?;
        let (n, ..) = T::gains_fields(g);
        let ctrl: AnyN<T> = with_dof!(n, N => {
            let gains = match alpha3 {
                None => core_gains::<T, N>(g),
                Some(a3) => core_gains_alpha3::<T, N>(g, a3),
            }
            .map_err(FfiError::Gain)?;
            SatRise::new(gains, law).into()
        }, else return Err(gain_dof(n)));
        Ok(Self {
            magic: T::MAGIC,
            heap,
            ctrl,
            fault: None,
        })
    }

    /// Number of joints.
    pub(crate) fn dof(&self) -> usize {
        dispatch!(&self.ctrl, c => c.dof())
    }

    /// The mode, Faulted for a fault latched at the boundary.
    pub(crate) fn mode(&self) -> SatriseMode {
        if self.fault.is_some() {
            return SatriseMode::Faulted;
        }
        match dispatch!(&self.ctrl, c => c.mode()) {
            Mode::Idle => SatriseMode::Idle,
            Mode::Running => SatriseMode::Running,
            Mode::Faulted => SatriseMode::Faulted,
        }
    }

    /// The latched fault.
    pub(crate) fn fault(&self) -> Option<FfiError> {
        self.fault
    }

    /// Whether `create` allocated it.
    #[cfg(feature = "alloc")]
    pub(crate) fn on_heap(&self) -> bool {
        self.heap
    }

    /// Back to Idle, clearing any fault.
    pub(crate) fn reset(&mut self) {
        dispatch!(&mut self.ctrl, c => c.reset());
        self.fault = None;
    }

    /// Latches `e` unless a fault is latched already (the first cause is kept).
    pub(crate) fn latch(&mut self, e: FfiError) {
        if self.fault.is_none() {
            self.fault = Some(e);
        }
    }

    /// The torque to apply now (zero unless running) into `u`.
    ///
    /// # Safety
    /// `u` is NULL or valid for `n` writes.
    pub(crate) unsafe fn torque(&self, n: usize, u: *mut T) -> Result<(), FfiError> {
        let dof = self.dof();
        if u.is_null() {
            return Err(FfiError::Null(SatriseArg::Torque));
        }
        if n != dof {
            // SAFETY: `u` is valid for n writes and min(n, dof) <= n.
            unsafe { write_zeros(u, n.min(dof)) };
            return Err(FfiError::WrongDof {
                expected: dof,
                got: n,
            });
        }
        if self.fault.is_some() {
            // SAFETY: `u` is valid for n = dof writes.
            unsafe { write_zeros(u, dof) };
        } else {
            // SAFETY: `u` is valid for n = dof writes, the torque has dof entries.
            dispatch!(&self.ctrl, c => unsafe { write_all(u, c.torque().iter()) });
        }
        Ok(())
    }

    /// One checked update through the boundary: on any error the fault is latched and the
    /// first `min(n, dof)` entries of `u` (if not NULL) are zero.
    ///
    /// # Safety
    /// Every non-NULL input pointer is valid for its `n`- or `n*n`-sized reads and `u` for
    /// `n` writes.
    pub(crate) unsafe fn update(
        &mut self,
        n: usize,
        inp: &Inputs<T>,
        dt: T,
        u: *mut T,
    ) -> Result<(), FfiError> {
        // SAFETY: forwarded contract.
        let result = unsafe { self.try_update(n, inp, dt, u) };
        if let Err(e) = result {
            self.latch(e);
            // SAFETY: `u` is NULL or valid for n writes, min(n, dof) <= n.
            unsafe { write_zeros(u, n.min(self.dof())) };
        }
        result
    }

    /// # Safety
    /// As [`Handle::update`].
    unsafe fn try_update(
        &mut self,
        n: usize,
        inp: &Inputs<T>,
        dt: T,
        u: *mut T,
    ) -> Result<(), FfiError> {
        if self.fault.is_some() {
            return Err(FfiError::Core(Error::Faulted));
        }
        for (p, arg) in [
            (inp.q, SatriseArg::Q),
            (inp.q_dot, SatriseArg::QDot),
            (inp.qd, SatriseArg::Qd),
            (inp.qd_dot, SatriseArg::QdDot),
            (inp.m, SatriseArg::M),
            (inp.m_dot, SatriseArg::MDot),
        ] {
            if p.is_null() {
                return Err(FfiError::Null(arg));
            }
        }
        if u.is_null() {
            return Err(FfiError::Null(SatriseArg::Torque));
        }
        let dof = self.dof();
        if n != dof {
            return Err(FfiError::WrongDof {
                expected: dof,
                got: n,
            });
        }
        // SAFETY: every pointer is non-NULL and, by the caller's contract, valid for its
        // reads (n = N values, n * n for the matrices) and `u` for n = N writes.
        dispatch!(&mut self.ctrl, c => unsafe { update_n(c, inp, dt, u) }).map_err(FfiError::Core)
    }
}

/// The handle in `storage`, checked for NULL, alignment and the magic tag.
///
/// # Safety
/// `storage` is NULL or points to memory of at least `size_of::<T::Storage>()` bytes that
/// was initialised by this library or holds bytes whose first word is not the magic tag,
/// and no other reference to it is live.
pub(crate) unsafe fn handle_mut<'a, T: Real>(
    storage: *mut T::Storage,
) -> Result<&'a mut Handle<T>, FfiError> {
    // SAFETY: forwarded contract; the exclusive reference is then sound.
    unsafe { check_storage::<T>(storage)? };
    // SAFETY: the tag says `init` wrote a `Handle<T>` here (aligned, checked above).
    Ok(unsafe { &mut *storage.cast::<Handle<T>>() })
}

/// As [`handle_mut`] for shared access.
///
/// # Safety
/// As [`handle_mut`], except that only shared references may be live.
pub(crate) unsafe fn handle_ref<'a, T: Real>(
    storage: *const T::Storage,
) -> Result<&'a Handle<T>, FfiError> {
    // SAFETY: forwarded contract.
    unsafe { check_storage::<T>(storage.cast_mut())? };
    // SAFETY: the tag says `init` wrote a `Handle<T>` here (aligned, checked above).
    Ok(unsafe { &*storage.cast::<Handle<T>>() })
}

/// NULL, alignment and magic-tag checks.
///
/// # Safety
/// As [`handle_mut`].
unsafe fn check_storage<T: Real>(storage: *mut T::Storage) -> Result<(), FfiError> {
    if storage.is_null() {
        return Err(FfiError::Null(SatriseArg::Controller));
    }
    if !storage.cast::<Handle<T>>().is_aligned() {
        return Err(FfiError::Misaligned);
    }
    // SAFETY: non-NULL, aligned for Handle<T> (hence for u64), and the storage is at least
    // one word long.
    let magic = unsafe { storage.cast::<u64>().read() };
    if magic == T::MAGIC {
        Ok(())
    } else {
        Err(FfiError::NotInitialized)
    }
}

/// Initialises `storage` with a controller from `gains`. On error the storage holds no
/// controller (its tag is cleared when the storage pointer is usable).
///
/// # Safety
/// `storage` is NULL or valid for writes of one `T::Storage`; `gains` is NULL or valid for
/// a read of one `T::CGains` (no alignment needed).
pub(crate) unsafe fn init<T: Real>(
    storage: *mut T::Storage,
    gains: *const T::CGains,
    law: u32,
    heap: bool,
) -> Result<(), FfiError> {
    // SAFETY: forwarded contract; no alpha3 array is read.
    unsafe { init_alpha3::<T>(storage, gains, None, law, heap) }
}

/// Reads the per-joint alpha3 array of `satrise_*_init_alpha3`: `n` values, the gains' `n`
/// in `1..=SATRISE_MAX_DOF` (else `GAIN_DIMENSION` naming the number of joints) and `n` equal
/// to it (else `GAIN_DIMENSION` naming alpha3).
///
/// # Safety
/// `alpha3` is NULL or valid for `n` reads (no alignment needed).
pub(crate) unsafe fn read_alpha3<T: Real>(
    gains_n: usize,
    n: usize,
    alpha3: *const T,
) -> Result<[T; SATRISE_MAX_DOF], FfiError> {
    if alpha3.is_null() {
        return Err(FfiError::Null(SatriseArg::Alpha3));
    }
    if !(1..=SATRISE_MAX_DOF).contains(&gains_n) {
        return Err(gain_dof(gains_n));
    }
    if n != gains_n {
        return Err(FfiError::Gain(GainError::DimensionMismatch {
            param: satrise_core::Param::Alpha3,
            expected: gains_n,
            got: n,
        }));
    }
    let mut out = [T::zero(); SATRISE_MAX_DOF];
    for (i, dst) in out.iter_mut().enumerate().take(n) {
        // SAFETY: i < n and `alpha3` is valid for n reads (the caller's contract).
        *dst = unsafe { alpha3.add(i).read_unaligned() };
    }
    Ok(out)
}

/// [`init`] with one alpha3 per joint: `alpha3` is `Some((n, array))`, checked by
/// [`read_alpha3`] against the gains' `n`.
///
/// # Safety
/// As [`init`]; the array is NULL or valid for its `n` reads.
pub(crate) unsafe fn init_alpha3<T: Real>(
    storage: *mut T::Storage,
    gains: *const T::CGains,
    alpha3: Option<(usize, *const T)>,
    law: u32,
    heap: bool,
) -> Result<(), FfiError> {
    if storage.is_null() {
        return Err(FfiError::Null(SatriseArg::Controller));
    }
    if !storage.cast::<Handle<T>>().is_aligned() {
        return Err(FfiError::Misaligned);
    }
    let handle = if gains.is_null() {
        Err(FfiError::Null(SatriseArg::Gains))
    } else {
        // SAFETY: non-NULL and valid for one read (the caller's contract).
        let g = unsafe { gains.read_unaligned() };
        let (gains_n, ..) = T::gains_fields(&g);
        match alpha3 {
            None => Handle::<T>::new(&g, law, heap),
            // SAFETY: forwarded contract.
            Some((n, p)) => unsafe { read_alpha3::<T>(gains_n, n, p) }
                .and_then(|a3| Handle::<T>::with_alpha3(&g, Some(&a3), law, heap)),
        }
    };
    match handle {
        Ok(h) => {
            // SAFETY: aligned, valid for writes of a T::Storage, which is at least as large
            // as Handle<T> (asserted at compile time). Whatever was there is not dropped: a
            // Handle owns no resources.
            unsafe { storage.cast::<Handle<T>>().write(h) };
            Ok(())
        }
        Err(e) => {
            // SAFETY: aligned and valid for writes of at least one word.
            unsafe { storage.cast::<u64>().write(0) };
            Err(e)
        }
    }
}

/// Clears the tag of `storage` (NULL and unaligned storage are ignored).
///
/// # Safety
/// `storage` is NULL or valid for a write of one word.
pub(crate) unsafe fn clear_tag<T: Real>(storage: *mut T::Storage) {
    if !storage.is_null() && storage.cast::<u64>().is_aligned() {
        // SAFETY: non-NULL, aligned, valid for one word.
        unsafe { storage.cast::<u64>().write(0) };
    }
}

/// Evaluates the conditions for the C gains and bounds into `out`.
///
/// # Safety
/// Each pointer is NULL or valid for one read (inputs) or write (`out`), no alignment needed.
pub(crate) unsafe fn check<T: Real>(
    gains: *const T::CGains,
    bounds: *const T::CBounds,
    zeta: T,
    gamma_a_fraction: T,
    out: *mut T::CReport,
) -> Result<(), FfiError> {
    if gains.is_null() {
        return Err(FfiError::Null(SatriseArg::Gains));
    }
    if bounds.is_null() {
        return Err(FfiError::Null(SatriseArg::Bounds));
    }
    if out.is_null() {
        return Err(FfiError::Null(SatriseArg::Out));
    }
    // SAFETY: non-NULL, valid for one read.
    let g = unsafe { gains.read_unaligned() };
    // SAFETY: non-NULL, valid for one read.
    let b = core_bounds::<T>(&unsafe { bounds.read_unaligned() });
    let (n, ..) = T::gains_fields(&g);
    let report = with_dof!(n, N => {
        let gains = core_gains::<T, N>(&g).map_err(FfiError::Gain)?;
        check_conditions(&gains, &b, zeta, gamma_a_fraction).map_err(FfiError::Gain)?
    }, else return Err(gain_dof(n)));
    // SAFETY: non-NULL, valid for one write.
    unsafe { out.write_unaligned(c_report(&report)) };
    Ok(())
}

/// `None` for 0, the value otherwise.
fn chosen<T: Real>(x: T) -> Option<T> {
    if x == T::zero() { None } else { Some(x) }
}

/// Designs gains for the `n` torque limits `gamma1` into `out`.
///
/// # Safety
/// `gamma1` is NULL or valid for `n` reads; `spec` NULL or valid for one read, `out` NULL or
/// valid for one write; no alignment needed.
pub(crate) unsafe fn design<T: Real>(
    n: usize,
    gamma1: *const T,
    spec: *const T::CSpec,
    out: *mut T::CDesign,
) -> Result<(), FfiError> {
    if gamma1.is_null() {
        return Err(FfiError::Null(SatriseArg::Gamma1));
    }
    if spec.is_null() {
        return Err(FfiError::Null(SatriseArg::Spec));
    }
    if out.is_null() {
        return Err(FfiError::Null(SatriseArg::Out));
    }
    // SAFETY: non-NULL, valid for one read.
    let (bounds, [zeta, margin, frac, a1, a2, a3, g2, beta]) =
        T::spec_fields(&unsafe { spec.read_unaligned() });
    let mut s = DesignSpec::new(core_bounds::<T>(&bounds));
    s.zeta = chosen(zeta);
    if let Some(m) = chosen(margin) {
        s.margin = m;
    }
    if let Some(f) = chosen(frac) {
        s.gamma_a_fraction = f;
    }
    s.alpha1 = chosen(a1);
    s.alpha2 = chosen(a2);
    s.alpha3 = chosen(a3);
    // The ABI's gains struct has one alpha3 field: the designer chooses one for every joint.
    s.per_joint_alpha3 = false;
    s.gamma2 = chosen(g2);
    s.beta = chosen(beta);
    let result = with_dof!(n, N => {
        // SAFETY: non-NULL and valid for n = N reads.
        let g1 = unsafe { read_vec::<T, N>(gamma1) };
        let d = design_gains(g1, &s).map_err(FfiError::Gain)?;
        T::make_design(c_gains(&d.gains), d.zeta, c_report(&d.report))
    }, else return Err(FfiError::GainDof { param: SatriseParam::Gamma1, got: n }));
    // SAFETY: non-NULL, valid for one write.
    unsafe { out.write_unaligned(result) };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn storage_leaves_room_for_the_core_to_grow() {
        // The words of the header are an ABI constant: the handles fit with headroom.
        let (h64, h32) = (size_of::<Handle<f64>>(), size_of::<Handle<f32>>());
        std::println!("Handle<f64> = {h64} B, Handle<f32> = {h32} B");
        assert!(h64 * 5 / 4 <= size_of::<SatriseF64>());
        assert!(h32 * 5 / 4 <= size_of::<SatriseF32>());
    }
}
