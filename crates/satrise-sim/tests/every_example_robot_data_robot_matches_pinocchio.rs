//! Every URDF of example-robot-data that Pinocchio loads with a fixed base (no root joint)
//! loads here too, with Pinocchio's joint order and names (`JointOrder::Pinocchio` against
//! `model.names[1:]`), and matches Pinocchio to 1e-12 relative (Frobenius norm): `M`,
//! `C q' + G` (`nonLinearEffects`), RNEA, the Coriolis matrix `C` and `Mdot` (from
//! Pinocchio's RNEA derivatives, independent of `C`), both relative to the larger of the
//! reference and `|M| |q'|`, their natural scale (Iris's propellers spin about their symmetry
//! axes, so its `C` is rounding noise), and forward dynamics by ABA against `pin.aba`, as
//! the normwise backward error `|M (q''_ours - q''_pin)| / (|M| |q''_pin|)` (the forward
//! error is bounded by it times the condition number of `M`, large for iCub's and TIAGo's
//! light fingers; it is printed and held to 1e-9).
//! One Python process computes every reference. Fails, with an install hint, when Python,
//! `pin` or `example-robot-data` is missing.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::too_many_lines,
    reason = "tests fail loudly; one pass over every robot"
)]

mod robot_support;

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use robot_support::{rel_err_mat, rel_err_vec, robots_dir, run_reference_with_input};
use satrise_sim::robot::{
    Data, JointOrder, Model, ModelOptions, RobotError, aba, coriolis_matrix, dynamics_terms,
    mass_matrix_dot, rnea,
};
use serde_json::{Value, json};

/// The relative tolerance of the comparison.
const TOL: f64 = 1e-12;

/// URDFs of example-robot-data that are not loadable robots, with what both loaders say.
const NOT_ROBOTS: &[(&str, &str)] = &[
    // An empty xacro stub: no name, no link (Pinocchio: "No name given for the robot").
    ("ur_description/urdf/ur3.urdf", "no <link>"),
    // Single rigid bodies: Pinocchio gives nv = 0, here "no actuated joint".
    (
        "hector_description/robots/quadrotor_base.urdf",
        "no actuated joint",
    ),
    (
        "iris_description/robots/iris_simple.urdf",
        "no actuated joint",
    ),
];

/// Robots with a moving link whose rotational inertia is indefinite (Romeo's hip pitch
/// links, smallest eigenvalue -0.0027 kg m^2): loaded with `accept_indefinite_inertia`, as
/// Pinocchio loads them.
const INDEFINITE_INERTIA: &[&str] = &["romeo_description/urdf/romeo_laas_small.urdf"];

fn urdfs(dir: &Path, under: &Path, out: &mut Vec<String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            urdfs(&path, under, out);
        } else if path.extension().is_some_and(|e| e == "urdf") {
            out.push(path.strip_prefix(under).unwrap().display().to_string());
        }
    }
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn vector(v: &Value) -> DVector<f64> {
    DVector::from_vec(numbers(v))
}

fn matrix(v: &Value, n: usize) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().expect("matrix").iter().map(numbers).collect();
    DMatrix::from_fn(n, n, |r, c| rows[r][c])
}

/// Worst relative errors `[M, C q' + G, rnea, C, Mdot, aba (backward), aba (forward)]` of
/// one robot.
fn compare(model: &Model, reference: &Value) -> [f64; 7] {
    let n = model.dof();
    let mut data = Data::new(model);
    let mut worst = [0.0f64; 7];
    for s in reference["samples"].as_array().expect("samples") {
        let (q, qd, qdd) = (vector(&s["q"]), vector(&s["qdot"]), vector(&s["qddot"]));
        dynamics_terms(model, &mut data, &q, &qd).unwrap();
        let nle = data.coriolis_product() + data.gravity();
        let m_ref = matrix(&s["M"], n);
        let scale = m_ref.norm() * qd.norm();
        let e_m = rel_err_mat(data.mass_matrix(), &m_ref, 1e-12);
        let e_nle = rel_err_vec(&nle, &vector(&s["nle"]), 1e-12);
        rnea(model, &mut data, &q, &qd, &qdd).unwrap();
        let e_rnea = rel_err_vec(data.tau(), &vector(&s["rnea"]), 1e-12);
        coriolis_matrix(model, &mut data, &q, &qd).unwrap();
        let e_c = rel_err_mat(data.coriolis_matrix(), &matrix(&s["C"], n), scale);
        mass_matrix_dot(model, &mut data, &q, &qd).unwrap();
        let e_mdot = rel_err_mat(data.mass_matrix_dot(), &matrix(&s["Mdot"], n), scale);
        assert!(aba(model, &mut data, &q, &qd, &vector(&s["tau"])).unwrap());
        let aba_ref = vector(&s["aba"]);
        let e_aba_forward = rel_err_vec(data.qddot(), &aba_ref, 1e-12);
        let e_aba = (&m_ref * (data.qddot() - &aba_ref)).norm()
            / (m_ref.norm() * aba_ref.norm()).max(1e-12);
        for (w, e) in worst
            .iter_mut()
            .zip([e_m, e_nle, e_rnea, e_c, e_mdot, e_aba, e_aba_forward])
        {
            *w = w.max(if e.is_nan() { f64::INFINITY } else { e });
        }
    }
    worst
}

#[test]
fn every_example_robot_data_robot_matches_pinocchio() {
    let dir = robots_dir();
    let mut paths = Vec::new();
    urdfs(&dir, &dir, &mut paths);
    paths.sort();
    assert!(
        paths.len() >= 60,
        "only {} URDFs under {}",
        paths.len(),
        dir.display()
    );
    let mut robots = Vec::new();
    let mut jobs = Vec::new();
    let mut reordered = 0;
    for (k, path) in paths.iter().enumerate() {
        let full = dir.join(path);
        if let Some((_, why)) = NOT_ROBOTS.iter().find(|(p, _)| p == path) {
            let err = Model::from_urdf_file(&full, &ModelOptions::default()).unwrap_err();
            assert!(err.to_string().contains(why), "{path}: {err}");
            continue;
        }
        let options = ModelOptions {
            joint_order: JointOrder::Pinocchio,
            accept_indefinite_inertia: INDEFINITE_INERTIA.contains(&path.as_str()),
            ..ModelOptions::default()
        };
        let model =
            Model::from_urdf_file(&full, &options).unwrap_or_else(|e| panic!("{path}: {e}"));
        if options.accept_indefinite_inertia {
            assert!(matches!(
                Model::from_urdf_file(&full, &ModelOptions::default()),
                Err(RobotError::InertiaNotPositiveSemidefinite { .. })
            ));
        } else {
            let strict = Model::from_urdf_file(&full, &ModelOptions::default());
            assert!(strict.is_ok(), "{path}: {:?}", strict.err());
        }
        // The file order is a permutation of Pinocchio's.
        let file_order = Model::from_urdf_file(
            &full,
            &ModelOptions {
                joint_order: JointOrder::Urdf,
                ..options.clone()
            },
        )
        .unwrap();
        let (mut a, mut b) = (
            file_order.joint_names().to_vec(),
            model.joint_names().to_vec(),
        );
        reordered += usize::from(a != b);
        a.sort();
        b.sort();
        assert_eq!(a, b, "{path}");
        jobs.push(json!({
            "urdf": full.to_str().expect("utf-8 path"),
            "seed": 7000 + k,
            "locked": model.auto_locked_joints(),
            "samples": 2,
        }));
        robots.push((path.clone(), model));
    }
    let reference: Value = serde_json::from_str(&run_reference_with_input(
        &["--batch"],
        &Value::Array(jobs).to_string(),
    ))
    .expect("reference JSON");
    let reference = reference.as_array().expect("one entry per robot");
    assert_eq!(reference.len(), robots.len());
    let mut failures = Vec::new();
    println!(
        "{:<58} {:>3}  max rel err: M, C q' + G, rnea, C, Mdot, aba (backward, forward)",
        "robot", "dof"
    );
    for ((path, model), r) in robots.iter().zip(reference) {
        assert!(
            r.get("error").is_none(),
            "{path}: Pinocchio: {}",
            r["error"]
        );
        let names: Vec<String> = r["joint_names"]
            .as_array()
            .expect("joint_names")
            .iter()
            .map(|n| n.as_str().expect("name").to_owned())
            .collect();
        assert_eq!(model.joint_names(), names, "{path}: joint order");
        let worst = compare(model, r);
        println!(
            "{path:<58} {:>3}  {}{}",
            model.dof(),
            worst.map(|e| format!("{e:.0e}")).join(" "),
            if model.auto_locked_joints().is_empty() {
                String::new()
            } else {
                format!("  (locked: {})", model.auto_locked_joints().join(", "))
            }
        );
        if worst[..6].iter().any(|e| *e >= TOL) || worst[6] >= 1e-9 {
            failures.push(format!("{path}: {worst:?}"));
        }
    }
    println!(
        "{} robots; the file's joint order differs from Pinocchio's on {reordered}",
        robots.len()
    );
    assert!(robots.len() >= 60);
    assert!(
        failures.is_empty(),
        "disagreement with Pinocchio above {TOL}: {failures:#?}"
    );
}
