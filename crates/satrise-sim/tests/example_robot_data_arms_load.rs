//! The example-robot-data arms load (meshes never resolved), with names, limits and a
//! working `UrdfPlant`. Fails, with an install hint, when the pip package is missing.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

mod robot_support;

use nalgebra::{DMatrix, DVector};
use robot_support::{ARMS, robots_dir};
use satrise_sim::plant::Plant;
use satrise_sim::robot::{ModelOptions, UrdfPlant};

#[test]
fn example_robot_data_arms_load_and_simulate() {
    let dir = robots_dir();
    for arm in ARMS {
        let options = ModelOptions::locking(arm.locked.iter().map(|n| (*n, 0.0)));
        let plant = UrdfPlant::from_urdf_file(dir.join(arm.path), &options)
            .unwrap_or_else(|e| panic!("{}: {e}", arm.name));
        let model = plant.model();
        assert_eq!(plant.dof(), arm.dof, "{}", arm.name);
        assert_eq!(model.effort_limits().len(), arm.dof);
        println!(
            "{:>15}: joints {:?}\n{:>15}  effort {:?}",
            arm.name,
            model.joint_names(),
            "",
            model.effort_limits()
        );
        let n = plant.dof();
        let mut ws = plant.workspace();
        let q = DVector::from_fn(n, |i, _| 0.1 * i as f64);
        let qd = DVector::from_element(n, 0.5);
        let mut m = DMatrix::zeros(n, n);
        plant.mass_matrix(&mut ws, &q, &mut m);
        assert!(
            m.clone().symmetric_eigenvalues().min() > 0.0,
            "{}: M not SPD",
            arm.name
        );
        // Plant inverse dynamics includes friction; forward dynamics undoes it.
        let tau = DVector::from_element(n, 1.0);
        let mut qdd = DVector::zeros(n);
        assert!(plant.forward_dynamics(&mut ws, &q, &qd, &tau, &mut qdd));
        let mut back = DVector::zeros(n);
        plant.inverse_dynamics(&mut ws, &q, &qd, &qdd, &mut back);
        assert!(
            (&back - &tau).norm() < 1e-9 * tau.norm(),
            "{}: {back} vs {tau}",
            arm.name
        );
        // Parts add up: M q'' + C q' + G + F = tau.
        let (mut c, mut g, mut f) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
        plant.coriolis_product(&mut ws, &q, &qd, &mut c);
        plant.gravity(&mut ws, &q, &mut g);
        plant.friction(&qd, &mut f);
        let sum = &m * &qdd + c + g + f;
        assert!(
            (&sum - &tau).norm() < 1e-9 * tau.norm().max(sum.norm()),
            "{}",
            arm.name
        );
    }
}

#[test]
fn panda_effort_limits_come_from_the_urdf() {
    let plant = UrdfPlant::from_urdf_file(
        robots_dir().join("panda_description/urdf/panda.urdf"),
        &ModelOptions::locking([("panda_finger_joint1", 0.0), ("panda_finger_joint2", 0.0)]),
    )
    .unwrap();
    assert_eq!(
        plant.model().effort_limits(),
        [
            Some(87.0),
            Some(87.0),
            Some(87.0),
            Some(87.0),
            Some(12.0),
            Some(12.0),
            Some(12.0)
        ]
    );
}
