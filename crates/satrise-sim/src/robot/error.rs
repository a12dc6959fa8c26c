//! Typed errors of URDF loading and of the checked algorithm entry points.

use std::path::PathBuf;

/// Everything that can go wrong building a [`Model`](super::Model) or calling a checked
/// algorithm. Each variant names the offending element or value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RobotError {
    /// The URDF file does not exist.
    #[error("URDF file not found: {path}")]
    FileNotFound {
        /// The path that was given.
        path: PathBuf,
    },
    /// The URDF file exists but could not be read.
    #[error("cannot read URDF file {path}: {message}")]
    Io {
        /// The path that was given.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The text is not well-formed XML or not a URDF `<robot>` (urdf-rs's message).
    #[error("malformed URDF: {message}")]
    Xml {
        /// The parser's message.
        message: String,
    },
    /// The URDF has no `<link>`.
    #[error("URDF has no <link>")]
    NoLinks,
    /// Two links have the same name.
    #[error("duplicate link name \"{link}\"")]
    DuplicateLink {
        /// The repeated name.
        link: String,
    },
    /// Two joints have the same name.
    #[error("duplicate joint name \"{joint}\"")]
    DuplicateJoint {
        /// The repeated name.
        joint: String,
    },
    /// A joint references a parent or child link that is not defined.
    #[error("joint \"{joint}\" references missing link \"{link}\"")]
    MissingLink {
        /// The joint.
        joint: String,
        /// The link name it references.
        link: String,
    },
    /// A link is the child of two joints (a closed kinematic loop).
    #[error("link \"{link}\" is the child of two joints, \"{first}\" and \"{second}\"")]
    MultipleParents {
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second joint naming it as child.
        second: String,
    },
    /// The joints form a cycle (no root, or links unreachable from the root).
    #[error("kinematic cycle through link \"{link}\"")]
    Cycle {
        /// A link on the cycle.
        link: String,
    },
    /// More than one link has no parent joint.
    #[error("two root links, \"{first}\" and \"{second}\" (a URDF tree has exactly one)")]
    MultipleRoots {
        /// The first root link.
        first: String,
        /// The second root link.
        second: String,
    },
    /// A link's mass is negative or not finite, or zero with a non-zero inertia tensor.
    #[error("link \"{link}\" has invalid mass {mass} (must be > 0, or 0 with a zero inertia)")]
    NonPositiveMass {
        /// The link.
        link: String,
        /// The mass given.
        mass: f64,
    },
    /// A link with positive mass has an inertia tensor with a negative principal moment (not
    /// positive semidefinite). Zero (point-mass) and singular tensors are accepted.
    #[error(
        "link \"{link}\" inertia [ixx ixy ixz iyy iyz izz] = {inertia:?} is not positive semidefinite"
    )]
    InertiaNotPositiveSemidefinite {
        /// The link.
        link: String,
        /// `[ixx, ixy, ixz, iyy, iyz, izz]` as given.
        inertia: [f64; 6],
    },
    /// An actuated joint carries no mass at all in its subtree, so `M(q)` would be singular.
    #[error("actuated joint \"{joint}\" moves no mass (its whole subtree is massless)")]
    MasslessSubtree {
        /// The joint.
        joint: String,
    },
    /// A number in the URDF (origin, axis, limit, dynamics, inertial) is NaN or infinite.
    #[error("non-finite value in {element}")]
    NonFinite {
        /// Which element, e.g. `joint "j1" origin`.
        element: String,
    },
    /// A movable joint's axis is zero.
    #[error("joint \"{joint}\" has a zero axis")]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// A floating, planar or spherical joint (unsupported: fixed base, 1-DoF joints only).
    #[error(
        "joint \"{joint}\" has unsupported type {kind} (only revolute, continuous, prismatic, fixed)"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: &'static str,
    },
    /// An actuated or locked joint name that the URDF does not define.
    #[error("{role} joint \"{joint}\" does not exist in the URDF")]
    UnknownJoint {
        /// The name given.
        joint: String,
        /// `"actuated"` or `"locked"`.
        role: &'static str,
    },
    /// An actuated or locked joint that is a fixed joint.
    #[error("{role} joint \"{joint}\" is a fixed joint")]
    NotMovable {
        /// The name given.
        joint: String,
        /// `"actuated"` or `"locked"`.
        role: &'static str,
    },
    /// A joint named both actuated and locked.
    #[error("joint \"{joint}\" is both actuated and locked")]
    ActuatedAndLocked {
        /// The joint.
        joint: String,
    },
    /// The model has no actuated joint.
    #[error("the model has no actuated joint")]
    NoActuatedJoint,
    /// An input vector or a workspace has the wrong size.
    #[error("{what} has length {got}, expected {expected}")]
    DimensionMismatch {
        /// Which argument (`"q"`, `"qdot"`, `"qddot"`, `"tau"`, `"data"`).
        what: &'static str,
        /// The model's size.
        expected: usize,
        /// The size given.
        got: usize,
    },
}
