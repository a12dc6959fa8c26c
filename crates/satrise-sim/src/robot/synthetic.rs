//! A synthetic serial arm as URDF text, for benchmarks, examples and tests that must not
//! depend on files outside the repository.

use std::fmt::Write as _;

/// A serial arm with `dof` revolute joints whose axes alternate z, y, z, y, ... (like a
/// Panda or an iiwa), links 0.3 m apart that get lighter towards the tip (4 kg at the base,
/// 0.7 factor per link), full non-diagonal inertia tensors with off-centre centres of mass,
/// joint limits of +-2.9 rad, effort limits from 90 N m down, and viscous and Coulomb friction
/// in `<dynamics>`. Deterministic: the same `dof` gives the same text.
pub fn serial_arm_urdf(dof: usize) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"synthetic_arm\">\n");
    let mut mass = 4.0_f64;
    for i in 0..=dof {
        #[allow(clippy::cast_precision_loss)]
        let k = i as f64;
        let (ixx, iyy, izz) = (0.02 * mass, 0.018 * mass, 0.012 * mass);
        let (ixy, ixz, iyz) = (0.001 * mass, -0.0008 * mass, 0.0005 * mass);
        let _ = write!(
            s,
            "  <link name=\"link{i}\">\n    <inertial>\n      <origin xyz=\"{:.3} {:.3} {:.3}\" rpy=\"0 0 0\"/>\n      <mass value=\"{mass:.4}\"/>\n      <inertia ixx=\"{ixx:.5}\" ixy=\"{ixy:.5}\" ixz=\"{ixz:.5}\" iyy=\"{iyy:.5}\" iyz=\"{iyz:.5}\" izz=\"{izz:.5}\"/>\n    </inertial>\n  </link>\n",
            0.01 * (k + 1.0),
            -0.005 * k,
            0.12,
        );
        mass *= 0.7;
    }
    for i in 0..dof {
        let axis = if i % 2 == 0 { "0 0 1" } else { "0 1 0" };
        #[allow(clippy::cast_precision_loss)]
        let effort = 90.0 - 10.0 * i as f64;
        let _ = write!(
            s,
            "  <joint name=\"joint{}\" type=\"revolute\">\n    <parent link=\"link{i}\"/>\n    <child link=\"link{}\"/>\n    <origin xyz=\"0 0 {}\" rpy=\"0 0 0\"/>\n    <axis xyz=\"{axis}\"/>\n    <limit lower=\"-2.9\" upper=\"2.9\" effort=\"{effort:.1}\" velocity=\"2.5\"/>\n    <dynamics damping=\"0.5\" friction=\"0.2\"/>\n  </joint>\n",
            i + 1,
            i + 1,
            if i == 0 { 0.1 } else { 0.3 },
        );
    }
    s.push_str("</robot>\n");
    s
}

/// A serial chain of `dof` continuous joints with axes alternating x, y, x, ..., links
/// 0.1 m apart of 1 kg each (centre of mass 0.05 m along the link, a full inertia tensor), and
/// no friction: every link keeps its mass at any length, unlike [`serial_arm_urdf`] whose
/// masses decay (and print as zero beyond about 30 links). For scaling benchmarks and tests.
/// Deterministic.
pub fn uniform_chain_urdf(dof: usize) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<robot name=\"uniform_chain\">\n  <link name=\"link0\"/>\n",
    );
    for i in 1..=dof {
        let axis = if i % 2 == 1 { "1 0 0" } else { "0 1 0" };
        let _ = write!(
            s,
            "  <link name=\"link{i}\"><inertial><origin xyz=\"0.002 -0.001 0.05\"/><mass value=\"1\"/>\
             <inertia ixx=\"0.001\" ixy=\"0.0001\" ixz=\"-0.00005\" iyy=\"0.0009\" iyz=\"0.00002\" izz=\"0.0005\"/></inertial></link>\n  \
             <joint name=\"joint{i}\" type=\"continuous\"><parent link=\"link{}\"/><child link=\"link{i}\"/>\
             <origin xyz=\"0 0 0.1\"/><axis xyz=\"{axis}\"/></joint>\n",
            i - 1
        );
    }
    s.push_str("</robot>\n");
    s
}

/// The planar two-link direct-drive arm of [`crate::plants::TwoLinkArm`] as URDF: two links
/// rotating about parallel vertical axes (gravity along the axes, so `G = 0`), with masses,
/// centres of mass and inertias chosen so that `M(q)` equals the arm's
/// `[[p1 + 2 p3 c2, p2 + p3 c2], [p2 + p3 c2, p2]]` (`l1 = 0.5` m, `lc2 = 0.2` m; link 1's
/// inertia absorbs the rest of `p1`), and the viscous friction `fd` and Coulomb level `fs` in
/// `<dynamics>`. Returns `None` when the parameters admit no such arm (`p1 - p2 - m2 l1^2`
/// must stay positive).
pub fn two_link_urdf(arm: &crate::plants::TwoLinkArm) -> Option<String> {
    let l1 = 0.5;
    let lc2 = 0.2;
    let m2 = arm.p3 / (l1 * lc2);
    let i2 = arm.p2 - m2 * lc2 * lc2;
    let i1 = arm.p1 - arm.p2 - m2 * l1 * l1;
    if !(i1 > 0.0 && i2 > 0.0 && m2 > 0.0) {
        return None;
    }
    let [fd1, fd2] = arm.fd;
    let [fs1, fs2] = arm.fs;
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<robot name=\"two_link_arm\">\n  <link name=\"base\"/>\n",
    );
    let _ = write!(
        s,
        "  <link name=\"link1\">\n    <inertial>\n      <origin xyz=\"0 0 0\"/>\n      <mass value=\"1.0\"/>\n      <inertia ixx=\"{i1}\" ixy=\"0\" ixz=\"0\" iyy=\"{i1}\" iyz=\"0\" izz=\"{i1}\"/>\n    </inertial>\n  </link>\n  <link name=\"link2\">\n    <inertial>\n      <origin xyz=\"{lc2} 0 0\"/>\n      <mass value=\"{m2}\"/>\n      <inertia ixx=\"{i2}\" ixy=\"0\" ixz=\"0\" iyy=\"{i2}\" iyz=\"0\" izz=\"{i2}\"/>\n    </inertial>\n  </link>\n  <joint name=\"shoulder\" type=\"continuous\">\n    <parent link=\"base\"/>\n    <child link=\"link1\"/>\n    <axis xyz=\"0 0 1\"/>\n    <dynamics damping=\"{fd1}\" friction=\"{fs1}\"/>\n  </joint>\n  <joint name=\"elbow\" type=\"continuous\">\n    <parent link=\"link1\"/>\n    <child link=\"link2\"/>\n    <origin xyz=\"{l1} 0 0\"/>\n    <axis xyz=\"0 0 1\"/>\n    <dynamics damping=\"{fd2}\" friction=\"{fs2}\"/>\n  </joint>\n</robot>\n"
    );
    Some(s)
}
