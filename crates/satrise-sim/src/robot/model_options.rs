//! Options for building a [`Model`](super::Model) from a URDF.

use nalgebra::Vector3;

/// Default gravity (m/s^2), along `-z` of the root link.
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// Default friction sharpness `k` (s/rad): `tanh(k q')` reaches 0.76 of the Coulomb level at
/// `|q'| = 0.01` rad/s and 0.9999 at 0.05 rad/s.
pub const DEFAULT_FRICTION_SHARPNESS: f64 = 100.0;

/// Default [`ModelOptions::max_urdf_bytes`]: 64 MiB (the largest example-robot-data URDF,
/// TIAGo dual, is 0.2 MB; a 20,000-link chain about 10 MB).
pub const DEFAULT_MAX_URDF_BYTES: usize = 64 << 20;

/// Default [`ModelOptions::max_urdf_depth`]: 100 nested elements (example-robot-data needs 7:
/// robot, link, visual, geometry, mesh).
pub const DEFAULT_MAX_URDF_DEPTH: usize = 100;

/// The order of the generalized coordinates (both are depth-first from the root link, so a
/// parent always comes before its children).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JointOrder {
    /// Children in the order their joints appear in the file.
    #[default]
    Urdf,
    /// Pinocchio's (urdfdom's) order: children sorted by joint name (byte order), so that
    /// [`Model::joint_names`](super::Model::joint_names) equals Pinocchio's `model.names[1:]`
    /// and vectors need no permutation.
    Pinocchio,
}

/// How to reduce and configure a URDF model (like Pinocchio's `buildReducedModel`).
///
/// - `actuated: None` keeps every movable joint not listed in `locked` as actuated.
/// - `actuated: Some(names)` keeps exactly those; every other movable joint is locked, at its
///   value in `locked` if listed there, else at `0`.
///
/// Locked joints become fixed with `jMc(value)` folded into their transform (their mass is
/// merged into the parent body).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelOptions {
    /// Actuated joint names (see the type docs), or `None` for all not locked.
    pub actuated: Option<Vec<String>>,
    /// Locked joints and their values (rad or m).
    pub locked: Vec<(String, f64)>,
    /// Gravity in the root link frame (m/s^2).
    pub gravity: Vector3<f64>,
    /// Friction sharpness `k` (s/rad) of `F(q') = fd q' + fs tanh(k q')`.
    pub friction_sharpness: f64,
    /// Order of the generalized coordinates.
    pub joint_order: JointOrder,
    /// Longest URDF text accepted (bytes), checked before parsing.
    pub max_urdf_bytes: usize,
    /// Deepest element nesting accepted, checked before parsing (the `<robot>` root is 1).
    pub max_urdf_depth: usize,
    /// Load links whose rotational inertia is not positive semidefinite (Pinocchio does) and
    /// record a warning ([`Model::warnings`](super::Model::warnings)) instead of failing with
    /// [`RobotError::InertiaNotPositiveSemidefinite`](super::RobotError). `M(q)` may then be
    /// indefinite. Links welded to the fixed base are never checked (they do not move).
    pub accept_indefinite_inertia: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        Self {
            actuated: None,
            locked: Vec::new(),
            gravity: Vector3::from(DEFAULT_GRAVITY),
            friction_sharpness: DEFAULT_FRICTION_SHARPNESS,
            joint_order: JointOrder::Urdf,
            max_urdf_bytes: DEFAULT_MAX_URDF_BYTES,
            max_urdf_depth: DEFAULT_MAX_URDF_DEPTH,
            accept_indefinite_inertia: false,
        }
    }
}

impl ModelOptions {
    /// Options that lock the named joints at the given values, everything else actuated.
    pub fn locking<S: Into<String>>(locked: impl IntoIterator<Item = (S, f64)>) -> Self {
        Self {
            locked: locked.into_iter().map(|(n, v)| (n.into(), v)).collect(),
            ..Self::default()
        }
    }

    /// Options that actuate exactly the named joints, locking all others at `0`.
    pub fn actuating<S: Into<String>>(actuated: impl IntoIterator<Item = S>) -> Self {
        Self {
            actuated: Some(actuated.into_iter().map(Into::into).collect()),
            ..Self::default()
        }
    }
}
