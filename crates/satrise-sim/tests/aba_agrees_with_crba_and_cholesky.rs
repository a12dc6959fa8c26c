//! The articulated-body algorithm gives the same `q''` as CRBA + Cholesky (with and without
//! friction) on random trees and on long chains, and inverts RNEA. Pinocchio's `pin.aba` is
//! compared in `every_example_robot_data_robot_matches_pinocchio`.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

mod robot_support;

use nalgebra::DVector;
use proptest::prelude::*;
use robot_support::{random_tree, rel_err_vec, tree_urdf};
use satrise_sim::plant::Plant;
use satrise_sim::robot::synthetic::uniform_chain_urdf;
use satrise_sim::robot::{
    Data, Model, ModelOptions, RobotError, UrdfPlant, aba, aba_unchecked, forward_dynamics,
    forward_dynamics_unchecked, rnea,
};

fn state(n: usize, raw: &[f64]) -> DVector<f64> {
    DVector::from_iterator(n, raw.iter().copied().cycle().take(n))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn aba_equals_crba_cholesky_on_random_trees(
        joints in random_tree(),
        q in prop::collection::vec(-2.0f64..2.0, 8),
        qd in prop::collection::vec(-2.0f64..2.0, 8),
        tau in prop::collection::vec(-5.0f64..5.0, 8),
    ) {
        let model = Model::from_urdf_str(&tree_urdf(&joints), &ModelOptions::default()).unwrap();
        let n = model.dof();
        let (q, qd, tau) = (state(n, &q), state(n, &qd), state(n, &tau));
        let mut data = Data::new(&model);
        for with_friction in [false, true] {
            prop_assert!(forward_dynamics_unchecked(&model, &mut data, &q, &qd, &tau, with_friction));
            let reference = data.qddot().clone();
            prop_assert!(aba_unchecked(&model, &mut data, &q, &qd, &tau, with_friction));
            let err = rel_err_vec(data.qddot(), &reference, 1e-9);
            prop_assert!(err < 1e-9, "friction {with_friction}: {} vs {reference} ({err:e})", data.qddot());
        }
        // ABA inverts RNEA.
        prop_assert!(aba(&model, &mut data, &q, &qd, &tau).unwrap());
        let qdd = data.qddot().clone();
        rnea(&model, &mut data, &q, &qd, &qdd).unwrap();
        prop_assert!(rel_err_vec(data.tau(), &tau, 1e-9) < 1e-9);
    }
}

#[test]
fn aba_equals_crba_cholesky_on_chains() {
    for n in [1, 2, 7, 40, 120] {
        let model = Model::from_urdf_str(&uniform_chain_urdf(n), &ModelOptions::default()).unwrap();
        let mut data = Data::new(&model);
        let q = DVector::from_fn(n, |i, _| 0.3 * (i as f64).sin());
        let qd = DVector::from_fn(n, |i, _| 0.5 * (0.7 * i as f64).cos());
        let tau = DVector::from_fn(n, |i, _| (i % 3) as f64 - 1.0);
        assert!(forward_dynamics(&model, &mut data, &q, &qd, &tau).unwrap());
        let reference = data.qddot().clone();
        assert!(aba(&model, &mut data, &q, &qd, &tau).unwrap());
        let err = rel_err_vec(data.qddot(), &reference, 1e-9);
        println!("chain of {n:>3}: |aba - crba+cholesky| / |q''| = {err:.1e}");
        assert!(err < 1e-9, "n = {n}: {err:e}");
    }
}

#[test]
fn aba_reports_non_finite_results_and_wrong_sizes() {
    let model = Model::from_urdf_str(&uniform_chain_urdf(3), &ModelOptions::default()).unwrap();
    let mut data = Data::new(&model);
    let q = DVector::zeros(3);
    assert!(
        !aba(
            &model,
            &mut data,
            &q,
            &q,
            &DVector::from_element(3, f64::NAN)
        )
        .unwrap()
    );
    assert_eq!(
        aba(&model, &mut data, &q, &q, &DVector::zeros(2)),
        Err(RobotError::DimensionMismatch {
            what: "tau",
            expected: 3,
            got: 2
        })
    );
}

#[test]
fn plant_forward_dynamics_agrees_on_both_sides_of_the_switch() {
    for n in [
        UrdfPlant::ABA_MIN_DOF - 1,
        UrdfPlant::ABA_MIN_DOF,
        2 * UrdfPlant::ABA_MIN_DOF,
    ] {
        let plant =
            UrdfPlant::from_urdf_str(&uniform_chain_urdf(n), &ModelOptions::default()).unwrap();
        let mut ws = plant.workspace();
        let q = DVector::from_fn(n, |i, _| 0.2 * i as f64);
        let qd = DVector::from_element(n, 0.3);
        let tau = DVector::from_element(n, 0.5);
        let mut out = DVector::zeros(n);
        assert!(plant.forward_dynamics(&mut ws, &q, &qd, &tau, &mut out));
        let mut back = DVector::zeros(n);
        plant.inverse_dynamics(&mut ws, &q, &qd, &out, &mut back);
        assert!(rel_err_vec(&back, &tau, 1e-12) < 1e-9, "n = {n}");
    }
}
