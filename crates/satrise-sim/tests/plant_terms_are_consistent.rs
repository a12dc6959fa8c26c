//! Structural properties every analytic plant must have, at many random states:
//! `M` symmetric positive definite, `Mdot` equal to the central difference
//! `(M(q + h q') - M(q - h q')) / (2h)` to ~1e-6, `Mdot - 2 Vm` skew-symmetric where `Vm` is
//! exposed, `Vm q'` equal to the exposed `Vm` times `q'`, `G = dU/dq`, and forward and inverse
//! dynamics inverse to each other.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use satrise_sim::plant::Plant;
use satrise_sim::plants::{Link, NLinkArm, Pendulum, TwoLinkArm};

fn assert_close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64, what: &str) {
    let err = (a - b).amax();
    let scale = a.amax().max(b.amax()).max(1.0);
    assert!(err <= tol * scale, "{what}: max error {err:e}\n{a}\n{b}");
}

/// Checks `M` SPD and symmetric, `Mdot` against finite differences, forward/inverse dynamics.
fn check_plant<P: Plant>(plant: &P, q: &DVector<f64>, qd: &DVector<f64>, tau: &DVector<f64>) {
    let n = plant.dof();
    let mut ws = plant.workspace();
    let mut m = DMatrix::zeros(n, n);
    plant.mass_matrix(&mut ws, q, &mut m);
    assert_close(&m, &m.transpose(), 1e-14, "M symmetric");
    let eig = m.clone().symmetric_eigen();
    assert!(eig.eigenvalues.min() > 0.0, "M not positive definite: {m}");

    let mut mdot = DMatrix::zeros(n, n);
    plant.mass_matrix_dot(&mut ws, q, qd, &mut mdot);
    let h = 1e-6;
    let (mut mp, mut mm) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    plant.mass_matrix(&mut ws, &(q + qd * h), &mut mp);
    plant.mass_matrix(&mut ws, &(q - qd * h), &mut mm);
    let fd = (mp - mm) / (2.0 * h);
    assert_close(&mdot, &fd, 1e-6, "Mdot vs finite difference");

    // G = dU/dq: compare with the finite difference of the potential energy at q' = 0.
    let zero = DVector::zeros(n);
    let mut g = DVector::zeros(n);
    plant.gravity(&mut ws, q, &mut g);
    let g_scale = g.amax().max(1.0);
    for (i, &gi) in g.iter().enumerate() {
        let e = DVector::from_fn(n, |j, _| if j == i { 1e-6 } else { 0.0 });
        let up = plant.energy(&mut ws, &(q + &e), &zero);
        let dn = plant.energy(&mut ws, &(q - &e), &zero);
        let fd = (up - dn) / 2e-6;
        assert!((gi - fd).abs() <= 1e-6 * g_scale, "G[{i}] {gi} vs {fd}");
    }

    // Forward then inverse dynamics returns the torque.
    let mut qdd = DVector::zeros(n);
    assert!(plant.forward_dynamics(&mut ws, q, qd, tau, &mut qdd));
    let mut tau_back = DVector::zeros(n);
    plant.inverse_dynamics(&mut ws, q, qd, &qdd, &mut tau_back);
    assert!((tau_back - tau).amax() <= 1e-10 * tau.amax().max(1.0));

    // Inverse dynamics is the sum of its parts.
    let (mut c, mut f) = (DVector::zeros(n), DVector::zeros(n));
    plant.coriolis_product(&mut ws, q, qd, &mut c);
    plant.friction(qd, &mut f);
    let sum = &m * &qdd + &c + &g + &f;
    assert!((sum - tau).amax() <= 1e-10 * tau.amax().max(1.0));
}

/// Checks an exposed `Vm`: `Vm q'` matches `coriolis_product` and `Mdot - 2 Vm` is skew.
fn check_coriolis(
    vm: &DMatrix<f64>,
    mdot: &DMatrix<f64>,
    product: &DVector<f64>,
    qd: &DVector<f64>,
) {
    let n = qd.len();
    let err = (vm * qd - product).amax();
    assert!(
        err <= 1e-12 * product.amax().max(1.0),
        "Vm q' mismatch {err:e}"
    );
    let s = mdot - vm * 2.0;
    let sym = (&s + s.transpose()).amax();
    assert!(sym <= 1e-12 * s.amax().max(1.0), "Mdot - 2Vm not skew: {s}");
    assert_eq!(s.nrows(), n);
}

fn vector(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-3.0..3.0f64, n)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn two_link_terms_are_consistent(q in vector(2), qd in vector(2), tau in vector(2)) {
        let arm = TwoLinkArm::default();
        let (q, qd, tau) = (DVector::from_vec(q), DVector::from_vec(qd), DVector::from_vec(tau));
        check_plant(&arm, &q, &qd, &tau);
        let (mut vm, mut mdot, mut c) = (DMatrix::zeros(2, 2), DMatrix::zeros(2, 2), DVector::zeros(2));
        arm.coriolis_matrix(&q, &qd, &mut vm);
        arm.mass_matrix_dot(&mut (), &q, &qd, &mut mdot);
        arm.coriolis_product(&mut (), &q, &qd, &mut c);
        check_coriolis(&vm, &mdot, &c, &qd);
    }

    #[test]
    fn pendulum_terms_are_consistent(q in vector(1), qd in vector(1), tau in vector(1)) {
        let p = Pendulum::default();
        check_plant(&p, &DVector::from_vec(q), &DVector::from_vec(qd), &DVector::from_vec(tau));
    }

    #[test]
    fn n_link_terms_are_consistent(n in 1usize..6, seed in vector(18)) {
        let links: Vec<Link> = (0..n)
            .map(|i| {
                let s = seed[i].abs();
                if i % 2 == 0 {
                    Link::uniform_rod(0.3 + 0.2 * s, 0.5 + s).with_friction(0.5, 0.3)
                } else {
                    Link::point_mass(0.4 + 0.1 * s, 1.0 + 0.5 * s)
                }
            })
            .collect();
        let arm = NLinkArm::new(links, 9.81).expect("valid links");
        let q = DVector::from_iterator(n, seed[6..6 + n].iter().copied());
        let qd = DVector::from_iterator(n, seed[12..12 + n].iter().copied());
        let tau = DVector::from_iterator(n, seed[0..n].iter().map(|x| 5.0 * x));
        check_plant(&arm, &q, &qd, &tau);
        let mut ws = arm.workspace();
        let (mut vm, mut mdot, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n), DVector::zeros(n));
        arm.coriolis_matrix(&mut ws, &q, &qd, &mut vm);
        arm.mass_matrix_dot(&mut ws, &q, &qd, &mut mdot);
        arm.coriolis_product(&mut ws, &q, &qd, &mut c);
        check_coriolis(&vm, &mdot, &c, &qd);
    }
}

/// For n = 2 without gravity the n-link model is the two-link arm with
/// `p1 = m1 lc1^2 + I1 + m2 (l1^2 + lc2^2) + I2`, `p2 = m2 lc2^2 + I2`, `p3 = m2 l1 lc2`.
#[test]
fn n_link_with_two_links_matches_two_link_arm() {
    let (l1, m1, l2, m2) = (0.7, 2.5, 0.5, 1.2);
    let (r1, r2) = (Link::uniform_rod(l1, m1), Link::uniform_rod(l2, m2));
    let nl = NLinkArm::new(vec![r1, r2], 0.0).expect("valid");
    let tl = TwoLinkArm {
        p1: m1 * r1.com_distance.powi(2)
            + r1.inertia
            + m2 * (l1 * l1 + r2.com_distance.powi(2))
            + r2.inertia,
        p2: m2 * r2.com_distance.powi(2) + r2.inertia,
        p3: m2 * l1 * r2.com_distance,
        ..TwoLinkArm::frictionless()
    };
    let mut ws = nl.workspace();
    for &(q1, q2, w1, w2) in &[
        (0.1, 0.7, 1.0, -2.0),
        (-1.3, 2.9, -0.4, 0.3),
        (0.0, 0.0, 0.0, 1.0),
    ] {
        let q = DVector::from_vec(vec![q1, q2]);
        let qd = DVector::from_vec(vec![w1, w2]);
        let (mut a, mut b) = (DMatrix::zeros(2, 2), DMatrix::zeros(2, 2));
        nl.mass_matrix(&mut ws, &q, &mut a);
        tl.mass_matrix(&mut (), &q, &mut b);
        assert_close(&a, &b, 1e-14, "M");
        nl.mass_matrix_dot(&mut ws, &q, &qd, &mut a);
        tl.mass_matrix_dot(&mut (), &q, &qd, &mut b);
        assert_close(&a, &b, 1e-14, "Mdot");
        nl.coriolis_matrix(&mut ws, &q, &qd, &mut a);
        tl.coriolis_matrix(&q, &qd, &mut b);
        assert_close(&a, &b, 1e-14, "Vm");
    }
}

/// A one-link arm made of a uniform rod is the uniform-rod pendulum.
#[test]
fn n_link_with_one_rod_matches_pendulum() {
    let nl = NLinkArm::new(
        vec![Link::uniform_rod(1.0, 1.0).with_friction(0.1, 0.2)],
        9.81,
    )
    .expect("valid");
    let p = Pendulum::default();
    let mut ws = nl.workspace();
    for &(q, w, u) in &[(0.3, 1.0, 0.5), (-2.0, -0.1, 3.0), (3.1, 4.0, -1.0)] {
        let (q, w, u) = (
            DVector::from_element(1, q),
            DVector::from_element(1, w),
            DVector::from_element(1, u),
        );
        let (mut a, mut b) = (DVector::zeros(1), DVector::zeros(1));
        assert!(nl.forward_dynamics(&mut ws, &q, &w, &u, &mut a));
        assert!(p.forward_dynamics(&mut (), &q, &w, &u, &mut b));
        assert!((a[0] - b[0]).abs() < 1e-12, "{a} vs {b}");
        assert!((nl.energy(&mut ws, &q, &w) - p.energy(&mut (), &q, &w)).abs() < 1e-12);
    }
}

#[test]
fn n_link_rejects_invalid_links() {
    use satrise_sim::plants::NLinkError;
    assert_eq!(NLinkArm::new(vec![], 9.81), Err(NLinkError::NoLinks));
    let bad = Link {
        mass: -1.0,
        ..Link::uniform_rod(1.0, 1.0)
    };
    assert!(matches!(
        NLinkArm::new(vec![Link::uniform_rod(1.0, 1.0), bad], 9.81),
        Err(NLinkError::InvalidLink {
            index: 1,
            field: "mass",
            ..
        })
    ));
    let nan = Link {
        length: f64::NAN,
        ..Link::uniform_rod(1.0, 1.0)
    };
    assert!(NLinkArm::new(vec![nan], 9.81).is_err());
    let no_inertia = Link {
        com_distance: 0.0,
        inertia: 0.0,
        ..Link::uniform_rod(1.0, 1.0)
    };
    assert!(NLinkArm::new(vec![no_inertia], 9.81).is_err());
    assert!(NLinkArm::new(vec![Link::uniform_rod(1.0, 1.0)], f64::INFINITY).is_err());
    let arm = NLinkArm::new(vec![Link::uniform_rod(1.0, 1.0)], 9.81).expect("valid");
    assert!(arm.with_friction_sharpness(-1.0).is_err());
}

#[test]
fn forward_dynamics_reports_non_finite_state() {
    let arm = TwoLinkArm::default();
    let q = DVector::from_vec(vec![0.0, f64::NAN]);
    let z = DVector::zeros(2);
    let mut out = DVector::zeros(2);
    assert!(!arm.forward_dynamics(&mut (), &q, &z, &z, &mut out));
    let nl = NLinkArm::new(vec![Link::uniform_rod(1.0, 1.0); 2], 9.81).expect("valid");
    let mut ws = nl.workspace();
    assert!(!nl.forward_dynamics(&mut ws, &q, &z, &z, &mut out));
}
