//! A per-joint alpha3 (`A3 = diag(alpha3_i)` in (8) and (15); docs/lyapunov.md, "Per-joint
//! conditions"): validated like gamma1, broadcast by the scalar constructors, used joint by
//! joint by the law, (25)-(26), Routh-Hurwitz and the designer.
#![allow(clippy::unwrap_used, clippy::indexing_slicing, clippy::float_cmp)]

use satrise_core::nalgebra::{DVector, Matrix2, Vector2};
use satrise_core::{
    Bounds, Condition, DesignSpec, GainError, Gains, Law, Param, Sample, SatRise, check_conditions,
    design_gains, hurwitz_check,
};

#[test]
fn per_joint_alpha3_is_validated_naming_alpha3() {
    let g = Gains::new(0.8, 0.1, 1.0, Vector2::new(30.0, 8.0), 15.0, 2.0).unwrap();
    assert_eq!(
        g.alpha3(),
        &Vector2::new(1.0, 1.0),
        "the scalar constructor broadcasts"
    );
    let g = g.with_alpha3(Vector2::new(20.0, 3.0)).unwrap();
    assert_eq!((g.alpha3_min(), g.alpha3_max()), (3.0, 20.0));
    for (bad, err) in [
        (
            Vector2::new(20.0, 0.0),
            GainError::OutOfRange {
                param: Param::Alpha3,
            },
        ),
        (
            Vector2::new(-1.0, 3.0),
            GainError::OutOfRange {
                param: Param::Alpha3,
            },
        ),
        (
            Vector2::new(20.0, f64::NAN),
            GainError::NonFinite {
                param: Param::Alpha3,
            },
        ),
    ] {
        assert_eq!(g.clone().with_alpha3(bad).unwrap_err(), err);
    }
    let d = Gains::new(0.8, 0.1, 1.0, DVector::from_vec(vec![30.0, 8.0]), 15.0, 2.0).unwrap();
    let e = d
        .with_alpha3(DVector::from_vec(vec![1.0, 2.0, 3.0]))
        .unwrap_err();
    assert_eq!(
        e,
        GainError::DimensionMismatch {
            param: Param::Alpha3,
            expected: 2,
            got: 3
        }
    );
    assert!(e.to_string().contains("alpha3"), "{e}");
}

#[test]
fn conditions_and_hurwitz_are_per_joint() {
    let b = Bounds {
        m_lower: 0.1,
        zeta_nd1: 1.0,
        zeta_nd2: 4.0,
    };
    let zeta = 0.5_f64;
    let g = Gains::new(0.8, 0.1, 1.0, Vector2::new(30.0, 8.0), 15.0, 2.0)
        .unwrap()
        .with_alpha3(Vector2::new(60.0, 5.0))
        .unwrap();
    let r = check_conditions(&g, &b, zeta, 0.5).unwrap();
    // (25) per joint: 60 > 1/2 + 900/16 = 56.75 and 5 > 1/2 + 64/16 = 4.5; the worst joint
    // (smallest margin) is reported.
    let a3 = r.get(Condition::Alpha3).unwrap();
    assert_eq!((a3.lhs, a3.rhs), (5.0, 0.5 + 64.0 * 0.25 / 4.0));
    assert!(r.all_hold());
    // (26) per joint: beta gamma1_i > zeta_Nd1 + zeta_Nd2 / alpha3_i; worst is joint 1.
    let beta = r.get(Condition::Beta).unwrap();
    assert_eq!((beta.lhs, beta.rhs), (16.0, 1.0 + 4.0 / 5.0));
    // A shared alpha3 of 5 fails (25) on the heavy joint.
    let shared = Gains::new(0.8, 0.1, 5.0, Vector2::new(30.0, 8.0), 15.0, 2.0).unwrap();
    assert!(!check_conditions(&shared, &b, zeta, 0.5).unwrap().all_hold());
    // Routh-Hurwitz is evaluated with each joint's own alpha3.
    let worst = (0..2)
        .map(|i| hurwitz_check(i, 0.8, 0.1, g.alpha3()[i], g.gamma1()[i], 15.0))
        .min_by(|a, b| a.relative_margin().total_cmp(&b.relative_margin()))
        .unwrap();
    assert_eq!(r.hurwitz, worst);
}

#[test]
fn the_law_uses_each_joints_alpha3_and_the_broadcast_is_exact() {
    let m = Matrix2::new(3.0, 0.4, 0.4, 0.5);
    let md = Matrix2::new(0.1, 0.0, 0.0, 0.05);
    let run = |g: Gains<f64, _>| {
        let mut c = SatRise::new(g, Law::Derived);
        let q = Vector2::new(0.1, -0.2);
        let z = Vector2::zeros();
        let mut u = Vector2::zeros();
        for _ in 0..50 {
            let sample = Sample {
                q: &q,
                q_dot: &z,
                qd: &z,
                qd_dot: &z,
                m: &m,
                m_dot: &md,
            };
            u = c.update(&sample, 1e-3).unwrap().u;
        }
        u
    };
    let one = Gains::new(2.0, 1.0, 12.0, Vector2::new(20.0, 8.0), 12.0, 2.0).unwrap();
    let each = one.clone().with_alpha3(Vector2::new(12.0, 12.0)).unwrap();
    assert_eq!(
        run(one.clone()),
        run(each),
        "one alpha3 broadcast is the scalar law exactly"
    );
    let other = one.clone().with_alpha3(Vector2::new(12.0, 3.0)).unwrap();
    assert_ne!(run(one), run(other));
}

#[test]
fn the_designer_chooses_alpha3_per_joint() {
    let spec = DesignSpec::new(Bounds {
        m_lower: 0.1,
        zeta_nd1: 1.0,
        zeta_nd2: 4.0,
    });
    let d = design_gains(Vector2::new(30.0_f64, 8.0), &spec).unwrap();
    let (a3, z2) = (d.gains.alpha3(), d.zeta * d.zeta);
    // (25) per joint with the margin: alpha3_i = 1.5 (1/2 + gamma1_i^2 zeta^2 / 4).
    assert!((a3[0] - 1.5 * (0.5 + 900.0 * z2 / 4.0)).abs() < 1e-9);
    assert!(a3[1] >= 1.5 * (0.5 + 64.0 * z2 / 4.0) - 1e-9);
    assert!(a3[1] < a3[0]);
    assert!(d.report.all_hold_and_hurwitz());
    // One shared alpha3 (the C ABI's mode) is the paper's: from gamma1_max.
    let shared = design_gains(
        Vector2::new(30.0, 8.0),
        &DesignSpec {
            per_joint_alpha3: false,
            ..spec
        },
    )
    .unwrap();
    assert_eq!(shared.gains.alpha3_min(), shared.gains.alpha3_max());
    assert!(shared.report.all_hold_and_hurwitz());
    // With alpha2 fixed, each joint's alpha3 is raised for its own Routh-Hurwitz test only.
    let fixed = design_gains(
        Vector2::new(30.0, 8.0),
        &DesignSpec {
            alpha2: Some(0.01),
            ..spec
        },
    )
    .unwrap();
    assert!(fixed.report.all_hold_and_hurwitz());
    for i in 0..2 {
        let g = &fixed.gains;
        assert!(
            hurwitz_check(
                i,
                g.alpha1(),
                g.alpha2(),
                g.alpha3()[i],
                g.gamma1()[i],
                g.gamma2()[i]
            )
            .holds()
        );
    }
}

#[test]
fn a_free_per_joint_alpha3_takes_the_routh_hurwitz_raise_not_alpha2() {
    // gamma1 = (30, 8) with the default zeta: the light joint needs a larger alpha2 + alpha3
    // for Routh-Hurwitz; its own alpha3 is raised and alpha2 stays 1.
    let spec = DesignSpec::new(Bounds {
        m_lower: 0.1,
        zeta_nd1: 1.0,
        zeta_nd2: 4.0,
    });
    let d = design_gains(Vector2::new(30.0_f64, 8.0), &spec).unwrap();
    assert_eq!(d.gains.alpha2(), 1.0);
    assert!(d.report.all_hold_and_hurwitz());
    let z2 = d.zeta * d.zeta;
    let from_25 = 1.5 * (0.5 + 64.0 * z2 / 4.0);
    let a3 = d.gains.alpha3()[1];
    assert!(
        a3 > 2.0 * from_25,
        "raised for Routh-Hurwitz: {a3} vs {from_25}"
    );
    assert!(hurwitz_check(1, 2.0, 1.0, a3, 8.0, d.gains.gamma2_max()).relative_margin() > 0.0);
}
