//! Bad input through the C ABI (NULL pointers, NaN and inf, an `M` that is not symmetric
//! positive definite, wrong sizes, `dt <= 0`, bad gains, uninitialised storage) returns the
//! documented status; the controller then latches Faulted with zero torque, keeps the first
//! cause, refuses every update until reset, and works again after it.

#![allow(
    clippy::borrow_as_ptr, // the tests pass references where C passes pointers
    clippy::too_many_arguments,
    clippy::unwrap_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::float_cmp,
    clippy::too_many_lines
)]

use std::ffi::CStr;
use std::ptr::{null, null_mut};

use satrise_ffi::*;

const N: usize = 2;

fn gains() -> SatriseGainsF64 {
    let mut gamma1 = [0.0; SATRISE_MAX_DOF];
    gamma1[0] = 30.0;
    gamma1[1] = 8.0;
    SatriseGainsF64 {
        n: N,
        alpha1: 6.0,
        alpha2: 1.0,
        alpha3: 40.0,
        gamma1,
        gamma2: 40.0,
        beta: 26.0,
    }
}

/// A good sample: the arm 0.3 rad off, M SPD and symmetric, row-major.
#[derive(Clone, Copy)]
struct Arrays {
    q: [f64; N],
    q_dot: [f64; N],
    qd: [f64; N],
    qd_dot: [f64; N],
    m: [f64; N * N],
    m_dot: [f64; N * N],
}

fn good() -> Arrays {
    Arrays {
        q: [0.3, -0.2],
        q_dot: [0.1, 0.0],
        qd: [0.0, 0.0],
        qd_dot: [0.0, 0.0],
        m: [3.9, 0.4, 0.4, 0.2],
        m_dot: [0.01, 0.02, 0.02, 0.0],
    }
}

/// Which pointer of an update to pass as NULL.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Null {
    None,
    Q,
    QDot,
    Qd,
    QdDot,
    M,
    MDot,
    U,
}

fn ptr<T>(a: &[T], null_it: bool) -> *const T {
    if null_it { null() } else { a.as_ptr() }
}

fn update(
    ctrl: *mut SatriseF64,
    n: usize,
    a: &Arrays,
    dt: f64,
    u: &mut [f64; 8],
    null: Null,
) -> SatriseStatus {
    let u_ptr = if null == Null::U {
        null_mut()
    } else {
        u.as_mut_ptr()
    };
    // SAFETY: every array holds at least n (n*n) values for the n used here (n <= 2, or the
    // call is refused before any read: the size check comes first), u holds 8.
    unsafe {
        satrise_f64_update(
            ctrl,
            n,
            ptr(&a.q, null == Null::Q),
            ptr(&a.q_dot, null == Null::QDot),
            ptr(&a.qd, null == Null::Qd),
            ptr(&a.qd_dot, null == Null::QdDot),
            ptr(&a.m, null == Null::M),
            ptr(&a.m_dot, null == Null::MDot),
            dt,
            u_ptr,
        )
    }
}

fn new_ctrl() -> Box<SatriseF64> {
    let mut storage = Box::new(unsafe_zeroed());
    // SAFETY: valid storage and gains, err may be NULL.
    let s = unsafe { satrise_f64_init(&raw mut *storage, &gains(), 0, null_mut()) };
    assert_eq!(s, SatriseStatus::Ok);
    storage
}

/// Storage full of zeros: holds no controller.
fn unsafe_zeroed() -> SatriseF64 {
    // SAFETY: SatriseF64 is plain words; all-zero is a valid value (no controller).
    unsafe { std::mem::zeroed() }
}

fn mode(ctrl: &SatriseF64) -> SatriseMode {
    // SAFETY: valid storage.
    unsafe { satrise_f64_mode(ctrl) }
}

fn torque(ctrl: &SatriseF64) -> [f64; N] {
    let mut u = [f64::NAN; N];
    // SAFETY: valid storage, u holds N values.
    let s = unsafe { satrise_f64_torque(ctrl, N, u.as_mut_ptr()) };
    assert_eq!(s, SatriseStatus::Ok);
    u
}

fn fault(ctrl: &SatriseF64) -> (SatriseStatus, SatriseErrorDetail) {
    // SAFETY: all-zero is a valid detail; it is overwritten.
    let mut d: SatriseErrorDetail = unsafe { std::mem::zeroed() };
    // SAFETY: valid storage and detail.
    let s = unsafe { satrise_f64_fault(ctrl, &raw mut d) };
    assert_eq!(s, d.status);
    (s, d)
}

fn message(d: &SatriseErrorDetail) -> String {
    // SAFETY: the library always NUL-terminates the message within its capacity.
    unsafe { CStr::from_ptr(d.message.as_ptr()) }
        .to_str()
        .unwrap()
        .to_owned()
}

/// Runs one bad update on a running controller and checks everything the docs promise.
fn assert_refused(
    label: &str,
    n: usize,
    a: &Arrays,
    dt: f64,
    null: Null,
    status: SatriseStatus,
    which: u32,
    text: &str,
) {
    let mut ctrl = new_ctrl();
    let mut u = [f64::NAN; 8];
    assert_eq!(
        update(&raw mut *ctrl, N, &good(), 1e-3, &mut u, Null::None),
        SatriseStatus::Ok
    );
    assert_eq!(mode(&ctrl), SatriseMode::Running);
    assert!(
        torque(&ctrl).iter().any(|&x| x != 0.0),
        "{label}: a running torque"
    );

    let mut u = [7.0; 8];
    let got = update(&raw mut *ctrl, n, a, dt, &mut u, null);
    assert_eq!(got, status, "{label}: status");
    if null != Null::U {
        for (i, &x) in u.iter().enumerate().take(n.min(N)) {
            assert_eq!(x, 0.0, "{label}: u[{i}] is the safe output");
        }
        // Nothing written past the caller's n entries.
        assert!(u[n.min(N)..].iter().all(|&x| x == 7.0), "{label}: {u:?}");
    }
    assert_eq!(mode(&ctrl), SatriseMode::Faulted, "{label}: latched");
    assert_eq!(
        torque(&ctrl),
        [0.0; N],
        "{label}: zero torque while faulted"
    );
    let (s, d) = fault(&ctrl);
    assert_eq!(s, status, "{label}: the fault keeps the cause");
    assert_eq!(d.which, which, "{label}: which");
    assert_eq!(message(&d), text, "{label}: message");

    // Latched: a good sample is refused with zero torque, the first cause is kept.
    let mut u = [7.0; 8];
    assert_eq!(
        update(&raw mut *ctrl, N, &good(), 1e-3, &mut u, Null::None),
        SatriseStatus::Faulted,
        "{label}"
    );
    assert_eq!(&u[..N], &[0.0; N], "{label}");
    assert_eq!(fault(&ctrl).0, status, "{label}: still the first cause");

    // SAFETY: valid storage.
    let s = unsafe { satrise_f64_reset(&raw mut *ctrl) };
    assert_eq!(s, SatriseStatus::Ok);
    assert_eq!(mode(&ctrl), SatriseMode::Idle);
    assert_eq!(fault(&ctrl).0, SatriseStatus::Ok);
    assert_eq!(
        update(&raw mut *ctrl, N, &good(), 1e-3, &mut u, Null::None),
        SatriseStatus::Ok,
        "{label}: works after reset"
    );
}

const NON_FINITE_TEXT: &str = "contains a non-finite value (NaN or infinity)";

#[test]
fn null_input_and_output_pointers_return_null_pointer_and_latch() {
    let cases = [
        (Null::Q, SatriseArg::Q, "q"),
        (Null::QDot, SatriseArg::QDot, "q_dot"),
        (Null::Qd, SatriseArg::Qd, "qd"),
        (Null::QdDot, SatriseArg::QdDot, "qd_dot"),
        (Null::M, SatriseArg::M, "m"),
        (Null::MDot, SatriseArg::MDot, "m_dot"),
        (Null::U, SatriseArg::Torque, "u"),
    ];
    for (null, arg, name) in cases {
        assert_refused(
            &format!("NULL {name}"),
            N,
            &good(),
            1e-3,
            null,
            SatriseStatus::NullPointer,
            arg as u32,
            &format!("pointer argument {name} is NULL"),
        );
    }
}

#[test]
fn nan_and_inf_in_each_input_return_non_finite_and_latch() {
    type Poke = fn(&mut Arrays, f64);
    let cases: [(Poke, SatriseArg, &str); 6] = [
        (|a, x| a.q[1] = x, SatriseArg::Q, "q"),
        (|a, x| a.q_dot[0] = x, SatriseArg::QDot, "q'"),
        (|a, x| a.qd[1] = x, SatriseArg::Qd, "qd"),
        (|a, x| a.qd_dot[0] = x, SatriseArg::QdDot, "qd'"),
        (|a, x| a.m[3] = x, SatriseArg::M, "M"),
        (|a, x| a.m_dot[1] = x, SatriseArg::MDot, "Mdot"),
    ];
    for (poke, arg, name) in cases {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut a = good();
            poke(&mut a, bad);
            assert_refused(
                &format!("{bad} in {name}"),
                N,
                &a,
                1e-3,
                Null::None,
                SatriseStatus::NonFinite,
                arg as u32,
                &format!("input {name} {NON_FINITE_TEXT}"),
            );
        }
    }
    for bad in [f64::NAN, f64::INFINITY] {
        assert_refused(
            &format!("dt = {bad}"),
            N,
            &good(),
            bad,
            Null::None,
            SatriseStatus::NonFinite,
            SatriseArg::Dt as u32,
            &format!("input dt {NON_FINITE_TEXT}"),
        );
    }
}

#[test]
fn m_not_symmetric_positive_definite_is_refused_and_latches() {
    let cases = [
        (
            [1.0, 2.0, 2.0, 1.0],
            SatriseStatus::NotPositiveDefinite,
            "M is not positive definite",
        ),
        (
            [-1.0, 0.0, 0.0, -1.0],
            SatriseStatus::NotPositiveDefinite,
            "M is not positive definite",
        ),
        (
            [0.0; 4],
            SatriseStatus::NotPositiveDefinite,
            "M is not positive definite",
        ),
        (
            [3.9, 0.4, 0.0, 0.2],
            SatriseStatus::NotSymmetric,
            "M is not symmetric",
        ),
    ];
    for (m, status, text) in cases {
        let mut a = good();
        a.m = m;
        assert_refused(
            &format!("M = {m:?}"),
            N,
            &a,
            1e-3,
            Null::None,
            status,
            SatriseArg::M as u32,
            text,
        );
    }
}

#[test]
fn wrong_sizes_return_dimension_and_latch() {
    for n in [0, 1, 3, 7, usize::MAX] {
        assert_refused(
            &format!("n = {n}"),
            n,
            &good(),
            1e-3,
            Null::None,
            SatriseStatus::Dimension,
            SatriseArg::N as u32,
            &format!("n = {n} but the controller has 2 joints (arrays of n, matrices of n*n)"),
        );
    }
    // The detail carries both sizes.
    let mut ctrl = new_ctrl();
    let mut u = [0.0; 8];
    update(&raw mut *ctrl, 3, &good(), 1e-3, &mut u, Null::None);
    let (_, d) = fault(&ctrl);
    assert_eq!((d.expected, d.got), (2, 3));
}

#[test]
fn dt_zero_or_negative_returns_non_positive_dt_and_latches() {
    for dt in [0.0, -0.0, -1e-3, -f64::MIN_POSITIVE] {
        assert_refused(
            &format!("dt = {dt}"),
            N,
            &good(),
            dt,
            Null::None,
            SatriseStatus::NonPositiveDt,
            SatriseArg::Dt as u32,
            "dt must be finite and > 0",
        );
    }
}

#[test]
fn null_or_uninitialised_controller_is_refused_and_zeroes_the_output() {
    let mut u = [7.0; 8];
    assert_eq!(
        update(null_mut(), N, &good(), 1e-3, &mut u, Null::None),
        SatriseStatus::NullPointer
    );
    assert_eq!(&u[..N], &[0.0; N]);
    // SAFETY: NULL is allowed everywhere.
    unsafe {
        assert_eq!(satrise_f64_mode(null()), SatriseMode::Invalid);
        assert_eq!(satrise_f64_dof(null()), 0);
        assert_eq!(satrise_f64_reset(null_mut()), SatriseStatus::NullPointer);
        assert_eq!(
            satrise_f64_fault(null(), null_mut()),
            SatriseStatus::NullPointer
        );
    }

    // Zeroed storage, storage after deinit, and f32 storage read as f64 hold no controller.
    let mut zeroed = Box::new(unsafe_zeroed());
    let mut u = [7.0; 8];
    assert_eq!(
        update(&raw mut *zeroed, N, &good(), 1e-3, &mut u, Null::None),
        SatriseStatus::NotInitialized
    );
    assert_eq!(&u[..N], &[0.0; N]);
    assert_eq!(mode(&zeroed), SatriseMode::Invalid);

    let mut ctrl = new_ctrl();
    // SAFETY: valid storage.
    unsafe { satrise_f64_deinit(&raw mut *ctrl) };
    assert_eq!(
        update(&raw mut *ctrl, N, &good(), 1e-3, &mut u, Null::None),
        SatriseStatus::NotInitialized
    );

    let mut g32 = [0.0_f32; SATRISE_MAX_DOF];
    g32[0] = 1.0;
    g32[1] = 1.0;
    let gains32 = SatriseGainsF32 {
        n: 2,
        alpha1: 1.0,
        alpha2: 1.0,
        alpha3: 1.0,
        gamma1: g32,
        gamma2: 1.0,
        beta: 1.0,
    };
    // A SatriseF64-sized buffer, initialised as an f32 controller.
    let mut storage = Box::new(unsafe_zeroed());
    let as32 = (&raw mut *storage).cast::<SatriseF32>();
    // SAFETY: SatriseF64 is larger than SatriseF32 and as aligned.
    let s = unsafe { satrise_f32_init(as32, &gains32, 0, null_mut()) };
    assert_eq!(s, SatriseStatus::Ok);
    assert_eq!(
        update(&raw mut *storage, N, &good(), 1e-3, &mut u, Null::None),
        SatriseStatus::NotInitialized
    );

    // Misaligned storage is refused before it is read.
    let mut words = vec![0_u64; SATRISE_F64_WORDS + 1];
    let odd = words.as_mut_ptr().cast::<u8>().wrapping_add(4);
    #[allow(clippy::cast_ptr_alignment)] // misaligned on purpose
    let odd = odd.cast::<SatriseF64>();
    // SAFETY: the buffer is large enough; the library checks alignment first.
    let s = unsafe { satrise_f64_init(odd, &gains(), 0, null_mut()) };
    assert_eq!(s, SatriseStatus::Misaligned);
}

#[test]
fn bad_gains_and_law_are_refused_at_creation_with_typed_codes() {
    fn init(g: &SatriseGainsF64, law: u32) -> (SatriseStatus, SatriseErrorDetail) {
        let mut storage = Box::new(unsafe_zeroed());
        // SAFETY: all-zero is a valid detail.
        let mut d: SatriseErrorDetail = unsafe { std::mem::zeroed() };
        // SAFETY: valid pointers.
        let s = unsafe { satrise_f64_init(&raw mut *storage, g, law, &raw mut d) };
        assert_eq!(s, d.status);
        if s != SatriseStatus::Ok {
            assert_eq!(mode(&storage), SatriseMode::Invalid, "no controller");
        }
        (s, d)
    }
    let (s, d) = init(&gains(), 0);
    assert_eq!((s, message(&d).as_str()), (SatriseStatus::Ok, ""));

    let mut g = gains();
    g.alpha1 = 0.0;
    let (s, d) = init(&g, 0);
    assert_eq!(s, SatriseStatus::GainOutOfRange);
    assert_eq!(d.which, SatriseParam::Alpha1 as u32);
    assert_eq!(message(&d), "alpha1 must be > 0");

    let mut g = gains();
    g.beta = f64::NAN;
    let (s, d) = init(&g, 0);
    assert_eq!(
        (s, d.which),
        (SatriseStatus::GainNonFinite, SatriseParam::Beta as u32)
    );
    assert_eq!(message(&d), "beta must be finite");

    let mut g = gains();
    g.gamma1[1] = -8.0;
    let (s, d) = init(&g, 0);
    assert_eq!(
        (s, d.which),
        (SatriseStatus::GainOutOfRange, SatriseParam::Gamma1 as u32)
    );

    for n in [0, 8, usize::MAX] {
        let mut g = gains();
        g.n = n;
        let (s, d) = init(&g, 0);
        assert_eq!(s, SatriseStatus::GainDimension, "n = {n}");
        assert_eq!(
            (d.which, d.expected, d.got),
            (SatriseParam::Dof as u32, 7, n)
        );
    }

    let (s, d) = init(&gains(), 2);
    assert_eq!((s, d.got), (SatriseStatus::BadLaw, 2));

    // SAFETY: NULL is allowed.
    unsafe {
        let mut storage = Box::new(unsafe_zeroed());
        assert_eq!(
            satrise_f64_init(&raw mut *storage, null(), 0, null_mut()),
            SatriseStatus::NullPointer
        );
        assert_eq!(
            satrise_f64_init(null_mut(), &gains(), 0, null_mut()),
            SatriseStatus::NullPointer
        );
    }
}

#[test]
fn create_and_destroy_on_the_heap() {
    let mut ctrl: *mut SatriseF64 = null_mut();
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_create(&gains(), 1, &raw mut ctrl, null_mut()) };
    assert_eq!(s, SatriseStatus::Ok);
    assert!(!ctrl.is_null());
    let mut u = [0.0; 8];
    assert_eq!(
        update(ctrl, N, &good(), 1e-3, &mut u, Null::None),
        SatriseStatus::Ok
    );
    assert!(u[0].abs() <= 30.0 && u[1].abs() <= 8.0);
    // SAFETY: from create, destroyed once.
    unsafe { satrise_f64_destroy(ctrl) };

    let mut g = gains();
    g.gamma2 = -1.0;
    let mut out: *mut SatriseF64 = std::ptr::dangling_mut(); // overwritten with NULL
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_create(&g, 0, &raw mut out, null_mut()) };
    assert_eq!(s, SatriseStatus::GainOutOfRange);
    assert!(out.is_null(), "NULL on error");
    // SAFETY: valid pointers; NULL out is refused.
    let s = unsafe { satrise_f64_create(&gains(), 0, null_mut(), null_mut()) };
    assert_eq!(s, SatriseStatus::NullPointer);

    // destroy ignores NULL and caller-owned storage.
    let mut owned = new_ctrl();
    // SAFETY: NULL and init-ed storage are allowed.
    unsafe {
        satrise_f64_destroy(null_mut());
        satrise_f64_destroy(&raw mut *owned);
    }
    assert_eq!(
        mode(&owned),
        SatriseMode::Idle,
        "caller-owned storage untouched"
    );
}

/// `(n, q, m, dt, status)` of one f32 case.
type Case<'a> = (usize, &'a [f32; 2], &'a [f32; 4], f32, SatriseStatus);

#[test]
fn f32_rejects_the_same_bad_inputs() {
    let mut g32 = [0.0_f32; SATRISE_MAX_DOF];
    g32[0] = 30.0;
    g32[1] = 8.0;
    let gains = SatriseGainsF32 {
        n: 2,
        alpha1: 6.0,
        alpha2: 1.0,
        alpha3: 40.0,
        gamma1: g32,
        gamma2: 40.0,
        beta: 26.0,
    };
    let q = [0.3_f32, -0.2];
    let z = [0.0_f32; 2];
    let m = [3.9_f32, 0.4, 0.4, 0.2];
    let bad_m = [1.0_f32, 2.0, 2.0, 1.0];
    let nan = [f32::NAN, 0.0];
    // (n, q, m, dt, status)
    let cases: [Case<'_>; 5] = [
        (2, &nan, &m, 1e-3, SatriseStatus::NonFinite),
        (2, &q, &bad_m, 1e-3, SatriseStatus::NotPositiveDefinite),
        (3, &q, &m, 1e-3, SatriseStatus::Dimension),
        (2, &q, &m, 0.0, SatriseStatus::NonPositiveDt),
        (2, &q, &m, -1.0, SatriseStatus::NonPositiveDt),
    ];
    for (n, qq, mm, dt, status) in cases {
        // SAFETY: all-zero storage is valid (no controller).
        let mut c: Box<SatriseF32> = Box::new(unsafe { std::mem::zeroed() });
        let mut u = [7.0_f32; 8];
        // SAFETY: valid pointers, arrays of 2 and 4 (n = 3 is refused before any read).
        unsafe {
            assert_eq!(
                satrise_f32_init(&raw mut *c, &gains, 0, null_mut()),
                SatriseStatus::Ok
            );
            // One good update first (running, non-zero torque).
            let s = satrise_f32_update(
                &raw mut *c,
                2,
                q.as_ptr(),
                z.as_ptr(),
                z.as_ptr(),
                z.as_ptr(),
                m.as_ptr(),
                m.as_ptr(),
                1e-3,
                u.as_mut_ptr(),
            );
            assert_eq!(s, SatriseStatus::Ok);
            assert!(u[0] != 0.0 && u[0].abs() <= 30.0);
            let s = satrise_f32_update(
                &raw mut *c,
                n,
                qq.as_ptr(),
                z.as_ptr(),
                z.as_ptr(),
                z.as_ptr(),
                mm.as_ptr(),
                m.as_ptr(),
                dt,
                u.as_mut_ptr(),
            );
            assert_eq!(s, status, "f32 n = {n} dt = {dt}");
            assert_eq!(&u[..2], &[0.0; 2]);
            assert_eq!(satrise_f32_mode(&raw const *c), SatriseMode::Faulted);
            let mut t = [7.0_f32; 2];
            satrise_f32_torque(&raw const *c, 2, t.as_mut_ptr());
            assert_eq!(t, [0.0; 2]);
            assert_eq!(satrise_f32_fault(&raw const *c, null_mut()), status);
        }
    }
}

#[test]
fn every_status_has_a_message() {
    for code in 0..=18 {
        // SAFETY: always a static NUL-terminated string.
        let text = unsafe { CStr::from_ptr(satrise_status_message(code)) };
        let text = text.to_str().unwrap();
        assert!(
            !text.is_empty() && text != "not a satrise status code",
            "{code}"
        );
    }
    for code in [-1, 19, i32::MAX, i32::MIN] {
        // SAFETY: as above.
        let text = unsafe { CStr::from_ptr(satrise_status_message(code)) };
        assert_eq!(text.to_str().unwrap(), "not a satrise status code");
    }
    // SAFETY: a static string.
    let v = unsafe { CStr::from_ptr(satrise_version()) };
    assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
}
