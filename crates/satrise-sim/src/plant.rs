//! The plant interface: an Euler-Lagrange system `M(q) q'' + Vm(q, q') q' + G(q) + F(q') = tau`
//! (paper eq. 1, the disturbance `d(t)` is added by the simulator, not by the plant).
//!
//! Every method writes into caller-provided buffers and uses a preallocated
//! [`Plant::Workspace`], so a simulation step allocates nothing. All vectors have length
//! [`Plant::dof`] and all matrices are `dof x dof`. Methods do not re-check sizes on the hot
//! path: the simulator checks every buffer once, before a run, and user-facing entry points
//! (Python, CLI) validate lengths and return typed errors before calling into a plant.

use nalgebra::{DMatrix, DVector};

use crate::trajectory::TrajectorySample;

/// A rigid-body plant in generalized coordinates, in SI units (rad, rad/s, N m).
pub trait Plant: Send + Sync {
    /// Scratch space the plant's algorithms write into. Built once by [`Plant::workspace`].
    type Workspace: Send;

    /// Number of generalized coordinates `n`.
    fn dof(&self) -> usize;

    /// A fresh workspace for this plant (allocates; call once per run).
    fn workspace(&self) -> Self::Workspace;

    /// Inertia matrix `M(q)` (n x n, symmetric positive definite) into `out`.
    fn mass_matrix(&self, ws: &mut Self::Workspace, q: &DVector<f64>, out: &mut DMatrix<f64>);

    /// Time derivative `Mdot(q, q') = sum_k dM/dq_k q'_k` into `out`.
    fn mass_matrix_dot(
        &self,
        ws: &mut Self::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    );

    /// Centripetal-Coriolis product `Vm(q, q') q'` into `out`.
    fn coriolis_product(
        &self,
        ws: &mut Self::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DVector<f64>,
    );

    /// Gravity vector `G(q)` into `out`.
    fn gravity(&self, ws: &mut Self::Workspace, q: &DVector<f64>, out: &mut DVector<f64>);

    /// Smooth friction `F(q')` into `out`.
    fn friction(&self, qdot: &DVector<f64>, out: &mut DVector<f64>);

    /// Inverse dynamics `tau = M(q) q'' + Vm(q, q') q' + G(q) + F(q')` into `out`.
    fn inverse_dynamics(
        &self,
        ws: &mut Self::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        out: &mut DVector<f64>,
    );

    /// Forward dynamics: `q''` solving `M(q) q'' = tau - Vm(q, q') q' - G(q) - F(q')`, into
    /// `out`. Returns `false` when `M(q)` could not be factorised (not positive definite or
    /// not finite); `out` is then unspecified.
    fn forward_dynamics(
        &self,
        ws: &mut Self::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool;

    /// `Sd'(t)` and `Sd''(t)` in closed form, where `Sd = M(qd) qd'' + Vm(qd, qd') qd' + G(qd)
    /// + F(qd')` is the inverse dynamics along the desired trajectory (the `Sd` of the
    /// paper's `Nd = Sd' + d'`), from `reference` (`qd` and its first four derivatives), into
    /// `sd_dot` and `sd_ddot` (N m/s, N m/s^2). Returns `false` when the plant has no closed
    /// form; callers then differentiate `Sd` numerically. The default returns `false`.
    fn desired_dynamics_rates(
        &self,
        ws: &mut Self::Workspace,
        reference: &TrajectorySample,
        sd_dot: &mut DVector<f64>,
        sd_ddot: &mut DVector<f64>,
    ) -> bool {
        let _ = (ws, reference, sd_dot, sd_ddot);
        false
    }

    /// Total mechanical energy (kinetic plus potential), for conservation checks.
    fn energy(&self, ws: &mut Self::Workspace, q: &DVector<f64>, qdot: &DVector<f64>) -> f64;
}
