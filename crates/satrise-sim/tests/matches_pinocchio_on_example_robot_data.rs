//! `M`, `C q'`, `G`, RNEA and the Coriolis matrix `C` agree with Pinocchio (run through `tests/pinocchio_reference.py`)
//! to 1e-9 relative on the example-robot-data arms. Fails, with an install hint, when Python,
//! `pin` or `example-robot-data` is missing.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

mod robot_support;

use nalgebra::{DMatrix, DVector};
use robot_support::{ARMS, Arm, INSTALL_HINT, rel_err_mat, rel_err_vec, robots_dir, run_reference};
use satrise_sim::robot::{Data, Model, ModelOptions, coriolis_matrix, dynamics_terms, rnea};
use serde_json::Value;

const TOL: f64 = 1e-9;

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// Max relative errors `[M, C q', G, rnea, C]` over the samples for one arm.
fn compare(arm: &Arm, seed: u64) -> [f64; 5] {
    let path = robots_dir().join(arm.path);
    assert!(path.is_file(), "{} missing: {INSTALL_HINT}", path.display());
    let locked = arm.locked.join(",");
    let json = run_reference(&[
        path.to_str().expect("utf-8 path"),
        &seed.to_string(),
        &locked,
        "10",
    ]);
    let reference: Value = serde_json::from_str(&json).expect("reference JSON");
    let options = ModelOptions::locking(arm.locked.iter().map(|n| (*n, 0.0)));
    let model =
        Model::from_urdf_file(&path, &options).unwrap_or_else(|e| panic!("{}: {e}", arm.name));
    assert_eq!(model.dof(), arm.dof, "{}: dof", arm.name);
    let names: Vec<String> = reference["joint_names"]
        .as_array()
        .expect("joint_names")
        .iter()
        .map(|n| n.as_str().expect("name").to_owned())
        .collect();
    assert_eq!(
        names.len(),
        model.dof(),
        "{}: Pinocchio has joints {names:?}",
        arm.name
    );
    // perm[k]: our index of Pinocchio's k-th joint.
    let perm: Vec<usize> = names
        .iter()
        .map(|n| {
            model
                .joint_index(n)
                .unwrap_or_else(|| panic!("{}: joint {n} not in our model", arm.name))
        })
        .collect();
    let n = model.dof();
    let to_ours = |pin: &[f64]| {
        let mut v = DVector::zeros(n);
        for (k, &i) in perm.iter().enumerate() {
            v[i] = pin[k];
        }
        v
    };
    let mut data = Data::new(&model);
    let mut worst = [0.0f64; 5];
    for sample in reference["samples"].as_array().expect("samples") {
        let q = to_ours(&numbers(&sample["q"]));
        let qd = to_ours(&numbers(&sample["qdot"]));
        let qdd = to_ours(&numbers(&sample["qddot"]));
        let matrix = |key: &str| {
            let mut out = DMatrix::zeros(n, n);
            for (r, row) in sample[key].as_array().expect("matrix").iter().enumerate() {
                for (c, x) in numbers(row).into_iter().enumerate() {
                    out[(perm[r], perm[c])] = x;
                }
            }
            out
        };
        let m_ref = matrix("M");
        let c_ref = matrix("C");
        let cv_ref = to_ours(&numbers(&sample["Cv"]));
        let g_ref = to_ours(&numbers(&sample["G"]));
        let tau_ref = to_ours(&numbers(&sample["rnea"]));

        dynamics_terms(&model, &mut data, &q, &qd).unwrap();
        let errs = [
            rel_err_mat(data.mass_matrix(), &m_ref, 1e-12),
            rel_err_vec(data.coriolis_product(), &cv_ref, 1e-12),
            rel_err_vec(data.gravity(), &g_ref, 1e-12),
        ];
        coriolis_matrix(&model, &mut data, &q, &qd).unwrap();
        let cv_matrix = data.coriolis_matrix() * &qd;
        let c_err = rel_err_mat(data.coriolis_matrix(), &c_ref, 1e-12);
        rnea(&model, &mut data, &q, &qd, &qdd).unwrap();
        let errs = [
            errs[0],
            errs[1].max(rel_err_vec(&cv_matrix, &cv_ref, 1e-12)),
            errs[2],
            rel_err_vec(data.tau(), &tau_ref, 1e-12),
            c_err,
        ];
        for (w, e) in worst.iter_mut().zip(errs) {
            *w = w.max(e);
        }
    }
    println!(
        "{:>15}: max rel err  M {:.1e}  Cq' {:.1e}  G {:.1e}  rnea {:.1e}  C {:.1e}",
        arm.name, worst[0], worst[1], worst[2], worst[3], worst[4]
    );
    worst
}

#[test]
fn dynamics_match_pinocchio_on_example_robot_data_arms() {
    let mut failures = Vec::new();
    for (k, arm) in ARMS.iter().enumerate() {
        let worst = compare(arm, 1000 + k as u64);
        if worst.iter().any(|e| e.is_nan() || *e >= TOL) {
            failures.push(format!("{}: {worst:?}", arm.name));
        }
    }
    assert!(ARMS.len() >= 4);
    assert!(
        failures.is_empty(),
        "disagreement with Pinocchio above {TOL}: {failures:#?}"
    );
}
