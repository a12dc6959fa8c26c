//! Text that would crash or exhaust urdf-rs is refused by the pre-scan with a typed error,
//! and a long chain loads in O(n) memory (the dense matrices of `Data` come on first use).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

mod robot_support;

use nalgebra::DVector;
use robot_support::TWO_LINK;
use satrise_sim::plant::Plant;
use satrise_sim::robot::{
    DEFAULT_MAX_URDF_DEPTH, Data, Model, ModelOptions, RobotError, UrdfPlant, crba,
};

/// `TWO_LINK` with `depth` nested `<junk>` elements inside the base link.
fn nested(depth: usize) -> String {
    let inner = format!("{}{}", "<junk>".repeat(depth), "</junk>".repeat(depth));
    TWO_LINK.replace(
        "<link name=\"base\"/>",
        &format!("<link name=\"base\">{inner}</link>"),
    )
}

#[test]
fn thirty_thousand_nested_elements_are_too_deep_not_a_stack_overflow() {
    for depth in [30_000, 100_000] {
        let err = Model::from_urdf_str(&nested(depth), &ModelOptions::default()).unwrap_err();
        assert_eq!(
            err,
            RobotError::TooDeep {
                element: "junk".into(),
                // robot (1), link (2), then junk from depth 3.
                depth: DEFAULT_MAX_URDF_DEPTH + 1,
                limit: DEFAULT_MAX_URDF_DEPTH,
            }
        );
        assert!(err.to_string().contains("<junk>"), "{err}");
    }
}

#[test]
fn nesting_up_to_the_limit_still_parses() {
    // The deepest accepted text goes through urdf-rs on a test thread's stack.
    let model = Model::from_urdf_str(
        &nested(DEFAULT_MAX_URDF_DEPTH - 2),
        &ModelOptions::default(),
    )
    .unwrap();
    assert_eq!(model.dof(), 2);
}

#[test]
fn text_longer_than_the_limit_is_too_large() {
    let options = ModelOptions {
        max_urdf_bytes: 100,
        ..ModelOptions::default()
    };
    let err = Model::from_urdf_str(TWO_LINK, &options).unwrap_err();
    assert_eq!(
        err,
        RobotError::TooLarge {
            bytes: TWO_LINK.len(),
            limit: 100
        }
    );
    let path = std::env::temp_dir().join(format!("satrise-too-large-{}.urdf", std::process::id()));
    std::fs::write(&path, TWO_LINK).unwrap();
    let err = Model::from_urdf_file(&path, &options).unwrap_err();
    std::fs::remove_file(&path).unwrap();
    assert_eq!(
        err,
        RobotError::TooLarge {
            bytes: TWO_LINK.len(),
            limit: 100
        }
    );
}

/// A serial chain of `n` revolute joints.
fn chain(n: usize) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("<robot name=\"chain\"><link name=\"l0\"/>");
    for i in 1..=n {
        let _ = write!(
            s,
            "<link name=\"l{i}\"><inertial><origin xyz=\"0 0 0.05\"/><mass value=\"0.1\"/>\
             <inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/></inertial></link>\
             <joint name=\"j{i}\" type=\"continuous\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0 0 0.1\"/><axis xyz=\"{}\"/></joint>",
            i - 1,
            if i % 2 == 0 { "0 1 0" } else { "1 0 0" }
        );
    }
    s.push_str("</robot>");
    s
}

#[test]
fn a_long_chain_loads_without_dense_matrices() {
    let n = 5_000;
    let plant = UrdfPlant::from_urdf_str(&chain(n), &ModelOptions::default()).unwrap();
    assert_eq!(plant.dof(), n);
    let mut ws = plant.workspace();
    // O(n) at load: the n x n matrices are not there yet.
    assert_eq!(ws.mass_matrix().shape(), (0, 0));
    assert_eq!(ws.coriolis_matrix().shape(), (0, 0));
    assert_eq!(ws.mass_matrix_dot().shape(), (0, 0));
    // Forward dynamics at this size is O(n) and needs none of them either.
    let q = DVector::from_element(n, 0.01);
    let mut qdd = DVector::zeros(n);
    assert!(plant.forward_dynamics(&mut ws, &q, &q, &q, &mut qdd));
    assert!(qdd.iter().all(|x| x.is_finite()));
    assert_eq!(ws.mass_matrix().shape(), (0, 0));
}

#[test]
fn dense_matrices_appear_on_first_use_with_the_right_size() {
    let model = Model::from_urdf_str(&chain(3), &ModelOptions::default()).unwrap();
    let mut data = Data::new(&model);
    assert_eq!(data.mass_matrix().shape(), (0, 0));
    crba(&model, &mut data, &DVector::from_element(3, 0.2)).unwrap();
    assert_eq!(data.mass_matrix().shape(), (3, 3));
    assert!(data.mass_matrix()[(0, 0)] > 0.0);
}
