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
    /// The URDF text is longer than the limit (checked before parsing).
    #[error("URDF is {bytes} bytes, more than the limit of {limit} (ModelOptions::max_urdf_bytes)")]
    TooLarge {
        /// Length of the text (bytes).
        bytes: usize,
        /// The limit (bytes).
        limit: usize,
    },
    /// Elements are nested deeper than the limit (checked before parsing; urdf-rs recurses
    /// once per level and would overflow the stack).
    #[error(
        "URDF element <{element}> is nested {depth} levels deep, more than the limit of {limit} \
         (ModelOptions::max_urdf_depth)"
    )]
    TooDeep {
        /// The element that went past the limit.
        element: String,
        /// Its depth (the `<robot>` root is depth 1).
        depth: usize,
        /// The limit.
        limit: usize,
    },
    /// The text has more than one root element (a URDF has exactly one `<robot>`).
    #[error(
        "URDF has a second root element <{element}> after <{first}> (exactly one <robot> allowed)"
    )]
    MultipleRootElements {
        /// The first root element's name.
        first: String,
        /// The second root element's name.
        element: String,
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
    /// A link's mass is negative.
    #[error("link \"{link}\" has invalid mass {mass} (must be >= 0)")]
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
    /// A [`ModelOptions`](super::ModelOptions) value out of its range.
    #[error("{option} = {value} is invalid (must be {requirement})")]
    InvalidOption {
        /// The option's field name, e.g. `friction_sharpness`.
        option: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must be.
        requirement: &'static str,
    },
    /// A number in the URDF (origin, axis, limit, dynamics, inertial) is NaN or infinite.
    #[error("non-finite value in {element}")]
    NonFinite {
        /// Which element, e.g. `joint "j1" origin`.
        element: String,
    },
    /// A number is finite but beyond what the dynamics can use without overflow (a length
    /// beyond [`MAX_LENGTH`](super::MAX_LENGTH), a mass beyond [`MAX_MASS`](super::MAX_MASS),
    /// an inertia entry beyond [`MAX_INERTIA`](super::MAX_INERTIA)).
    #[error("{element} = {value:e} is out of range (|value| <= {limit:e} {unit})")]
    OutOfRange {
        /// Which element, e.g. `joint "j1" origin xyz`.
        element: String,
        /// The offending value.
        value: f64,
        /// The largest magnitude accepted.
        limit: f64,
        /// The unit of `value` and `limit`.
        unit: &'static str,
    },
    /// A revolute or prismatic joint has no `<limit>`, or a `<limit>` without `effort` or
    /// `velocity` (both required, as in urdfdom; `lower` and `upper` default to `0`).
    #[error(
        "{kind} joint \"{joint}\" has no {missing} (required for revolute and prismatic joints)"
    )]
    MissingLimit {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: &'static str,
        /// What is missing: `"<limit>"`, `"<limit effort>"` or `"<limit velocity>"`.
        missing: &'static str,
    },
    /// A joint's `<limit lower>` is above its `upper`.
    #[error("joint \"{joint}\" has <limit lower=\"{lower}\"> above upper=\"{upper}\"")]
    LimitsReversed {
        /// The joint.
        joint: String,
        /// `lower` as given.
        lower: f64,
        /// `upper` as given.
        upper: f64,
    },
    /// A joint's `<limit effort|velocity>` or `<dynamics damping|friction>` is negative.
    #[error("joint \"{joint}\" has negative {attribute} = {value} (must be >= 0)")]
    NegativeJointParameter {
        /// The joint.
        joint: String,
        /// `"<limit effort>"`, `"<limit velocity>"`, `"<dynamics damping>"` or
        /// `"<dynamics friction>"`.
        attribute: &'static str,
        /// The value given.
        value: f64,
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
    /// A joint listed twice among the actuated (or the locked) joints.
    #[error("{role} joint \"{joint}\" is listed twice")]
    RepeatedJoint {
        /// The name given twice.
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
