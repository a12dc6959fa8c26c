//! Property tests over 100,000 random inputs each in f32 and f64, with NaN, infinities,
//! huge values (1e300 / 1e30) and denormals: the torque bound always holds, nothing panics,
//! and errors are returned exactly for the invalid inputs (with the first invalid input
//! named), leaving the state unchanged.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss,
    clippy::indexing_slicing,
    clippy::too_many_lines
)]

use nalgebra::{Matrix3, U3, Vector3};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use satrise_core::{Error, Gains, Input, Law, Mode, Sample, SatRise, State};

/// How the generated inertia matrix is built, so the oracle knows what to expect.
#[derive(Debug, Clone, Copy, PartialEq)]
enum MKind {
    Spd,
    NotSymmetric,
    Indefinite,
    NonFinite,
}

macro_rules! bound_property {
    ($modname:ident, $t:ty, $huge:expr, $tiny:expr, $moderate:expr) => {
        mod $modname {
            use super::*;
            type T = $t;

            fn scalar() -> impl Strategy<Value = T> {
                prop_oneof![
                    40 => -10.0 as T..10.0 as T,
                    2 => Just(T::NAN),
                    1 => Just(T::INFINITY),
                    1 => Just(T::NEG_INFINITY),
                    1 => Just($huge),
                    1 => Just(-$huge),
                    1 => Just($tiny),
                    1 => Just(-$tiny),
                    1 => Just(0.0 as T),
                    1 => Just(T::MAX),
                ]
            }

            fn vec3() -> impl Strategy<Value = Vector3<T>> {
                (scalar(), scalar(), scalar()).prop_map(|(a, b, c)| Vector3::new(a, b, c))
            }

            fn gain() -> impl Strategy<Value = T> {
                (-3.0 as T..3.0 as T).prop_map(|e| (10.0 as T).powf(e))
            }

            fn mass() -> impl Strategy<Value = (Matrix3<T>, MKind)> {
                let l = proptest::array::uniform6(-2.0 as T..2.0 as T);
                let diag = proptest::array::uniform3(0.3 as T..3.0 as T);
                let scale = prop_oneof![
                    8 => Just(1.0 as T), 1 => Just($huge), 1 => Just($tiny * (1e8 as T))
                ];
                let kind = prop_oneof![
                    12 => Just(MKind::Spd),
                    1 => Just(MKind::NotSymmetric),
                    1 => Just(MKind::Indefinite),
                    1 => Just(MKind::NonFinite),
                ];
                (l, diag, scale, kind, 0usize..9).prop_map(|(l, d, scale, kind, at)| {
                    let lower = Matrix3::new(d[0], 0.0, 0.0, l[0], d[1], 0.0, l[1], l[2], d[2]);
                    // L L^T with diag(L) >= 0.3 is clearly positive definite.
                    let mut m = lower * lower.transpose();
                    m = (m + m.transpose()) * (0.5 as T);
                    match kind {
                        MKind::Spd => {}
                        MKind::NotSymmetric => m[(0, 2)] += m.amax() + 1.0,
                        MKind::Indefinite => m[(1, 1)] = -(m.amax() + 1.0),
                        MKind::NonFinite => {
                            if let Some(x) = m.as_mut_slice().get_mut(at) {
                                *x = T::NAN;
                            }
                        }
                    }
                    (m * scale, kind)
                })
            }

            fn dt() -> impl Strategy<Value = T> {
                prop_oneof![
                    20 => 1e-5 as T..0.1 as T,
                    1 => Just(0.0 as T),
                    1 => Just(-1e-3 as T),
                    1 => Just(T::NAN),
                    1 => Just(T::INFINITY),
                    1 => Just($tiny),
                    1 => Just($huge),
                ]
            }

            fn finite(v: &Vector3<T>) -> bool {
                v.iter().all(|x| x.is_finite())
            }

            fn moderate(xs: &[&Vector3<T>], m: &Matrix3<T>, mdot: &Matrix3<T>, dt: T) -> bool {
                let lim: T = $moderate;
                xs.iter().all(|v| v.amax() <= lim)
                    && m.amax() <= lim
                    && mdot.amax() <= lim
                    && dt <= 1.0
            }

            #[derive(Debug, Clone)]
            struct Case {
                v: (Vector3<T>, Vector3<T>, Vector3<T>, Vector3<T>),
                m: (Matrix3<T>, MKind),
                m_dot: [T; 9],
                dt: T,
                gains: (T, T, T, T, T),
                g1: [T; 3],
                w0: [T; 3],
                s0: [T; 3],
                printed: bool,
            }

            fn case() -> impl Strategy<Value = Case> {
                (
                    (vec3(), vec3(), vec3(), vec3()),
                    mass(),
                    proptest::array::uniform9(scalar()),
                    dt(),
                    (gain(), gain(), gain(), gain(), gain()),
                    proptest::array::uniform3(gain()),
                    proptest::array::uniform3(-1.0 as T..=1.0 as T),
                    proptest::array::uniform3(-1.0 as T..=1.0 as T),
                    any::<bool>(),
                )
                    .prop_map(|(v, m, m_dot, dt, gains, g1, w0, s0, printed)| Case {
                        v, m, m_dot, dt, gains, g1, w0, s0, printed,
                    })
            }

            fn check(case: Case) -> Result<(), TestCaseError> {
                let Case { v: (q, q_dot, qd, qd_dot), m: (m, kind), m_dot, dt, gains, g1, w0, s0, printed } = case;
                let (a1, a2, a3, g2, beta) = gains;
                let m_dot = Matrix3::from_column_slice(&m_dot);
                let gamma1 = Vector3::from(g1);
                let gains = Gains::new(a1, a2, a3, gamma1, g2, beta).unwrap();
                let law = if printed { Law::AsPrinted } else { Law::Derived };
                let mut c = SatRise::<T, U3>::new(gains, law);
                let state = State { w: Vector3::from(w0), s: Vector3::from(s0) };
                c.set_state(&state).unwrap();
                let sample = Sample { q: &q, q_dot: &q_dot, qd: &qd, qd_dot: &qd_dot, m: &m, m_dot: &m_dot };

                let expected = if !finite(&q) { Some(Error::NonFinite { input: Input::Q }) }
                    else if !finite(&q_dot) { Some(Error::NonFinite { input: Input::QDot }) }
                    else if !finite(&qd) { Some(Error::NonFinite { input: Input::Qd }) }
                    else if !finite(&qd_dot) { Some(Error::NonFinite { input: Input::QdDot }) }
                    else if kind == MKind::NonFinite || !m.iter().all(|x| x.is_finite()) {
                        Some(Error::NonFinite { input: Input::M })
                    }
                    else if !m_dot.iter().all(|x| x.is_finite()) { Some(Error::NonFinite { input: Input::MDot }) }
                    else if !dt.is_finite() { Some(Error::NonFinite { input: Input::Dt }) }
                    else if dt <= 0.0 { Some(Error::NonPositiveTimeStep) }
                    else if kind == MKind::NotSymmetric { Some(Error::NotSymmetric) }
                    else if kind == MKind::Indefinite { Some(Error::NotPositiveDefinite) }
                    else { None };

                let result = c.update(&sample, dt).map(|s| s.u);
                match (expected, result) {
                    (Some(want), Err(got)) => {
                        prop_assert_eq!(got, want);
                        prop_assert_eq!(c.state(), &state);
                        prop_assert_eq!(c.mode(), Mode::Faulted);
                    }
                    (Some(want), Ok(_)) => prop_assert!(false, "expected {want:?}, got Ok"),
                    (None, Err(Error::Overflow { .. })) => {
                        // Only for inputs beyond the moderate range: finite but too large for
                        // the arithmetic. The state is unchanged.
                        prop_assert!(!moderate(&[&q, &q_dot, &qd, &qd_dot], &m, &m_dot, dt),
                            "overflow on moderate inputs");
                        prop_assert_eq!(c.state(), &state);
                        prop_assert_eq!(c.mode(), Mode::Faulted);
                    }
                    (None, Err(e)) => prop_assert!(false, "unexpected error {e:?}"),
                    (None, Ok(u)) => {
                        prop_assert_eq!(c.mode(), Mode::Running);
                        for (ui, gi) in u.iter().zip(gamma1.iter()) {
                            prop_assert!(ui.is_finite() && ui.abs() <= *gi, "|u| = {ui} > {gi}");
                        }
                        let st = c.state();
                        prop_assert!(st.w.iter().chain(st.s.iter()).all(|x| x.abs() <= 1.0));
                    }
                }
                for (ui, gi) in c.torque().iter().zip(gamma1.iter()) {
                    prop_assert!(ui.abs() <= *gi);
                }
                Ok(())
            }

            #[test]
            fn bound_holds_and_errors_are_exact() {
                // proptest's nested strategies need more stack than a test thread has in debug.
                let worker = std::thread::Builder::new().stack_size(256 << 20).spawn(|| {
                    let config = ProptestConfig { cases: 100_000, failure_persistence: None, ..ProptestConfig::default() };
                    let mut runner = proptest::test_runner::TestRunner::new(config);
                    runner.run(&case(), check).map_err(|e| e.to_string())
                });
                let outcome = worker.expect("spawn").join().expect("worker panicked");
                if let Err(e) = outcome {
                    panic!("{e}");
                }
            }
        }
    };
}

bound_property!(f64_inputs, f64, 1e300, 1e-310, 1e100);
bound_property!(f32_inputs, f32, 1e30, 1e-40, 1e12);
