//! Real robots: rigid-body dynamics of fixed-base kinematic trees loaded from URDF.
//!
//! Pinocchio's split: an immutable [`Model`] (tree, inertias, limits, friction, gravity) built
//! from a URDF by [`Model::from_urdf_str`] / [`Model::from_urdf_file`] /
//! [`Model::from_urdf_robot`], and a [`Data`] workspace built once by [`Data::new`]. The
//! algorithms are free functions that write into `Data` and allocate nothing; each has a
//! checked form returning [`RobotError::DimensionMismatch`] and an `_unchecked` twin:
//!
//! | function | result in `Data` |
//! | --- | --- |
//! | [`forward_kinematics`] | [`Data::placements`] |
//! | [`rnea`] | [`Data::tau`] = `M q'' + C q' + G` |
//! | [`crba`] | [`Data::mass_matrix`] |
//! | [`coriolis_product`] | [`Data::coriolis_product`] = `C q'` |
//! | [`gravity`] | [`Data::gravity`] |
//! | [`dynamics_terms`] | `M`, `C q'` and `G` in one pass |
//! | [`coriolis_matrix`] | [`Data::coriolis_matrix`] (Christoffel-consistent) and `M` |
//! | [`mass_matrix_dot`] | [`Data::mass_matrix_dot`] = `C + C^T` |
//! | [`forward_dynamics`] | [`Data::qddot`] (CRBA + Cholesky, O(n d + n^3)) |
//! | [`aba`] | [`Data::qddot`] (articulated-body algorithm, O(n)) |
//! | [`energy`] | returned |
//!
//! [`friction`] is the smooth URDF friction `fd q' + fs tanh(k q')` and [`UrdfPlant`] puts it
//! all behind the simulator's [`Plant`](crate::plant::Plant) trait.
//!
//! Conventions: spatial vectors `(linear, angular)` in the world (root link) frame at its
//! origin; `q` holds angles (rad) for revolute and continuous joints (continuous joints are
//! *not* Pinocchio's `(cos, sin)` pair) and displacements (m) for prismatic ones, in the
//! depth-first order of [`Model::joint_names`]. Out of scope: floating bases, multi-DoF
//! joints, closed loops, mimic coupling, collision geometry.
//!
//! Joint order: by default children follow the file; with
//! [`ModelOptions::joint_order`] = [`JointOrder::Pinocchio`] (scenario key
//! `plant.joint_order = "pinocchio"`) they are sorted by joint name as urdfdom does, so
//! [`Model::joint_names`] equals Pinocchio's `model.names[1:]` and vectors need no
//! permutation (the two orders differ on 35 of the 66 example-robot-data robots). Either
//! way, map a Pinocchio vector `x_pin` with `x[model.joint_index(name_k)] = x_pin[k]`.
//!
//! Loading (see [`Model::from_urdf_str`]): the text is pre-scanned before urdf-rs parses it
//! ([`ModelOptions::max_urdf_bytes`], [`ModelOptions::max_urdf_depth`], one root element);
//! revolute and prismatic joints need `<limit effort velocity>` as in urdfdom; reversed
//! limits, negative effort, velocity, damping or friction, and lengths, masses or inertias
//! beyond [`MAX_LENGTH`], [`MAX_MASS`], [`MAX_INERTIA`] are typed errors naming the joint or
//! link. What Pinocchio loads loads here too (every fixed-base example-robot-data robot,
//! tested): massless rotors, rounding-noise inertia tensors, unchecked inertias of links
//! welded to the base; joints that move no mass are locked with a warning
//! ([`Model::warnings`]); indefinite inertias of moving links need
//! [`ModelOptions::accept_indefinite_inertia`].
//!
//! Floating and planar joints are refused ([`RobotError::UnsupportedJoint`]): the base is
//! fixed. Workarounds: load the URDF as it is when its root link is the floating base (no
//! `floating` joint written): that link is then welded to the world, as in Pinocchio without
//! a root joint; for a `floating` or `planar` joint written in the file, lock it by making it
//! `fixed` (its child is welded to its parent at the joint origin), or split the model there.

mod aba;
mod coriolis_matrix;
mod crba;
mod data;
mod dimension_check;
mod dynamics_terms;
mod energy;
mod error;
mod forward_dynamics;
mod forward_kinematics;
mod friction;
mod gravity;
mod model;
mod model_options;
mod payload;
mod rnea;
pub mod spatial;
pub mod synthetic;
mod urdf_loader;
mod urdf_plant;
mod urdf_prescan;

pub use aba::{aba, aba_unchecked};
pub use coriolis_matrix::{
    coriolis_matrix, coriolis_matrix_unchecked, mass_matrix_dot, mass_matrix_dot_unchecked,
};
pub use crba::{crba, crba_unchecked};
pub use data::Data;
pub use dynamics_terms::{dynamics_terms, dynamics_terms_unchecked};
pub use energy::{energy, energy_unchecked};
pub use error::RobotError;
pub use forward_dynamics::{forward_dynamics, forward_dynamics_unchecked};
pub use forward_kinematics::{forward_kinematics, forward_kinematics_unchecked};
pub use friction::{friction, friction_unchecked};
pub use gravity::{gravity, gravity_unchecked};
pub use model::{JointKind, Model};
pub use model_options::{
    DEFAULT_FRICTION_SHARPNESS, DEFAULT_GRAVITY, DEFAULT_MAX_URDF_BYTES, DEFAULT_MAX_URDF_DEPTH,
    JointOrder, ModelOptions,
};
pub use payload::{Payload, PayloadError};
pub use rnea::{coriolis_product, coriolis_product_unchecked, rnea, rnea_unchecked};
pub use urdf_loader::{MAX_INERTIA, MAX_LENGTH, MAX_MASS, parse_urdf};
pub use urdf_plant::UrdfPlant;
