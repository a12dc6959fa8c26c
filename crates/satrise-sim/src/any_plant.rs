//! One plant type for every plant the project ships, so scenarios, the CLI and Python can
//! choose a plant at run time, and a wrapper that scales a model's inertia (model mismatch).

use nalgebra::{DMatrix, DVector};

use crate::plant::Plant;
use crate::plants::{NLinkArm, NLinkWorkspace, Pendulum, TwoLinkArm};
use crate::robot::{Data, UrdfPlant};
use crate::trajectory::TrajectorySample;

/// Any of the shipped plants.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub enum AnyPlant {
    /// The planar two-link direct-drive arm.
    TwoLink(TwoLinkArm),
    /// A 1-DoF pendulum.
    Pendulum(Pendulum),
    /// An n-link planar arm with gravity.
    NLink(NLinkArm),
    /// A robot from URDF.
    Urdf(UrdfPlant),
}

/// The workspace of an [`AnyPlant`].
#[derive(Debug)]
pub enum AnyWorkspace {
    /// Plants that need none.
    None,
    /// The n-link arm's.
    NLink(NLinkWorkspace),
    /// A URDF robot's `Data`.
    Urdf(Box<Data>),
}

macro_rules! dispatch {
    ($self:ident, $ws:ident, $p:ident, $w:ident => $call:expr, $fallback:expr) => {
        match ($self, $ws) {
            (AnyPlant::TwoLink($p), _) => {
                let $w = &mut ();
                $call
            }
            (AnyPlant::Pendulum($p), _) => {
                let $w = &mut ();
                $call
            }
            (AnyPlant::NLink($p), AnyWorkspace::NLink($w)) => $call,
            (AnyPlant::Urdf($p), AnyWorkspace::Urdf(boxed)) => {
                let $w = boxed.as_mut();
                $call
            }
            _ => $fallback,
        }
    };
}

impl Plant for AnyPlant {
    type Workspace = AnyWorkspace;

    fn dof(&self) -> usize {
        match self {
            Self::TwoLink(p) => p.dof(),
            Self::Pendulum(p) => p.dof(),
            Self::NLink(p) => p.dof(),
            Self::Urdf(p) => p.dof(),
        }
    }

    fn workspace(&self) -> AnyWorkspace {
        match self {
            Self::TwoLink(_) | Self::Pendulum(_) => AnyWorkspace::None,
            Self::NLink(p) => AnyWorkspace::NLink(p.workspace()),
            Self::Urdf(p) => AnyWorkspace::Urdf(Box::new(p.workspace())),
        }
    }

    fn mass_matrix(&self, ws: &mut AnyWorkspace, q: &DVector<f64>, out: &mut DMatrix<f64>) {
        dispatch!(self, ws, p, w => p.mass_matrix(w, q, out), out.fill(f64::NAN));
    }

    fn mass_matrix_dot(
        &self,
        ws: &mut AnyWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        dispatch!(self, ws, p, w => p.mass_matrix_dot(w, q, qdot, out), out.fill(f64::NAN));
    }

    fn coriolis_product(
        &self,
        ws: &mut AnyWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        dispatch!(self, ws, p, w => p.coriolis_product(w, q, qdot, out), out.fill(f64::NAN));
    }

    fn gravity(&self, ws: &mut AnyWorkspace, q: &DVector<f64>, out: &mut DVector<f64>) {
        dispatch!(self, ws, p, w => p.gravity(w, q, out), out.fill(f64::NAN));
    }

    fn friction(&self, qdot: &DVector<f64>, out: &mut DVector<f64>) {
        match self {
            Self::TwoLink(p) => p.friction(qdot, out),
            Self::Pendulum(p) => p.friction(qdot, out),
            Self::NLink(p) => p.friction(qdot, out),
            Self::Urdf(p) => p.friction(qdot, out),
        }
    }

    fn inverse_dynamics(
        &self,
        ws: &mut AnyWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        dispatch!(self, ws, p, w => p.inverse_dynamics(w, q, qdot, qddot, out), out.fill(f64::NAN));
    }

    fn forward_dynamics(
        &self,
        ws: &mut AnyWorkspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        dispatch!(self, ws, p, w => p.forward_dynamics(w, q, qdot, tau, out), false)
    }

    fn desired_dynamics_rates(
        &self,
        ws: &mut AnyWorkspace,
        reference: &TrajectorySample,
        sd_dot: &mut DVector<f64>,
        sd_ddot: &mut DVector<f64>,
    ) -> bool {
        dispatch!(self, ws, p, w => p.desired_dynamics_rates(w, reference, sd_dot, sd_ddot), false)
    }

    fn energy(&self, ws: &mut AnyWorkspace, q: &DVector<f64>, qdot: &DVector<f64>) -> f64 {
        dispatch!(self, ws, p, w => p.energy(w, q, qdot), f64::NAN)
    }
}

/// A controller model whose masses and inertias are the inner plant's times `inertia_scale`
/// (a simple, common model mismatch): `M`, `Mdot`, `Vm q'` and `G` scale by the factor (all
/// are linear in the inertial parameters), friction `F` does not.
#[derive(Debug, Clone)]
pub struct ScaledModel<P> {
    /// The model plant.
    pub inner: P,
    /// Factor on the inertial parameters (1: exact).
    pub inertia_scale: f64,
}

impl<P: Plant> Plant for ScaledModel<P> {
    type Workspace = (P::Workspace, DVector<f64>, DVector<f64>);
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn workspace(&self) -> Self::Workspace {
        (
            self.inner.workspace(),
            DVector::zeros(self.inner.dof()),
            DVector::zeros(self.inner.dof()),
        )
    }
    fn mass_matrix(&self, ws: &mut Self::Workspace, q: &DVector<f64>, out: &mut DMatrix<f64>) {
        self.inner.mass_matrix(&mut ws.0, q, out);
        *out *= self.inertia_scale;
    }
    fn mass_matrix_dot(
        &self,
        ws: &mut Self::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        self.inner.mass_matrix_dot(&mut ws.0, q, qdot, out);
        *out *= self.inertia_scale;
    }
    fn coriolis_product(
        &self,
        ws: &mut Self::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        self.inner.coriolis_product(&mut ws.0, q, qdot, out);
        *out *= self.inertia_scale;
    }
    fn gravity(&self, ws: &mut Self::Workspace, q: &DVector<f64>, out: &mut DVector<f64>) {
        self.inner.gravity(&mut ws.0, q, out);
        *out *= self.inertia_scale;
    }
    fn friction(&self, qdot: &DVector<f64>, out: &mut DVector<f64>) {
        self.inner.friction(qdot, out);
    }
    fn inverse_dynamics(
        &self,
        ws: &mut Self::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        // s (M q'' + Vm q' + G) + F = s (ID - F) + F.
        self.inner.inverse_dynamics(&mut ws.0, q, qdot, qddot, out);
        self.inner.friction(qdot, &mut ws.1);
        out.zip_apply(&ws.1, |o, f| *o = self.inertia_scale * (*o - f) + f);
    }
    fn forward_dynamics(
        &self,
        ws: &mut Self::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        // s (M q'' + Vm q' + G) = tau - F  <=>  the inner plant under (tau - F) / s + F.
        self.inner.friction(qdot, &mut ws.1);
        let s = self.inertia_scale;
        ws.2.zip_zip_apply(tau, &ws.1, |o, t, f| *o = (t - f) / s + f);
        self.inner.forward_dynamics(&mut ws.0, q, qdot, &ws.2, out)
    }
    fn energy(&self, ws: &mut Self::Workspace, q: &DVector<f64>, qdot: &DVector<f64>) -> f64 {
        self.inertia_scale * self.inner.energy(&mut ws.0, q, qdot)
    }
}
