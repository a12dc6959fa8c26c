//! Building a [`Model`] from a URDF (via `urdf-rs` 0.9).
//!
//! Rules (documented here once, enforced by [`Model::from_urdf_str`] and
//! [`Model::from_urdf_robot`]):
//! - Before parsing, the text is pre-scanned in one pass without recursion: longer than
//!   [`ModelOptions::max_urdf_bytes`] or nested deeper than [`ModelOptions::max_urdf_depth`]
//!   is an error (urdf-rs would overflow the stack), so is a second root element; `<texture>`
//!   elements without `filename` are dropped (urdfdom accepts them, urdf-rs does not).
//! - The tree must have exactly one root link (the fixed base); every other link is the child
//!   of exactly one joint; no cycles.
//! - Joint types: `revolute`, `continuous`, `prismatic`, `fixed`. `floating` and `planar`
//!   (and `spherical`) are rejected: the base is fixed. Workaround for a free-flying or
//!   planar-base robot: give the URDF a fixed base (treat its root link as welded to the
//!   world, which is what loading it without a root joint means in Pinocchio too), or lock or
//!   remove the floating/planar joint by editing the file, e.g. make it `fixed`. `<mimic>`
//!   is ignored (the joint stays independent, as in Pinocchio). `<calibration>` and
//!   `<safety_controller>` are ignored.
//! - Limits, as urdfdom: `revolute` and `prismatic` joints need a `<limit>` with `effort` and
//!   `velocity` ([`RobotError::MissingLimit`]); `lower`/`upper` default to `0`. Beyond
//!   urdfdom: `lower > upper` ([`RobotError::LimitsReversed`]) and negative `effort`,
//!   `velocity`, `damping` or `friction` ([`RobotError::NegativeJointParameter`]) are
//!   errors. Continuous joints get `(-inf, inf)`; `velocity`/`effort` equal to `0` become
//!   `None`.
//! - Axes are normalised (any non-zero finite direction, `1e300 0 0` included); a zero axis
//!   is an error.
//! - Ranges: every number must be finite; lengths (origins, centres of mass, locked
//!   prismatic values) at most [`MAX_LENGTH`], masses at most [`MAX_MASS`], inertia entries
//!   at most [`MAX_INERTIA`] in magnitude ([`RobotError::OutOfRange`]), so that the dynamics
//!   cannot overflow.
//! - Fixed and locked joints are merged: the child link's inertia joins the parent body
//!   (parallel-axis theorem) and its transform is composed into the children's placements.
//! - Masses, as Pinocchio: `>= 0`; a missing `<inertial>` is a massless link; a link with
//!   mass `0` and a non-zero tensor is a pure rotor (its rotational inertia counts). The
//!   tensor of a link that moves must be positive semidefinite up to rounding: its smallest
//!   eigenvalue may not be below `-max(1e-12 |lambda|_max, m * (1 um)^2)` (the second term
//!   forgives tensors that are rounding noise of a point mass, as iCub's); else
//!   [`RobotError::InertiaNotPositiveSemidefinite`], unless
//!   [`ModelOptions::accept_indefinite_inertia`] (then a warning). Links welded to the fixed
//!   base are not checked: they never move (TIAGo's antennas). Like Pinocchio, the triangle
//!   inequality is not checked.
//! - A movable joint that moves nothing (its subtree has no mass, and for a revolute joint
//!   no rotational inertia either, as Romeo's finger joints) is locked at `0` with a warning
//!   ([`Model::auto_locked_joints`]) when [`ModelOptions::actuated`] is `None`; naming it
//!   actuated is [`RobotError::MasslessSubtree`].
//! - Inertia tensors are given at the `<inertial><origin>`, in its rotated axes; they are
//!   rotated into the link frame (`R I R^T`).
//! - Geometry (`<visual>`, `<collision>`, mesh `package://` file names) is never resolved.

use std::collections::{HashMap, HashSet};
use std::io::Read as _;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use urdf_rs::JointType;

use super::error::RobotError;
use super::model::{JointKind, Model};
use super::model_options::{JointOrder, ModelOptions};
use super::spatial::{Inertia, Se3};
use super::urdf_prescan::prescan;

/// Largest length accepted in a URDF (m): joint origins, centres of mass, locked prismatic
/// values. Beyond it the world-frame dynamics lose all precision (and `1e200` overflows).
pub const MAX_LENGTH: f64 = 1e4;

/// Largest link mass accepted (kg).
pub const MAX_MASS: f64 = 1e6;

/// Largest magnitude of an inertia tensor entry accepted (kg m^2).
pub const MAX_INERTIA: f64 = 1e9;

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

/// `Err(OutOfRange)` for the first of `values` beyond `limit` in magnitude.
fn in_range(
    values: &[f64],
    limit: f64,
    unit: &'static str,
    element: impl FnOnce() -> String,
) -> Result<(), RobotError> {
    match values.iter().find(|x| x.abs() > limit) {
        Some(&value) => Err(RobotError::OutOfRange {
            element: element(),
            value,
            limit,
            unit,
        }),
        None => Ok(()),
    }
}

fn pose(p: &urdf_rs::Pose, element: impl Fn() -> String) -> Result<Se3, RobotError> {
    if !(finite3(p.xyz.0) && finite3(p.rpy.0)) {
        return Err(RobotError::NonFinite { element: element() });
    }
    in_range(&p.xyz.0, MAX_LENGTH, "m", || format!("{} xyz", element()))?;
    Ok(Se3::from_xyz_rpy(p.xyz.0, p.rpy.0))
}

/// Whether a symmetric 3x3 rotational inertia of a body of mass `mass` is positive
/// semidefinite up to rounding (see the module docs for the tolerance).
fn symmetric_positive_semidefinite(m: &Matrix3<f64>, mass: f64) -> bool {
    let eig = m.symmetric_eigenvalues();
    let tolerance = (1e-12 * eig.amax()).max(mass * 1e-12);
    eig.min() >= -tolerance
}

/// A link's inertia in its frame, and whether its tensor passed the semidefiniteness check
/// (enforced only for links that move).
struct LinkInertia {
    inertia: Inertia,
    tensor: [f64; 6],
    positive_semidefinite: bool,
}

fn link_inertia(link: &urdf_rs::Link) -> Result<LinkInertia, RobotError> {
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
    if mass < 0.0 {
        return Err(RobotError::NonPositiveMass {
            link: link.name.clone(),
            mass,
        });
    }
    in_range(&[mass], MAX_MASS, "kg", || {
        format!("link \"{}\" mass", link.name)
    })?;
    in_range(&tensor, MAX_INERTIA, "kg m^2", || {
        format!("link \"{}\" inertia", link.name)
    })?;
    let local = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    Ok(LinkInertia {
        inertia: Inertia {
            mass,
            com: if mass > 0.0 {
                origin.translation
            } else {
                nalgebra::Vector3::zeros()
            },
            rotational: origin.rotation * local * origin.rotation.transpose(),
        },
        tensor,
        positive_semidefinite: symmetric_positive_semidefinite(&local, mass),
    })
}

/// The urdfdom and range rules for a movable joint's `<limit>` and `<dynamics>`.
fn check_limits(joint: &urdf_rs::Joint) -> Result<(), RobotError> {
    let limit = &joint.limit;
    let name = || joint.name.clone();
    let bounded = matches!(joint.joint_type, JointType::Revolute | JointType::Prismatic);
    if bounded && limit.lower > limit.upper {
        return Err(RobotError::LimitsReversed {
            joint: name(),
            lower: limit.lower,
            upper: limit.upper,
        });
    }
    let (damping, friction) = joint
        .dynamics
        .as_ref()
        .map_or((0.0, 0.0), |d| (d.damping, d.friction));
    for (attribute, value) in [
        ("<limit effort>", limit.effort),
        ("<limit velocity>", limit.velocity),
        ("<dynamics damping>", damping),
        ("<dynamics friction>", friction),
    ] {
        if value < 0.0 {
            return Err(RobotError::NegativeJointParameter {
                joint: name(),
                attribute,
                value,
            });
        }
    }
    Ok(())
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
    // Scale by the largest component first, so that `1e300 0 0` and `1e-300 0 0` normalise.
    let scale = axis.amax();
    if scale == 0.0 {
        return Err(RobotError::ZeroAxis {
            joint: joint.name.clone(),
        });
    }
    let axis = axis / scale;
    let axis = axis / axis.norm();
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
    auto_locked: &[usize],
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
        if let Some(Some(JointKind::Prismatic { .. })) = kinds.get(i) {
            in_range(&[*value], MAX_LENGTH, "m", || {
                format!("locked value of joint \"{name}\"")
            })?;
        }
        match locked.get_mut(i) {
            Some(Some(_)) => {
                return Err(RobotError::RepeatedJoint {
                    joint: name.clone(),
                    role: "locked",
                });
            }
            Some(slot) => *slot = Some(*value),
            None => {}
        }
    }
    for &i in auto_locked {
        if let Some(slot) = locked.get_mut(i) {
            *slot = Some(0.0);
        }
    }
    let mut actuated: Vec<bool> = kinds.iter().map(Option::is_some).collect();
    if let Some(names) = &options.actuated {
        actuated.fill(false);
        let mut seen: HashSet<&str> = HashSet::with_capacity(names.len());
        for name in names {
            if !seen.insert(name.as_str()) {
                return Err(RobotError::RepeatedJoint {
                    joint: name.clone(),
                    role: "actuated",
                });
            }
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

/// Why a build attempt stopped: a real error, or joints that move nothing (which
/// [`Model::from_urdf_robot`] may lock and retry).
enum BuildError {
    Robot(RobotError),
    Massless(Vec<usize>),
}

impl From<RobotError> for BuildError {
    fn from(e: RobotError) -> Self {
        BuildError::Robot(e)
    }
}

impl Model {
    /// Reads a URDF file (at most [`ModelOptions::max_urdf_bytes`]) and builds the model.
    ///
    /// # Errors
    /// [`RobotError::FileNotFound`] (with the path), [`RobotError::Io`] or
    /// [`RobotError::TooLarge`], then everything [`Model::from_urdf_str`] returns.
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        options: &ModelOptions,
    ) -> Result<Self, RobotError> {
        let path = path.as_ref();
        let io = |e: std::io::Error| {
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
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let limit = options.max_urdf_bytes;
        let mut text = String::new();
        file.take(u64::try_from(limit).unwrap_or(u64::MAX).saturating_add(1))
            .read_to_string(&mut text)
            .map_err(io)?;
        if text.len() > limit {
            let bytes = std::fs::metadata(path)
                .ok()
                .and_then(|m| usize::try_from(m.len()).ok())
                .unwrap_or(text.len());
            return Err(RobotError::TooLarge { bytes, limit });
        }
        Self::from_urdf_str(&text, options)
    }

    /// Parses URDF text and builds the model.
    ///
    /// # Errors
    /// [`RobotError::TooLarge`], [`RobotError::TooDeep`], [`RobotError::MultipleRootElements`]
    /// and [`RobotError::MissingLimit`] from the pre-scan (see the module docs),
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
        let robot = parse_urdf(xml, options)?;
        Self::from_urdf_robot(&robot, options)
    }

    /// Builds the model from a parsed `urdf_rs::Robot` (the same value can feed rapier).
    /// urdf-rs gives a missing `<limit>` as zeros, indistinguishable from a written
    /// `<limit lower="0" upper="0" effort="0" velocity="0"/>` (which the double pendulum of
    /// example-robot-data has): parse with [`parse_urdf`] to reject missing limits.
    ///
    /// # Errors
    /// The structural and numerical errors of [`RobotError`] (see the module docs for the
    /// rules), and [`RobotError::NoActuatedJoint`] when no joint is left actuated.
    pub fn from_urdf_robot(
        robot: &urdf_rs::Robot,
        options: &ModelOptions,
    ) -> Result<Self, RobotError> {
        let name = |j: usize| {
            robot
                .joints
                .get(j)
                .map_or_else(String::new, |j| j.name.clone())
        };
        match build(robot, options, &[]) {
            Ok(model) => Ok(model),
            Err(BuildError::Robot(e)) => Err(e),
            Err(BuildError::Massless(joints)) if options.actuated.is_none() => {
                match build(robot, options, &joints) {
                    Ok(model) => Ok(model),
                    Err(BuildError::Robot(e)) => Err(e),
                    Err(BuildError::Massless(again)) => Err(RobotError::MasslessSubtree {
                        joint: again.first().map_or_else(String::new, |&j| name(j)),
                    }),
                }
            }
            Err(BuildError::Massless(joints)) => Err(RobotError::MasslessSubtree {
                joint: joints.first().map_or_else(String::new, |&j| name(j)),
            }),
        }
    }
}

/// Pre-scans URDF text (size, depth, one root, `<limit>`s; see the module docs) and parses it
/// with urdf-rs, so that hostile text gives an error instead of a stack overflow. The result
/// can feed [`Model::from_urdf_robot`] and rapier.
///
/// # Errors
/// [`RobotError::TooLarge`], [`RobotError::TooDeep`], [`RobotError::MultipleRootElements`],
/// [`RobotError::MissingLimit`], and [`RobotError::Xml`] for text urdf-rs cannot parse.
pub fn parse_urdf(xml: &str, options: &ModelOptions) -> Result<urdf_rs::Robot, RobotError> {
    let scanned = prescan(xml, options.max_urdf_bytes, options.max_urdf_depth)?;
    urdf_rs::read_from_string(&scanned.text).map_err(|e| RobotError::Xml {
        message: e.to_string(),
    })
}

/// One attempt at building the model, with the URDF joints `auto_locked` locked at `0`.
#[allow(clippy::too_many_lines, reason = "one linear pass over the URDF tree")]
fn build(
    robot: &urdf_rs::Robot,
    options: &ModelOptions,
    auto_locked: &[usize],
) -> Result<Model, BuildError> {
    if robot.links.is_empty() {
        return Err(RobotError::NoLinks.into());
    }
    if !finite3(options.gravity.into()) {
        return Err(RobotError::NonFinite {
            element: "gravity option".to_owned(),
        }
        .into());
    }
    // k = 0 is allowed as on the analytic plants: it turns the Coulomb term fs tanh(k q') off.
    if !(options.friction_sharpness.is_finite() && options.friction_sharpness >= 0.0) {
        return Err(RobotError::InvalidOption {
            option: "friction_sharpness",
            value: options.friction_sharpness,
            requirement: "finite and >= 0",
        }
        .into());
    }
    let mut link_index: HashMap<&str, usize> = HashMap::with_capacity(robot.links.len());
    for (i, link) in robot.links.iter().enumerate() {
        if link_index.insert(link.name.as_str(), i).is_some() {
            return Err(RobotError::DuplicateLink {
                link: link.name.clone(),
            }
            .into());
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
            }
            .into());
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
        let kind = joint_kind(joint)?;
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
            }
            .into());
        }
        if kind.is_some() {
            check_limits(joint)?;
        }
        kinds.push(kind);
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
                }
                .into());
            }
            *slot = Some(j);
        }
        if let Some(c) = children.get_mut(parent) {
            c.push(j);
        }
        child_link.push(child);
    }
    if options.joint_order == JointOrder::Pinocchio {
        // urdfdom keeps joints in a std::map by name and lists each link's children in that
        // order; Pinocchio numbers joints depth-first over those lists.
        let joint_name = |j: &usize| robot.joints.get(*j).map(|x| x.name.as_bytes());
        for c in &mut children {
            c.sort_by(|a, b| joint_name(a).cmp(&joint_name(b)));
        }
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
        }
        .into());
    }
    let roles = roles(robot, &kinds, options, auto_locked)?;

    // Depth-first traversal; bodies are numbered in preorder so subtrees are contiguous.
    let mut visited = vec![false; robot.links.len()];
    let mut parents: Vec<Option<usize>> = Vec::new();
    let mut placements = Vec::new();
    let mut body_kinds = Vec::new();
    let mut body_inertias: Vec<Inertia> = Vec::new();
    let mut body_links: Vec<Vec<String>> = Vec::new();
    let mut body_joint: Vec<usize> = Vec::new();
    let mut warnings: Vec<String> = Vec::new();
    let mut link_frames: Vec<(String, Option<usize>, Se3)> = Vec::new();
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
        let (body, in_body) = match (joint, joint.and_then(|j| kinds.get(j).copied().flatten())) {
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
        link_frames.push((link_name(link), body, in_body));
        if let Some(b) = body {
            if let Some(li) = inertias.get(link) {
                if !li.positive_semidefinite {
                    if options.accept_indefinite_inertia {
                        warnings.push(format!(
                            "link \"{}\" has an inertia tensor [ixx ixy ixz iyy iyz izz] = {:?} \
                             that is not positive semidefinite (accepted as Pinocchio does)",
                            link_name(link),
                            li.tensor
                        ));
                    } else {
                        return Err(RobotError::InertiaNotPositiveSemidefinite {
                            link: link_name(link),
                            inertia: li.tensor,
                        }
                        .into());
                    }
                }
                if let Some(acc) = body_inertias.get_mut(b) {
                    *acc = acc.combined(&li.inertia.transformed(&in_body));
                }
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
        }
        .into());
    }
    let n = parents.len();
    if n == 0 {
        return Err(RobotError::NoActuatedJoint.into());
    }
    let mut subtree_size = vec![1usize; n];
    // Subtree mass, and whether any rotational inertia is in the subtree.
    let mut subtree_mass: Vec<(f64, bool)> = body_inertias
        .iter()
        .map(|i| (i.mass, i.rotational.iter().any(|x| *x != 0.0)))
        .collect();
    for i in (0..n).rev() {
        if let Some(Some(p)) = parents.get(i).copied() {
            let (s, (m, r)) = (
                subtree_size.get(i).copied().unwrap_or(0),
                subtree_mass.get(i).copied().unwrap_or((0.0, false)),
            );
            if let Some(ps) = subtree_size.get_mut(p) {
                *ps += s;
            }
            if let Some(pm) = subtree_mass.get_mut(p) {
                *pm = (pm.0 + m, pm.1 || r);
            }
        }
    }
    let massless: Vec<usize> = subtree_mass
        .iter()
        .zip(&body_kinds)
        .zip(&body_joint)
        .filter(|(((m, rotational), kind), _)| {
            *m <= 0.0 && (!*rotational || matches!(kind, JointKind::Prismatic { .. }))
        })
        .map(|(_, &j)| j)
        .collect();
    if !massless.is_empty() {
        return Err(BuildError::Massless(massless));
    }
    let joints: Vec<&urdf_rs::Joint> = body_joint
        .iter()
        .filter_map(|&j| robot.joints.get(j))
        .collect();
    let auto_locked: Vec<String> = auto_locked
        .iter()
        .filter_map(|&j| robot.joints.get(j))
        .map(|j| j.name.clone())
        .collect();
    for j in &auto_locked {
        warnings.push(format!(
            "joint \"{j}\" is locked at 0: nothing it moves has mass (M(q) would be singular)"
        ));
    }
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
        auto_locked,
        warnings,
        link_frames,
    })
}
