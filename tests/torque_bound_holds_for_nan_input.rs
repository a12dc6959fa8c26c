//! Through the `satrise` facade: a NaN in any input is refused with an error naming it, the
//! controller latches Faulted and its torque is zero; valid inputs never exceed the bound.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use satrise::nalgebra::{Matrix3, U3, Vector3};
use satrise::{Error, Gains, Input, Law, Mode, Sample, SatRise};

#[test]
fn nan_in_each_input_is_named_and_the_torque_is_zero() {
    let gamma1 = Vector3::new(40.0_f32, 20.0, 5.0);
    let gains = Gains::new(2.0, 1.0, 20.0, gamma1, 20.0, 1.0).unwrap();
    let q = Vector3::new(0.3_f32, -0.2, 0.1);
    let z = Vector3::zeros();
    let m = Matrix3::new(2.0, 0.1, 0.0, 0.1, 1.0, 0.05, 0.0, 0.05, 0.3);
    let md = Matrix3::zeros();
    let nan = Vector3::new(0.0, f32::NAN, 0.0);
    let mut nan_m = m;
    nan_m[(2, 1)] = f32::NAN;
    let ok = Sample {
        q: &q,
        q_dot: &z,
        qd: &z,
        qd_dot: &z,
        m: &m,
        m_dot: &md,
    };
    let cases = [
        (Sample { q: &nan, ..ok }, Input::Q),
        (Sample { q_dot: &nan, ..ok }, Input::QDot),
        (Sample { qd: &nan, ..ok }, Input::Qd),
        (Sample { qd_dot: &nan, ..ok }, Input::QdDot),
        (Sample { m: &nan_m, ..ok }, Input::M),
        (
            Sample {
                m_dot: &nan_m,
                ..ok
            },
            Input::MDot,
        ),
    ];
    for (sample, input) in cases {
        let mut c = SatRise::<f32, U3>::new(gains.clone(), Law::Derived);
        for _ in 0..100 {
            let u = c.update(&ok, 1e-3).unwrap().u;
            assert!(u.iter().zip(gamma1.iter()).all(|(u, g)| u.abs() <= *g));
        }
        let before = c.state().clone();
        assert_eq!(
            c.update(&sample, 1e-3).unwrap_err(),
            Error::NonFinite { input }
        );
        assert_eq!(c.state(), &before);
        assert_eq!(c.mode(), Mode::Faulted);
        assert_eq!(c.torque(), &Vector3::zeros());
    }
}
