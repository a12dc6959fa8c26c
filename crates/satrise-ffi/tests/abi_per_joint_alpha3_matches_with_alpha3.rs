//! `satrise_f64_init_alpha3` / `satrise_f32_init_alpha3`: a controller with one alpha3 per
//! joint through the C ABI gives, for every size n = 1..=7 and both precisions, the torque of
//! the Rust controller built with `Gains::with_alpha3` bit for bit (and differs from the
//! shared-alpha3 controller, so the array is really used); a NULL array, a length other than
//! `gains->n` and a bad entry are refused with the existing codes, naming alpha3, and leave
//! the storage without a controller.

#![allow(
    clippy::borrow_as_ptr, // the tests pass references where C passes pointers
    clippy::unwrap_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::float_cmp,
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation
)]

use std::ffi::CStr;
use std::ptr::{null, null_mut};

use satrise_core::nalgebra::{Const, RealField, SMatrix, SVector};
use satrise_core::{Gains, Law, Sample, SatRise};
use satrise_ffi::*;

/// A deterministic, varied sample at step `k` (as in `abi_matches_the_rust_api_for_every_size`):
/// errors up to a few rad, `M = A A^T + I` SPD, `Mdot` not symmetric.
fn sample_at<const N: usize>(k: usize) -> ([[f64; N]; 4], Vec<f64>, Vec<f64>) {
    let x = |j: usize, i: usize| (1.3 * k as f64 + 0.7 * i as f64 + 2.1 * j as f64).sin();
    let vecs = [0, 1, 2, 3].map(|j| {
        let mut v = [0.0; N];
        for (i, e) in v.iter_mut().enumerate() {
            *e = (if j % 2 == 0 { 2.0 } else { 5.0 }) * x(j, i);
        }
        v
    });
    let a = |i: usize, j: usize| 0.3 * (0.5 * (i * N + j) as f64 + 0.1 * k as f64).cos();
    let mut m = vec![0.0; N * N];
    let mut m_dot = vec![0.0; N * N];
    for i in 0..N {
        for j in 0..N {
            let mut s = if i == j { 1.0 } else { 0.0 };
            for l in 0..N {
                s += a(i, l) * a(j, l);
            }
            m[i * N + j] = s;
            m_dot[i * N + j] = 0.2 * x(4, i * N + j);
        }
    }
    (vecs, m, m_dot)
}

const DT: f64 = 0.05;

fn c_gains(n: usize) -> SatriseGainsF64 {
    let mut gamma1 = [0.0; SATRISE_MAX_DOF];
    for (i, g) in gamma1.iter_mut().enumerate().take(n) {
        *g = 5.0 + 3.0 * i as f64;
    }
    SatriseGainsF64 {
        n,
        alpha1: 2.0,
        alpha2: 1.0,
        // Not used by the per-joint init: the array's values are.
        alpha3: 20.0,
        gamma1,
        gamma2: 20.0,
        beta: 1.0,
    }
}

fn c_gains_f32(n: usize) -> SatriseGainsF32 {
    let g = c_gains(n);
    SatriseGainsF32 {
        n,
        alpha1: g.alpha1 as f32,
        alpha2: g.alpha2 as f32,
        alpha3: g.alpha3 as f32,
        gamma1: g.gamma1.map(|x| x as f32),
        gamma2: g.gamma2 as f32,
        beta: g.beta as f32,
    }
}

/// One alpha3 per joint, all different and none equal to the struct's 20.
fn alpha3_of(n: usize) -> [f64; SATRISE_MAX_DOF] {
    let mut a = [0.0; SATRISE_MAX_DOF];
    for (i, x) in a.iter_mut().enumerate().take(n) {
        *x = 3.0 + 4.5 * i as f64;
    }
    a
}

fn rust_gains<T: RealField + Copy, const N: usize>(g: &SatriseGainsF64) -> Gains<T, Const<N>> {
    let c = |x: f64| satrise_core::nalgebra::convert::<f64, T>(x);
    let a3 = alpha3_of(N);
    Gains::new(
        c(g.alpha1),
        c(g.alpha2),
        c(g.alpha3),
        SVector::from_fn(|i, _| c(g.gamma1[i])),
        c(g.gamma2),
        c(g.beta),
    )
    .unwrap()
    .with_alpha3(SVector::from_fn(|i, _| c(a3[i])))
    .unwrap()
}

/// The Rust torques of 300 updates on the samples, in `T`.
fn rust_torques<T: RealField + Copy, const N: usize>(gains: Gains<T, Const<N>>) -> Vec<[T; N]> {
    let c = |x: f64| satrise_core::nalgebra::convert::<f64, T>(x);
    let mut rust = SatRise::new(gains, Law::Derived);
    (0..300)
        .map(|k| {
            let ([q, q_dot, qd, qd_dot], m, m_dot) = sample_at::<N>(k);
            let v = |a: [f64; N]| SVector::<T, N>::from_fn(|i, _| c(a[i]));
            let (q, q_dot, qd, qd_dot) = (v(q), v(q_dot), v(qd), v(qd_dot));
            let row_major = |a: &[f64]| SMatrix::<T, N, N>::from_fn(|i, j| c(a[i * N + j]));
            let (m, m_dot) = (row_major(&m), row_major(&m_dot));
            let sample = Sample {
                q: &q,
                q_dot: &q_dot,
                qd: &qd,
                qd_dot: &qd_dot,
                m: &m,
                m_dot: &m_dot,
            };
            let u = rust.update(&sample, c(DT)).unwrap().u;
            core::array::from_fn(|i| u[i])
        })
        .collect()
}

fn f64_matches<const N: usize>() {
    let g = c_gains(N);
    let a3 = alpha3_of(N);
    // SAFETY: all-zero storage is valid (no controller).
    let mut ctrl: Box<SatriseF64> = Box::new(unsafe { std::mem::zeroed() });
    // SAFETY: valid pointers, `a3` holds at least N values.
    let s = unsafe { satrise_f64_init_alpha3(&raw mut *ctrl, &g, N, a3.as_ptr(), 0, null_mut()) };
    assert_eq!(s, SatriseStatus::Ok);
    let want = rust_torques::<f64, N>(rust_gains::<f64, N>(&g));
    let shared = rust_torques::<f64, N>(
        rust_gains::<f64, N>(&g)
            .with_alpha3(SVector::from_element(20.0))
            .unwrap(),
    );
    let mut differs = false;
    for (k, want) in want.iter().enumerate() {
        let ([q, q_dot, qd, qd_dot], m, m_dot) = sample_at::<N>(k);
        let mut u = [f64::NAN; N];
        // SAFETY: arrays of N and N*N values, u of N.
        let s = unsafe {
            satrise_f64_update(
                &raw mut *ctrl,
                N,
                q.as_ptr(),
                q_dot.as_ptr(),
                qd.as_ptr(),
                qd_dot.as_ptr(),
                m.as_ptr(),
                m_dot.as_ptr(),
                DT,
                u.as_mut_ptr(),
            )
        };
        assert_eq!(s, SatriseStatus::Ok, "n = {N} step {k}");
        for i in 0..N {
            assert_eq!(
                u[i].to_bits(),
                want[i].to_bits(),
                "n = {N} step {k} joint {i}"
            );
            differs |= u[i] != shared[k][i];
        }
    }
    assert!(
        differs,
        "n = {N}: the per-joint alpha3 changed nothing (a weak test)"
    );
}

fn f32_matches<const N: usize>() {
    let g = c_gains_f32(N);
    let a3 = alpha3_of(N).map(|x| x as f32);
    // SAFETY: all-zero storage is valid (no controller).
    let mut ctrl: Box<SatriseF32> = Box::new(unsafe { std::mem::zeroed() });
    // SAFETY: valid pointers, `a3` holds at least N values.
    let s = unsafe { satrise_f32_init_alpha3(&raw mut *ctrl, &g, N, a3.as_ptr(), 0, null_mut()) };
    assert_eq!(s, SatriseStatus::Ok);
    let want = rust_torques::<f32, N>(rust_gains::<f32, N>(&c_gains(N)));
    for (k, want) in want.iter().enumerate() {
        let ([q, q_dot, qd, qd_dot], m, m_dot) = sample_at::<N>(k);
        let f = |a: [f64; N]| a.map(|x| x as f32);
        let (q, q_dot, qd, qd_dot) = (f(q), f(q_dot), f(qd), f(qd_dot));
        let m: Vec<f32> = m.iter().map(|&x| x as f32).collect();
        let m_dot: Vec<f32> = m_dot.iter().map(|&x| x as f32).collect();
        let mut u = [f32::NAN; N];
        // SAFETY: arrays of N and N*N values, u of N.
        let s = unsafe {
            satrise_f32_update(
                &raw mut *ctrl,
                N,
                q.as_ptr(),
                q_dot.as_ptr(),
                qd.as_ptr(),
                qd_dot.as_ptr(),
                m.as_ptr(),
                m_dot.as_ptr(),
                DT as f32,
                u.as_mut_ptr(),
            )
        };
        assert_eq!(s, SatriseStatus::Ok, "f32 n = {N} step {k}");
        for i in 0..N {
            assert_eq!(
                u[i].to_bits(),
                want[i].to_bits(),
                "f32 n = {N} step {k} joint {i}"
            );
        }
    }
}

#[test]
fn per_joint_alpha3_equals_gains_with_alpha3_for_n_1_to_7_in_f64_and_f32() {
    f64_matches::<1>();
    f64_matches::<2>();
    f64_matches::<3>();
    f64_matches::<4>();
    f64_matches::<5>();
    f64_matches::<6>();
    f64_matches::<7>();
    f32_matches::<1>();
    f32_matches::<2>();
    f32_matches::<3>();
    f32_matches::<4>();
    f32_matches::<5>();
    f32_matches::<6>();
    f32_matches::<7>();
}

/// `satrise_f64_init_alpha3` into fresh storage: its status, the detail, and the mode after.
fn init_f64(g: &SatriseGainsF64, n: usize, a3: *const f64) -> (SatriseErrorDetail, SatriseMode) {
    // SAFETY: all-zero storage and detail are valid.
    let mut ctrl: Box<SatriseF64> = Box::new(unsafe { std::mem::zeroed() });
    // SAFETY: as above.
    let mut d: SatriseErrorDetail = unsafe { std::mem::zeroed() };
    // SAFETY: valid pointers; `a3` is NULL or holds at least n values.
    let s = unsafe { satrise_f64_init_alpha3(&raw mut *ctrl, g, n, a3, 0, &raw mut d) };
    assert_eq!(s, d.status);
    // SAFETY: valid storage.
    let mode = unsafe { satrise_f64_mode(&raw const *ctrl) };
    (d, mode)
}

fn message(d: &SatriseErrorDetail) -> String {
    // SAFETY: the library NUL-terminates the message.
    unsafe { CStr::from_ptr(d.message.as_ptr()) }
        .to_string_lossy()
        .into_owned()
}

#[test]
fn bad_alpha3_arrays_are_refused_naming_alpha3() {
    let g = c_gains(3);
    let good = alpha3_of(3);
    let (d, mode) = init_f64(&g, 3, good.as_ptr());
    assert_eq!((d.status, mode), (SatriseStatus::Ok, SatriseMode::Idle));

    let (d, mode) = init_f64(&g, 3, null());
    assert_eq!(d.status, SatriseStatus::NullPointer);
    assert_eq!(d.which, SatriseArg::Alpha3 as u32);
    assert!(message(&d).contains("alpha3"), "{}", message(&d));
    assert_eq!(mode, SatriseMode::Invalid);

    let (d, mode) = init_f64(&g, 2, good.as_ptr());
    assert_eq!(d.status, SatriseStatus::GainDimension);
    assert_eq!(d.which, SatriseParam::Alpha3 as u32);
    assert_eq!((d.expected, d.got), (3, 2));
    assert!(message(&d).contains("alpha3"), "{}", message(&d));
    assert_eq!(mode, SatriseMode::Invalid);

    // The gains' own n is checked first, as satrise_f64_init checks it.
    let (d, _) = init_f64(&c_gains(0), 0, good.as_ptr());
    assert_eq!(d.status, SatriseStatus::GainDimension);
    assert_eq!(d.which, SatriseParam::Dof as u32);

    for (bad, status) in [
        (f64::NAN, SatriseStatus::GainNonFinite),
        (f64::INFINITY, SatriseStatus::GainNonFinite),
        (0.0, SatriseStatus::GainOutOfRange),
        (-1.0, SatriseStatus::GainOutOfRange),
    ] {
        for joint in 0..3 {
            let mut a3 = good;
            a3[joint] = bad;
            let (d, mode) = init_f64(&g, 3, a3.as_ptr());
            assert_eq!(d.status, status, "alpha3[{joint}] = {bad}");
            assert_eq!(
                d.which,
                SatriseParam::Alpha3 as u32,
                "alpha3[{joint}] = {bad}"
            );
            assert!(message(&d).contains("alpha3"), "{}", message(&d));
            assert_eq!(mode, SatriseMode::Invalid);
        }
    }

    // The struct's own alpha3 is not used: a bad one does not matter here.
    let g_bad = SatriseGainsF64 {
        alpha3: f64::NAN,
        ..g
    };
    let (d, mode) = init_f64(&g_bad, 3, good.as_ptr());
    assert_eq!((d.status, mode), (SatriseStatus::Ok, SatriseMode::Idle));

    // f32: the same checks.
    let g32 = c_gains_f32(2);
    // SAFETY: all-zero storage and detail are valid.
    let mut ctrl: Box<SatriseF32> = Box::new(unsafe { std::mem::zeroed() });
    // SAFETY: as above.
    let mut d: SatriseErrorDetail = unsafe { std::mem::zeroed() };
    let a3 = [1.0_f32, f32::NAN];
    // SAFETY: valid pointers, `a3` holds 2 values.
    let s = unsafe { satrise_f32_init_alpha3(&raw mut *ctrl, &g32, 2, a3.as_ptr(), 0, &raw mut d) };
    assert_eq!(s, SatriseStatus::GainNonFinite);
    assert_eq!(d.which, SatriseParam::Alpha3 as u32);
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f32_init_alpha3(&raw mut *ctrl, &g32, 2, null(), 0, &raw mut d) };
    assert_eq!(s, SatriseStatus::NullPointer);
    assert_eq!(d.which, SatriseArg::Alpha3 as u32);
}
