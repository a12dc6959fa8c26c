//! A payload merged by [`Model::with_payloads`] gives the dynamics (`M`, `C q' + G`, `G`,
//! RNEA) Pinocchio gives with the same payload appended to the link's frame
//! (`model.appendBodyToJoint`), to 1e-12 relative, on example-robot-data's Panda (fingers
//! locked). Skips with a message when Python, `pin` or `example-robot-data` is missing (set
//! `SATRISE_PYTHON` to the interpreter that has them).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    reason = "tests fail loudly"
)]

use std::io::Write as _;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use nalgebra::{DMatrix, DVector};
use satrise_sim::robot::{Data, Model, ModelOptions, Payload, dynamics_terms, rnea};
use serde_json::{Value, json};

const TOL: f64 = 1e-12;

fn script() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/pinocchio_payload_reference.py")
}

/// The script's stdout, or `None` (with a message) when Python or Pinocchio is missing.
fn reference(args: &[&str], input: &str) -> Option<String> {
    let py = std::env::var("SATRISE_PYTHON").unwrap_or_else(|_| "python3".to_owned());
    let Ok(mut child) = Command::new(&py)
        .arg(script())
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
    else {
        eprintln!("skipped: cannot run `{py}` (set SATRISE_PYTHON)");
        return None;
    };
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes())
        .expect("write stdin");
    let out = child.wait_with_output().expect("wait");
    if out.status.code() == Some(3) {
        eprintln!(
            "skipped: {} (pip install pin example-robot-data, set SATRISE_PYTHON)",
            String::from_utf8_lossy(&out.stderr).trim()
        );
        return None;
    }
    assert!(
        out.status.success(),
        "reference failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(String::from_utf8(out.stdout).expect("utf-8"))
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / b.abs().max().max(1e-300)
}

#[test]
fn panda_payload_dynamics_match_pinocchio() {
    let Some(dir) = reference(&["--robots-dir"], "") else {
        return;
    };
    let urdf = PathBuf::from(dir.trim()).join("panda_description/urdf/panda.urdf");
    let locked = ["panda_finger_joint1", "panda_finger_joint2"];
    // A 2 kg body off-centre at the hand (welded to link 7 through link 8), a point mass on
    // link 5 and a small rotated box on link 3.
    let payloads = [
        Payload::rigid_body(
            "panda_hand",
            2.0,
            [0.02, -0.01, 0.08],
            [0.004, 0.0002, -0.0001, 0.003, 0.0003, 0.002],
        ),
        Payload::point_mass("panda_link5", 0.7, [0.0, 0.05, -0.1]),
        Payload::rigid_body(
            "panda_link3",
            0.3,
            [0.1, 0.0, 0.0],
            [0.001, 0.0, 0.0, 0.002, 0.0, 0.003],
        ),
    ];
    let job = json!({
        "urdf": urdf.to_str().unwrap(),
        "locked": locked,
        "seed": 19,
        "samples": 8,
        "payloads": payloads.iter().map(|p| json!({
            "link": p.link,
            "mass": p.mass,
            "com": [p.com.x, p.com.y, p.com.z],
            "inertia": [p.inertia[(0, 0)], p.inertia[(0, 1)], p.inertia[(0, 2)],
                        p.inertia[(1, 1)], p.inertia[(1, 2)], p.inertia[(2, 2)]],
        })).collect::<Vec<_>>(),
    });
    let Some(text) = reference(&[], &job.to_string()) else {
        return;
    };
    let r: Value = serde_json::from_str(&text).expect("JSON");
    let options = ModelOptions::locking(locked.iter().map(|n| (*n, 0.0)));
    let bare = Model::from_urdf_file(&urdf, &options).expect("panda");
    let model = bare.with_payloads(&payloads).expect("payloads");
    let names: Vec<&str> = r["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    let perm: Vec<usize> = names
        .iter()
        .map(|n| model.joint_index(n).unwrap())
        .collect();
    let n = model.dof();
    let ours = |pin: &[f64]| {
        let mut v = DVector::zeros(n);
        for (k, &i) in perm.iter().enumerate() {
            v[i] = pin[k];
        }
        v
    };
    let (mut data, mut bare_data) = (Data::new(&model), Data::new(&bare));
    let mut worst = [0.0f64; 4];
    let mut heavier = 0.0f64;
    for s in r["samples"].as_array().unwrap() {
        let (q, qd, qdd) = (
            ours(&numbers(&s["q"])),
            ours(&numbers(&s["qdot"])),
            ours(&numbers(&s["qddot"])),
        );
        let rows: Vec<Vec<f64>> = s["M"].as_array().unwrap().iter().map(numbers).collect();
        let mut m_ref = DMatrix::zeros(n, n);
        for (a, &i) in perm.iter().enumerate() {
            for (b, &j) in perm.iter().enumerate() {
                m_ref[(i, j)] = rows[a][b];
            }
        }
        dynamics_terms(&model, &mut data, &q, &qd).unwrap();
        let nle = data.coriolis_product() + data.gravity();
        let col = |v: DVector<f64>| DMatrix::from_column_slice(n, 1, v.as_slice());
        worst[0] = worst[0].max(rel(data.mass_matrix(), &m_ref));
        worst[1] = worst[1].max(rel(&col(nle), &col(ours(&numbers(&s["nle"])))));
        worst[2] = worst[2].max(rel(
            &col(data.gravity().clone()),
            &col(ours(&numbers(&s["G"]))),
        ));
        dynamics_terms(&bare, &mut bare_data, &q, &qd).unwrap();
        heavier = heavier.max(rel(bare_data.mass_matrix(), &m_ref));
        rnea(&model, &mut data, &q, &qd, &qdd).unwrap();
        worst[3] = worst[3].max(rel(
            &col(data.tau().clone()),
            &col(ours(&numbers(&s["rnea"]))),
        ));
    }
    eprintln!("worst relative errors [M, C q' + G, G, rnea] = {worst:?}");
    assert!(worst.iter().all(|e| *e <= TOL), "{worst:?}");
    // The payload is visible: without it M is far from Pinocchio's.
    assert!(heavier > 1e-2, "the payloads changed M by only {heavier}");
}
