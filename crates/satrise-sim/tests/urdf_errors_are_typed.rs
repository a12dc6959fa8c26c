//! Each way a URDF or an input can be wrong gives its own typed error naming the culprit.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::float_cmp,
    reason = "tests fail loudly"
)]

mod robot_support;

use std::path::PathBuf;

use nalgebra::DVector;
use robot_support::TWO_LINK;
use satrise_sim::robot::{
    Data, Model, ModelOptions, RobotError, coriolis_matrix, crba, dynamics_terms, forward_dynamics,
    friction, gravity, rnea,
};

fn load(xml: &str) -> Result<Model, RobotError> {
    Model::from_urdf_str(xml, &ModelOptions::default())
}

#[test]
fn valid_two_link_loads() {
    let model = load(TWO_LINK).unwrap();
    assert_eq!(model.joint_names(), ["shoulder", "elbow"]);
    assert_eq!(model.effort_limits(), [Some(50.0), Some(30.0)]);
    assert_eq!(model.damping(), [0.1, 0.0]);
    assert_eq!(model.coulomb_friction(), [0.2, 0.0]);
}

#[test]
fn malformed_xml_is_an_xml_error() {
    let err = load("<robot name=\"x\"><link name=\"a\"></robot>").unwrap_err();
    assert!(matches!(err, RobotError::Xml { .. }), "{err}");
}

#[test]
fn missing_file_names_the_path() {
    let path = PathBuf::from("/nonexistent/robot.urdf");
    let err = Model::from_urdf_file(&path, &ModelOptions::default()).unwrap_err();
    assert_eq!(err, RobotError::FileNotFound { path: path.clone() });
    assert!(err.to_string().contains("/nonexistent/robot.urdf"));
}

#[test]
fn joint_to_missing_link_names_both() {
    let err = load(&TWO_LINK.replace("<child link=\"lower\"/>", "<child link=\"forearm\"/>"))
        .unwrap_err();
    assert_eq!(
        err,
        RobotError::MissingLink {
            joint: "elbow".into(),
            link: "forearm".into()
        }
    );
}

#[test]
fn cycle_is_detected() {
    // base -> upper -> lower -> upper: `upper` has two parents; make a pure cycle instead by
    // rooting nothing: lower is the parent of base.
    let xml = TWO_LINK.replace(
        "</robot>",
        "<joint name=\"loop\" type=\"fixed\"><parent link=\"lower\"/><child link=\"base\"/></joint></robot>",
    );
    let err = load(&xml).unwrap_err();
    assert!(matches!(err, RobotError::Cycle { .. }), "{err}");
}

#[test]
fn link_with_two_parents_is_rejected() {
    let xml = TWO_LINK.replace(
        "</robot>",
        "<joint name=\"extra\" type=\"fixed\"><parent link=\"base\"/><child link=\"lower\"/></joint></robot>",
    );
    let err = load(&xml).unwrap_err();
    assert_eq!(
        err,
        RobotError::MultipleParents {
            link: "lower".into(),
            first: "elbow".into(),
            second: "extra".into()
        }
    );
}

#[test]
fn two_roots_are_rejected() {
    let err = load(&TWO_LINK.replace("</robot>", "<link name=\"stray\"/></robot>")).unwrap_err();
    assert_eq!(
        err,
        RobotError::MultipleRoots {
            first: "base".into(),
            second: "stray".into()
        }
    );
}

#[test]
fn negative_mass_is_rejected() {
    let xml = TWO_LINK.replacen("<mass value=\"1\"/>", "<mass value=\"-2\"/>", 1);
    assert_eq!(
        load(&xml).unwrap_err(),
        RobotError::NonPositiveMass {
            link: "upper".into(),
            mass: -2.0
        }
    );
}

#[test]
fn zero_mass_with_inertia_is_rejected() {
    let xml = TWO_LINK.replacen("<mass value=\"1\"/>", "<mass value=\"0\"/>", 1);
    assert!(
        matches!(load(&xml).unwrap_err(), RobotError::NonPositiveMass { link, .. } if link == "upper")
    );
}

#[test]
fn indefinite_inertia_is_rejected() {
    let xml = TWO_LINK.replacen("ixx=\"0.1\"", "ixx=\"-0.1\"", 1);
    assert!(matches!(
        load(&xml).unwrap_err(),
        RobotError::InertiaNotPositiveSemidefinite { link, inertia } if link == "upper" && inertia[0] == -0.1
    ));
}

#[test]
fn massless_leaf_link_merged_by_fixed_joint_is_fine() {
    let xml = TWO_LINK.replace(
        "</robot>",
        "<link name=\"tool\"/><joint name=\"flange\" type=\"fixed\"><parent link=\"lower\"/><child link=\"tool\"/></joint></robot>",
    );
    let model = load(&xml).unwrap();
    assert_eq!(model.body_links(1).unwrap(), ["lower", "tool"]);
}

#[test]
fn actuated_joint_moving_no_mass_is_rejected() {
    let xml = TWO_LINK.replace(
        "</robot>",
        "<link name=\"tool\"/><joint name=\"spin\" type=\"continuous\"><parent link=\"lower\"/><child link=\"tool\"/></joint></robot>",
    );
    assert_eq!(
        load(&xml).unwrap_err(),
        RobotError::MasslessSubtree {
            joint: "spin".into()
        }
    );
}

#[test]
fn floating_and_planar_joints_are_unsupported() {
    for kind in ["floating", "planar"] {
        let xml = TWO_LINK.replace(
            "name=\"elbow\" type=\"revolute\"",
            &format!("name=\"elbow\" type=\"{kind}\""),
        );
        assert_eq!(
            load(&xml).unwrap_err(),
            RobotError::UnsupportedJoint {
                joint: "elbow".into(),
                kind: if kind == "floating" {
                    "floating"
                } else {
                    "planar"
                }
            }
        );
    }
}

#[test]
fn unknown_locked_or_actuated_joint_is_named() {
    let err = Model::from_urdf_str(TWO_LINK, &ModelOptions::locking([("wrist", 0.0)])).unwrap_err();
    assert_eq!(
        err,
        RobotError::UnknownJoint {
            joint: "wrist".into(),
            role: "locked"
        }
    );
    let err = Model::from_urdf_str(TWO_LINK, &ModelOptions::actuating(["wrist"])).unwrap_err();
    assert_eq!(
        err,
        RobotError::UnknownJoint {
            joint: "wrist".into(),
            role: "actuated"
        }
    );
}

#[test]
fn locking_folds_the_value_into_the_transform() {
    let locked = Model::from_urdf_str(TWO_LINK, &ModelOptions::locking([("elbow", 0.7)])).unwrap();
    let full = load(TWO_LINK).unwrap();
    assert_eq!(locked.dof(), 1);
    let (mut dl, mut df) = (Data::new(&locked), Data::new(&full));
    for theta in [-1.0, 0.3, 2.0] {
        crba(&locked, &mut dl, &DVector::from_vec(vec![theta])).unwrap();
        crba(&full, &mut df, &DVector::from_vec(vec![theta, 0.7])).unwrap();
        assert!((dl.mass_matrix()[(0, 0)] - df.mass_matrix()[(0, 0)]).abs() < 1e-12);
        gravity(&locked, &mut dl, &DVector::from_vec(vec![theta])).unwrap();
        gravity(&full, &mut df, &DVector::from_vec(vec![theta, 0.7])).unwrap();
        assert!((dl.gravity()[0] - df.gravity()[0]).abs() < 1e-12);
    }
    let only = Model::from_urdf_str(TWO_LINK, &ModelOptions::actuating(["elbow"])).unwrap();
    assert_eq!(only.joint_names(), ["elbow"]);
    let err = Model::from_urdf_str(
        TWO_LINK,
        &ModelOptions {
            locked: vec![("elbow".into(), 0.0)],
            ..ModelOptions::actuating(["elbow"])
        },
    )
    .unwrap_err();
    assert_eq!(
        err,
        RobotError::ActuatedAndLocked {
            joint: "elbow".into()
        }
    );
}

#[test]
fn wrong_lengths_are_dimension_mismatches() {
    let model = load(TWO_LINK).unwrap();
    let mut data = Data::new(&model);
    let (two, three) = (DVector::zeros(2), DVector::zeros(3));
    let mismatch = |what, got| RobotError::DimensionMismatch {
        what,
        expected: 2,
        got,
    };
    assert_eq!(crba(&model, &mut data, &three), Err(mismatch("q", 3)));
    assert_eq!(
        rnea(&model, &mut data, &two, &three, &two),
        Err(mismatch("qdot", 3))
    );
    assert_eq!(
        rnea(&model, &mut data, &two, &two, &three),
        Err(mismatch("qddot", 3))
    );
    assert_eq!(
        dynamics_terms(&model, &mut data, &two, &three),
        Err(mismatch("qdot", 3))
    );
    assert_eq!(
        coriolis_matrix(&model, &mut data, &three, &two),
        Err(mismatch("q", 3))
    );
    assert_eq!(
        forward_dynamics(&model, &mut data, &two, &two, &three),
        Err(mismatch("tau", 3))
    );
    let mut out = DVector::zeros(3);
    assert_eq!(friction(&model, &two, &mut out), Err(mismatch("out", 3)));
    let other = Model::from_urdf_str(TWO_LINK, &ModelOptions::locking([("elbow", 0.0)])).unwrap();
    let mut wrong_data = Data::new(&other);
    assert_eq!(
        crba(&model, &mut wrong_data, &two),
        Err(mismatch("data", 1))
    );
}
