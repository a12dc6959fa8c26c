//! Conditions (23)-(26), lambda (24), and the gain designer, against hand-computed values.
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

use nalgebra::{U2, Vector2, Vector3};
use satrise_core::{
    Bounds, Condition, DesignSpec, GainError, Gains, Param, check_conditions, design_gains,
};

const B: Bounds<f64> = Bounds {
    m_lower: 0.2,
    zeta_nd1: 10.0,
    zeta_nd2: 40.0,
};

#[test]
fn conditions_match_hand_values() {
    // g1 = 20, zeta = 0.25: a3 > 1/2 + 400 * 0.0625 / 4 = 6.75; g2 > 16;
    // beta g1 = 40 > 10 + 40 / 8 = 15; gamma_a = gamma_b = 0.2 * 20 / 2 = 2.
    let g = Gains::<f64, U2>::uniform(2.0, 1.0, 8.0, 20.0, 17.0, 2.0).unwrap();
    let r = check_conditions(&g, &B, 0.25, 0.5).unwrap();
    let a3 = r.get(Condition::Alpha3).unwrap();
    assert!((a3.rhs - 6.75).abs() < 1e-12 && a3.holds());
    assert!((r.get(Condition::Gamma2).unwrap().rhs - 16.0).abs() < 1e-12);
    let beta = r.get(Condition::Beta).unwrap();
    assert!((beta.lhs - 40.0).abs() < 1e-12 && (beta.rhs - 15.0).abs() < 1e-12);
    assert!((r.gamma_a - 2.0).abs() < 1e-12 && (r.gamma_b - 2.0).abs() < 1e-12);
    // lambda = min{1.5, 10, 1.25, 1, 2} = 1.
    assert!((r.lambda - 1.0).abs() < 1e-12);
    assert!(r.all_hold() && r.uniform_gamma1);
}

#[test]
fn violated_conditions_are_reported_with_their_margin() {
    let g = Gains::<f64, U2>::uniform(0.4, 1.0, 5.0, 20.0, 10.0, 0.5).unwrap();
    let r = check_conditions(&g, &B, 0.25, 0.5).unwrap();
    assert!(!r.all_hold());
    assert!(!r.get(Condition::Alpha1).unwrap().holds());
    assert!((r.get(Condition::Alpha3).unwrap().margin() - (5.0 - 6.75)).abs() < 1e-12);
    assert!(!r.get(Condition::Gamma2).unwrap().holds());
    assert!(!r.get(Condition::Beta).unwrap().holds());
    assert!(r.lambda < 0.0);
}

#[test]
fn per_joint_gamma1_uses_the_conservative_extremes() {
    let g = Gains::new(2.0, 1.0, 8.0, Vector2::new(20.0, 5.0), 17.0, 2.0).unwrap();
    let r = check_conditions(&g, &B, 0.25, 0.5).unwrap();
    assert!(!r.uniform_gamma1);
    assert!(
        (r.get(Condition::Alpha3).unwrap().rhs - 6.75).abs() < 1e-12,
        "uses gamma1_max"
    );
    assert!(
        (r.get(Condition::Beta).unwrap().lhs - 10.0).abs() < 1e-12,
        "uses gamma1_min"
    );
    assert!((r.gamma_a + r.gamma_b - 0.2 * 5.0).abs() < 1e-12);
}

#[test]
fn checker_rejects_bad_parameters_by_name() {
    let g = Gains::<f64, U2>::uniform(2.0, 1.0, 8.0, 20.0, 17.0, 2.0).unwrap();
    let e = check_conditions(&g, &B, 0.0, 0.5).unwrap_err();
    assert_eq!(e, GainError::OutOfRange { param: Param::Zeta });
    let e = check_conditions(&g, &B, 0.25, 1.0).unwrap_err();
    assert_eq!(
        e,
        GainError::OutOfRange {
            param: Param::GammaAFraction
        }
    );
    let bad = Bounds {
        m_lower: f64::NAN,
        ..B
    };
    assert_eq!(
        check_conditions(&g, &bad, 0.25, 0.5).unwrap_err(),
        GainError::NonFinite {
            param: Param::MLower
        }
    );
    let bad = Bounds {
        zeta_nd2: -1.0,
        ..B
    };
    assert_eq!(
        check_conditions(&g, &bad, 0.25, 0.5).unwrap_err(),
        GainError::OutOfRange {
            param: Param::ZetaNd2
        }
    );
}

#[test]
fn designer_satisfies_every_condition_with_the_margin() {
    let limits = Vector3::new(80.0, 40.0, 10.0);
    let d = design_gains(limits, &DesignSpec::new(B)).unwrap();
    assert!(d.report.all_hold());
    assert_eq!(d.gains.gamma1(), &limits);
    // zeta = sqrt(2 / g_max) balances alpha3 and gamma2 near margin * g_max / 2.
    assert!((d.zeta - (2.0_f64 / 80.0).sqrt()).abs() < 1e-12);
    assert!((d.gains.gamma2_max() - 1.5 * 40.0).abs() < 1e-9);
    // alpha3 per joint: the heaviest joint's is margin * (1/2 + g_max / 2).
    assert!((d.gains.alpha3()[0] - 1.5 * (0.5 + 40.0)).abs() < 1e-9);
    // Each joint's alpha3 is at least (25) with the margin for its own gamma1 (raised above
    // it when that joint's Routh-Hurwitz test needs more).
    let z2 = d.zeta * d.zeta;
    for (&a3, &g1) in d.gains.alpha3().iter().zip(limits.iter()) {
        assert!(a3 >= 1.5 * (0.5 + g1 * g1 * z2 / 4.0) * (1.0 - 1e-12));
    }
    for c in &d.report.checks {
        if c.rhs > 0.0 {
            assert!(
                c.lhs >= 1.5 * c.rhs * (1.0 - 1e-12),
                "{:?} lacks the margin",
                c.condition
            );
        }
    }
}

#[test]
fn designer_respects_fixed_gains_or_says_why_not() {
    let limits = Vector2::new(30.0, 10.0);
    let spec = DesignSpec {
        alpha3: Some(20.0),
        ..DesignSpec::new(B)
    };
    let d = design_gains(limits, &spec).unwrap();
    assert_eq!(d.gains.alpha3(), &Vector2::new(20.0, 20.0));
    assert!(d.report.all_hold());
    let spec = DesignSpec {
        alpha3: Some(20.0),
        gamma2: Some(30.0),
        ..DesignSpec::new(B)
    };
    assert!(design_gains(limits, &spec).unwrap().report.all_hold());
    // 4 g2 (a3 - 1/2) = 4 * 2 * 4.5 = 36 <= 900: no zeta exists.
    let spec = DesignSpec {
        alpha3: Some(5.0),
        gamma2: Some(2.0),
        ..DesignSpec::new(B)
    };
    assert_eq!(
        design_gains(limits, &spec).unwrap_err(),
        GainError::Infeasible {
            condition: Condition::Alpha3
        }
    );
    let spec = DesignSpec {
        alpha1: Some(0.3),
        ..DesignSpec::new(B)
    };
    assert_eq!(
        design_gains(limits, &spec).unwrap_err(),
        GainError::Infeasible {
            condition: Condition::Alpha1
        }
    );
    let spec = DesignSpec {
        beta: Some(0.01),
        ..DesignSpec::new(B)
    };
    assert_eq!(
        design_gains(limits, &spec).unwrap_err(),
        GainError::Infeasible {
            condition: Condition::Beta
        }
    );
    assert_eq!(
        design_gains(Vector2::new(30.0, 0.0), &DesignSpec::new(B)).unwrap_err(),
        GainError::OutOfRange {
            param: Param::Gamma1
        }
    );
    let spec = DesignSpec {
        margin: 1.0,
        ..DesignSpec::new(B)
    };
    assert_eq!(
        design_gains(limits, &spec).unwrap_err(),
        GainError::OutOfRange {
            param: Param::Margin
        }
    );
    assert_eq!(
        GainError::Infeasible {
            condition: Condition::Beta
        }
        .to_string(),
        "no gains satisfy beta gamma1 > zeta_Nd1 + zeta_Nd2/alpha3 (26) with the values fixed by the caller"
    );
}

#[test]
fn designer_works_in_f32() {
    let b = Bounds {
        m_lower: 0.2_f32,
        zeta_nd1: 10.0,
        zeta_nd2: 40.0,
    };
    let d = design_gains(Vector2::new(30.0_f32, 10.0), &DesignSpec::new(b)).unwrap();
    assert!(d.report.all_hold());
}
