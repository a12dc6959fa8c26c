//! Shared helpers of the robot tests: random URDF trees, example-robot-data lookup, Python.

#![allow(dead_code, reason = "each test file uses a subset")]

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::Command;

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// What to install when the Pinocchio reference is unavailable.
pub const INSTALL_HINT: &str = "install Python 3 and run `pip install example-robot-data pin` \
    (set SATRISE_PYTHON to choose the interpreter)";

/// The Python interpreter: `$SATRISE_PYTHON` or `python3`.
pub fn python() -> String {
    std::env::var("SATRISE_PYTHON").unwrap_or_else(|_| "python3".to_owned())
}

/// Path of `tests/pinocchio_reference.py`.
pub fn reference_script() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("pinocchio_reference.py")
}

/// Runs the reference script with `args`; panics with an install hint on any failure.
pub fn run_reference(args: &[&str]) -> String {
    let py = python();
    let output = Command::new(&py)
        .arg(reference_script())
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run `{py}` ({e}): {INSTALL_HINT}"));
    assert!(
        output.status.success(),
        "`{py} pinocchio_reference.py {}` failed:\n{}\n{INSTALL_HINT}",
        args.join(" "),
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap_or_else(|e| panic!("non-UTF-8 output: {e}"))
}

/// Runs the reference script with `args`, writing `stdin` to it; panics with an install hint
/// on any failure.
pub fn run_reference_with_input(args: &[&str], stdin: &str) -> String {
    use std::io::Write as _;
    let py = python();
    let mut child = Command::new(&py)
        .arg(reference_script())
        .args(args)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run `{py}` ({e}): {INSTALL_HINT}"));
    let mut input = child
        .stdin
        .take()
        .unwrap_or_else(|| panic!("no stdin for `{py}`"));
    let text = stdin.to_owned();
    let writer = std::thread::spawn(move || input.write_all(text.as_bytes()));
    let output = child
        .wait_with_output()
        .unwrap_or_else(|e| panic!("`{py}` failed: {e}"));
    writer
        .join()
        .unwrap_or_else(|_| panic!("stdin writer panicked"))
        .unwrap_or_else(|e| panic!("cannot write to `{py}`: {e}"));
    assert!(
        output.status.success(),
        "`{py} pinocchio_reference.py {}` failed:\n{}\n{INSTALL_HINT}",
        args.join(" "),
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap_or_else(|e| panic!("non-UTF-8 output: {e}"))
}

/// The example-robot-data `robots/` directory (from the pip package), panicking with an install
/// hint when it is missing.
pub fn robots_dir() -> PathBuf {
    let dir = PathBuf::from(run_reference(&["--robots-dir"]).trim());
    assert!(
        dir.is_dir(),
        "example-robot-data robots dir {} missing: {INSTALL_HINT}",
        dir.display()
    );
    dir
}

/// An arm from example-robot-data: path under `robots/` and joints to lock at 0.
pub struct Arm {
    /// Short name.
    pub name: &'static str,
    /// Path under `robots/`.
    pub path: &'static str,
    /// Joints locked at 0.
    pub locked: &'static [&'static str],
    /// Expected number of actuated joints.
    pub dof: usize,
}

/// The arms every example-robot-data test loads.
pub const ARMS: &[Arm] = &[
    Arm {
        name: "panda",
        path: "panda_description/urdf/panda.urdf",
        locked: &["panda_finger_joint1", "panda_finger_joint2"],
        dof: 7,
    },
    Arm {
        name: "ur5",
        path: "ur_description/urdf/ur5_robot.urdf",
        locked: &[],
        dof: 6,
    },
    Arm {
        name: "ur10",
        path: "ur_description/urdf/ur10_robot.urdf",
        locked: &[],
        dof: 6,
    },
    Arm {
        name: "kinova",
        path: "kinova_description/robots/kinova.urdf",
        locked: &[],
        dof: 6,
    },
    Arm {
        name: "xarm7",
        path: "xarm_description/urdf/xarm7.urdf",
        locked: &[],
        dof: 7,
    },
    Arm {
        name: "z1",
        path: "z1_description/urdf/z1.urdf",
        locked: &[],
        dof: 7,
    },
    Arm {
        name: "talos_left_arm",
        path: "talos_data/robots/talos_left_arm.urdf",
        locked: &[],
        dof: 7,
    },
    Arm {
        name: "so100",
        path: "so_arm_description/urdf/so100.urdf",
        locked: &[],
        dof: 6,
    },
    Arm {
        name: "solo",
        path: "solo_description/robots/solo.urdf",
        locked: &[],
        dof: 8,
    },
];

/// `|a - b| / max(|b|, floor)` in the Frobenius norm.
pub fn rel_err_mat(a: &DMatrix<f64>, b: &DMatrix<f64>, floor: f64) -> f64 {
    (a - b).norm() / b.norm().max(floor)
}

/// `|a - b| / max(|b|, floor)`.
pub fn rel_err_vec(a: &DVector<f64>, b: &DVector<f64>, floor: f64) -> f64 {
    (a - b).norm() / b.norm().max(floor)
}

/// One random joint of a random tree.
#[derive(Clone, Debug)]
pub struct RandomJoint {
    /// Parent link index, reduced modulo the number of links already present.
    pub parent: usize,
    /// 0 revolute, 1 continuous, 2 prismatic, 3 fixed.
    pub kind: u8,
    /// Axis (normalised by the parser; never near zero).
    pub axis: [f64; 3],
    /// Origin xyz.
    pub xyz: [f64; 3],
    /// Origin rpy.
    pub rpy: [f64; 3],
    /// Child link mass.
    pub mass: f64,
    /// Child link centre of mass.
    pub com: [f64; 3],
    /// Inertial frame rpy.
    pub inertial_rpy: [f64; 3],
    /// Lower-triangular factor entries of the inertia (`L L^T + 0.01 I`).
    pub factor: [f64; 6],
    /// Damping and Coulomb friction.
    pub dynamics: [f64; 2],
}

fn vec3(range: f64) -> impl Strategy<Value = [f64; 3]> {
    [-range..range, -range..range, -range..range]
}

fn random_joint() -> impl Strategy<Value = RandomJoint> {
    (
        (0usize..64, 0u8..4, vec3(1.0), vec3(0.5), vec3(3.1)),
        (
            0.1f64..5.0,
            vec3(0.2),
            vec3(3.1),
            [
                -0.5f64..0.5,
                -0.5f64..0.5,
                -0.5f64..0.5,
                -0.5f64..0.5,
                -0.5f64..0.5,
                -0.5f64..0.5,
            ],
            [0.0f64..1.0, 0.0f64..1.0],
        ),
    )
        .prop_filter("axis away from zero", |((_, _, axis, _, _), _)| {
            axis.iter().map(|a| a * a).sum::<f64>() > 0.01
        })
        .prop_map(
            |((parent, kind, axis, xyz, rpy), (mass, com, inertial_rpy, factor, dynamics))| {
                RandomJoint {
                    parent,
                    kind,
                    axis,
                    xyz,
                    rpy,
                    mass,
                    com,
                    inertial_rpy,
                    factor,
                    dynamics,
                }
            },
        )
}

/// A random tree of 1..=8 joints (at least one movable), as joint descriptions.
pub fn random_tree() -> impl Strategy<Value = Vec<RandomJoint>> {
    prop::collection::vec(random_joint(), 1..=8).prop_map(|mut joints| {
        if joints.iter().all(|j| j.kind == 3)
            && let Some(first) = joints.first_mut()
        {
            first.kind = 0;
        }
        joints
    })
}

fn inertial(xml: &mut String, mass: f64, com: [f64; 3], rpy: [f64; 3], l: [f64; 6]) {
    let [a, b, c, d, e, f] = l;
    // L = [[a,0,0],[b,c,0],[d,e,f]], I = L L^T + 0.01 I.
    let ixx = a * a + 0.01;
    let ixy = a * b;
    let ixz = a * d;
    let iyy = b * b + c * c + 0.01;
    let iyz = b * d + c * e;
    let izz = d * d + e * e + f * f + 0.01;
    let _ = write!(
        xml,
        "<inertial><origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><mass value=\"{mass}\"/>\
         <inertia ixx=\"{ixx}\" ixy=\"{ixy}\" ixz=\"{ixz}\" iyy=\"{iyy}\" iyz=\"{iyz}\" izz=\"{izz}\"/></inertial>",
        com[0], com[1], com[2], rpy[0], rpy[1], rpy[2]
    );
}

/// The URDF text of a random tree; link `k + 1` is joint `k`'s child, link 0 the base.
pub fn tree_urdf(joints: &[RandomJoint]) -> String {
    let mut xml = String::from("<robot name=\"random\"><link name=\"link0\"/>");
    for (k, j) in joints.iter().enumerate() {
        let _ = write!(xml, "<link name=\"link{}\">", k + 1);
        inertial(&mut xml, j.mass, j.com, j.inertial_rpy, j.factor);
        xml.push_str("<visual><geometry><mesh filename=\"package://nowhere/mesh.stl\"/></geometry></visual></link>");
    }
    for (k, j) in joints.iter().enumerate() {
        let kind = ["revolute", "continuous", "prismatic", "fixed"][usize::from(j.kind % 4)];
        let parent = j.parent % (k + 1);
        let _ = write!(
            xml,
            "<joint name=\"j{k}\" type=\"{kind}\"><parent link=\"link{parent}\"/><child link=\"link{}\"/>\
             <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><axis xyz=\"{} {} {}\"/>\
             <limit lower=\"-3\" upper=\"3\" effort=\"{}\" velocity=\"2\"/>\
             <dynamics damping=\"{}\" friction=\"{}\"/></joint>",
            k + 1,
            j.xyz[0],
            j.xyz[1],
            j.xyz[2],
            j.rpy[0],
            j.rpy[1],
            j.rpy[2],
            j.axis[0],
            j.axis[1],
            j.axis[2],
            10 * (k + 1),
            j.dynamics[0],
            j.dynamics[1]
        );
    }
    xml.push_str("</robot>");
    xml
}

/// A fixed two-link planar arm used by the error tests (valid as is).
pub const TWO_LINK: &str = r#"<robot name="two_link">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="50" velocity="2"/>
    <dynamics damping="0.1" friction="0.2"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="lower"/>
    <origin xyz="0 0 -1"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="30" velocity="2"/></joint>
</robot>"#;
