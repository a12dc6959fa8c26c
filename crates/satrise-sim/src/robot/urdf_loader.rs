//! Building a [`Model`] from a URDF (via `urdf-rs` 0.9).
//!
//! Rules (documented here once, enforced by [`Model::from_urdf_robot`]):
//! - The tree must have exactly one root link (the fixed base); every other link is the child
//!   of exactly one joint; no cycles.
//! - Joint types: `revolute`, `continuous`, `prismatic`, `fixed`. `floating`, `planar` and
//!   `spherical` are rejected. `<mimic>` is ignored (the joint stays independent, as in
//!   Pinocchio). `<calibration>` and `<safety_controller>` are ignored.
//! - Fixed and locked joints are merged: the child link's inertia joins the parent body
//!   (parallel-axis theorem) and its transform is composed into the children's placements.
//! - Masses: a link with mass `> 0` needs a positive semidefinite inertia tensor (a zero
//!   tensor is a point mass, as Talos's force-torque sensor links are; like Pinocchio, the
//!   triangle inequality is not checked); a link
//!   with mass `0` must have an all-zero tensor (a missing `<inertial>` is exactly that) and is
//!   then massless, which is fine. Negative or non-finite masses are rejected. Every actuated
//!   joint must move some mass (its subtree's total mass `> 0`), else `M(q)` is singular.
//! - Inertia tensors are given at the `<inertial><origin>`, in its rotated axes; they are
//!   rotated into the link frame (`R I R^T`).
//! - Limits: continuous joints get `(-inf, inf)`; `velocity`/`effort` equal to `0` or absent
//!   become `None`.
//! - Geometry (`<visual>`, `<collision>`, mesh `package://` file names) is never resolved.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use urdf_rs::JointType;

use super::error::RobotError;
use super::model::{JointKind, Model};
use super::model_options::ModelOptions;
use super::spatial::{Inertia, Se3};

/// What a URDF joint becomes in the reduced model.
#[derive(Clone, Copy, Debug)]
enum Role {
    Fixed,
    Locked(f64),
    Actuated,
}

fn finite3(v: [f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn pose(p: &urdf_rs::Pose, element: impl FnOnce() -> String) -> Result<Se3, RobotError> {
    if finite3(p.xyz.0) && finite3(p.rpy.0) {
        Ok(Se3::from_xyz_rpy(p.xyz.0, p.rpy.0))
    } else {
        Err(RobotError::NonFinite { element: element() })
    }
}

/// Whether a symmetric 3x3 matrix is positive semidefinite (smallest eigenvalue not below
/// `-1e-12` times the largest magnitude, to forgive rounding in printed tensors).
fn symmetric_positive_semidefinite(m: &Matrix3<f64>) -> bool {
    let eig = m.symmetric_eigenvalues();
    let scale = eig.amax();
    eig.min() >= -1e-12 * scale
}

fn link_inertia(link: &urdf_rs::Link) -> Result<Inertia, RobotError> {
    let inertial = &link.inertial;
    let i = &inertial.inertia;
    let tensor = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    let mass = inertial.mass.value;
    if !mass.is_finite() || tensor.iter().any(|x| !x.is_finite()) {
        return Err(RobotError::NonFinite {
            element: format!("link \"{}\" inertial", link.name),
        });
    }
    let origin = pose(&inertial.origin, || {
        format!("link \"{}\" inertial origin", link.name)
    })?;
    let local = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    if mass < 0.0 || (mass == 0.0 && tensor.iter().any(|x| *x != 0.0)) {
        return Err(RobotError::NonPositiveMass {
            link: link.name.clone(),
            mass,
        });
    }
    if mass == 0.0 {
        return Ok(Inertia::zero());
    }
    if !symmetric_positive_semidefinite(&local) {
        return Err(RobotError::InertiaNotPositiveSemidefinite {
            link: link.name.clone(),
            inertia: tensor,
        });
    }
    Ok(Inertia {
        mass,
        com: origin.translation,
        rotational: origin.rotation * local * origin.rotation.transpose(),
    })
}

fn joint_type_name(t: &JointType) -> &'static str {
    match t {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

fn joint_kind(joint: &urdf_rs::Joint) -> Result<Option<JointKind>, RobotError> {
    let movable = match joint.joint_type {
        JointType::Fixed => false,
        JointType::Revolute | JointType::Continuous | JointType::Prismatic => true,
        ref other => {
            return Err(RobotError::UnsupportedJoint {
                joint: joint.name.clone(),
                kind: joint_type_name(other),
            });
        }
    };
    if !movable {
        return Ok(None);
    }
    let axis = Vector3::from(joint.axis.xyz.0);
    if !finite3(joint.axis.xyz.0) {
        return Err(RobotError::NonFinite {
            element: format!("joint \"{}\" axis", joint.name),
        });
    }
    let norm = axis.norm();
    if norm <= f64::EPSILON {
        return Err(RobotError::ZeroAxis {
            joint: joint.name.clone(),
        });
    }
    let axis = axis / norm;
    Ok(Some(if joint.joint_type == JointType::Prismatic {
        JointKind::Prismatic { axis }
    } else {
        JointKind::Revolute { axis }
    }))
}

/// Resolves each joint's role from the options.
fn roles(
    robot: &urdf_rs::Robot,
    kinds: &[Option<JointKind>],
    options: &ModelOptions,
) -> Result<Vec<Role>, RobotError> {
    let index: HashMap<&str, usize> = robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    let lookup = |name: &str, role: &'static str| -> Result<usize, RobotError> {
        let i = *index.get(name).ok_or_else(|| RobotError::UnknownJoint {
            joint: name.to_owned(),
            role,
        })?;
        match kinds.get(i) {
            Some(Some(_)) => Ok(i),
            _ => Err(RobotError::NotMovable {
                joint: name.to_owned(),
                role,
            }),
        }
    };
    let mut locked: Vec<Option<f64>> = vec![None; robot.joints.len()];
    for (name, value) in &options.locked {
        let i = lookup(name, "locked")?;
        if !value.is_finite() {
            return Err(RobotError::NonFinite {
                element: format!("locked value of joint \"{name}\""),
            });
        }
        if let Some(slot) = locked.get_mut(i) {
            *slot = Some(*value);
        }
    }
    let mut actuated: Vec<bool> = kinds.iter().map(Option::is_some).collect();
    if let Some(names) = &options.actuated {
        actuated.fill(false);
        for name in names {
            let i = lookup(name, "actuated")?;
            if locked.get(i).copied().flatten().is_some() {
                return Err(RobotError::ActuatedAndLocked {
                    joint: name.clone(),
                });
            }
            if let Some(a) = actuated.get_mut(i) {
                *a = true;
            }
        }
    }
    Ok(kinds
        .iter()
        .zip(locked)
        .zip(actuated)
        .map(|((kind, lock), act)| match (kind, lock, act) {
            (None, _, _) => Role::Fixed,
            (Some(_), Some(v), _) => Role::Locked(v),
            (Some(_), None, true) => Role::Actuated,
            (Some(_), None, false) => Role::Locked(0.0),
        })
        .collect())
}

impl Model {
    /// Parses a URDF file and builds the model.
    ///
    /// # Errors
    /// [`RobotError::FileNotFound`] (with the path) or [`RobotError::Io`], then everything
    /// [`Model::from_urdf_str`] returns.
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        options: &ModelOptions,
    ) -> Result<Self, RobotError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                RobotError::FileNotFound {
                    path: path.to_path_buf(),
                }
            } else {
                RobotError::Io {
                    path: path.to_path_buf(),
                    message: e.to_string(),
                }
            }
        })?;
        Self::from_urdf_str(&text, options)
    }

    /// Parses URDF text and builds the model.
    ///
    /// # Errors
    /// [`RobotError::Xml`] for text urdf-rs cannot parse, then everything
    /// [`Model::from_urdf_robot`] returns.
    ///
    /// # Example
    /// ```
    /// use satrise_sim::robot::{Model, ModelOptions};
    /// let urdf = r#"<robot name="pendulum">
    ///   <link name="base"/>
    ///   <link name="arm"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
    ///     <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
    ///   <joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/>
    ///     <axis xyz="0 1 0"/></joint>
    /// </robot>"#;
    /// let model = Model::from_urdf_str(urdf, &ModelOptions::default())?;
    /// assert_eq!(model.dof(), 1);
    /// # Ok::<(), satrise_sim::robot::RobotError>(())
    /// ```
    pub fn from_urdf_str(xml: &str, options: &ModelOptions) -> Result<Self, RobotError> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| RobotError::Xml {
            message: e.to_string(),
        })?;
        Self::from_urdf_robot(&robot, options)
    }

    /// Builds the model from a parsed `urdf_rs::Robot` (the same value can feed rapier).
    ///
    /// # Errors
    /// The structural and numerical errors of [`RobotError`] (see the module docs for the
    /// rules), and [`RobotError::NoActuatedJoint`] when no joint is left actuated.
    #[allow(clippy::too_many_lines, reason = "one linear pass over the URDF tree")]
    pub fn from_urdf_robot(
        robot: &urdf_rs::Robot,
        options: &ModelOptions,
    ) -> Result<Self, RobotError> {
        if robot.links.is_empty() {
            return Err(RobotError::NoLinks);
        }
        if !finite3(options.gravity.into()) {
            return Err(RobotError::NonFinite {
                element: "gravity option".to_owned(),
            });
        }
        if !(options.friction_sharpness.is_finite() && options.friction_sharpness > 0.0) {
            return Err(RobotError::NonFinite {
                element: format!("friction_sharpness option {}", options.friction_sharpness),
            });
        }
        let mut link_index: HashMap<&str, usize> = HashMap::with_capacity(robot.links.len());
        for (i, link) in robot.links.iter().enumerate() {
            if link_index.insert(link.name.as_str(), i).is_some() {
                return Err(RobotError::DuplicateLink {
                    link: link.name.clone(),
                });
            }
        }
        let inertias = robot
            .links
            .iter()
            .map(link_inertia)
            .collect::<Result<Vec<_>, _>>()?;

        let mut seen_joints: HashSet<&str> = HashSet::with_capacity(robot.joints.len());
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        let mut origins = Vec::with_capacity(robot.joints.len());
        let mut kinds = Vec::with_capacity(robot.joints.len());
        let mut child_link = Vec::with_capacity(robot.joints.len());
        for (j, joint) in robot.joints.iter().enumerate() {
            if !seen_joints.insert(joint.name.as_str()) {
                return Err(RobotError::DuplicateJoint {
                    joint: joint.name.clone(),
                });
            }
            let find = |name: &str| {
                link_index
                    .get(name)
                    .copied()
                    .ok_or_else(|| RobotError::MissingLink {
                        joint: joint.name.clone(),
                        link: name.to_owned(),
                    })
            };
            let parent = find(&joint.parent.link)?;
            let child = find(&joint.child.link)?;
            kinds.push(joint_kind(joint)?);
            origins.push(pose(&joint.origin, || {
                format!("joint \"{}\" origin", joint.name)
            })?);
            let limit = &joint.limit;
            let dynamics_finite = joint
                .dynamics
                .as_ref()
                .is_none_or(|d| d.damping.is_finite() && d.friction.is_finite());
            if ![limit.lower, limit.upper, limit.effort, limit.velocity]
                .iter()
                .all(|x| x.is_finite())
                || !dynamics_finite
            {
                return Err(RobotError::NonFinite {
                    element: format!("joint \"{}\" limit or dynamics", joint.name),
                });
            }
            if let Some(slot) = parent_joint.get_mut(child) {
                if let Some(first) = slot {
                    let first = robot
                        .joints
                        .get(*first)
                        .map_or_else(String::new, |f| f.name.clone());
                    return Err(RobotError::MultipleParents {
                        link: joint.child.link.clone(),
                        first,
                        second: joint.name.clone(),
                    });
                }
                *slot = Some(j);
            }
            if let Some(c) = children.get_mut(parent) {
                c.push(j);
            }
            child_link.push(child);
        }
        let link_name = |i: usize| {
            robot
                .links
                .get(i)
                .map_or_else(String::new, |l| l.name.clone())
        };
        let mut roots = parent_joint
            .iter()
            .enumerate()
            .filter(|(_, p)| p.is_none())
            .map(|(i, _)| i);
        let root = roots
            .next()
            .ok_or_else(|| RobotError::Cycle { link: link_name(0) })?;
        if let Some(second) = roots.next() {
            return Err(RobotError::MultipleRoots {
                first: link_name(root),
                second: link_name(second),
            });
        }
        let roles = roles(robot, &kinds, options)?;

        // Depth-first traversal; bodies are numbered in preorder so subtrees are contiguous.
        let mut visited = vec![false; robot.links.len()];
        let mut parents: Vec<Option<usize>> = Vec::new();
        let mut placements = Vec::new();
        let mut body_kinds = Vec::new();
        let mut body_inertias: Vec<Inertia> = Vec::new();
        let mut body_links: Vec<Vec<String>> = Vec::new();
        let mut body_joint: Vec<usize> = Vec::new();
        // (link, body holding the link's parent, placement of the link (or joint) frame in that
        // body, the actuated joint creating a new body).
        let mut stack: Vec<(usize, Option<usize>, Se3, Option<usize>)> =
            vec![(root, None, Se3::identity(), None)];
        while let Some((link, parent_body, placement, joint)) = stack.pop() {
            if visited.get(link).copied().unwrap_or(true) {
                continue;
            }
            if let Some(v) = visited.get_mut(link) {
                *v = true;
            }
            let (body, in_body) = match (joint, joint.and_then(|j| kinds.get(j).copied().flatten()))
            {
                (Some(j), Some(kind)) => {
                    let b = parents.len();
                    parents.push(parent_body);
                    placements.push(placement);
                    body_kinds.push(kind);
                    body_inertias.push(Inertia::zero());
                    body_links.push(Vec::new());
                    body_joint.push(j);
                    (Some(b), Se3::identity())
                }
                _ => (parent_body, placement),
            };
            if let Some(b) = body {
                if let (Some(acc), Some(li)) = (body_inertias.get_mut(b), inertias.get(link)) {
                    *acc = acc.combined(&li.transformed(&in_body));
                }
                if let Some(names) = body_links.get_mut(b) {
                    names.push(link_name(link));
                }
            }
            for &j in children
                .get(link)
                .map_or(&[][..], Vec::as_slice)
                .iter()
                .rev()
            {
                let (Some(origin), Some(&child), Some(role)) =
                    (origins.get(j), child_link.get(j), roles.get(j))
                else {
                    continue;
                };
                let at = in_body.compose(origin);
                match (role, kinds.get(j).copied().flatten()) {
                    (Role::Actuated, Some(_)) => stack.push((child, body, at, Some(j))),
                    (Role::Locked(v), Some(kind)) => {
                        stack.push((child, body, at.compose(&kind.transform(*v)), None));
                    }
                    _ => stack.push((child, body, at, None)),
                }
            }
        }
        if let Some(unreached) = visited.iter().position(|v| !v) {
            return Err(RobotError::Cycle {
                link: link_name(unreached),
            });
        }
        let n = parents.len();
        if n == 0 {
            return Err(RobotError::NoActuatedJoint);
        }
        let mut subtree_size = vec![1usize; n];
        let mut subtree_mass: Vec<f64> = body_inertias.iter().map(|i| i.mass).collect();
        for i in (0..n).rev() {
            if let Some(Some(p)) = parents.get(i).copied() {
                let (s, m) = (
                    subtree_size.get(i).copied().unwrap_or(0),
                    subtree_mass.get(i).copied().unwrap_or(0.0),
                );
                if let Some(ps) = subtree_size.get_mut(p) {
                    *ps += s;
                }
                if let Some(pm) = subtree_mass.get_mut(p) {
                    *pm += m;
                }
            }
        }
        let joint_of = |b: usize| body_joint.get(b).and_then(|&j| robot.joints.get(j));
        if let Some(b) = subtree_mass.iter().position(|m| *m <= 0.0) {
            return Err(RobotError::MasslessSubtree {
                joint: joint_of(b).map_or_else(String::new, |j| j.name.clone()),
            });
        }
        let joints: Vec<&urdf_rs::Joint> = body_joint
            .iter()
            .filter_map(|&j| robot.joints.get(j))
            .collect();
        let positive = |x: f64| (x > 0.0).then_some(x);
        Ok(Model {
            name: robot.name.clone(),
            root_link: link_name(root),
            joint_names: joints.iter().map(|j| j.name.clone()).collect(),
            body_links,
            parents,
            subtree_size,
            placements,
            kinds: body_kinds,
            inertias: body_inertias,
            lower: joints
                .iter()
                .map(|j| {
                    if j.joint_type == JointType::Continuous {
                        f64::NEG_INFINITY
                    } else {
                        j.limit.lower
                    }
                })
                .collect(),
            upper: joints
                .iter()
                .map(|j| {
                    if j.joint_type == JointType::Continuous {
                        f64::INFINITY
                    } else {
                        j.limit.upper
                    }
                })
                .collect(),
            velocity_limits: joints.iter().map(|j| positive(j.limit.velocity)).collect(),
            effort_limits: joints.iter().map(|j| positive(j.limit.effort)).collect(),
            damping: joints
                .iter()
                .map(|j| j.dynamics.as_ref().map_or(0.0, |d| d.damping))
                .collect(),
            coulomb: joints
                .iter()
                .map(|j| j.dynamics.as_ref().map_or(0.0, |d| d.friction))
                .collect(),
            friction_sharpness: options.friction_sharpness,
            gravity: options.gravity,
        })
    }
}
