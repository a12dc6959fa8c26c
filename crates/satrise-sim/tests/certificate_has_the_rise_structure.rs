//! The SDP certificate (feature `sdp`): its X has the RISE structure and certifies the decay
//! rate it reports, a perturbed X does not, a certificate needs `gamma1 > alpha1 + alpha2 +
//! alpha3`, and the designer's max-decay mode finds one on the light joint.
#![cfg(feature = "sdp")]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use nalgebra::{DVector, Matrix4};
use satrise_core::{Bounds, DesignSpec, linearisation};
use satrise_sim::certificate::{
    CertificateError, certify, decay_rate, design_max_decay, has_rise_structure,
};

#[test]
fn the_certificate_has_the_structure_and_its_rate() {
    let (a1, a2, a3, g1, g2) = (2.0, 1.0, 12.0, 20.0, 12.0);
    let c = certify(a1, a2, a3, g1, g2).unwrap();
    let a = linearisation(a1, a2, a3, g1, g2);
    assert!(has_rise_structure(&c.x), "{}", c.x);
    assert!(c.x.symmetric_eigenvalues().min() > 0.0);
    assert!((decay_rate(&a, &c.x) - c.sigma).abs() < 1e-9);
    // The (r, r) entry of A'X + XA bounds sigma by gamma1 - (alpha1 + alpha2 + alpha3) = 5,
    // and the structure-free supremum bounds it too.
    assert!(c.sigma > 0.0 && c.sigma < g1 - (a1 + a2 + a3));
    assert!(c.sigma <= c.sigma_unstructured * (1.0 + 1e-9));
    println!("sigma = {}, unstructured {}", c.sigma, c.sigma_unstructured);
}

#[test]
fn a_perturbed_x_is_not_a_certificate() {
    let (a1, a2, a3, g1, g2) = (2.0, 1.0, 12.0, 20.0, 12.0);
    let c = certify(a1, a2, a3, g1, g2).unwrap();
    let a = linearisation(a1, a2, a3, g1, g2);
    // Any perturbation certifies less (the optimum is on the boundary), and one breaking the
    // structure with a large (e1, s) term certifies no decay at all.
    for (i, j) in [(0, 1), (0, 2), (1, 2), (2, 2), (1, 3)] {
        for sign in [-1.0, 1.0] {
            let mut e = Matrix4::zeros();
            e[(i, j)] = 1.0;
            e[(j, i)] = 1.0;
            let x = c.x + e * (sign * 1e-3 * c.x.amax());
            assert!(
                decay_rate(&a, &x) <= c.sigma + 1e-6 * c.sigma,
                "({i}, {j}) {sign}"
            );
        }
    }
    let mut worst = f64::INFINITY;
    for (i, j) in [(0, 1), (0, 2), (1, 2), (0, 3), (2, 3)] {
        for sign in [-1.0, 1.0] {
            let mut x = c.x;
            let t = sign * 0.9 * (c.x[(i, i)] * c.x[(j, j)]).sqrt();
            x[(i, j)] += t;
            x[(j, i)] += t;
            worst = worst.min(decay_rate(&a, &x));
        }
    }
    assert!(worst < 0.0, "a perturbed X must fail: {worst}");
}

#[test]
fn no_certificate_when_gamma1_is_below_alpha1_plus_alpha2_plus_alpha3() {
    // The designer's default gains for the light joint: alpha1 + alpha2 + alpha3 = 15 = gamma1.
    assert_eq!(
        certify(2.0, 1.0, 12.0, 15.0, 0.75 * 15.0),
        Err(CertificateError::Infeasible)
    );
    // The example of issue 14 is not even Hurwitz.
    assert!(matches!(
        certify(3.0, 0.1, 1.0, 1.0, 1.0),
        Err(CertificateError::NotHurwitz(_))
    ));
    assert_eq!(
        certify(f64::NAN, 1.0, 1.0, 1.0, 1.0),
        Err(CertificateError::BadGain("alpha1"))
    );
}

#[test]
fn the_max_decay_designer_certifies_the_light_joint() {
    let spec = DesignSpec::new(Bounds {
        m_lower: 0.0083,
        zeta_nd1: 0.053,
        zeta_nd2: 0.128,
    });
    let d = design_max_decay(&DVector::from_element(1, 15.0), &spec).unwrap();
    assert!(d.design.report.all_hold_and_hurwitz());
    assert!(d.sigma > 1.0, "sigma {}", d.sigma);
    // Unequal torque limits (30, 8): with one shared alpha3, (25) with gamma1_max leaves no
    // room below gamma1_min; with alpha3 per joint (the default) both joints are certified.
    let shared = DesignSpec {
        per_joint_alpha3: false,
        ..spec
    };
    let err = design_max_decay(&DVector::from_vec(vec![30.0, 8.0]), &shared).unwrap_err();
    assert!(
        err.contains("gamma1_i > alpha1 + alpha2 + alpha3_i"),
        "{err}"
    );
    let d = design_max_decay(&DVector::from_vec(vec![30.0, 8.0]), &spec).unwrap();
    assert_eq!(d.certificates.len(), 2);
    assert!(d.sigma > 0.0 && d.design.report.all_hold_and_hurwitz());
}
