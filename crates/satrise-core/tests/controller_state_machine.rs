//! Idle -> Running -> Faulted -> reset -> Idle; errors name the input and change no state;
//! the continuous right-hand side; the runtime-sized controller shares the code path.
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

use nalgebra::{DMatrix, DVector, Dyn, Matrix2, U2, Vector2};
use satrise_core::{DSatRise, Error, Gains, Input, Law, Mode, Sample, SatRise, State};

fn ctrl() -> SatRise<f64, U2> {
    SatRise::new(
        Gains::<f64, U2>::uniform(2.0, 1.0, 20.0, 10.0, 20.0, 1.0).unwrap(),
        Law::Derived,
    )
}

struct Data {
    q: Vector2<f64>,
    z: Vector2<f64>,
    m: Matrix2<f64>,
    md: Matrix2<f64>,
}

fn data() -> Data {
    Data {
        q: Vector2::new(0.3, -0.2),
        z: Vector2::zeros(),
        m: Matrix2::new(3.9, 0.4, 0.4, 0.2),
        md: Matrix2::zeros(),
    }
}

impl Data {
    fn sample(&self) -> Sample<'_, f64, U2> {
        Sample {
            q: &self.q,
            q_dot: &self.z,
            qd: &self.z,
            qd_dot: &self.z,
            m: &self.m,
            m_dot: &self.md,
        }
    }
}

#[test]
fn modes_follow_the_state_machine() {
    let d = data();
    let mut c = ctrl();
    assert_eq!(c.mode(), Mode::Idle);
    assert_eq!(c.torque(), &Vector2::zeros());
    c.update(&d.sample(), 1e-3).unwrap();
    assert_eq!(c.mode(), Mode::Running);
    assert_ne!(c.torque(), &Vector2::zeros());
    assert_eq!(
        c.update(&d.sample(), 0.0).unwrap_err(),
        Error::NonPositiveTimeStep
    );
    assert_eq!(c.mode(), Mode::Faulted);
    assert_eq!(c.fault(), Some(Error::NonPositiveTimeStep));
    assert_eq!(c.torque(), &Vector2::zeros(), "safe output is zero torque");
    assert_eq!(
        c.update(&d.sample(), 1e-3).unwrap_err(),
        Error::Faulted,
        "fault is latched"
    );
    c.reset();
    assert_eq!(c.mode(), Mode::Idle);
    assert_eq!(c.fault(), None);
    assert_eq!(c.state().w, Vector2::zeros());
    c.update(&d.sample(), 1e-3).unwrap();
    assert_eq!(c.mode(), Mode::Running);
}

#[test]
fn each_bad_input_is_named_and_changes_no_state() {
    let d = data();
    let nan = Vector2::new(0.0, f64::NAN);
    let inf_m = Matrix2::new(1.0, 0.0, 0.0, f64::INFINITY);
    let asym = Matrix2::new(2.0, 1.0, 0.0, 2.0);
    let indef = Matrix2::new(1.0, 2.0, 2.0, 1.0);
    let base = d.sample();
    let cases: Vec<(Sample<'_, f64, U2>, f64, Error)> = vec![
        (
            Sample { q: &nan, ..base },
            1e-3,
            Error::NonFinite { input: Input::Q },
        ),
        (
            Sample {
                q_dot: &nan,
                ..base
            },
            1e-3,
            Error::NonFinite { input: Input::QDot },
        ),
        (
            Sample { qd: &nan, ..base },
            1e-3,
            Error::NonFinite { input: Input::Qd },
        ),
        (
            Sample {
                qd_dot: &nan,
                ..base
            },
            1e-3,
            Error::NonFinite {
                input: Input::QdDot,
            },
        ),
        (
            Sample { m: &inf_m, ..base },
            1e-3,
            Error::NonFinite { input: Input::M },
        ),
        (
            Sample {
                m_dot: &inf_m,
                ..base
            },
            1e-3,
            Error::NonFinite { input: Input::MDot },
        ),
        (base, f64::NAN, Error::NonFinite { input: Input::Dt }),
        (base, f64::INFINITY, Error::NonFinite { input: Input::Dt }),
        (base, -1e-3, Error::NonPositiveTimeStep),
        (Sample { m: &asym, ..base }, 1e-3, Error::NotSymmetric),
        (
            Sample { m: &indef, ..base },
            1e-3,
            Error::NotPositiveDefinite,
        ),
    ];
    for (sample, dt, want) in cases {
        let mut c = ctrl();
        c.update(&base, 1e-3).unwrap();
        let before = c.state().clone();
        assert_eq!(c.update(&sample, dt).unwrap_err(), want);
        assert_eq!(c.state(), &before, "{want}: state must not change");
        assert_eq!(c.mode(), Mode::Faulted);
        assert_eq!(c.torque(), &Vector2::zeros());
    }
}

#[test]
fn unchecked_update_skips_only_the_spd_test() {
    let d = data();
    let indef = Matrix2::new(1.0, 2.0, 2.0, 1.0);
    let mut c = ctrl();
    let out = c
        .update_unchecked(
            &Sample {
                m: &indef,
                ..d.sample()
            },
            1e-3,
        )
        .unwrap();
    assert!(out.u.iter().all(|u| u.abs() <= 10.0));
    let nan = Vector2::new(f64::NAN, 0.0);
    assert_eq!(
        c.update_unchecked(
            &Sample {
                q: &nan,
                ..d.sample()
            },
            1e-3
        )
        .unwrap_err(),
        Error::NonFinite { input: Input::Q }
    );
}

#[test]
fn messages_say_what_was_wrong() {
    assert_eq!(
        Error::NonFinite { input: Input::MDot }.to_string(),
        "input Mdot contains a non-finite value (NaN or infinity)"
    );
    assert_eq!(
        Error::DimensionMismatch {
            input: Input::Qd,
            expected: 3,
            got: 2
        }
        .to_string(),
        "input qd has dimension 2, expected 3"
    );
    assert_eq!(
        Error::Faulted.to_string(),
        "controller is faulted; call reset()"
    );
}

#[test]
fn continuous_rhs_is_h_and_s_dot_projected_at_the_bound() {
    let d = data();
    let mut c = ctrl();
    let state = State {
        w: Vector2::new(1.0, 0.0),
        s: Vector2::new(-1.0, 0.2),
    };
    let mut deriv = State::zeros_generic(U2);
    let sig = c
        .derivative(&state, &d.sample(), &mut deriv)
        .unwrap()
        .clone();
    // q = (0.3, -0.2), qd = 0: e1 = (-0.3, 0.2); joint 0 pushes w down (h < 0): not projected.
    assert!(sig.h[0] < 0.0);
    assert_eq!(deriv.w[0], sig.h[0]);
    assert_eq!(deriv.w[1], sig.h[1]);
    // s[0] = -1 and s' = -g1 e2 + ... > 0 for e2 < 0: moves inward, kept.
    assert_eq!(deriv.s[0], sig.s_dot[0]);
    assert_eq!(c.mode(), Mode::Idle, "derivative does not change the mode");
    // At w = 1 with h > 0 the derivative is zero (the bound is invariant).
    let state = State {
        w: Vector2::new(-1.0, 1.0),
        s: Vector2::zeros(),
    };
    let sig = c
        .derivative(&state, &d.sample(), &mut deriv)
        .unwrap()
        .clone();
    assert!(sig.h[0] < 0.0);
    assert_eq!(deriv.w[0], 0.0);
    assert!(sig.u[0] == -10.0 && sig.u[1] == 10.0);
}

#[test]
fn set_state_clamps_and_rejects_non_finite() {
    let mut c = ctrl();
    c.set_state(&State {
        w: Vector2::new(3.0, -0.5),
        s: Vector2::new(-7.0, 0.1),
    })
    .unwrap();
    assert_eq!(c.state().w, Vector2::new(1.0, -0.5));
    assert_eq!(c.state().s, Vector2::new(-1.0, 0.1));
    assert_eq!(c.torque(), &Vector2::new(10.0, -5.0));
    let bad = State {
        w: Vector2::new(f64::NAN, 0.0),
        s: Vector2::zeros(),
    };
    assert_eq!(
        c.set_state(&bad).unwrap_err(),
        Error::NonFinite {
            input: Input::State
        }
    );
    assert_eq!(c.state().w, Vector2::new(1.0, -0.5));
}

#[test]
fn runtime_sized_controller_matches_fixed_size_and_checks_dimensions() {
    let d = data();
    let mut fixed = ctrl();
    let gains =
        Gains::<f64, Dyn>::uniform_generic(Dyn(2), 2.0, 1.0, 20.0, 10.0, 20.0, 1.0).unwrap();
    let mut dynamic: DSatRise<f64> = SatRise::new(gains, Law::Derived);
    let q = DVector::from_column_slice(d.q.as_slice());
    let z = DVector::zeros(2);
    let m = DMatrix::from_column_slice(2, 2, d.m.as_slice());
    let md = DMatrix::zeros(2, 2);
    let s = Sample {
        q: &q,
        q_dot: &z,
        qd: &z,
        qd_dot: &z,
        m: &m,
        m_dot: &md,
    };
    for _ in 0..5 {
        let a = fixed.update(&d.sample(), 1e-3).unwrap().u;
        let b = dynamic.update(&s, 1e-3).unwrap().u.clone();
        assert_eq!(a.as_slice(), b.as_slice());
    }
    let short = DVector::zeros(1);
    let err = dynamic
        .update(
            &Sample {
                qd_dot: &short,
                ..s
            },
            1e-3,
        )
        .unwrap_err();
    assert_eq!(
        err,
        Error::DimensionMismatch {
            input: Input::QdDot,
            expected: 2,
            got: 1
        }
    );
    let mut dynamic2: DSatRise<f64> = SatRise::new(
        Gains::<f64, Dyn>::uniform_generic(Dyn(2), 2.0, 1.0, 20.0, 10.0, 20.0, 1.0).unwrap(),
        Law::Derived,
    );
    let m3 = DMatrix::identity(3, 3);
    let err = dynamic2.update(&Sample { m: &m3, ..s }, 1e-3).unwrap_err();
    assert_eq!(
        err,
        Error::DimensionMismatch {
            input: Input::M,
            expected: 2,
            got: 3
        }
    );
}
