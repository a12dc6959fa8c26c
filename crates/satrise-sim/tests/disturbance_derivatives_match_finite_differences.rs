//! Every disturbance term's `d'` and `d''` equal central finite differences, the stated
//! bounds hold on a dense grid, and per-joint sums add up.

#![allow(clippy::float_cmp)] // exact equality is part of what these tests pin

use satrise_sim::disturbance::{Disturbance, DisturbanceSample, DisturbanceTerm, JointDisturbance};

fn terms() -> Vec<DisturbanceTerm> {
    vec![
        DisturbanceTerm::Constant { amplitude: -0.7 },
        DisturbanceTerm::Sine {
            amplitude: 0.5,
            omega: 3.0,
            phase: 0.2,
        },
        DisturbanceTerm::Gaussian {
            amplitude: 2.0,
            center: 1.0,
            width: 0.3,
        },
        DisturbanceTerm::Bump {
            amplitude: -1.5,
            center: 2.0,
            half_width: 0.5,
        },
    ]
}

#[test]
fn disturbance_derivatives_match_finite_differences() {
    let h = 1e-6;
    for term in terms() {
        for k in 0..400 {
            let t = f64::from(k) * 0.01;
            let (d, up, dn) = (
                term.derivatives(t),
                term.derivatives(t + h),
                term.derivatives(t - h),
            );
            for order in 1..3 {
                let fd = (up[order - 1] - dn[order - 1]) / (2.0 * h);
                let scale = d[order].abs().max(1.0);
                assert!(
                    (d[order] - fd).abs() <= 1e-5 * scale,
                    "{term:?} order {order} at t = {t}: {} vs {fd}",
                    d[order]
                );
            }
        }
    }
}

#[test]
fn disturbance_bounds_hold() {
    for term in terms() {
        let b = term.bound();
        for k in 0..40_000 {
            let t = -1.0 + f64::from(k) * 1e-4;
            let d = term.derivatives(t);
            for i in 0..3 {
                assert!(
                    d[i].abs() <= b[i] * (1.0 + 1e-12),
                    "{term:?}: |d^({i})({t})| = {} > {}",
                    d[i],
                    b[i]
                );
            }
        }
    }
}

#[test]
fn bump_is_compactly_supported_and_peaks_at_center() {
    let bump = DisturbanceTerm::Bump {
        amplitude: 3.0,
        center: 1.0,
        half_width: 0.25,
    };
    assert_eq!(bump.derivatives(0.75), [0.0; 3]);
    assert_eq!(bump.derivatives(1.25), [0.0; 3]);
    assert_eq!(bump.derivatives(5.0), [0.0; 3]);
    assert_eq!(bump.derivatives(1.0)[0], 3.0);
    // Just inside the support everything is tiny and finite.
    let d = bump.derivatives(0.7501);
    assert!(d.iter().all(|v| v.is_finite() && v.abs() < 1e-10), "{d:?}");
}

#[test]
fn joint_disturbance_sums_terms_per_joint() {
    let all = terms();
    let dist = JointDisturbance::new(vec![all.clone(), vec![], vec![all[1]]]);
    assert_eq!(dist.dof(), 3);
    let mut s = DisturbanceSample::new(3);
    let t = 1.9;
    dist.eval(t, &mut s);
    let sum = all.iter().fold([0.0; 3], |acc, term| {
        let d = term.derivatives(t);
        [acc[0] + d[0], acc[1] + d[1], acc[2] + d[2]]
    });
    assert!((s.d[0] - sum[0]).abs() < 1e-15 && (s.dd[0] - sum[1]).abs() < 1e-15);
    assert!((s.ddd[0] - sum[2]).abs() < 1e-12);
    assert_eq!([s.d[1], s.dd[1], s.ddd[1]], [0.0; 3]);
    assert_eq!(s.d[2], all[1].derivatives(t)[0]);
    let mut v = nalgebra::DVector::zeros(3);
    dist.value(t, &mut v);
    assert_eq!(v, s.d);
    let bounds = dist.bounds();
    assert_eq!(bounds.len(), 3);
    assert_eq!(bounds[1], [0.0; 3]);
    assert_eq!(JointDisturbance::zero(2).dof(), 2);
}

#[test]
fn value_alone_is_the_first_derivative_entry_bit_for_bit() {
    for term in terms() {
        for k in 0..4000 {
            let t = f64::from(k) * 0.001 - 0.5;
            assert_eq!(
                term.value(t).to_bits(),
                term.derivatives(t)[0].to_bits(),
                "{term:?} at t = {t}"
            );
        }
    }
}
