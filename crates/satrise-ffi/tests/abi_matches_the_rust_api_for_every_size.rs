//! Through the C ABI, for every supported size n = 1..=7 and both precisions, an update
//! gives the Rust controller's torque bit for bit (row-major `M`, a non-symmetric `Mdot`),
//! the bound `|u_i| <= gamma1_i` holds, and the conditions check and the designer return the
//! Rust API's numbers and errors.

#![allow(
    clippy::borrow_as_ptr, // the tests pass references where C passes pointers
    clippy::too_many_arguments,
    clippy::unwrap_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::float_cmp,
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::too_many_lines
)]

use std::ptr::null_mut;

use satrise_core::nalgebra::{Const, RealField, SMatrix, SVector, Vector2};
use satrise_core::{
    Bounds, Condition, DesignSpec, GainError, Gains, Law, Sample, SatRise, check_conditions,
    design_gains,
};
use satrise_ffi::*;

/// A deterministic, varied sample at step `k`: errors up to a few rad (so the torque
/// saturates at times), `M = A A^T + I` SPD, `Mdot` not symmetric.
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

/// A long sample period, so that 300 updates reach the bound.
const DT: f64 = 0.05;

fn c_gains<const N: usize>() -> SatriseGainsF64 {
    let mut gamma1 = [0.0; SATRISE_MAX_DOF];
    for (i, g) in gamma1.iter_mut().enumerate().take(N) {
        *g = 5.0 + 3.0 * i as f64;
    }
    SatriseGainsF64 {
        n: N,
        alpha1: 2.0,
        alpha2: 1.0,
        alpha3: 20.0,
        gamma1,
        gamma2: 20.0,
        beta: 1.0,
    }
}

fn rust_gains<T: RealField + Copy, const N: usize>(g: &SatriseGainsF64) -> Gains<T, Const<N>> {
    let c = |x: f64| satrise_core::nalgebra::convert::<f64, T>(x);
    Gains::new(
        c(g.alpha1),
        c(g.alpha2),
        c(g.alpha3),
        SVector::from_fn(|i, _| c(g.gamma1[i])),
        c(g.gamma2),
        c(g.beta),
    )
    .unwrap()
}

fn f64_matches<const N: usize>(law: u32) {
    let g = c_gains::<N>();
    // SAFETY: all-zero storage is valid (no controller).
    let mut ctrl: Box<SatriseF64> = Box::new(unsafe { std::mem::zeroed() });
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_init(&raw mut *ctrl, &g, law, null_mut()) };
    assert_eq!(s, SatriseStatus::Ok);
    let rust_law = if law == 0 {
        Law::Derived
    } else {
        Law::AsPrinted
    };
    let mut rust = SatRise::new(rust_gains::<f64, N>(&g), rust_law);
    let mut saturated = false;
    for k in 0..300 {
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
        let v = |a: [f64; N]| SVector::<f64, N>::from(a);
        let (q, q_dot, qd, qd_dot) = (v(q), v(q_dot), v(qd), v(qd_dot));
        let row_major = |a: &[f64]| SMatrix::<f64, N, N>::from_fn(|i, j| a[i * N + j]);
        let (m, m_dot) = (row_major(&m), row_major(&m_dot));
        let sample = Sample {
            q: &q,
            q_dot: &q_dot,
            qd: &qd,
            qd_dot: &qd_dot,
            m: &m,
            m_dot: &m_dot,
        };
        let want = rust.update(&sample, DT).unwrap().u;
        for i in 0..N {
            assert_eq!(
                u[i].to_bits(),
                want[i].to_bits(),
                "n = {N} step {k} joint {i}"
            );
            assert!(u[i].abs() <= g.gamma1[i]);
            saturated |= u[i].abs() == g.gamma1[i];
        }
    }
    assert!(
        saturated,
        "n = {N}: the bound was never reached (a weak test)"
    );
    // SAFETY: valid storage.
    assert_eq!(unsafe { satrise_f64_dof(&raw const *ctrl) }, N);
}

fn f32_matches<const N: usize>() {
    let g64 = c_gains::<N>();
    let mut gamma1 = [0.0_f32; SATRISE_MAX_DOF];
    for (d, s) in gamma1.iter_mut().zip(g64.gamma1) {
        *d = s as f32;
    }
    let g = SatriseGainsF32 {
        n: N,
        alpha1: 2.0,
        alpha2: 1.0,
        alpha3: 20.0,
        gamma1,
        gamma2: 20.0,
        beta: 1.0,
    };
    // SAFETY: all-zero storage is valid (no controller).
    let mut ctrl: Box<SatriseF32> = Box::new(unsafe { std::mem::zeroed() });
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f32_init(&raw mut *ctrl, &g, 0, null_mut()) };
    assert_eq!(s, SatriseStatus::Ok);
    let mut rust = SatRise::new(rust_gains::<f32, N>(&g64), Law::Derived);
    for k in 0..300 {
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
        let v = |a: [f32; N]| SVector::<f32, N>::from(a);
        let (q, q_dot, qd, qd_dot) = (v(q), v(q_dot), v(qd), v(qd_dot));
        let row_major = |a: &[f32]| SMatrix::<f32, N, N>::from_fn(|i, j| a[i * N + j]);
        let (m, m_dot) = (row_major(&m), row_major(&m_dot));
        let sample = Sample {
            q: &q,
            q_dot: &q_dot,
            qd: &qd,
            qd_dot: &qd_dot,
            m: &m,
            m_dot: &m_dot,
        };
        let want = rust.update(&sample, DT as f32).unwrap().u;
        for i in 0..N {
            assert_eq!(
                u[i].to_bits(),
                want[i].to_bits(),
                "f32 n = {N} step {k} joint {i}"
            );
            assert!(u[i].abs() <= g.gamma1[i]);
        }
    }
}

#[test]
fn update_equals_the_rust_controller_for_n_1_to_7_in_f64_and_f32() {
    for law in [0, 1] {
        f64_matches::<1>(law);
        f64_matches::<2>(law);
        f64_matches::<3>(law);
        f64_matches::<4>(law);
        f64_matches::<5>(law);
        f64_matches::<6>(law);
        f64_matches::<7>(law);
    }
    f32_matches::<1>();
    f32_matches::<2>();
    f32_matches::<3>();
    f32_matches::<4>();
    f32_matches::<5>();
    f32_matches::<6>();
    f32_matches::<7>();
}

fn zero_detail() -> SatriseErrorDetail {
    // SAFETY: all-zero is a valid detail.
    unsafe { std::mem::zeroed() }
}

#[test]
fn conditions_check_equals_the_rust_report() {
    let g = SatriseGainsF64 {
        n: 2,
        alpha1: 2.0,
        alpha2: 1.0,
        alpha3: 12.0,
        gamma1: [20.0, 15.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        gamma2: 12.0,
        beta: 2.0,
    };
    let b = SatriseBoundsF64 {
        m_lower: 0.1,
        zeta_nd1: 10.0,
        zeta_nd2: 50.0,
    };
    let zeta = (2.0_f64 / 20.0).sqrt();
    // SAFETY: all-zero is a valid report; it is overwritten.
    let mut out: SatriseConditionReportF64 = unsafe { std::mem::zeroed() };
    let mut err = zero_detail();
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_check_conditions(&g, &b, zeta, 0.5, &raw mut out, &raw mut err) };
    assert_eq!((s, err.status), (SatriseStatus::Ok, SatriseStatus::Ok));

    let gains = Gains::new(2.0, 1.0, 12.0, Vector2::new(20.0, 15.0), 12.0, 2.0).unwrap();
    let bounds = Bounds {
        m_lower: 0.1,
        zeta_nd1: 10.0,
        zeta_nd2: 50.0,
    };
    let r = check_conditions(&gains, &bounds, zeta, 0.5).unwrap();
    for (c, want) in out.checks.iter().zip(r.checks.iter()) {
        assert_eq!((c.lhs, c.rhs, c.holds), (want.lhs, want.rhs, want.holds()));
    }
    let conds: Vec<SatriseCondition> = out.checks.iter().map(|c| c.condition).collect();
    assert_eq!(
        conds,
        [
            SatriseCondition::Alpha1,
            SatriseCondition::Alpha2,
            SatriseCondition::Alpha3,
            SatriseCondition::Gamma2,
            SatriseCondition::Beta
        ]
    );
    assert_eq!(
        [
            out.lambda,
            out.gamma_a,
            out.gamma_b,
            out.gamma1_min,
            out.gamma1_max
        ],
        [r.lambda, r.gamma_a, r.gamma_b, r.gamma1_min, r.gamma1_max]
    );
    assert_eq!(
        (out.uniform_gamma1, out.all_hold, out.all_hold_and_hurwitz),
        (false, r.all_hold(), r.all_hold_and_hurwitz())
    );
    let h = &out.hurwitz;
    assert_eq!(
        (
            h.joint,
            h.gamma1,
            h.coefficients,
            h.holds,
            h.relative_margin
        ),
        (
            r.hurwitz.joint,
            r.hurwitz.gamma1,
            r.hurwitz.coefficients,
            r.hurwitz.holds(),
            r.hurwitz.relative_margin()
        )
    );
    assert_eq!(
        h.checks.map(|c| c.condition),
        [
            SatriseCondition::HurwitzGamma1,
            SatriseCondition::HurwitzRouth
        ]
    );

    // A bad zeta or split names the parameter.
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_check_conditions(&g, &b, -1.0, 0.5, &raw mut out, &raw mut err) };
    assert_eq!(
        (s, err.which),
        (SatriseStatus::GainOutOfRange, SatriseParam::Zeta as u32)
    );
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_check_conditions(&g, &b, zeta, 1.5, &raw mut out, &raw mut err) };
    assert_eq!(
        (s, err.which),
        (
            SatriseStatus::GainOutOfRange,
            SatriseParam::GammaAFraction as u32
        )
    );
    let bad_b = SatriseBoundsF64 { m_lower: 0.0, ..b };
    // SAFETY: valid pointers.
    let s =
        unsafe { satrise_f64_check_conditions(&g, &bad_b, zeta, 0.5, &raw mut out, &raw mut err) };
    assert_eq!(
        (s, err.which),
        (SatriseStatus::GainOutOfRange, SatriseParam::MLower as u32)
    );
    // SAFETY: NULL is allowed.
    let s = unsafe {
        satrise_f64_check_conditions(&g, std::ptr::null(), zeta, 0.5, &raw mut out, &raw mut err)
    };
    assert_eq!(
        (s, err.which),
        (SatriseStatus::NullPointer, SatriseArg::Bounds as u32)
    );
}

#[test]
fn designer_equals_the_rust_designer_and_reports_infeasible_specs() {
    let bounds = SatriseBoundsF64 {
        m_lower: 0.15,
        zeta_nd1: 20.0,
        zeta_nd2: 60.0,
    };
    // A zeroed spec with its bounds set is the default spec.
    let spec = SatriseDesignSpecF64 {
        bounds,
        zeta: 0.0,
        margin: 0.0,
        gamma_a_fraction: 0.0,
        alpha1: 0.0,
        alpha2: 0.0,
        alpha3: 0.0,
        gamma2: 0.0,
        beta: 0.0,
    };
    let gamma1 = [60.0, 15.0];
    // SAFETY: all-zero is a valid design; it is overwritten.
    let mut out: SatriseDesignF64 = unsafe { std::mem::zeroed() };
    let mut err = zero_detail();
    // SAFETY: valid pointers, gamma1 of 2.
    let s = unsafe { satrise_f64_design(2, gamma1.as_ptr(), &spec, &raw mut out, &raw mut err) };
    assert_eq!(s, SatriseStatus::Ok);
    // The C gains struct holds one alpha3: the ABI's designer is the shared-alpha3 mode.
    let rust_spec = DesignSpec {
        per_joint_alpha3: false,
        ..DesignSpec::new(Bounds {
            m_lower: 0.15,
            zeta_nd1: 20.0,
            zeta_nd2: 60.0,
        })
    };
    let d = design_gains(Vector2::new(60.0, 15.0), &rust_spec).unwrap();
    let gg = &out.gains;
    assert_eq!(
        [
            gg.alpha1, gg.alpha2, gg.alpha3, gg.gamma2, gg.beta, out.zeta
        ],
        [
            d.gains.alpha1(),
            d.gains.alpha2(),
            d.gains.alpha3()[0],
            d.gains.gamma2_max(),
            d.gains.beta(),
            d.zeta
        ]
    );
    assert_eq!(gg.n, 2);
    assert_eq!(&gg.gamma1[..2], &gamma1);
    assert!(out.report.all_hold && out.report.all_hold_and_hurwitz);
    assert_eq!(out.report.lambda, d.report.lambda);

    // The designed gains create a controller directly.
    // SAFETY: all-zero storage is valid; valid pointers.
    let mut ctrl: Box<SatriseF64> = Box::new(unsafe { std::mem::zeroed() });
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_init(&raw mut *ctrl, &out.gains, 0, null_mut()) };
    assert_eq!(s, SatriseStatus::Ok);

    // A fixed alpha3 at or below 1/2 * margin cannot satisfy (25).
    let fixed = SatriseDesignSpecF64 {
        alpha3: 0.4,
        ..spec
    };
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_design(2, gamma1.as_ptr(), &fixed, &raw mut out, &raw mut err) };
    assert_eq!(
        (s, err.which),
        (SatriseStatus::Infeasible, SatriseCondition::Alpha3 as u32)
    );
    let want = design_gains(
        Vector2::new(60.0, 15.0),
        &DesignSpec {
            alpha3: Some(0.4),
            ..rust_spec
        },
    )
    .unwrap_err();
    assert_eq!(
        want,
        GainError::Infeasible {
            condition: Condition::Alpha3
        }
    );

    // A torque bound of 1/2 or less cannot be made Hurwitz: the joint is named.
    let unit = SatriseDesignSpecF64 {
        bounds: SatriseBoundsF64 {
            m_lower: 1.0,
            zeta_nd1: 1.0,
            zeta_nd2: 1.0,
        },
        ..spec
    };
    let small = [10.0, 0.5];
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_design(2, small.as_ptr(), &unit, &raw mut out, &raw mut err) };
    assert_eq!(s, SatriseStatus::NotHurwitz);
    assert_eq!(
        (err.which, err.joint),
        (SatriseCondition::HurwitzGamma1 as u32, 1)
    );
    // SAFETY: the message is NUL-terminated.
    let text = unsafe { std::ffi::CStr::from_ptr(err.message.as_ptr()) };
    assert!(text.to_str().unwrap().contains("joint 1"), "{text:?}");

    // Sizes: n outside 1..=7 names gamma1; a margin <= 1 is out of range.
    for n in [0, 8] {
        // SAFETY: n is refused before any read.
        let s =
            unsafe { satrise_f64_design(n, gamma1.as_ptr(), &spec, &raw mut out, &raw mut err) };
        assert_eq!(
            (s, err.which, err.got),
            (SatriseStatus::GainDimension, SatriseParam::Gamma1 as u32, n)
        );
    }
    let low = SatriseDesignSpecF64 {
        margin: 0.9,
        ..spec
    };
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f64_design(2, gamma1.as_ptr(), &low, &raw mut out, &raw mut err) };
    assert_eq!(
        (s, err.which),
        (SatriseStatus::GainOutOfRange, SatriseParam::Margin as u32)
    );

    // f32 designs too.
    let spec32 = SatriseDesignSpecF32 {
        bounds: SatriseBoundsF32 {
            m_lower: 0.15,
            zeta_nd1: 20.0,
            zeta_nd2: 60.0,
        },
        zeta: 0.0,
        margin: 0.0,
        gamma_a_fraction: 0.0,
        alpha1: 0.0,
        alpha2: 0.0,
        alpha3: 0.0,
        gamma2: 0.0,
        beta: 0.0,
    };
    // SAFETY: all-zero is a valid design.
    let mut out32: SatriseDesignF32 = unsafe { std::mem::zeroed() };
    let g32 = [60.0_f32, 15.0];
    // SAFETY: valid pointers.
    let s = unsafe { satrise_f32_design(2, g32.as_ptr(), &spec32, &raw mut out32, null_mut()) };
    assert_eq!(s, SatriseStatus::Ok);
    assert!(out32.report.all_hold);
}
