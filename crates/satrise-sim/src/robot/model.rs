//! The immutable robot [`Model`]: kinematic tree, inertias, limits, friction, gravity.

use nalgebra::Vector3;

use super::spatial::{Inertia, Se3};

/// The kind of a 1-DoF actuated joint, with its unit axis in the joint frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Rotation about `axis` by `q` (rad). URDF `revolute` and `continuous` (whose `q` is
    /// the angle itself, not Pinocchio's `(cos, sin)` pair).
    Revolute {
        /// Unit axis in the joint frame.
        axis: Vector3<f64>,
    },
    /// Translation along `axis` by `q` (m). URDF `prismatic`.
    Prismatic {
        /// Unit axis in the joint frame.
        axis: Vector3<f64>,
    },
}

impl JointKind {
    /// The unit axis in the joint frame.
    pub fn axis(&self) -> &Vector3<f64> {
        match self {
            JointKind::Revolute { axis } | JointKind::Prismatic { axis } => axis,
        }
    }

    /// The joint's motion `jMc(q)` (joint frame to child frame).
    #[inline]
    pub fn transform(&self, q: f64) -> Se3 {
        match self {
            JointKind::Revolute { axis } => Se3::rotation_about(axis, q),
            JointKind::Prismatic { axis } => Se3::translation_along(axis, q),
        }
    }
}

/// An immutable rigid-body model with a fixed base and `n` actuated 1-DoF joints.
///
/// Body `i` is the rigid group of links moved by actuated joint `i` (fixed and locked joints
/// merged in). Bodies are in depth-first order from the root link, so a parent always comes
/// before its children and body `i`'s subtree is `i .. i + subtree_size(i)`. Generalized
/// coordinate `q[i]` is joint `i`'s angle (rad) or displacement (m); the joint frame is the
/// URDF child-link frame of that joint.
///
/// Build one with [`Model::from_urdf_str`], [`Model::from_urdf_file`] or
/// [`Model::from_urdf_robot`].
#[derive(Clone, Debug)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) root_link: String,
    pub(crate) joint_names: Vec<String>,
    pub(crate) body_links: Vec<Vec<String>>,
    pub(crate) parents: Vec<Option<usize>>,
    pub(crate) subtree_size: Vec<usize>,
    pub(crate) placements: Vec<Se3>,
    pub(crate) kinds: Vec<JointKind>,
    pub(crate) inertias: Vec<Inertia>,
    pub(crate) lower: Vec<f64>,
    pub(crate) upper: Vec<f64>,
    pub(crate) velocity_limits: Vec<Option<f64>>,
    pub(crate) effort_limits: Vec<Option<f64>>,
    pub(crate) damping: Vec<f64>,
    pub(crate) coulomb: Vec<f64>,
    pub(crate) friction_sharpness: f64,
    pub(crate) gravity: Vector3<f64>,
    pub(crate) auto_locked: Vec<String>,
    pub(crate) warnings: Vec<String>,
    /// Every URDF link: name, body holding it (`None`: the fixed base), placement in it.
    pub(crate) link_frames: Vec<(String, Option<usize>, Se3)>,
}

impl Model {
    /// Number of actuated joints (= `nq` = `nv`).
    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }

    /// The URDF `<robot name>`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The root link (the fixed base).
    pub fn root_link(&self) -> &str {
        &self.root_link
    }

    /// Actuated joint names, in coordinate order.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Index of the actuated joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joint_names.iter().position(|n| n == name)
    }

    /// The URDF links rigidly merged into body `i` (the joint's child link first).
    pub fn body_links(&self, i: usize) -> Option<&[String]> {
        self.body_links.get(i).map(Vec::as_slice)
    }

    /// Parent body of each body (`None`: the fixed base).
    pub fn parents(&self) -> &[Option<usize>] {
        &self.parents
    }

    /// Number of bodies in each body's subtree, itself included.
    pub fn subtree_sizes(&self) -> &[usize] {
        &self.subtree_size
    }

    /// Placement of each joint frame in its parent body frame at `q = 0` (URDF joint origins
    /// composed with merged fixed and locked joints).
    pub fn joint_placements(&self) -> &[Se3] {
        &self.placements
    }

    /// Kind and axis of each joint.
    pub fn joint_kinds(&self) -> &[JointKind] {
        &self.kinds
    }

    /// Inertia of each body in its joint frame (merged links combined by the parallel-axis
    /// theorem).
    pub fn inertias(&self) -> &[Inertia] {
        &self.inertias
    }

    /// Lower position limits (rad or m; `-inf` for continuous joints).
    pub fn lower_limits(&self) -> &[f64] {
        &self.lower
    }

    /// Upper position limits (rad or m; `+inf` for continuous joints).
    pub fn upper_limits(&self) -> &[f64] {
        &self.upper
    }

    /// Velocity limits (rad/s or m/s); `None` where the URDF gives none or `0`.
    pub fn velocity_limits(&self) -> &[Option<f64>] {
        &self.velocity_limits
    }

    /// Effort limits (N m or N), the default torque limits `g1` for a gain designer; `None`
    /// where the URDF gives no `<limit effort>` or `0`.
    pub fn effort_limits(&self) -> &[Option<f64>] {
        &self.effort_limits
    }

    /// Viscous damping `fd` from `<dynamics damping>` (N m s/rad or N s/m).
    pub fn damping(&self) -> &[f64] {
        &self.damping
    }

    /// Coulomb friction `fs` from `<dynamics friction>` (N m or N).
    pub fn coulomb_friction(&self) -> &[f64] {
        &self.coulomb
    }

    /// The sharpness `k` (s/rad or s/m) of the smooth friction `fd q' + fs tanh(k q')`.
    pub fn friction_sharpness(&self) -> f64 {
        self.friction_sharpness
    }

    /// Gravity acceleration in the world (root link) frame (m/s^2).
    pub fn gravity(&self) -> &Vector3<f64> {
        &self.gravity
    }

    /// Movable joints the loader locked at `0` because nothing they move has mass or
    /// rotational inertia (their column of `M(q)` would be zero, so `M` singular); only when
    /// [`ModelOptions::actuated`](super::ModelOptions) is `None` (naming such a joint as
    /// actuated is an error). Pinocchio keeps them, with a singular `M`; lock them there too
    /// (`buildReducedModel`) to compare. Also listed in [`Model::warnings`].
    pub fn auto_locked_joints(&self) -> &[String] {
        &self.auto_locked
    }

    /// What the loader changed or accepted that deserves a look, one sentence each: joints
    /// locked because they move no mass, and (with
    /// [`ModelOptions::accept_indefinite_inertia`](super::ModelOptions)) indefinite inertias.
    /// Empty for a clean URDF.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
}
