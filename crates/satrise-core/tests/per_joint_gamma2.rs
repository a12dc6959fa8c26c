//! A per-joint gamma2 (`G2 = diag(gamma2_i)` in (9), `M G2 e2` in `h`; docs/reproduction.md,
//! "A per-joint gamma2"): validated like alpha3, broadcast by the scalar constructors, used
//! joint by joint by both laws, (25), lambda (24) and Routh-Hurwitz.
#![allow(clippy::unwrap_used, clippy::indexing_slicing, clippy::float_cmp)]

use satrise_core::law::evaluate;
use satrise_core::nalgebra::{DVector, Matrix2, U2, Vector2};
use satrise_core::{
    Bounds, Condition, GainError, Gains, Law, Param, Sample, SatRise, Signals, State,
    check_conditions, hurwitz_check,
};

#[test]
fn per_joint_gamma2_is_validated_naming_gamma2() {
    let g = Gains::new(0.8, 0.1, 1.0, Vector2::new(30.0, 8.0), 15.0, 2.0).unwrap();
    assert_eq!(
        g.gamma2(),
        &Vector2::new(15.0, 15.0),
        "the scalar constructor broadcasts"
    );
    let g = g.with_gamma2(Vector2::new(20.0, 3.0)).unwrap();
    assert_eq!((g.gamma2_min(), g.gamma2_max()), (3.0, 20.0));
    for (bad, err) in [
        (
            Vector2::new(20.0, 0.0),
            GainError::OutOfRange {
                param: Param::Gamma2,
            },
        ),
        (
            Vector2::new(-1.0, 3.0),
            GainError::OutOfRange {
                param: Param::Gamma2,
            },
        ),
        (
            Vector2::new(20.0, f64::INFINITY),
            GainError::NonFinite {
                param: Param::Gamma2,
            },
        ),
    ] {
        assert_eq!(g.clone().with_gamma2(bad).unwrap_err(), err);
    }
    let d = Gains::new(0.8, 0.1, 1.0, DVector::from_vec(vec![30.0, 8.0]), 15.0, 2.0).unwrap();
    let e = d.with_gamma2(DVector::from_vec(vec![1.0])).unwrap_err();
    assert_eq!(
        e,
        GainError::DimensionMismatch {
            param: Param::Gamma2,
            expected: 2,
            got: 1
        }
    );
    assert!(e.to_string().contains("gamma2"), "{e}");
}

#[test]
fn condition_25_and_lambda_take_the_smallest_gamma2() {
    let b = Bounds {
        m_lower: 0.1,
        zeta_nd1: 1.0,
        zeta_nd2: 4.0,
    };
    let zeta = 0.5_f64; // 1/zeta^2 = 4
    let g = Gains::new(0.8, 0.1, 60.0, Vector2::new(30.0, 8.0), 15.0, 2.0)
        .unwrap()
        .with_gamma2(Vector2::new(15.0, 5.0))
        .unwrap();
    let r = check_conditions(&g, &b, zeta, 0.5).unwrap();
    let g2 = r.get(Condition::Gamma2).unwrap();
    assert_eq!((g2.lhs, g2.rhs), (5.0, 4.0));
    assert!(r.all_hold());
    // lambda (24): min(a1 - 1/2, 2 a2 + a3_min, (25)'s alpha3 margin, g2_min - 1/zeta^2,
    // gamma_a) = a1 - 1/2 here; with gamma2_2 = 4.1 the gamma2 term binds.
    let tight = g.clone().with_gamma2(Vector2::new(15.0, 4.1)).unwrap();
    let rt = check_conditions(&tight, &b, zeta, 0.5).unwrap();
    assert!((rt.lambda - (4.1 - 4.0)).abs() < 1e-12, "{}", rt.lambda);
    // One joint below 1/zeta^2 fails (25).
    let low = g.clone().with_gamma2(Vector2::new(15.0, 3.0)).unwrap();
    let rl = check_conditions(&low, &b, zeta, 0.5).unwrap();
    assert!(!rl.get(Condition::Gamma2).unwrap().holds());
    assert!(rl.lambda < 0.0);
    // Routh-Hurwitz is evaluated with each joint's own gamma2.
    let worst = (0..2)
        .map(|i| hurwitz_check(i, 0.8, 0.1, 60.0, g.gamma1()[i], g.gamma2()[i]))
        .min_by(|a, b| a.relative_margin().total_cmp(&b.relative_margin()))
        .unwrap();
    assert_eq!(r.hurwitz, worst);
}

fn run(g: Gains<f64, U2>, law: Law) -> Vector2<f64> {
    let m = Matrix2::new(3.0, 0.4, 0.4, 0.5);
    let md = Matrix2::new(0.1, 0.0, 0.0, 0.05);
    let mut c = SatRise::new(g, law);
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
}

#[test]
fn both_laws_use_each_joints_gamma2_and_the_broadcast_is_exact() {
    let one = Gains::new(2.0, 1.0, 12.0, Vector2::new(20.0, 8.0), 12.0, 2.0).unwrap();
    let each = one.clone().with_gamma2(Vector2::new(12.0, 12.0)).unwrap();
    let other = one.clone().with_gamma2(Vector2::new(12.0, 3.0)).unwrap();
    for law in [Law::Derived, Law::AsPrinted] {
        assert_eq!(
            run(one.clone(), law),
            run(each.clone(), law),
            "{law:?}: one gamma2 broadcast is the scalar law exactly"
        );
        assert_ne!(run(one.clone(), law), run(other.clone(), law), "{law:?}");
    }
}

#[test]
fn h_holds_m_g2_e2_and_s_dot_holds_g2_s() {
    // Uniform gamma1, so the derived law's G1 weighting cancels: h = M (a2 Tanh(e2) +
    // (A3 + G2) e2 + a1 Sech2(e1) e2) - Mdot e2 + beta sgn(e2) (15), s' = -g1 e2 + Tanh(e1)
    // - G2 s (9).
    let (a1, a2, a3, g1, beta) = (2.0, 1.0, 12.0, 20.0, 2.0);
    let g2 = Vector2::new(12.0, 3.0);
    let gains = Gains::<f64, U2>::uniform(a1, a2, a3, g1, 7.0, beta)
        .unwrap()
        .with_gamma2(g2)
        .unwrap();
    let m = Matrix2::new(3.0, 0.4, 0.4, 0.5);
    let md = Matrix2::new(0.1, 0.0, 0.0, 0.05);
    let q = Vector2::new(0.1, -0.2);
    let qd = Vector2::new(0.3, 0.1);
    let z = Vector2::zeros();
    let state = State {
        w: Vector2::new(0.2, -0.1),
        s: Vector2::new(0.3, -0.4),
    };
    let sample = Sample {
        q: &q,
        q_dot: &z,
        qd: &qd,
        qd_dot: &z,
        m: &m,
        m_dot: &md,
    };
    let mut out = Signals::zeros_generic(U2);
    evaluate(&gains, Law::Derived, &state, &sample, &mut out).unwrap();
    let e1 = qd - q;
    let t1 = e1.map(f64::tanh);
    let e2 = a1 * t1 + state.s;
    let sech2 = t1.map(|t| 1.0 - t * t);
    let x = a2 * e2.map(f64::tanh)
        + a3 * e2
        + Matrix2::from_diagonal(&g2) * e2
        + a1 * sech2.component_mul(&e2);
    let h = m * x - md * e2 + beta * e2.map(f64::signum);
    assert!((out.h - h).norm() < 1e-12, "{} vs {}", out.h, h);
    let s_dot = -g1 * e2 + t1 - Matrix2::from_diagonal(&g2) * state.s;
    assert!((out.s_dot - s_dot).norm() < 1e-12);
}
