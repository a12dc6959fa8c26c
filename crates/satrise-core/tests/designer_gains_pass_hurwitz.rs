//! The designer never returns gains whose linearisation fails Routh-Hurwitz, and says why when
//! none exist; the test itself in f32 and f64 on hand-computed values.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    clippy::indexing_slicing
)]

use nalgebra::{DVector, Vector2};
use proptest::prelude::*;
use satrise_core::{
    Bounds, Condition, DesignSpec, GainError, Gains, check_conditions, design_gains, hurwitz_check,
};

#[test]
fn hand_computed_routh_hurwitz_in_f32_and_f64() {
    // (2, 1, 12, 20, 12): K = 20 * 27 = 540, lhs = 540 * 14 * 18 = 136080, rhs = 32^2 * 25.
    let h = hurwitz_check(3, 2.0_f64, 1.0, 12.0, 20.0, 12.0);
    assert_eq!(h.joint, 3);
    assert_eq!(h.coefficients, [32.0, 540.0, 7560.0, 13500.0]);
    assert_eq!((h.checks[1].lhs, h.checks[1].rhs), (136_080.0, 25_600.0));
    assert!(h.holds() && h.relative_margin() > 0.0);
    let h32 = hurwitz_check(0, 2.0_f32, 1.0, 12.0, 20.0, 12.0);
    assert!(h32.holds());
    assert_eq!(h32.checks[1].lhs, 136_080.0_f32);
    // The example of issue 14: gamma1 = 1 < alpha1 = 3.
    let bad = hurwitz_check(0, 3.0_f32, 0.1, 1.0, 1.0, 1.0);
    assert!(!bad.holds() && !bad.checks[0].holds() && bad.relative_margin() < 0.0);
    assert_eq!(bad.checks[0].condition, Condition::HurwitzGamma1);
}

#[test]
fn the_report_names_the_worst_joint() {
    // Joint 1 has gamma1 = 1.5 < alpha1 = 2.
    let g = Gains::new(2.0, 1.0, 8.0, Vector2::new(20.0, 1.5), 17.0, 2.0).unwrap();
    let b = Bounds {
        m_lower: 0.2,
        zeta_nd1: 1.0,
        zeta_nd2: 1.0,
    };
    let r = check_conditions(&g, &b, 0.25, 0.5).unwrap();
    assert!(!r.is_hurwitz());
    assert_eq!(r.hurwitz.joint, 1);
    assert_eq!(r.hurwitz.gamma1, 1.5);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn designed_gains_always_pass_routh_hurwitz(
        log_gamma1 in proptest::collection::vec(-0.25_f64..3.0, 1..=7),
        log_margin in -2.0_f64..0.5,
        log_m in -3.0_f64..1.0,
        log_z1 in -2.0_f64..3.0,
        log_z2 in -2.0_f64..4.0,
    ) {
        let gamma1 = DVector::from_iterator(log_gamma1.len(), log_gamma1.iter().map(|l| 10f64.powf(*l)));
        let spec = DesignSpec {
            margin: 1.0 + 10f64.powf(log_margin),
            ..DesignSpec::new(Bounds {
                m_lower: 10f64.powf(log_m),
                zeta_nd1: 10f64.powf(log_z1),
                zeta_nd2: 10f64.powf(log_z2),
            })
        };
        let d = design_gains(gamma1.clone(), &spec).unwrap();
        prop_assert!(d.report.all_hold_and_hurwitz(), "{:?}", d.report);
        let g = &d.gains;
        for (i, (&g1, &a3)) in gamma1.iter().zip(g.alpha3().iter()).enumerate() {
            prop_assert!(hurwitz_check(i, g.alpha1(), g.alpha2(), a3, g1, g.gamma2_max()).holds());
        }
    }
}

#[test]
fn no_gains_for_a_torque_bound_of_one_half_or_less() {
    let spec = DesignSpec::new(Bounds {
        m_lower: 1.0,
        zeta_nd1: 1.0,
        zeta_nd2: 1.0,
    });
    let err = design_gains(Vector2::new(10.0, 0.5), &spec).unwrap_err();
    assert_eq!(
        err,
        GainError::NotHurwitz {
            joint: 1,
            condition: Condition::HurwitzGamma1
        }
    );
    let text = err.to_string();
    assert!(
        text.contains("joint 1") && text.contains("gamma1 > alpha1 > 1/2"),
        "{text}"
    );
    // A fixed alpha1 at or above a joint's gamma1.
    let fixed = DesignSpec {
        alpha1: Some(3.0),
        ..spec
    };
    let err = design_gains(Vector2::new(10.0, 2.0), &fixed).unwrap_err();
    assert!(
        matches!(err, GainError::NotHurwitz { joint: 1, .. }),
        "{err}"
    );
}

#[test]
fn fixed_alpha2_and_alpha3_too_small_are_refused() {
    // gamma1 = 1: alpha1 = sqrt(1/2), gamma2 = 0.75 (zeta^2 = 2); the Routh inequality needs
    // alpha2 + alpha3 > about 8.5, far above 0.1 + 1.5.
    let spec = DesignSpec {
        alpha2: Some(0.1),
        alpha3: Some(1.5),
        ..DesignSpec::new(Bounds {
            m_lower: 1.0,
            zeta_nd1: 0.05,
            zeta_nd2: 0.1,
        })
    };
    let err = design_gains(DVector::from_element(1, 1.0), &spec).unwrap_err();
    assert_eq!(
        err,
        GainError::NotHurwitz {
            joint: 0,
            condition: Condition::HurwitzRouth
        }
    );
    assert!(err.to_string().contains("alpha2 or alpha3 free"), "{err}");
    // With alpha3 free, it is raised instead.
    let d = design_gains(
        DVector::from_element(1, 1.0),
        &DesignSpec {
            alpha3: None,
            ..spec
        },
    )
    .unwrap();
    assert_eq!(d.gains.alpha2(), 0.1);
    assert!(d.report.all_hold_and_hurwitz());
}
