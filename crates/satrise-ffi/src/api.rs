//! The `extern "C"` functions. Each is a thin typed entry point over the generic code of
//! [`crate::handle`]; the `f32` functions behave exactly as their `f64` twins.

use core::ffi::c_char;

use crate::guard;
use crate::handle::{self, Inputs};
use crate::status::{FfiError, SatriseErrorDetail, SatriseStatus, ok_detail, write_detail};
use crate::types::{
    Real, SATRISE_MAX_DOF, SatriseBoundsF32, SatriseBoundsF64, SatriseConditionReportF32,
    SatriseConditionReportF64, SatriseDesignF32, SatriseDesignF64, SatriseDesignSpecF32,
    SatriseDesignSpecF64, SatriseF32, SatriseF64, SatriseGainsF32, SatriseGainsF64, SatriseMode,
};

fn status_of(r: Result<(), FfiError>) -> SatriseStatus {
    match r {
        Ok(()) => SatriseStatus::Ok,
        Err(e) => e.status(),
    }
}

/// The status of `r`, with its detail written through `err` (NULL allowed).
///
/// # Safety
/// `err` is NULL or valid for one write.
unsafe fn reported(r: Result<(), FfiError>, err: *mut SatriseErrorDetail) -> SatriseStatus {
    match r {
        Ok(()) => {
            if !err.is_null() {
                // SAFETY: non-NULL, valid for one write (the caller's contract).
                unsafe { err.write_unaligned(ok_detail()) };
            }
            SatriseStatus::Ok
        }
        Err(e) => {
            // SAFETY: forwarded contract.
            unsafe { write_detail(err, &e) };
            e.status()
        }
    }
}

/// # Safety
/// As [`satrise_f64_init`].
unsafe fn init_entry<T: Real>(
    storage: *mut T::Storage,
    gains: *const T::CGains,
    law: u32,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: forwarded contract.
    let r = guard(|| unsafe { handle::init::<T>(storage, gains, law, false) });
    // SAFETY: forwarded contract.
    unsafe { reported(r, err) }
}

/// # Safety
/// As [`satrise_f64_init_alpha3`].
unsafe fn init_alpha3_entry<T: Real>(
    storage: *mut T::Storage,
    gains: *const T::CGains,
    n: usize,
    alpha3: *const T,
    law: u32,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: forwarded contract.
    let r = guard(|| unsafe {
        handle::init_alpha3::<T>(storage, gains, Some((n, alpha3)), law, false)
    });
    // SAFETY: forwarded contract.
    unsafe { reported(r, err) }
}

/// # Safety
/// As [`satrise_f64_create`].
#[cfg(feature = "alloc")]
unsafe fn create_entry<T: Real>(
    gains: *const T::CGains,
    law: u32,
    out: *mut *mut T::Storage,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    use alloc::boxed::Box;
    let r = guard(|| {
        if out.is_null() {
            return Err(FfiError::Null(crate::SatriseArg::Out));
        }
        let storage = Box::into_raw(Box::new(T::empty_storage()));
        // SAFETY: `storage` is a fresh, aligned allocation of one T::Storage; `gains` is
        // forwarded.
        match unsafe { handle::init::<T>(storage, gains, law, true) } {
            Ok(()) => {
                // SAFETY: `out` is non-NULL and valid for one write (the caller's contract).
                unsafe { out.write_unaligned(storage) };
                Ok(())
            }
            Err(e) => {
                // SAFETY: `storage` came from Box::into_raw above and is not used again.
                drop(unsafe { Box::from_raw(storage) });
                // SAFETY: as above.
                unsafe { out.write_unaligned(core::ptr::null_mut()) };
                Err(e)
            }
        }
    });
    // SAFETY: forwarded contract.
    unsafe { reported(r, err) }
}

/// # Safety
/// As [`satrise_f64_destroy`].
#[cfg(feature = "alloc")]
unsafe fn destroy_entry<T: Real>(ctrl: *mut T::Storage) {
    use alloc::boxed::Box;
    let _ = guard(|| {
        // SAFETY: forwarded contract.
        let h = unsafe { handle::handle_mut::<T>(ctrl) }?;
        if h.on_heap() {
            // SAFETY: a heap handle was allocated by `create_entry` with Box::into_raw of a
            // T::Storage; the tag is cleared first so that a stale copy reads as invalid.
            unsafe {
                handle::clear_tag::<T>(ctrl);
                drop(Box::from_raw(ctrl));
            }
        }
        Ok(())
    });
}

/// # Safety
/// As [`satrise_f64_update`].
#[allow(clippy::too_many_arguments)]
unsafe fn update_entry<T: Real>(
    ctrl: *mut T::Storage,
    n: usize,
    inp: Inputs<T>,
    dt: T,
    u: *mut T,
) -> SatriseStatus {
    let r = guard(|| {
        // SAFETY: forwarded contract.
        let h = unsafe { handle::handle_mut::<T>(ctrl) }?;
        // SAFETY: forwarded contract.
        unsafe { h.update(n, &inp, dt, u) }
    });
    if let Err(e) = r {
        // SAFETY: forwarded contract (the reference of the closure has ended).
        match unsafe { handle::handle_mut::<T>(ctrl) } {
            Ok(h) => h.latch(e),
            Err(_) if !u.is_null() => {
                // No controller: still the safe output, within the caller's n entries.
                for i in 0..n.min(SATRISE_MAX_DOF) {
                    // SAFETY: i < n and `u` is valid for n writes.
                    unsafe { u.add(i).write_unaligned(T::zero()) };
                }
            }
            Err(_) => {}
        }
    }
    status_of(r)
}

/// # Safety
/// As [`satrise_f64_reset`].
unsafe fn reset_entry<T: Real>(ctrl: *mut T::Storage) -> SatriseStatus {
    status_of(guard(|| {
        // SAFETY: forwarded contract.
        unsafe { handle::handle_mut::<T>(ctrl) }.map(handle::Handle::reset)
    }))
}

/// # Safety
/// As [`satrise_f64_mode`].
unsafe fn mode_entry<T: Real>(ctrl: *const T::Storage) -> SatriseMode {
    guard(|| {
        // SAFETY: forwarded contract.
        unsafe { handle::handle_ref::<T>(ctrl) }.map(handle::Handle::mode)
    })
    .unwrap_or(SatriseMode::Invalid)
}

/// # Safety
/// As [`satrise_f64_dof`].
unsafe fn dof_entry<T: Real>(ctrl: *const T::Storage) -> usize {
    guard(|| {
        // SAFETY: forwarded contract.
        unsafe { handle::handle_ref::<T>(ctrl) }.map(handle::Handle::dof)
    })
    .unwrap_or(0)
}

/// # Safety
/// As [`satrise_f64_torque`].
unsafe fn torque_entry<T: Real>(ctrl: *const T::Storage, n: usize, u: *mut T) -> SatriseStatus {
    status_of(guard(|| {
        // SAFETY: forwarded contract.
        let h = unsafe { handle::handle_ref::<T>(ctrl) }?;
        // SAFETY: forwarded contract.
        unsafe { h.torque(n, u) }
    }))
}

/// # Safety
/// As [`satrise_f64_fault`].
unsafe fn fault_entry<T: Real>(
    ctrl: *const T::Storage,
    detail: *mut SatriseErrorDetail,
) -> SatriseStatus {
    let r = guard(|| {
        // SAFETY: forwarded contract.
        let h = unsafe { handle::handle_ref::<T>(ctrl) }?;
        Ok(h.fault())
    });
    let fault = match r {
        Ok(None) => Ok(()),
        Ok(Some(e)) | Err(e) => Err(e),
    };
    // SAFETY: forwarded contract.
    unsafe { reported(fault, detail) }
}

/// # Safety
/// As [`satrise_f64_check_conditions`].
unsafe fn check_entry<T: Real>(
    gains: *const T::CGains,
    bounds: *const T::CBounds,
    zeta: T,
    gamma_a_fraction: T,
    out: *mut T::CReport,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: forwarded contract.
    let r = guard(|| unsafe { handle::check::<T>(gains, bounds, zeta, gamma_a_fraction, out) });
    // SAFETY: forwarded contract.
    unsafe { reported(r, err) }
}

/// # Safety
/// As [`satrise_f64_design`].
unsafe fn design_entry<T: Real>(
    n: usize,
    gamma1: *const T,
    spec: *const T::CSpec,
    out: *mut T::CDesign,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: forwarded contract.
    let r = guard(|| unsafe { handle::design::<T>(n, gamma1, spec, out) });
    // SAFETY: forwarded contract.
    unsafe { reported(r, err) }
}

// ---------------------------------------------------------------------------------------
// Shared.

/// The fixed text of a status code: a static NUL-terminated string, never NULL (a value
/// that is no status gives "not a satrise status code"). Thread-safe.
#[unsafe(no_mangle)]
pub extern "C" fn satrise_status_message(status: i32) -> *const c_char {
    crate::status::status_text(status).as_ptr()
}

/// The library version, a static NUL-terminated string such as "0.1.0".
#[unsafe(no_mangle)]
pub extern "C" fn satrise_version() -> *const c_char {
    const VERSION: &core::ffi::CStr = match core::ffi::CStr::from_bytes_with_nul(
        concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes(),
    ) {
        Ok(v) => v,
        Err(_) => c"unknown",
    };
    VERSION.as_ptr()
}

// ---------------------------------------------------------------------------------------
// f64.

/// Initialises caller-owned storage with an `f64` controller in `SATRISE_MODE_IDLE`
/// (`v(0) = ef(0) = 0`), from validated `gains` and `law` (`SATRISE_LAW_DERIVED` or
/// `SATRISE_LAW_AS_PRINTED`). Allocates nothing. Re-initialising storage is allowed (the
/// old controller is simply overwritten); the storage needs no clean-up.
///
/// Returns `SATRISE_STATUS_OK`, or `NULL_POINTER` (`storage`, `gains`), `MISALIGNED`,
/// `BAD_LAW`, `GAIN_DIMENSION` (`gains->n` outside `1..=SATRISE_MAX_DOF`), `GAIN_NON_FINITE`
/// or `GAIN_OUT_OF_RANGE` (naming the first bad gain). On error the storage holds no
/// controller. `err` (may be NULL) receives the detail.
///
/// # Safety
/// `storage` is NULL or valid for writes of one `SatriseF64`; `gains` NULL or valid for one
/// read; `err` NULL or valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_init(
    storage: *mut SatriseF64,
    gains: *const SatriseGainsF64,
    law: u32,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { init_entry::<f64>(storage, gains, law, err) }
}

/// [`satrise_f64_init`] with one alpha3 per joint (`A3 = diag(alpha3_i)` in (8) and (15), the
/// Rust `Gains::with_alpha3`): `alpha3` holds `n` values, `n` equal to `gains->n`;
/// `gains->alpha3` is not used. The gains of `satrise_f64_design` have one alpha3 for every
/// joint; per-joint values come from `satrise gains` or the Rust and Python designers.
///
/// Returns what [`satrise_f64_init`] returns, and `NULL_POINTER` (`which` =
/// `SATRISE_ARG_ALPHA3`) for a NULL `alpha3`, `GAIN_DIMENSION` (`which` =
/// `SATRISE_PARAM_ALPHA3`, `expected` = `gains->n`, `got` = `n`) when `n` differs from
/// `gains->n`, `GAIN_NON_FINITE` or `GAIN_OUT_OF_RANGE` (`which` = `SATRISE_PARAM_ALPHA3`)
/// for an entry that is not finite and `> 0`.
///
/// # Safety
/// As [`satrise_f64_init`]; `alpha3` is NULL or valid for `n` reads (no alignment needed).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_init_alpha3(
    storage: *mut SatriseF64,
    gains: *const SatriseGainsF64,
    n: usize,
    alpha3: *const f64,
    law: u32,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { init_alpha3_entry::<f64>(storage, gains, n, alpha3, law, err) }
}

/// Marks caller-owned storage as holding no controller (optional: the storage owns no
/// resources). Later calls on it return `SATRISE_STATUS_NOT_INITIALIZED`. NULL is ignored.
///
/// # Safety
/// `storage` is NULL or valid for writes of one `SatriseF64`, not in use by another thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_deinit(storage: *mut SatriseF64) {
    // SAFETY: the same contract.
    unsafe { handle::clear_tag::<f64>(storage) }
}

/// Allocates and initialises an `f64` controller (as [`satrise_f64_init`]) and writes it to
/// `*out` (NULL on error). The only allocation of the library; free it with
/// [`satrise_f64_destroy`]. Not in a build without the `alloc` feature.
///
/// # Safety
/// `gains` NULL or valid for one read; `out` NULL or valid for one write; `err` NULL or
/// valid for one write.
#[cfg(feature = "alloc")]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_create(
    gains: *const SatriseGainsF64,
    law: u32,
    out: *mut *mut SatriseF64,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { create_entry::<f64>(gains, law, out, err) }
}

/// Frees a controller from [`satrise_f64_create`]. NULL, and storage that
/// [`satrise_f64_init`] initialised (caller-owned), are left alone.
///
/// # Safety
/// `ctrl` is NULL, caller-owned storage, or a pointer from `satrise_f64_create` not yet
/// destroyed; no other call on it may run at the same time or follow.
#[cfg(feature = "alloc")]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_destroy(ctrl: *mut SatriseF64) {
    // SAFETY: the same contract.
    unsafe { destroy_entry::<f64>(ctrl) }
}

/// One checked controller update (forward Euler on `(Tanh(v), Tanh(ef))`, the Rust
/// `SatRise::update`), writing the torque `u` with `|u_i| <= gamma1_i`.
///
/// `n` is the number of joints and must equal the controller's; `q`, `q_dot`, `qd`,
/// `qd_dot` and `u` hold `n` values, `m` (`M(q)`) and `m_dot` (`Mdot`) `n*n` values,
/// row-major (`m[i*n + j] = M_ij`). Arrays need no alignment; every input is read before
/// `u` is written, so `u` may alias one. `dt` is the sample period in s.
///
/// Checks, in order: the handle; NULL `q`, `q_dot`, `qd`, `qd_dot`, `m`, `m_dot`, `u`
/// (`NULL_POINTER`, `which` = the `SatriseArg`); `n` (`DIMENSION`); NaN or inf in q, q', qd,
/// qd', M, Mdot, dt (`NON_FINITE`); `dt <= 0` (`NON_POSITIVE_DT`); `M` not symmetric
/// (`NOT_SYMMETRIC`) or not positive definite (`NOT_POSITIVE_DEFINITE`); an overflow inside
/// (`OVERFLOW`). On any error the controller's state is unchanged, it latches
/// `SATRISE_MODE_FAULTED` (the cause is kept for [`satrise_f64_fault`]), the first
/// `min(n, dof)` entries of `u` are set to zero (if `u` is not NULL), and every later update
/// returns `SATRISE_STATUS_FAULTED` with zero torque until [`satrise_f64_reset`].
/// `NULL_POINTER` for `ctrl` itself, `NOT_INITIALIZED` and `MISALIGNED` latch nothing (there
/// is no controller) but still zero `u`.
///
/// No allocation, no lock, no system call.
///
/// # Safety
/// `ctrl` is NULL or storage of a `SatriseF64`, not used by another thread during the call;
/// every non-NULL array is valid for its `n` (or `n*n`) reads, and `u` for `n` writes.
#[allow(clippy::too_many_arguments)]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_update(
    ctrl: *mut SatriseF64,
    n: usize,
    q: *const f64,
    q_dot: *const f64,
    qd: *const f64,
    qd_dot: *const f64,
    m: *const f64,
    m_dot: *const f64,
    dt: f64,
    u: *mut f64,
) -> SatriseStatus {
    let inp = Inputs {
        q,
        q_dot,
        qd,
        qd_dot,
        m,
        m_dot,
    };
    // SAFETY: the same contract.
    unsafe { update_entry::<f64>(ctrl, n, inp, dt, u) }
}

/// Back to `SATRISE_MODE_IDLE` with `v = ef = 0`, clearing any fault.
///
/// # Safety
/// `ctrl` is NULL or storage of a `SatriseF64`, not used by another thread during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_reset(ctrl: *mut SatriseF64) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { reset_entry::<f64>(ctrl) }
}

/// The mode: `IDLE`, `RUNNING`, `FAULTED`, or `INVALID` for NULL or uninitialised storage.
///
/// # Safety
/// `ctrl` is NULL or storage of a `SatriseF64`, not being updated by another thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_mode(ctrl: *const SatriseF64) -> SatriseMode {
    // SAFETY: the same contract.
    unsafe { mode_entry::<f64>(ctrl) }
}

/// The number of joints (0 for NULL or uninitialised storage).
///
/// # Safety
/// As [`satrise_f64_mode`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_dof(ctrl: *const SatriseF64) -> usize {
    // SAFETY: the same contract.
    unsafe { dof_entry::<f64>(ctrl) }
}

/// The torque to apply now into `u` (`n` values): the last update's while running, zero
/// when idle or faulted. `DIMENSION` if `n` differs from the controller's (the first
/// `min(n, dof)` entries are then zero).
///
/// # Safety
/// As [`satrise_f64_mode`]; `u` is NULL or valid for `n` writes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_torque(
    ctrl: *const SatriseF64,
    n: usize,
    u: *mut f64,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { torque_entry::<f64>(ctrl, n, u) }
}

/// The latched fault: `SATRISE_STATUS_OK` when not faulted, otherwise the status of the
/// update that faulted the controller (not `FAULTED`: the first cause), with its detail and
/// message through `detail` (may be NULL). For NULL or uninitialised storage, that error.
///
/// # Safety
/// As [`satrise_f64_mode`]; `detail` is NULL or valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_fault(
    ctrl: *const SatriseF64,
    detail: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { fault_entry::<f64>(ctrl, detail) }
}

/// Evaluates the paper's sufficient conditions (23)-(26) for `gains`, `bounds`, the free
/// constant `zeta > 0` of (24) and the split `gamma_a_fraction` in (0, 1) of (23), into
/// `out`. Errors: `NULL_POINTER`, `GAIN_DIMENSION`, `GAIN_NON_FINITE`, `GAIN_OUT_OF_RANGE`
/// (`which` = the `SatriseParam`). Thread-safe.
///
/// # Safety
/// Each pointer is NULL or valid for one read (`gains`, `bounds`) or write (`out`, `err`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_check_conditions(
    gains: *const SatriseGainsF64,
    bounds: *const SatriseBoundsF64,
    zeta: f64,
    gamma_a_fraction: f64,
    out: *mut SatriseConditionReportF64,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { check_entry::<f64>(gains, bounds, zeta, gamma_a_fraction, out, err) }
}

/// Designs gains for the `n` torque limits `gamma1` (`|u_i| <= gamma1[i]`) that satisfy
/// (25)-(26) with the spec's margin, into `out` (the Rust `design_gains`). Errors:
/// `NULL_POINTER`, `GAIN_DIMENSION` (`n` outside `1..=SATRISE_MAX_DOF`), `GAIN_NON_FINITE`,
/// `GAIN_OUT_OF_RANGE`, `INFEASIBLE` (`which` = the `SatriseCondition` no gains can satisfy
/// with the values fixed in `spec`). Thread-safe.
///
/// # Safety
/// `gamma1` is NULL or valid for `n` reads; `spec` NULL or valid for one read; `out` and
/// `err` NULL or valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f64_design(
    n: usize,
    gamma1: *const f64,
    spec: *const SatriseDesignSpecF64,
    out: *mut SatriseDesignF64,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { design_entry::<f64>(n, gamma1, spec, out, err) }
}

// ---------------------------------------------------------------------------------------
// f32: the same functions in single precision.

/// [`satrise_f64_init`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_init`], for a `SatriseF32` and `SatriseGainsF32`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_init(
    storage: *mut SatriseF32,
    gains: *const SatriseGainsF32,
    law: u32,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { init_entry::<f32>(storage, gains, law, err) }
}

/// [`satrise_f64_init_alpha3`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_init_alpha3`], for a `SatriseF32`, `SatriseGainsF32` and `float` alpha3.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_init_alpha3(
    storage: *mut SatriseF32,
    gains: *const SatriseGainsF32,
    n: usize,
    alpha3: *const f32,
    law: u32,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { init_alpha3_entry::<f32>(storage, gains, n, alpha3, law, err) }
}

/// [`satrise_f64_deinit`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_deinit`], for a `SatriseF32`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_deinit(storage: *mut SatriseF32) {
    // SAFETY: the same contract.
    unsafe { handle::clear_tag::<f32>(storage) }
}

/// [`satrise_f64_create`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_create`].
#[cfg(feature = "alloc")]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_create(
    gains: *const SatriseGainsF32,
    law: u32,
    out: *mut *mut SatriseF32,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { create_entry::<f32>(gains, law, out, err) }
}

/// [`satrise_f64_destroy`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_destroy`].
#[cfg(feature = "alloc")]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_destroy(ctrl: *mut SatriseF32) {
    // SAFETY: the same contract.
    unsafe { destroy_entry::<f32>(ctrl) }
}

/// [`satrise_f64_update`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_update`], with `float` arrays.
#[allow(clippy::too_many_arguments)]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_update(
    ctrl: *mut SatriseF32,
    n: usize,
    q: *const f32,
    q_dot: *const f32,
    qd: *const f32,
    qd_dot: *const f32,
    m: *const f32,
    m_dot: *const f32,
    dt: f32,
    u: *mut f32,
) -> SatriseStatus {
    let inp = Inputs {
        q,
        q_dot,
        qd,
        qd_dot,
        m,
        m_dot,
    };
    // SAFETY: the same contract.
    unsafe { update_entry::<f32>(ctrl, n, inp, dt, u) }
}

/// [`satrise_f64_reset`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_reset`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_reset(ctrl: *mut SatriseF32) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { reset_entry::<f32>(ctrl) }
}

/// [`satrise_f64_mode`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_mode`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_mode(ctrl: *const SatriseF32) -> SatriseMode {
    // SAFETY: the same contract.
    unsafe { mode_entry::<f32>(ctrl) }
}

/// [`satrise_f64_dof`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_dof`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_dof(ctrl: *const SatriseF32) -> usize {
    // SAFETY: the same contract.
    unsafe { dof_entry::<f32>(ctrl) }
}

/// [`satrise_f64_torque`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_torque`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_torque(
    ctrl: *const SatriseF32,
    n: usize,
    u: *mut f32,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { torque_entry::<f32>(ctrl, n, u) }
}

/// [`satrise_f64_fault`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_fault`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_fault(
    ctrl: *const SatriseF32,
    detail: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { fault_entry::<f32>(ctrl, detail) }
}

/// [`satrise_f64_check_conditions`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_check_conditions`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_check_conditions(
    gains: *const SatriseGainsF32,
    bounds: *const SatriseBoundsF32,
    zeta: f32,
    gamma_a_fraction: f32,
    out: *mut SatriseConditionReportF32,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { check_entry::<f32>(gains, bounds, zeta, gamma_a_fraction, out, err) }
}

/// [`satrise_f64_design`] in `f32`.
///
/// # Safety
/// As [`satrise_f64_design`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn satrise_f32_design(
    n: usize,
    gamma1: *const f32,
    spec: *const SatriseDesignSpecF32,
    out: *mut SatriseDesignF32,
    err: *mut SatriseErrorDetail,
) -> SatriseStatus {
    // SAFETY: the same contract.
    unsafe { design_entry::<f32>(n, gamma1, spec, out, err) }
}
