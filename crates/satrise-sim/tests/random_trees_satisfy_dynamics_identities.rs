//! On random kinematic trees: `M` is SPD, `rnea = M q'' + C q' + G`, `Mdot` matches a finite
//! difference of `M`, `Mdot - 2C` is skew-symmetric, and forward dynamics inverts RNEA and
//! balances power.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

mod robot_support;

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use robot_support::{random_tree, rel_err_mat, rel_err_vec, tree_urdf};
use satrise_sim::robot::{
    Data, Model, ModelOptions, coriolis_matrix, coriolis_product, crba, dynamics_terms, energy,
    forward_dynamics, gravity, mass_matrix_dot, rnea,
};

fn state(n: usize, raw: &[f64]) -> DVector<f64> {
    DVector::from_iterator(n, raw.iter().copied().take(n))
}

fn vec8() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-2.0f64..2.0, 8)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn dynamics_identities_hold(joints in random_tree(), q in vec8(), qd in vec8(), qdd in vec8()) {
        let urdf = tree_urdf(&joints);
        let model = Model::from_urdf_str(&urdf, &ModelOptions::default()).expect("valid random tree");
        let n = model.dof();
        let (q, qd, qdd) = (state(n, &q), state(n, &qd), state(n, &qdd));
        let mut data = Data::new(&model);

        // M symmetric positive definite.
        crba(&model, &mut data, &q).unwrap();
        let m = data.mass_matrix().clone();
        prop_assert!((&m - m.transpose()).norm() == 0.0, "M not symmetric");
        let eig = m.clone().symmetric_eigenvalues();
        prop_assert!(eig.min() > 0.0, "M not positive definite: {eig}");

        // rnea = M q'' + C q' + G.
        coriolis_matrix(&model, &mut data, &q, &qd).unwrap();
        let c = data.coriolis_matrix().clone();
        prop_assert!(rel_err_mat(data.mass_matrix(), &m, 1e-12) < 1e-14, "coriolis_matrix's M differs from crba");
        gravity(&model, &mut data, &q).unwrap();
        let g = data.gravity().clone();
        rnea(&model, &mut data, &q, &qd, &qdd).unwrap();
        let tau = data.tau().clone();
        let sum = &m * &qdd + &c * &qd + &g;
        let scale = (&m * &qdd).norm() + (&c * &qd).norm() + g.norm() + 1e-9 * m.norm();
        prop_assert!((&tau - &sum).norm() / scale < 1e-9, "rnea != M qdd + C qd + G: {tau} vs {sum}");

        // C q' from RNEA and from dynamics_terms agree with the matrix.
        coriolis_product(&model, &mut data, &q, &qd).unwrap();
        let cqd = &c * &qd;
        let cq_scale = (c.norm() * qd.norm() + m.norm() * qd.norm_squared()).max(1e-12);
        prop_assert!((data.coriolis_product() - &cqd).norm() / cq_scale < 1e-12);
        dynamics_terms(&model, &mut data, &q, &qd).unwrap();
        prop_assert!(rel_err_mat(data.mass_matrix(), &m, 1e-12) < 1e-14);
        prop_assert!((data.coriolis_product() - &cqd).norm() / cq_scale < 1e-12);
        prop_assert!(rel_err_vec(data.gravity(), &g, 1e-9) < 1e-13);

        // Mdot against a central finite difference along q'.
        mass_matrix_dot(&model, &mut data, &q, &qd).unwrap();
        let mdot = data.mass_matrix_dot().clone();
        let h = 1e-6;
        crba(&model, &mut data, &(&q + &qd * h)).unwrap();
        let plus = data.mass_matrix().clone();
        crba(&model, &mut data, &(&q - &qd * h)).unwrap();
        let minus = data.mass_matrix().clone();
        let fd = (plus - minus) / (2.0 * h);
        // Rounding in M(q +- h q') contributes ~ |M| eps / h whatever |q'| is.
        let fd_scale = mdot.norm().max(m.norm() * qd.norm().max(1.0));
        prop_assert!((&mdot - &fd).norm() / fd_scale < 1e-6, "Mdot {mdot} vs finite difference {fd}");

        // Mdot - 2C skew-symmetric.
        let n_mat: DMatrix<f64> = &mdot - &c * 2.0;
        let skew_err = (&n_mat + n_mat.transpose()).norm() / (mdot.norm() + c.norm()).max(1e-12);
        prop_assert!(skew_err < 1e-12, "Mdot - 2C not skew: {skew_err}");

        // Forward dynamics inverts RNEA.
        prop_assert!(forward_dynamics(&model, &mut data, &q, &qd, &tau).unwrap());
        let qdd_back = data.qddot().clone();
        rnea(&model, &mut data, &q, &qd, &qdd_back).unwrap();
        prop_assert!(rel_err_vec(data.tau(), &tau, 1e-9) < 1e-9, "fd then rnea: {} vs {tau}", data.tau());

        // Power balance: dE/dt = q'^T tau along the forward-dynamics flow (no friction).
        let e_plus = energy(&model, &mut data, &(&q + &qd * h), &(&qd + &qdd_back * h)).unwrap();
        let e_minus = energy(&model, &mut data, &(&q - &qd * h), &(&qd - &qdd_back * h)).unwrap();
        let de = (e_plus - e_minus) / (2.0 * h);
        let power = qd.dot(&tau);
        let p_scale = (qd.norm() * tau.norm()).max(qd.dot(&(&m * &qd)).abs()).max(1e-9);
        prop_assert!((de - power).abs() / p_scale < 1e-5, "dE/dt {de} vs q'.tau {power}");
    }
}
