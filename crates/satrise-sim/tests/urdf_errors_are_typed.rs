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
fn zero_mass_with_inertia_is_a_rotor_as_in_pinocchio() {
    // Bolt's feet: mass 0 and a non-zero tensor. Pinocchio keeps the rotational inertia.
    let xml = TWO_LINK.replacen("<mass value=\"1\"/>", "<mass value=\"0\"/>", 1);
    let model = load(&xml).unwrap();
    assert_eq!(model.inertias()[0].mass, 0.0);
    assert_eq!(model.inertias()[0].rotational[(0, 0)], 0.1);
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
    let err = Model::from_urdf_str(
        &xml,
        &ModelOptions::actuating(["shoulder", "elbow", "spin"]),
    )
    .unwrap_err();
    assert_eq!(
        err,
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

fn with_elbow_limit(limit: &str) -> String {
    TWO_LINK.replace(
        "<limit lower=\"-3\" upper=\"3\" effort=\"30\" velocity=\"2\"/>",
        limit,
    )
}

#[test]
fn revolute_or_prismatic_joint_without_limit_is_rejected_as_in_urdfdom() {
    for kind in ["revolute", "prismatic"] {
        let xml = with_elbow_limit("").replace(
            "name=\"elbow\" type=\"revolute\"",
            &format!("name=\"elbow\" type=\"{kind}\""),
        );
        let err = load(&xml).unwrap_err();
        assert!(
            matches!(&err, RobotError::MissingLimit { joint, missing: "<limit>", .. } if joint == "elbow"),
            "{err}"
        );
        assert!(err.to_string().contains("\"elbow\""), "{err}");
        assert!(err.to_string().contains(kind), "{err}");
    }
    // urdfdom requires effort and velocity too.
    let err = load(&with_elbow_limit(
        "<limit lower=\"-1\" upper=\"1\" velocity=\"2\"/>",
    ))
    .unwrap_err();
    assert!(
        matches!(&err, RobotError::MissingLimit { joint, missing: "<limit effort>", .. } if joint == "elbow"),
        "{err}"
    );
    let err = load(&with_elbow_limit(
        "<limit lower=\"-1\" upper=\"1\" effort=\"2\"/>",
    ))
    .unwrap_err();
    assert!(
        matches!(&err, RobotError::MissingLimit { joint, missing: "<limit velocity>", .. } if joint == "elbow"),
        "{err}"
    );
    // Continuous joints need none; lower/upper default to 0 as in urdfdom.
    let xml = with_elbow_limit("").replace(
        "type=\"revolute\"><parent link=\"upper\"",
        "type=\"continuous\"><parent link=\"upper\"",
    );
    assert_eq!(load(&xml).unwrap().upper_limits()[1], f64::INFINITY);
    let model = load(&with_elbow_limit("<limit effort=\"2\" velocity=\"2\"/>")).unwrap();
    assert_eq!(
        (model.lower_limits()[1], model.upper_limits()[1]),
        (0.0, 0.0)
    );
}

#[test]
fn reversed_limits_are_rejected() {
    let err = load(&with_elbow_limit(
        "<limit lower=\"1\" upper=\"-1\" effort=\"2\" velocity=\"2\"/>",
    ))
    .unwrap_err();
    assert_eq!(
        err,
        RobotError::LimitsReversed {
            joint: "elbow".into(),
            lower: 1.0,
            upper: -1.0
        }
    );
    assert!(err.to_string().contains("\"elbow\""));
}

#[test]
fn negative_effort_velocity_damping_or_friction_is_rejected() {
    let cases = [
        (
            with_elbow_limit("<limit lower=\"-1\" upper=\"1\" effort=\"-5\" velocity=\"2\"/>"),
            "<limit effort>",
            -5.0,
        ),
        (
            with_elbow_limit("<limit lower=\"-1\" upper=\"1\" effort=\"5\" velocity=\"-2\"/>"),
            "<limit velocity>",
            -2.0,
        ),
        (
            TWO_LINK.replace("damping=\"0.1\"", "damping=\"-0.1\""),
            "<dynamics damping>",
            -0.1,
        ),
        (
            TWO_LINK.replace("friction=\"0.2\"", "friction=\"-0.2\""),
            "<dynamics friction>",
            -0.2,
        ),
    ];
    for (xml, attribute, value) in cases {
        let err = load(&xml).unwrap_err();
        let joint = if attribute.starts_with("<limit") {
            "elbow"
        } else {
            "shoulder"
        };
        assert_eq!(
            err,
            RobotError::NegativeJointParameter {
                joint: joint.into(),
                attribute,
                value
            }
        );
        assert!(err.to_string().contains(attribute), "{err}");
    }
}

#[test]
fn huge_or_tiny_axes_are_normalised_and_zero_axes_rejected() {
    for axis in ["0 1e300 0", "0 1e-300 0", "0 2 0"] {
        let model = load(&TWO_LINK.replacen(
            "<axis xyz=\"0 1 0\"/>",
            &format!("<axis xyz=\"{axis}\"/>"),
            1,
        ))
        .unwrap();
        assert_eq!(
            *model.joint_kinds()[0].axis(),
            nalgebra::Vector3::new(0.0, 1.0, 0.0),
            "{axis}"
        );
    }
    let huge =
        load(&TWO_LINK.replacen("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"1e300 1e300 0\"/>", 1))
            .unwrap();
    assert!((huge.joint_kinds()[0].axis().norm() - 1.0).abs() < 1e-15);
    let err =
        load(&TWO_LINK.replacen("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>", 1)).unwrap_err();
    assert_eq!(
        err,
        RobotError::ZeroAxis {
            joint: "shoulder".into()
        }
    );
}

#[test]
fn huge_origins_masses_and_inertias_are_out_of_range() {
    let err = load(&TWO_LINK.replace("<origin xyz=\"0 0 -1\"/>", "<origin xyz=\"0 0 1e200\"/>"))
        .unwrap_err();
    assert!(
        matches!(&err, RobotError::OutOfRange { element, value, .. } if element == "joint \"elbow\" origin xyz" && *value == 1e200),
        "{err}"
    );
    assert!(err.to_string().contains("elbow"), "{err}");
    let err = load(&TWO_LINK.replacen(
        "<origin xyz=\"0 0 -0.5\"/>",
        "<origin xyz=\"1e200 0 -0.5\"/>",
        1,
    ))
    .unwrap_err();
    assert!(
        matches!(&err, RobotError::OutOfRange { element, .. } if element == "link \"upper\" inertial origin xyz"),
        "{err}"
    );
    let err =
        load(&TWO_LINK.replacen("<mass value=\"1\"/>", "<mass value=\"1e300\"/>", 1)).unwrap_err();
    assert!(
        matches!(&err, RobotError::OutOfRange { element, value, unit: "kg", .. } if element == "link \"upper\" mass" && *value == 1e300),
        "{err}"
    );
    let err = load(&TWO_LINK.replacen("ixx=\"0.1\"", "ixx=\"1e300\"", 1)).unwrap_err();
    assert!(
        matches!(&err, RobotError::OutOfRange { element, .. } if element == "link \"upper\" inertia"),
        "{err}"
    );
    let err = Model::from_urdf_str(
        &TWO_LINK.replace(
            "type=\"revolute\"><parent link=\"upper\"",
            "type=\"prismatic\"><parent link=\"upper\"",
        ),
        &ModelOptions::locking([("elbow", 1e200)]),
    )
    .unwrap_err();
    assert!(
        matches!(&err, RobotError::OutOfRange { element, .. } if element.contains("elbow")),
        "{err}"
    );
    // The largest accepted values still give a finite, positive definite M.
    let xml = TWO_LINK
        .replacen(
            "<mass value=\"1\"/>",
            &format!("<mass value=\"{}\"/>", satrise_sim::robot::MAX_MASS),
            1,
        )
        .replace(
            "<origin xyz=\"0 0 -1\"/>",
            &format!("<origin xyz=\"0 0 -{}\"/>", satrise_sim::robot::MAX_LENGTH),
        );
    let model = load(&xml).unwrap();
    let mut data = Data::new(&model);
    crba(&model, &mut data, &DVector::from_vec(vec![0.4, -0.3])).unwrap();
    let m = data.mass_matrix().clone();
    assert!(
        m.iter().all(|x| x.is_finite()) && m[(0, 0)] > 0.0 && m[(1, 1)] > 0.0,
        "{m}"
    );
}

#[test]
fn a_second_robot_root_is_rejected() {
    let err = load(&format!(
        "{TWO_LINK}\n<robot name=\"other\"><link name=\"x\"/></robot>"
    ))
    .unwrap_err();
    assert_eq!(
        err,
        RobotError::MultipleRootElements {
            first: "robot".into(),
            element: "robot".into()
        }
    );
    assert!(err.to_string().contains("<robot>"), "{err}");
    // Comments, processing instructions and a DOCTYPE around the root are fine.
    let ok = format!(
        "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY x \"y\">]>\n<!-- <robot> -->\n{TWO_LINK}\n<!-- after -->\n"
    );
    assert_eq!(load(&ok).unwrap().dof(), 2);
}

#[test]
fn repeated_actuated_or_locked_joints_are_named() {
    let err =
        Model::from_urdf_str(TWO_LINK, &ModelOptions::actuating(["elbow", "elbow"])).unwrap_err();
    assert_eq!(
        err,
        RobotError::RepeatedJoint {
            joint: "elbow".into(),
            role: "actuated"
        }
    );
    assert!(err.to_string().contains("\"elbow\""));
    let err = Model::from_urdf_str(
        TWO_LINK,
        &ModelOptions::locking([("elbow", 0.0), ("elbow", 1.0)]),
    )
    .unwrap_err();
    assert_eq!(
        err,
        RobotError::RepeatedJoint {
            joint: "elbow".into(),
            role: "locked"
        }
    );
}

#[test]
fn texture_without_filename_is_ignored() {
    // iCub's materials have `<texture/>`: urdfdom accepts it, urdf-rs alone would not.
    let xml = TWO_LINK.replace(
        "<link name=\"base\"/>",
        "<link name=\"base\"><visual><geometry><box size=\"1 1 1\"/></geometry>\
         <material name=\"m\"><texture /><color rgba=\"0 0 0 1\"/></material></visual></link>\
         <material name=\"n\"><texture></texture></material>",
    );
    assert_eq!(load(&xml).unwrap().dof(), 2);
}

#[test]
fn rounding_noise_inertia_is_accepted_and_welded_links_are_not_checked() {
    // iCub's "l_ankle_2": a tensor of rounding noise, eigenvalues -1.4e-20, 0, 1.4e-20.
    let noise = "ixx=\"0\" ixy=\"1.35525e-20\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"";
    let xml = TWO_LINK.replacen(
        "ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.01\"",
        noise,
        1,
    );
    assert_eq!(load(&xml).unwrap().dof(), 2);
    // An indefinite inertia on a link welded to the fixed base never moves (TIAGo's antennas).
    let xml = TWO_LINK.replace(
        "</robot>",
        "<link name=\"antenna\"><inertial><mass value=\"1e-6\"/>\
         <inertia ixx=\"2.371e-8\" ixy=\"6.119e-8\" ixz=\"1.179e-8\" iyy=\"2.833e-8\" iyz=\"7.74e-9\" izz=\"3.849e-8\"/></inertial></link>\
         <joint name=\"weld\" type=\"fixed\"><parent link=\"base\"/><child link=\"antenna\"/></joint></robot>",
    );
    assert_eq!(load(&xml).unwrap().dof(), 2);
    // On a moving link it is an error unless accepted (then a warning), as Pinocchio accepts it.
    let moving = xml.replace(
        "<parent link=\"base\"/><child link=\"antenna\"/>",
        "<parent link=\"lower\"/><child link=\"antenna\"/>",
    );
    assert!(matches!(
        load(&moving).unwrap_err(),
        RobotError::InertiaNotPositiveSemidefinite { link, .. } if link == "antenna"
    ));
    let model = Model::from_urdf_str(
        &moving,
        &ModelOptions {
            accept_indefinite_inertia: true,
            ..ModelOptions::default()
        },
    )
    .unwrap();
    assert_eq!(model.warnings().len(), 1);
    assert!(
        model.warnings()[0].contains("\"antenna\""),
        "{:?}",
        model.warnings()
    );
}

#[test]
fn joints_that_move_no_mass_are_locked_with_a_warning() {
    // Romeo's hand joints: nothing below them has mass.
    let xml = TWO_LINK.replace(
        "</robot>",
        "<link name=\"tool\"/><joint name=\"spin\" type=\"continuous\"><parent link=\"lower\"/><child link=\"tool\"/></joint></robot>",
    );
    let model = load(&xml).unwrap();
    assert_eq!(model.joint_names(), ["shoulder", "elbow"]);
    assert_eq!(model.auto_locked_joints(), ["spin"]);
    assert!(model.warnings()[0].contains("\"spin\""));
}
