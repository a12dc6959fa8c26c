//! The [`Data`] workspace: every buffer the algorithms write, preallocated from a [`Model`].

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3, Vector6};

use super::model::{JointKind, Model};
use super::spatial::{Force, Motion, Se3, SpatialInertia, skew};

/// A revolute joint's `(axis, [axis]x, [axis]x^2)`.
pub(crate) type Rodrigues = (Vector3<f64>, Matrix3<f64>, Matrix3<f64>);

/// Workspace for the algorithms of one [`Model`] (Pinocchio's `Data`). Build it once with
/// [`Data::new`]; algorithms then allocate nothing, except that the dense `n x n` matrices
/// (`M`, `C`, `Mdot` and the Cholesky factor of `M`) are allocated by the first algorithm
/// that writes each: a workspace costs O(n) memory until then (a 20,000-link chain would
/// otherwise take 12.8 GB at load). All spatial quantities are expressed in the world (root
/// link) frame, at its origin.
#[derive(Clone, Debug)]
pub struct Data {
    pub(crate) nv: usize,
    /// `oMi`: world placement of each body (joint) frame.
    pub(crate) placements: Vec<Se3>,
    /// Joint motion subspace `S_i` (world frame).
    pub(crate) s: Vec<Motion>,
    /// `v_i x S_i` = d/dt `S_i` (world frame).
    pub(crate) sdot: Vec<Motion>,
    /// Body twists (world frame).
    pub(crate) v: Vec<Motion>,
    /// Body spatial accelerations (world frame).
    pub(crate) a: Vec<Motion>,
    /// Body forces, accumulated over subtrees in backward passes.
    pub(crate) f: Vec<Force>,
    /// Body inertias (world frame).
    pub(crate) body_inertia: Vec<SpatialInertia>,
    /// Composite (subtree) inertias (world frame).
    pub(crate) composite: Vec<SpatialInertia>,
    /// Composite Coriolis splitting matrices `B` (world frame).
    pub(crate) composite_b: Vec<Matrix6<f64>>,
    /// Articulated-body inertias `I^A_i` (world frame).
    pub(crate) articulated: Vec<Matrix6<f64>>,
    /// Articulated bias forces `p^A_i` (world frame).
    pub(crate) bias: Vec<Vector6<f64>>,
    /// ABA's `U_i = I^A_i S_i`.
    pub(crate) aba_u: Vec<Vector6<f64>>,
    /// ABA's `D_i = S_i^T U_i`.
    pub(crate) aba_d: Vec<f64>,
    /// ABA's `u_i = tau_i - S_i^T p^A_i`.
    pub(crate) aba_bias_u: Vec<f64>,
    /// ABA's body accelerations (world frame, with the base at `(-g, 0)`).
    pub(crate) aba_a: Vec<Vector6<f64>>,
    /// `(axis, [axis]x, [axis]x^2)` of each revolute joint of the model this workspace was
    /// built for (`None` for a prismatic one), the constants of its Rodrigues rotation
    /// ([`Se3::rotation_from_skew`]); used only while the model's axis is the same.
    pub(crate) rodrigues: Vec<Option<Rodrigues>>,
    pub(crate) mass: DMatrix<f64>,
    pub(crate) coriolis: DMatrix<f64>,
    pub(crate) mass_dot: DMatrix<f64>,
    pub(crate) cholesky: DMatrix<f64>,
    pub(crate) tau: DVector<f64>,
    pub(crate) coriolis_product: DVector<f64>,
    pub(crate) gravity: DVector<f64>,
    pub(crate) qddot: DVector<f64>,
    pub(crate) friction: DVector<f64>,
}

impl Data {
    /// A workspace sized for `model` (allocates O(n); the dense matrices come on first use).
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        Self {
            nv: n,
            placements: vec![Se3::identity(); n],
            s: vec![Motion::zero(); n],
            sdot: vec![Motion::zero(); n],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            body_inertia: vec![SpatialInertia::default(); n],
            composite: vec![SpatialInertia::default(); n],
            composite_b: vec![Matrix6::zeros(); n],
            articulated: vec![Matrix6::zeros(); n],
            bias: vec![Vector6::zeros(); n],
            aba_u: vec![Vector6::zeros(); n],
            aba_d: vec![0.0; n],
            aba_bias_u: vec![0.0; n],
            aba_a: vec![Vector6::zeros(); n],
            rodrigues: model
                .kinds
                .iter()
                .map(|kind| match kind {
                    JointKind::Revolute { axis } => {
                        let k = skew(axis);
                        Some((*axis, k, k * k))
                    }
                    JointKind::Prismatic { .. } => None,
                })
                .collect(),
            mass: DMatrix::zeros(0, 0),
            coriolis: DMatrix::zeros(0, 0),
            mass_dot: DMatrix::zeros(0, 0),
            cholesky: DMatrix::zeros(0, 0),
            tau: DVector::zeros(n),
            coriolis_product: DVector::zeros(n),
            gravity: DVector::zeros(n),
            qddot: DVector::zeros(n),
            friction: DVector::zeros(n),
        }
    }

    /// Number of generalized velocities this workspace was built for.
    pub fn dof(&self) -> usize {
        self.nv
    }

    /// World placements `oMi` of the body frames (after [`forward_kinematics`](super::forward_kinematics) or any algorithm).
    pub fn placements(&self) -> &[Se3] {
        &self.placements
    }

    /// Body twists in the world frame (after an algorithm that takes `qdot`).
    pub fn velocities(&self) -> &[Motion] {
        &self.v
    }

    /// `M(q)` (after [`crba`](super::crba), [`dynamics_terms`](super::dynamics_terms),
    /// [`coriolis_matrix`](super::coriolis_matrix) or
    /// [`forward_dynamics`](super::forward_dynamics)); `0 x 0` before the first of them.
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// `C(q, q')` (after [`coriolis_matrix`](super::coriolis_matrix)); `0 x 0` before.
    pub fn coriolis_matrix(&self) -> &DMatrix<f64> {
        &self.coriolis
    }

    /// `Mdot(q, q')` (after [`mass_matrix_dot`](super::mass_matrix_dot)); `0 x 0` before.
    pub fn mass_matrix_dot(&self) -> &DMatrix<f64> {
        &self.mass_dot
    }

    /// `tau` (after [`rnea`](super::rnea)).
    pub fn tau(&self) -> &DVector<f64> {
        &self.tau
    }

    /// `C(q, q') q'` (after [`coriolis_product`](super::coriolis_product) or
    /// [`dynamics_terms`](super::dynamics_terms)).
    pub fn coriolis_product(&self) -> &DVector<f64> {
        &self.coriolis_product
    }

    /// `G(q)` (after [`gravity`](super::gravity) or [`dynamics_terms`](super::dynamics_terms)).
    pub fn gravity(&self) -> &DVector<f64> {
        &self.gravity
    }

    /// `q''` (after [`forward_dynamics`](super::forward_dynamics) or [`aba`](super::aba)).
    pub fn qddot(&self) -> &DVector<f64> {
        &self.qddot
    }
}

/// Gives `m` the shape `n x n` (zeros) unless it has it: the lazy allocation of the dense
/// matrices of [`Data`]. Entries an algorithm never writes (structural zeros of a tree) stay
/// zero.
#[inline]
pub(crate) fn ensure_square(m: &mut DMatrix<f64>, n: usize) {
    if m.shape() != (n, n) {
        *m = DMatrix::zeros(n, n);
    }
}
