//! Each baseline controller against values computed by hand (an independent scalar
//! implementation in Python, numbers pasted below) for n = 2; the RISE integral over four
//! samples with and without clamp and anti-windup; bad inputs give the typed error and latch
//! `Faulted` with zero torque; gains and limits are validated; `Dyn` shares the code path.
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
use satrise_core::{
    AntiWindup, BaselineSample, ComputedTorque, Error, GainError, Input, Mode, Param,
    PdFeedforward, PdGains, Rise, RiseGains, SaturatedPd, Signal,
};

const TOL: f64 = 1e-12;

fn close(a: &Vector2<f64>, b: [f64; 2], what: &str) {
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x - y).abs() < TOL * (1.0 + y.abs()),
            "{what}: got {a:?}, want {b:?}"
        );
    }
}

/// One static fixture for the PD and computed-torque laws.
struct Fixture {
    q: Vector2<f64>,
    q_dot: Vector2<f64>,
    qd: Vector2<f64>,
    qd_dot: Vector2<f64>,
    qd_ddot: Vector2<f64>,
    m: Matrix2<f64>,
    bias: Vector2<f64>,
    gravity: Vector2<f64>,
    feedforward: Vector2<f64>,
}

impl Fixture {
    fn new() -> Self {
        Self {
            q: Vector2::new(0.1, -0.2),
            q_dot: Vector2::new(0.3, 0.05),
            qd: Vector2::new(0.4, 0.1),
            qd_dot: Vector2::new(-0.2, 0.25),
            qd_ddot: Vector2::new(1.5, -0.8),
            m: Matrix2::new(2.0, 0.3, 0.3, 0.5),
            bias: Vector2::new(0.7, -0.4),
            gravity: Vector2::new(1.2, -0.9),
            feedforward: Vector2::new(2.5, -1.0),
        }
    }
    fn sample(&self) -> BaselineSample<'_, f64, U2> {
        BaselineSample {
            q: &self.q,
            q_dot: &self.q_dot,
            qd: &self.qd,
            qd_dot: &self.qd_dot,
            qd_ddot: &self.qd_ddot,
            m: &self.m,
            bias: &self.bias,
            gravity: &self.gravity,
            feedforward: &self.feedforward,
        }
    }
}

const LIMIT: [f64; 2] = [30.0, 4.0];

fn pd_gains() -> PdGains<f64, U2> {
    PdGains::new(Vector2::new(50.0, 20.0), Vector2::new(8.0, 3.0)).unwrap()
}

#[test]
fn pd_plus_feedforward_matches_hand_values() {
    let f = Fixture::new();
    let mut c = PdFeedforward::new(pd_gains(), Vector2::from(LIMIT)).unwrap();
    assert_eq!(c.mode(), Mode::Idle);
    assert_eq!(c.torque(), &Vector2::zeros());
    let out = c.update(&f.sample(), 1e-3).unwrap().clone();
    close(
        &out.e1,
        [0.300_000_000_000_000_04, 0.300_000_000_000_000_04],
        "e1",
    );
    close(&out.e1_dot, [-0.5, 0.2], "e1'");
    close(
        &out.proportional,
        [15.000_000_000_000_002, 6.000_000_000_000_001],
        "Kp e1",
    );
    close(&out.derivative, [-4.0, 0.600_000_000_000_000_1], "Kd e1'");
    close(&out.model, [2.5, -1.0], "ff");
    close(
        &out.u_commanded,
        [13.500_000_000_000_002, 5.600_000_000_000_001],
        "u_cmd",
    );
    close(&out.u, [13.500_000_000_000_002, 4.0], "u = clamp(u_cmd)");
    assert_eq!(out.u[1], 4.0, "clamp is exact");
    assert_eq!(c.mode(), Mode::Running);
    assert_eq!(c.torque(), &out.u);
}

#[test]
fn saturated_pd_plus_gravity_matches_hand_values() {
    let f = Fixture::new();
    let mut c = SaturatedPd::new(
        pd_gains(),
        Vector2::new(10.0, 2.0),
        Vector2::new(5.0, 1.0),
        Vector2::from(LIMIT),
    )
    .unwrap();
    let out = c.update(&f.sample(), 1e-3).unwrap().clone();
    close(
        &out.proportional,
        [9.051_482_536_448_665, 1.990_109_507_373_461],
        "s_p tanh(kp e1 / s_p)",
    );
    close(
        &out.derivative,
        [-3.320_183_851_339_245_4, 0.537_049_566_998_035_4],
        "s_d tanh(kd e1' / s_d)",
    );
    close(&out.model, [1.2, -0.9], "G(q)");
    close(
        &out.u_commanded,
        [6.931_298_685_109_42, 1.627_159_074_371_496_3],
        "u_cmd",
    );
    assert_eq!(out.u, out.u_commanded, "below the limit: no clamp");
}

#[test]
fn computed_torque_matches_hand_values() {
    let f = Fixture::new();
    let gains = PdGains::new(Vector2::new(100.0, 64.0), Vector2::new(20.0, 16.0)).unwrap();
    let mut c = ComputedTorque::new(gains, Vector2::from(LIMIT)).unwrap();
    let out = c.update(&f.sample(), 1e-3).unwrap().clone();
    close(
        &out.acceleration,
        [21.500_000_000_000_004, 21.6],
        "qd'' + Kd e1' + Kp e1",
    );
    close(&out.inertial, [49.480_000_000_000_004, 17.25], "M (...)");
    close(&out.bias, [0.7, -0.4], "n");
    close(&out.u_commanded, [50.180_000_000_000_01, 16.85], "u_cmd");
    close(&out.u, [30.0, 4.0], "both joints clamped");
}

/// Four RISE samples (q, q', qd, qd'); in the last one joint 1 has e2 = 0 exactly.
fn rise_samples() -> [[Vector2<f64>; 4]; 4] {
    let v = Vector2::new;
    [
        [v(0.1, -0.2), v(0.3, 0.05), v(0.4, 0.1), v(-0.2, 0.25)],
        [v(0.12, -0.18), v(0.25, 0.1), v(0.41, 0.12), v(-0.1, 0.2)],
        [v(0.15, -0.15), v(0.2, 0.0), v(0.42, 0.13), v(0.0, 0.1)],
        [v(0.25, -0.1), v(0.5, 0.0), v(0.5, 0.13), v(0.0, 0.05)],
    ]
}

fn run_rise(
    limit: Option<Vector2<f64>>,
    aw: AntiWindup,
) -> Vec<satrise_core::RiseSignals<f64, U2>> {
    let gains = RiseGains::new(5.0, 2.0, 3.0, 0.7).unwrap();
    let mut c = Rise::new(gains, U2, limit, aw).unwrap();
    let z = Vector2::zeros();
    let m = Matrix2::zeros();
    let mut outs = vec![];
    for [q, q_dot, qd, qd_dot] in rise_samples() {
        let s = BaselineSample {
            q: &q,
            q_dot: &q_dot,
            qd: &qd,
            qd_dot: &qd_dot,
            qd_ddot: &z,
            m: &m,
            bias: &z,
            gravity: &z,
            feedforward: &z,
        };
        outs.push(c.update(&s, 0.01).unwrap().clone());
        let last = outs.last().unwrap();
        assert_eq!(
            *c.integral(),
            last.integral + last.integrand * 0.01,
            "I_k+1"
        );
    }
    outs
}

#[test]
fn rise_without_limit_matches_hand_values() {
    let o = run_rise(None, AntiWindup::None);
    // Sample 0: e2(0) captured, u(0) = 0 exactly.
    close(
        &o[0].e1,
        [0.300_000_000_000_000_04, 0.300_000_000_000_000_04],
        "e1",
    );
    close(
        &o[0].e2,
        [0.100_000_000_000_000_09, 0.8],
        "e2 = e1' + a1 e1",
    );
    close(&o[0].e2_initial, [0.100_000_000_000_000_09, 0.8], "e2(0)");
    assert_eq!(o[0].u, Vector2::zeros(), "u(0) = 0");
    close(
        &o[0].integrand_linear,
        [1.800_000_000_000_001_6, 14.4],
        "(ks+1) a2 e2",
    );
    close(&o[0].integrand_sign, [0.7, 0.7], "beta sgn(e2)");
    // Sample 1.
    close(&o[1].e2, [0.229_999_999_999_999_98, 0.7], "e2");
    close(
        &o[1].e2_initial,
        [0.100_000_000_000_000_09, 0.8],
        "e2(0) kept",
    );
    close(
        &o[1].proportional,
        [1.38, 4.199_999_999_999_999],
        "(ks+1) e2",
    );
    close(
        &o[1].initial,
        [-0.600_000_000_000_000_5, -4.800_000_000_000_001],
        "-(ks+1) e2(0)",
    );
    close(&o[1].integral, [0.025_000_000_000_000_02, 0.151], "I_1");
    close(
        &o[1].u_commanded,
        [0.804_999_999_999_999_4, -0.449_000_000_000_001_4],
        "u_1",
    );
    assert_eq!(o[1].u, o[1].u_commanded, "no limit: applied = commanded");
    // Sample 2.
    close(&o[2].integral, [0.073_400_000_000_000_02, 0.284], "I_2");
    close(
        &o[2].u_commanded,
        [1.513_399_999_999_999_4, -0.556_000_000_000_000_7],
        "u_2",
    );
    // Sample 3: e2_1 = 0 exactly, sgn(0) = 0.
    assert_eq!(o[3].e2[0], 0.0);
    close(&o[3].integrand_sign, [0.0, 0.7], "sgn(0) = 0");
    close(
        &o[3].integral,
        [0.141_600_000_000_000_03, 0.409_799_999_999_999_94],
        "I_3",
    );
    close(
        &o[3].u_commanded,
        [-0.458_400_000_000_000_5, -1.330_200_000_000_000_7],
        "u_3",
    );
    close(&o[3].integrand, [0.0, 9.879_999_999_999_999], "rate");
}

#[test]
fn rise_clamp_without_anti_windup_integrates_on() {
    let o = run_rise(Some(Vector2::new(1.0, 0.05)), AntiWindup::None);
    close(
        &o[1].u,
        [0.804_999_999_999_999_4, -0.05],
        "u_1 clamped on joint 2",
    );
    close(&o[2].u, [1.0, -0.05], "u_2 clamped on both");
    close(
        &o[2].integrand,
        [6.82, 12.58],
        "integrates although saturated",
    );
    close(
        &o[3].integral,
        [0.141_600_000_000_000_03, 0.409_799_999_999_999_94],
        "I_3",
    );
    close(
        &o[3].u_commanded,
        [-0.458_400_000_000_000_5, -1.330_200_000_000_000_7],
        "u_3",
    );
}

#[test]
fn rise_conditional_integration_holds_the_integral_that_deepens_saturation() {
    let o = run_rise(
        Some(Vector2::new(1.0, 0.05)),
        AntiWindup::ConditionalIntegration,
    );
    // Joint 2 sits at -limit from sample 1 on, but its integrand is positive (it pulls the
    // command back): it keeps integrating. Joint 1 at +limit with a positive integrand in
    // sample 2: held.
    close(&o[1].integrand, [4.84, 13.299_999_999_999_999], "rate 1");
    close(&o[2].integrand, [0.0, 12.58], "joint 1 held");
    close(
        &o[3].integral,
        [0.073_400_000_000_000_02, 0.409_799_999_999_999_94],
        "I_3",
    );
    close(
        &o[3].u_commanded,
        [-0.526_600_000_000_000_5, -1.330_200_000_000_000_7],
        "u_3",
    );
    close(&o[3].u, [-0.526_600_000_000_000_5, -0.05], "u_3 applied");
}

#[test]
fn rise_reset_captures_a_new_e2_initial() {
    let gains = RiseGains::new(5.0, 2.0, 3.0, 0.7).unwrap();
    let mut c = Rise::new(gains, U2, None, AntiWindup::None).unwrap();
    let [s0, s1, ..] = rise_samples();
    let z = Vector2::zeros();
    let m = Matrix2::zeros();
    let mk = |s: &[Vector2<f64>; 4]| (s[0], s[1], s[2], s[3]);
    let (q, qdot, qd, qdd) = mk(&s0);
    let sample = BaselineSample {
        q: &q,
        q_dot: &qdot,
        qd: &qd,
        qd_dot: &qdd,
        qd_ddot: &z,
        m: &m,
        bias: &z,
        gravity: &z,
        feedforward: &z,
    };
    c.update(&sample, 0.01).unwrap();
    c.reset();
    assert_eq!(c.mode(), Mode::Idle);
    assert_eq!(c.integral(), &Vector2::zeros());
    let (q, qdot, qd, qdd) = mk(&s1);
    let sample = BaselineSample {
        q: &q,
        q_dot: &qdot,
        qd: &qd,
        qd_dot: &qdd,
        ..sample
    };
    let out = c.update(&sample, 0.01).unwrap();
    close(
        &out.e2_initial,
        [0.229_999_999_999_999_98, 0.7],
        "new e2(0)",
    );
    assert_eq!(out.u, Vector2::zeros());
}

/// `good` with the field named by `input` replaced by a non-finite value.
fn poisoned<'a>(
    good: BaselineSample<'a, f64, U2>,
    input: Input,
    nan: &'a Vector2<f64>,
    nan_m: &'a Matrix2<f64>,
) -> BaselineSample<'a, f64, U2> {
    let mut s = good;
    match input {
        Input::Q => s.q = nan,
        Input::QDot => s.q_dot = nan,
        Input::Qd => s.qd = nan,
        Input::QdDot => s.qd_dot = nan,
        Input::QdDDot => s.qd_ddot = nan,
        Input::M => s.m = nan_m,
        Input::Bias => s.bias = nan,
        Input::Gravity => s.gravity = nan,
        Input::Feedforward => s.feedforward = nan,
        _ => unreachable!(),
    }
    s
}

/// Runs `update` through a closure so that one test covers all four controllers.
fn check_faults(
    name: &str,
    mut update: impl FnMut(&BaselineSample<'_, f64, U2>, f64) -> Result<Vector2<f64>, Error>,
    mut mode: impl FnMut() -> (Mode, Vector2<f64>),
    mut reset: impl FnMut(),
    bad_inputs: &[Input],
) {
    let f = Fixture::new();
    let nan = Vector2::new(0.0, f64::NAN);
    let nan_m = Matrix2::new(1.0, 0.0, 0.0, f64::INFINITY);
    let good = f.sample();
    for &input in [Input::Q, Input::QDot, Input::Qd, Input::QdDot]
        .iter()
        .chain(bad_inputs)
    {
        let bad = poisoned(good, input, &nan, &nan_m);
        update(&good, 1e-3).unwrap();
        assert_eq!(mode().0, Mode::Running, "{name}");
        assert_eq!(
            update(&bad, 1e-3).unwrap_err(),
            Error::NonFinite { input },
            "{name}: {input:?}"
        );
        assert_eq!(
            mode(),
            (Mode::Faulted, Vector2::zeros()),
            "{name}: latched, zero torque"
        );
        assert_eq!(update(&good, 1e-3).unwrap_err(), Error::Faulted, "{name}");
        reset();
        assert_eq!(mode(), (Mode::Idle, Vector2::zeros()), "{name}");
    }
    for (dt, want) in [
        (0.0, Error::NonPositiveTimeStep),
        (-1e-3, Error::NonPositiveTimeStep),
        (f64::NAN, Error::NonFinite { input: Input::Dt }),
        (f64::INFINITY, Error::NonFinite { input: Input::Dt }),
    ] {
        assert_eq!(update(&good, dt).unwrap_err(), want, "{name}: dt = {dt}");
        assert_eq!(mode(), (Mode::Faulted, Vector2::zeros()), "{name}");
        assert_eq!(update(&good, 1e-3).unwrap_err(), Error::Faulted, "{name}");
        reset();
    }
    // Fields a controller does not read are not checked.
    for input in [
        Input::QdDDot,
        Input::M,
        Input::Bias,
        Input::Gravity,
        Input::Feedforward,
    ] {
        if !bad_inputs.contains(&input) {
            let s = poisoned(good, input, &nan, &nan_m);
            assert!(
                update(&s, 1e-3).is_ok(),
                "{name}: unread {input:?} was checked"
            );
        }
    }
}

#[test]
fn bad_inputs_give_the_typed_error_and_latch_faulted() {
    use std::cell::RefCell;
    let rise = RefCell::new(
        Rise::new(
            RiseGains::new(5.0, 2.0, 3.0, 0.7).unwrap(),
            U2,
            Some(Vector2::from(LIMIT)),
            AntiWindup::ConditionalIntegration,
        )
        .unwrap(),
    );
    check_faults(
        "RISE",
        |s, dt| rise.borrow_mut().update(s, dt).map(|o| o.u),
        || {
            let c = rise.borrow();
            (c.mode(), *c.torque())
        },
        || rise.borrow_mut().reset(),
        &[],
    );
    // A refused update leaves the integral and e2(0) unchanged.
    let f = Fixture::new();
    let mut c = rise.into_inner();
    c.update(&f.sample(), 1e-3).unwrap();
    c.update(&f.sample(), 1e-3).unwrap();
    let (i, e20) = (*c.integral(), *c.e2_initial());
    let nan = Vector2::new(f64::NAN, 0.0);
    assert!(
        c.update(
            &BaselineSample {
                q: &nan,
                ..f.sample()
            },
            1e-3
        )
        .is_err()
    );
    assert_eq!((*c.integral(), *c.e2_initial()), (i, e20));
    assert_eq!(c.fault(), Some(Error::NonFinite { input: Input::Q }));

    let pd = RefCell::new(PdFeedforward::new(pd_gains(), Vector2::from(LIMIT)).unwrap());
    check_faults(
        "PD+ff",
        |s, dt| pd.borrow_mut().update(s, dt).map(|o| o.u),
        || {
            let c = pd.borrow();
            (c.mode(), *c.torque())
        },
        || pd.borrow_mut().reset(),
        &[Input::Feedforward],
    );
    let spd = RefCell::new(
        SaturatedPd::new(
            pd_gains(),
            Vector2::new(10.0, 2.0),
            Vector2::new(5.0, 1.0),
            Vector2::from(LIMIT),
        )
        .unwrap(),
    );
    check_faults(
        "saturated PD",
        |s, dt| spd.borrow_mut().update(s, dt).map(|o| o.u),
        || {
            let c = spd.borrow();
            (c.mode(), *c.torque())
        },
        || spd.borrow_mut().reset(),
        &[Input::Gravity],
    );
    let ct = RefCell::new(ComputedTorque::new(pd_gains(), Vector2::from(LIMIT)).unwrap());
    check_faults(
        "computed torque",
        |s, dt| ct.borrow_mut().update(s, dt).map(|o| o.u),
        || {
            let c = ct.borrow();
            (c.mode(), *c.torque())
        },
        || ct.borrow_mut().reset(),
        &[Input::QdDDot, Input::M, Input::Bias],
    );
}

#[test]
fn finite_inputs_that_overflow_are_refused() {
    let f = Fixture::new();
    let huge = Vector2::new(f64::MAX, 0.0);
    let neg = Vector2::new(-f64::MAX, 0.0);
    let mut ct = ComputedTorque::new(pd_gains(), Vector2::from(LIMIT)).unwrap();
    let s = BaselineSample {
        qd: &huge,
        q: &neg,
        ..f.sample()
    };
    assert_eq!(
        ct.update(&s, 1e-3).unwrap_err(),
        Error::Overflow {
            signal: Signal::Torque
        }
    );
    assert_eq!(ct.torque(), &Vector2::zeros());
    let mut rise = Rise::new(
        RiseGains::new(5.0, 2.0, 3.0, 0.7).unwrap(),
        U2,
        None,
        AntiWindup::None,
    )
    .unwrap();
    assert_eq!(
        rise.update(&s, 1e-3).unwrap_err(),
        Error::Overflow { signal: Signal::E2 }
    );
    // The saturated PD's terms stay bounded whatever the error.
    let mut spd = SaturatedPd::new(
        pd_gains(),
        Vector2::new(10.0, 2.0),
        Vector2::new(5.0, 1.0),
        Vector2::from(LIMIT),
    )
    .unwrap();
    let out = spd.update(&s, 1e-3).unwrap();
    assert_eq!(out.proportional[0], 10.0);
}

#[test]
fn gains_and_limits_are_validated_by_name() {
    assert_eq!(
        RiseGains::new(0.0, 1.0, 1.0, 1.0).unwrap_err(),
        GainError::OutOfRange { param: Param::Ks }
    );
    assert_eq!(
        RiseGains::new(1.0, 1.0, f64::NAN, 1.0).unwrap_err(),
        GainError::NonFinite {
            param: Param::Alpha2
        }
    );
    assert_eq!(
        RiseGains::new(1.0, 1.0, 1.0, -1.0).unwrap_err(),
        GainError::OutOfRange { param: Param::Beta }
    );
    let g = RiseGains::new(1.0, 1.0, 1.0, 1.0).unwrap();
    assert_eq!(
        Rise::new(g, U2, Some(Vector2::new(1.0, 0.0)), AntiWindup::None).unwrap_err(),
        GainError::OutOfRange {
            param: Param::Limit
        }
    );
    assert_eq!(
        Rise::<f64, Dyn>::new(g, Dyn(0), None, AntiWindup::None).unwrap_err(),
        GainError::DimensionMismatch {
            param: Param::Dof,
            expected: 1,
            got: 0
        }
    );
    assert_eq!(
        Rise::new(
            g,
            Dyn(2),
            Some(DVector::from_element(3, 1.0)),
            AntiWindup::None
        )
        .unwrap_err(),
        GainError::DimensionMismatch {
            param: Param::Limit,
            expected: 2,
            got: 3
        }
    );
    assert_eq!(
        PdGains::new(Vector2::new(1.0, f64::INFINITY), Vector2::new(1.0, 1.0)).unwrap_err(),
        GainError::NonFinite { param: Param::Kp }
    );
    assert_eq!(
        PdGains::new(DVector::from_element(2, 1.0), DVector::from_element(1, 1.0)).unwrap_err(),
        GainError::DimensionMismatch {
            param: Param::Kd,
            expected: 2,
            got: 1
        }
    );
    assert_eq!(
        PdGains::<f64, Dyn>::new(DVector::zeros(0), DVector::zeros(0)).unwrap_err(),
        GainError::DimensionMismatch {
            param: Param::Kp,
            expected: 1,
            got: 0
        }
    );
    assert_eq!(
        PdFeedforward::new(pd_gains(), Vector2::new(-1.0, 1.0)).unwrap_err(),
        GainError::OutOfRange {
            param: Param::Limit
        }
    );
    assert_eq!(
        SaturatedPd::new(
            pd_gains(),
            Vector2::new(1.0, 1.0),
            Vector2::new(0.0, 1.0),
            Vector2::new(1.0, 1.0)
        )
        .unwrap_err(),
        GainError::OutOfRange { param: Param::SatD }
    );
    assert_eq!(
        ComputedTorque::new(pd_gains(), Vector2::new(1.0, f64::NAN)).unwrap_err(),
        GainError::NonFinite {
            param: Param::Limit
        }
    );
    assert_eq!(
        GainError::OutOfRange { param: Param::Kp }.to_string(),
        "Kp must be > 0"
    );
    assert_eq!(
        Error::NonFinite {
            input: Input::QdDDot
        }
        .to_string(),
        "input qd'' contains a non-finite value (NaN or infinity)"
    );
}

#[test]
fn runtime_sized_controllers_share_the_code_path() {
    let f = Fixture::new();
    let d = |v: &Vector2<f64>| DVector::from_column_slice(v.as_slice());
    let (q, q_dot, qd, qd_dot, qd_ddot) =
        (d(&f.q), d(&f.q_dot), d(&f.qd), d(&f.qd_dot), d(&f.qd_ddot));
    let (bias, gravity, feedforward) = (d(&f.bias), d(&f.gravity), d(&f.feedforward));
    let m = DMatrix::from_column_slice(2, 2, f.m.as_slice());
    let s = BaselineSample {
        q: &q,
        q_dot: &q_dot,
        qd: &qd,
        qd_dot: &qd_dot,
        qd_ddot: &qd_ddot,
        m: &m,
        bias: &bias,
        gravity: &gravity,
        feedforward: &feedforward,
    };
    let gains = PdGains::new(
        DVector::from_vec(vec![100.0, 64.0]),
        DVector::from_vec(vec![20.0, 16.0]),
    )
    .unwrap();
    let mut ct = ComputedTorque::new(gains, DVector::from_vec(LIMIT.to_vec())).unwrap();
    let out = ct.update(&s, 1e-3).unwrap();
    close(
        &Vector2::new(out.u_commanded[0], out.u_commanded[1]),
        [50.180_000_000_000_01, 16.85],
        "Dyn u_cmd",
    );
    // A wrong size is a typed error that latches.
    let short = DVector::from_element(1, 0.0);
    assert_eq!(
        ct.update(&BaselineSample { bias: &short, ..s }, 1e-3)
            .unwrap_err(),
        Error::DimensionMismatch {
            input: Input::Bias,
            expected: 2,
            got: 1
        }
    );
    assert_eq!(ct.mode(), Mode::Faulted);
    let m3 = DMatrix::zeros(2, 3);
    ct.reset();
    assert_eq!(
        ct.update(&BaselineSample { m: &m3, ..s }, 1e-3)
            .unwrap_err(),
        Error::DimensionMismatch {
            input: Input::M,
            expected: 2,
            got: 3
        }
    );
    let mut rise = Rise::new(
        RiseGains::new(5.0, 2.0, 3.0, 0.7).unwrap(),
        Dyn(2),
        None,
        AntiWindup::None,
    )
    .unwrap();
    assert_eq!(
        rise.update(
            &BaselineSample {
                qd_dot: &short,
                ..s
            },
            1e-3
        )
        .unwrap_err(),
        Error::DimensionMismatch {
            input: Input::QdDot,
            expected: 2,
            got: 1
        }
    );
}
