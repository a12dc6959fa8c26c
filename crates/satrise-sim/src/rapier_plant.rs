//! [`RapierPlant`]: a URDF robot simulated by the rapier physics engine (0.36), as an
//! [`ExternalPlant`] driven by joint torques.
//!
//! The URDF is parsed once (urdf-rs 0.9, the version both we and `rapier3d-urdf` use), checked
//! by building our own [`Model`] with the same [`ModelOptions`], and handed to
//! `rapier3d-urdf`, which turns every link into a rigid body and every joint into a
//! *reduced-coordinate multibody joint* ([`UrdfRobot::insert_using_multibody_joints`]).
//!
//! * **Fixed base**: the root link is a fixed rigid body (`make_roots_fixed`), so the multibody
//!   has exactly the robot's joint coordinates, no free root.
//! * **Actuated joints** are those of the [`Model`] ([`Model::joint_names`], same order).
//! * **Locked joints** (listed in [`ModelOptions::locked`], or not in
//!   [`ModelOptions::actuated`]) are rewritten to URDF `fixed` joints *before* loading, with
//!   their motion `jMc(value)` folded into the joint origin: exactly what [`Model`] does, so the
//!   locked child is held rigidly at its value (a rapier fixed multibody joint: no coordinate,
//!   no spring, no drift).
//! * **Dynamics only**: no colliders are created (neither collision nor visual shapes), so links
//!   never collide; self-contacts are disabled on the multibody too.
//! * **Gravity** is the model's ([`Model::gravity`], default `(0, 0, -9.81)`), in the root link
//!   frame, which is rapier's world frame.
//! * **Inertias**: a link's `<inertial><origin rpy>` is folded into its inertia tensor before
//!   loading, since `rapier3d-urdf` 0.36 keeps only the translation of that origin.
//! * **No damping or friction**: rapier gives every angular multibody DoF a default damping of
//!   0.1 N m s/rad; it is zeroed. Bodies never sleep.
//!
//! **Joint torques.** Rapier has no generalised-force input for multibody joints, so each
//! step applies, for joint `i` with world axis `a` (the parent body's rotation times the
//! joint frame's x axis, which `rapier3d-urdf` aligns with the URDF `<axis>`):
//! * revolute / continuous: the torque `tau_i a` on the child body and `-tau_i a` on the parent
//!   body. Projected through the multibody Jacobians this is exactly `tau_i` on coordinate `i`
//!   and nothing on any other coordinate;
//! * prismatic: the force `tau_i a` at the child's centre of mass, `-tau_i a` at the parent's,
//!   and the couple `-(c_child - c_parent) x tau_i a` on the parent, so that the pair has the
//!   same line of action (no spurious moment on the ancestors).
//!
//! User forces are cleared on every body before they are applied, each step. `q`, `q'` are read
//! back from the multibody link's joint coordinate and generalised velocity.
//!
//! **Limitations** (what differs from [`UrdfPlant`](crate::robot::UrdfPlant)):
//! * rapier is `f32` only: inputs are rounded to `f32` and states come back as `f32` values
//!   (about 7 significant digits, so `q` carries errors of order `1e-7` rad per step);
//! * `rapier3d-urdf` ignores URDF `<dynamics>` (damping, friction), effort and velocity limits
//!   and `<mimic>`; it does enforce the `<limit lower upper>` of revolute and prismatic joints
//!   as unilateral constraints (a URDF revolute joint without `<limit>` gets `[0, 0]` and is
//!   therefore held at 0);
//! * the integrator is rapier's: each [`PhysicsPipeline::step`] splits `dt` into
//!   [`IntegrationParameters::num_solver_iterations`] substeps (default 4, see
//!   [`RapierPlant::set_substeps`]); in each it computes the multibody accelerations with a
//!   linearly implicit treatment of damping, gyroscopic and Coriolis terms, updates velocities,
//!   runs the (soft, PGS) constraint solver for joint limits, then integrates positions with
//!   the new velocities: a semi-implicit (symplectic) Euler scheme, first order.

use std::fmt;
use std::path::Path;

use nalgebra::{DVector, Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use rapier3d::dynamics::{
    CCDSolver, ImpulseJointSet, IntegrationParameters, IslandManager, MultibodyJointHandle,
    MultibodyJointSet, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet,
};
use rapier3d::geometry::{BroadPhaseBvh, ColliderSet, NarrowPhase};
use rapier3d::math::{Real, Vector};
use rapier3d::pipeline::PhysicsPipeline;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot, UrdfRobotHandles};

use crate::external::{ExternalPlant, ExternalPlantError};
use crate::robot::{JointKind, Model, ModelOptions, RobotError};

/// Why a [`RapierPlant`] could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RapierPlantError {
    /// The URDF (or the options) did not make a valid [`Model`].
    #[error(transparent)]
    Model(#[from] RobotError),
    /// The URDF is valid for our model but rapier cannot represent it as one fixed-base
    /// multibody with these joints (the message says why).
    #[error("rapier cannot load joint \"{joint}\": {reason}")]
    Unsupported {
        /// The joint concerned.
        joint: String,
        /// Why.
        reason: String,
    },
}

/// Which coordinate of the rapier joint carries `q`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Axis {
    /// Angle about the joint frame's x axis (`coords[3]`).
    Angular,
    /// Displacement along the joint frame's x axis (`coords[0]`).
    Linear,
}

impl Axis {
    /// Index into rapier's 6-vector of joint coordinates.
    fn coord(self) -> usize {
        match self {
            Axis::Angular => 3,
            Axis::Linear => 0,
        }
    }
}

/// One actuated joint: its multibody link and the two bodies it connects.
#[derive(Clone, Copy, Debug)]
struct Slot {
    axis: Axis,
    /// The multibody joint handle (that of the child body).
    handle: MultibodyJointHandle,
    parent: RigidBodyHandle,
    child: RigidBodyHandle,
}

/// A URDF robot simulated by rapier's reduced-coordinate multibody (see the module docs).
pub struct RapierPlant {
    joint_names: Vec<String>,
    slots: Vec<Slot>,
    gravity: Vector,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

impl fmt::Debug for RapierPlant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("RapierPlant")
            .field("joint_names", &self.joint_names)
            .field("gravity", &self.gravity)
            .field("substeps", &self.params.num_solver_iterations)
            .finish_non_exhaustive()
    }
}

#[allow(
    clippy::cast_possible_truncation,
    reason = "rapier is f32 only: the rounding is the documented behaviour"
)]
fn real(x: f64) -> Real {
    x as Real
}

/// `origin * jMc(value)` as a URDF pose (rpy: `Rz(yaw) Ry(pitch) Rx(roll)`).
fn fold_locked(joint: &mut urdf_rs::Joint, kind: &JointKind, value: f64) {
    let [x, y, z] = joint.origin.xyz.0;
    let [roll, pitch, yaw] = joint.origin.rpy.0;
    let origin = Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    );
    let motion = match kind {
        JointKind::Revolute { axis } => Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Unit::new_normalize(*axis), value),
        ),
        JointKind::Prismatic { axis } => Isometry3::from_parts(
            Translation3::from(axis.normalize() * value),
            UnitQuaternion::identity(),
        ),
    };
    let folded = origin * motion;
    let t = folded.translation.vector;
    let (r, p, yw) = folded.rotation.euler_angles();
    joint.origin.xyz = urdf_rs::Vec3([t.x, t.y, t.z]);
    joint.origin.rpy = urdf_rs::Vec3([r, p, yw]);
    joint.joint_type = urdf_rs::JointType::Fixed;
}

/// Expresses a link's inertia tensor in a frame parallel to the link frame (`R I R^T`, `rpy`
/// set to 0): `rapier3d-urdf` 0.36 uses only the translation of `<inertial><origin>` and
/// would silently drop its rotation.
fn unrotate_inertia(inertial: &mut urdf_rs::Inertial) {
    let [roll, pitch, yaw] = inertial.origin.rpy.0;
    if roll == 0.0 && pitch == 0.0 && yaw == 0.0 {
        return;
    }
    let r = UnitQuaternion::from_euler_angles(roll, pitch, yaw).to_rotation_matrix();
    let i = &inertial.inertia;
    let local = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    let world = r.matrix() * local * r.matrix().transpose();
    let m = |row: usize, col: usize| world.get((row, col)).copied().unwrap_or(0.0);
    inertial.inertia = urdf_rs::Inertia {
        ixx: m(0, 0),
        ixy: 0.5 * (m(0, 1) + m(1, 0)),
        ixz: 0.5 * (m(0, 2) + m(2, 0)),
        iyy: m(1, 1),
        iyz: 0.5 * (m(1, 2) + m(2, 1)),
        izz: m(2, 2),
    };
    inertial.origin.rpy = urdf_rs::Vec3([0.0, 0.0, 0.0]);
}

/// The URDF joint's motion as a [`JointKind`] (axis normalised), `None` for fixed joints and
/// kinds our model does not support.
fn urdf_kind(joint: &urdf_rs::Joint) -> Option<JointKind> {
    let axis = Vector3::from(joint.axis.xyz.0);
    match joint.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
            Some(JointKind::Revolute { axis })
        }
        urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic { axis }),
        _ => None,
    }
}

/// `robot` with the inertial rotations folded in and every movable joint not in `actuated`
/// rewritten as a fixed joint at its locked value (the [`ModelOptions`] rules).
fn reduced_robot(
    robot: &urdf_rs::Robot,
    actuated: &[String],
    options: &ModelOptions,
) -> Result<urdf_rs::Robot, RapierPlantError> {
    let mut reduced = robot.clone();
    for link in &mut reduced.links {
        unrotate_inertia(&mut link.inertial);
    }
    for joint in &mut reduced.joints {
        if actuated.contains(&joint.name) {
            continue;
        }
        if let Some(kind) = urdf_kind(joint) {
            let value = options
                .locked
                .iter()
                .find(|(n, _)| *n == joint.name)
                .map_or(0.0, |(_, v)| *v);
            fold_locked(joint, &kind, value);
        } else if joint.joint_type != urdf_rs::JointType::Fixed {
            return Err(RapierPlantError::Unsupported {
                joint: joint.name.clone(),
                reason: format!("joint type {:?}", joint.joint_type),
            });
        }
    }
    Ok(reduced)
}

/// The rapier joint and bodies of each actuated joint of `model`, in its order.
fn map_slots(
    model: &Model,
    reduced: &urdf_rs::Robot,
    urdf_indices: &[usize],
    handles: &UrdfRobotHandles<Option<MultibodyJointHandle>>,
) -> Result<Vec<Slot>, RapierPlantError> {
    let names = model.joint_names();
    let mut slots = Vec::with_capacity(names.len());
    for (name, kind) in names.iter().zip(model.joint_kinds()) {
        let unsupported = |reason: &str| RapierPlantError::Unsupported {
            joint: name.clone(),
            reason: reason.to_owned(),
        };
        let urdf_index = reduced
            .joints
            .iter()
            .position(|j| j.name == *name)
            .ok_or_else(|| unsupported("not in the URDF"))?;
        let joint = urdf_indices
            .iter()
            .position(|&k| k == urdf_index)
            .and_then(|p| handles.joints.get(p))
            .ok_or_else(|| unsupported("not created by rapier3d-urdf"))?;
        let handle = joint
            .joint
            .ok_or_else(|| unsupported("rapier refused the multibody joint"))?;
        slots.push(Slot {
            axis: match kind {
                JointKind::Revolute { .. } => Axis::Angular,
                JointKind::Prismatic { .. } => Axis::Linear,
            },
            handle,
            parent: joint.link1,
            child: joint.link2,
        });
    }
    Ok(slots)
}

impl RapierPlant {
    /// Loads a URDF file (see [`RapierPlant::from_urdf_robot`]).
    ///
    /// # Errors
    /// [`RapierPlantError::Model`] with [`RobotError::FileNotFound`], [`RobotError::Io`] or
    /// [`RobotError::Xml`], then everything [`RapierPlant::from_urdf_robot`] returns.
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        options: &ModelOptions,
    ) -> Result<Self, RapierPlantError> {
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

    /// Parses URDF text (see [`RapierPlant::from_urdf_robot`]).
    ///
    /// # Errors
    /// [`RapierPlantError::Model`] with the pre-scan's errors and [`RobotError::Xml`] (see
    /// [`crate::robot::parse_urdf`]), then everything [`RapierPlant::from_urdf_robot`]
    /// returns.
    pub fn from_urdf_str(xml: &str, options: &ModelOptions) -> Result<Self, RapierPlantError> {
        let robot = crate::robot::parse_urdf(xml, options)?;
        Self::from_urdf_robot(&robot, options)
    }

    /// Builds the rapier multibody of `robot` with the actuated and locked joints of
    /// `Model::from_urdf_robot(robot, options)`, at `q = 0`, `q' = 0`.
    ///
    /// # Errors
    /// [`RapierPlantError::Model`] with whatever [`Model::from_urdf_robot`] rejects (it is run
    /// first, so rapier only sees valid trees), and [`RapierPlantError::Unsupported`] when
    /// rapier does not produce one fixed-base multibody whose coordinates are exactly the
    /// actuated joints.
    pub fn from_urdf_robot(
        robot: &urdf_rs::Robot,
        options: &ModelOptions,
    ) -> Result<Self, RapierPlantError> {
        let model = Model::from_urdf_robot(robot, options)?;
        Self::build(robot, &model, options)
    }

    fn build(
        robot: &urdf_rs::Robot,
        model: &Model,
        options: &ModelOptions,
    ) -> Result<Self, RapierPlantError> {
        let names = model.joint_names();
        let reduced = reduced_robot(robot, names, options)?;

        let loader = UrdfLoaderOptions {
            create_colliders_from_collision_shapes: false,
            create_colliders_from_visual_shapes: false,
            apply_imported_mass_props: true,
            enable_joint_collisions: false,
            make_roots_fixed: true,
            rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
            // Keep every URDF link and joint, so that joint `k` of rapier is URDF joint `k` and
            // the root stays the URDF root (squeezing an empty root would drop its joint origin).
            squeeze_empty_fixed_links: false,
            ..UrdfLoaderOptions::default()
        };
        let urdf_robot = UrdfRobot::from_robot(&reduced, loader, Path::new("."));
        let urdf_indices: Vec<usize> = urdf_robot
            .joints
            .iter()
            .map(|j| j.urdf_joint_index)
            .collect();

        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let handles = urdf_robot.insert_using_multibody_joints(
            &mut bodies,
            &mut colliders,
            &mut multibody_joints,
            UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
        );

        let slots = map_slots(model, &reduced, &urdf_indices, &handles)?;

        let first = slots.first().ok_or(RobotError::NoActuatedJoint)?;
        let (multibody, _) = multibody_joints.get_mut(first.handle).ok_or_else(|| {
            RapierPlantError::Unsupported {
                joint: names.first().cloned().unwrap_or_default(),
                reason: "no multibody".to_owned(),
            }
        })?;
        // Collapse the (fixed) root's free joint now, so that the coordinates are final.
        multibody.forward_kinematics(&bodies, true);
        multibody.damping_mut().fill(0.0);
        multibody.update_rigid_bodies(&mut bodies, true);
        let ndofs = multibody.ndofs();
        if ndofs != names.len() {
            return Err(RapierPlantError::Unsupported {
                joint: names.first().cloned().unwrap_or_default(),
                reason: format!(
                    "the rapier multibody has {ndofs} coordinates, expected {}",
                    names.len()
                ),
            });
        }
        for (slot, name) in slots.iter().zip(names) {
            let same = multibody_joints
                .rigid_body_link(slot.child)
                .zip(multibody_joints.rigid_body_link(first.child))
                .is_some_and(|(a, b)| a.multibody == b.multibody);
            if !same {
                return Err(RapierPlantError::Unsupported {
                    joint: name.clone(),
                    reason: "not in the same multibody as the first joint".to_owned(),
                });
            }
        }

        let g = model.gravity();
        let mut plant = Self {
            joint_names: names.to_vec(),
            slots,
            gravity: Vector::new(real(g.x), real(g.y), real(g.z)),
            params: IntegrationParameters::default(),
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints,
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        };
        let zero = DVector::zeros(plant.dof());
        plant
            .reset(&zero, &zero)
            .map_err(|e| RapierPlantError::Unsupported {
                joint: String::new(),
                reason: e.to_string(),
            })?;
        Ok(plant)
    }

    /// The actuated joint names, in [`Model::joint_names`] order (the order of `q`).
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Gravity (m/s^2) in the root link (world) frame, as `f32`.
    pub fn gravity(&self) -> [f32; 3] {
        [self.gravity.x, self.gravity.y, self.gravity.z]
    }

    /// rapier substeps per [`ExternalPlant::step`]
    /// ([`IntegrationParameters::num_solver_iterations`], default 4).
    pub fn substeps(&self) -> usize {
        self.params.num_solver_iterations
    }

    /// Sets the rapier substeps per [`ExternalPlant::step`] (at least 1).
    ///
    /// # Errors
    /// [`ExternalPlantError::Invalid`] for `0`.
    pub fn set_substeps(&mut self, substeps: usize) -> Result<(), ExternalPlantError> {
        if substeps == 0 {
            return Err(ExternalPlantError::Invalid(
                "rapier substeps must be at least 1".to_owned(),
            ));
        }
        self.params.num_solver_iterations = substeps;
        Ok(())
    }

    fn check(what: &'static str, v: &DVector<f64>, n: usize) -> Result<(), ExternalPlantError> {
        if v.len() != n {
            return Err(ExternalPlantError::DimensionMismatch {
                what,
                expected: n,
                got: v.len(),
            });
        }
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(ExternalPlantError::Invalid(format!("{what}[{i}] = {x}")));
        }
        Ok(())
    }

    /// `(q, q')` of slot `i` as read from rapier, `None` if the multibody went missing.
    fn read(&self, slot: &Slot) -> Option<(f64, f64)> {
        let (multibody, link_id) = self.multibody_joints.get(slot.handle)?;
        let link = multibody.link(link_id)?;
        let q = *link.joint().coords().get(slot.axis.coord())?;
        let v = *multibody.joint_velocity(link).iter().next()?;
        Some((f64::from(q), f64::from(v)))
    }

    /// The world-frame joint axis of slot `i`: the parent body's rotation times the joint
    /// frame's x axis.
    fn world_axis(&self, slot: &Slot) -> Option<Vector> {
        let (multibody, link_id) = self.multibody_joints.get(slot.handle)?;
        let frame1 = multibody.link(link_id)?.joint().data.local_frame1;
        let parent = self.bodies.get(slot.parent)?.position();
        Some(parent.rotation * (frame1.rotation * Vector::X))
    }

    /// World centre of mass of a body, from its current pose.
    fn com(&self, body: RigidBodyHandle) -> Option<Vector> {
        let rb = self.bodies.get(body)?;
        Some(rb.position().transform_point(rb.local_center_of_mass()))
    }

    fn finite_state(&self) -> bool {
        self.slots.iter().all(|slot| {
            self.read(slot)
                .is_some_and(|(q, v)| q.is_finite() && v.is_finite())
        })
    }
}

impl ExternalPlant for RapierPlant {
    fn dof(&self) -> usize {
        self.slots.len()
    }

    fn reset(&mut self, q0: &DVector<f64>, qdot0: &DVector<f64>) -> Result<(), ExternalPlantError> {
        let n = self.dof();
        Self::check("q0", q0, n)?;
        Self::check("qdot0", qdot0, n)?;
        for (slot, (&q, &v)) in self.slots.iter().zip(q0.iter().zip(qdot0.iter())) {
            let (multibody, link_id) = self
                .multibody_joints
                .get_mut(slot.handle)
                .ok_or(ExternalPlantError::Diverged)?;
            let link = multibody
                .link_mut(link_id)
                .ok_or(ExternalPlantError::Diverged)?;
            let current = *link
                .joint
                .coords()
                .get(slot.axis.coord())
                .ok_or(ExternalPlantError::Diverged)?;
            link.joint.apply_displacement(&[real(q) - current]);
            let dof = link.assembly_id();
            let mut velocity = multibody.generalized_velocity_mut();
            let entry = velocity.get_mut(dof).ok_or(ExternalPlantError::Diverged)?;
            *entry = real(v);
        }
        if let Some(first) = self.slots.first()
            && let Some((multibody, _)) = self.multibody_joints.get_mut(first.handle)
        {
            multibody.forward_kinematics(&self.bodies, false);
            multibody.update_rigid_bodies(&mut self.bodies, true);
        }
        for (_, rb) in self.bodies.iter_mut() {
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.wake_up(true);
        }
        if self.finite_state() {
            Ok(())
        } else {
            Err(ExternalPlantError::Diverged)
        }
    }

    fn step(&mut self, tau: &DVector<f64>, dt: f64) -> Result<(), ExternalPlantError> {
        Self::check("tau", tau, self.dof())?;
        let h = real(dt);
        if !(dt.is_finite() && dt > 0.0 && h > 0.0 && h.is_finite()) {
            return Err(ExternalPlantError::Invalid(format!(
                "dt = {dt} must be finite and > 0"
            )));
        }
        for (_, rb) in self.bodies.iter_mut() {
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        for i in 0..self.slots.len() {
            let (Some(slot), Some(&t)) = (self.slots.get(i).copied(), tau.get(i)) else {
                continue;
            };
            let axis = self.world_axis(&slot).ok_or(ExternalPlantError::Diverged)?;
            let t = real(t);
            match slot.axis {
                Axis::Angular => {
                    if let Some(rb) = self.bodies.get_mut(slot.child) {
                        rb.add_torque(axis * t, false);
                    }
                    if let Some(rb) = self.bodies.get_mut(slot.parent) {
                        rb.add_torque(-axis * t, false);
                    }
                }
                Axis::Linear => {
                    let force = axis * t;
                    let lever = self
                        .com(slot.child)
                        .zip(self.com(slot.parent))
                        .map(|(c, p)| c - p)
                        .ok_or(ExternalPlantError::Diverged)?;
                    if let Some(rb) = self.bodies.get_mut(slot.child) {
                        rb.add_force(force, false);
                    }
                    if let Some(rb) = self.bodies.get_mut(slot.parent) {
                        rb.add_force(-force, false);
                        rb.add_torque(-lever.cross(force), false);
                    }
                }
            }
        }
        self.params.dt = h;
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        if self.finite_state() {
            Ok(())
        } else {
            Err(ExternalPlantError::Diverged)
        }
    }

    fn state(&self, q: &mut DVector<f64>, qdot: &mut DVector<f64>) {
        let n = self.dof();
        if q.len() != n {
            *q = DVector::zeros(n);
        }
        if qdot.len() != n {
            *qdot = DVector::zeros(n);
        }
        for ((slot, qi), vi) in self.slots.iter().zip(q.iter_mut()).zip(qdot.iter_mut()) {
            let (a, b) = self.read(slot).unwrap_or((f64::NAN, f64::NAN));
            *qi = a;
            *vi = b;
        }
    }
}
