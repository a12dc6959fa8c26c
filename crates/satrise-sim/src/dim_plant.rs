//! The plant terms the closed loop evaluates, at the loop's dimension `D`.
//!
//! [`crate::plant::Plant`] is the plants' own API, on runtime-sized vectors. The simulator
//! is generic over the dimension: for n = 1..=7 it runs on `Const<N>` vectors (no heap, loops
//! the compiler unrolls), otherwise on `Dyn`. [`DimPlant`] is what it needs of a plant at
//! `D`: every [`Plant`] is one at `Dyn`; [`AnyPlant`] and the controller's
//! [`ScaledModel`] are one at every `Const<N>`, natively: every shipped plant has its terms
//! on slices (`&[f64]` in, `&mut [f64]` out, matrices column-major), which its [`Plant`]
//! implementation calls on the `DVector`s' slices and this module on the `Const<N>` vectors'
//! (`as_slice()`), so both paths run the same arithmetic (bit-identical logs) and the
//! fixed-size one copies no vector in or out and allocates nothing per call.

use nalgebra::allocator::Allocator;
use nalgebra::{Const, DMatrix, DVector, DefaultAllocator, Dim, Dyn, OMatrix, OVector};

use crate::any_plant::{AnyPlant, AnyWorkspace, ScaledModel};
use crate::plant::Plant;

/// A plant's terms at dimension `D` (see the module docs). Same contracts as [`Plant`].
pub trait DimPlant<D: Dim>: Send + Sync
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    /// Scratch space, built once per run.
    type DimWorkspace: Send;

    /// A fresh workspace (allocates; call once per run).
    fn dim_workspace(&self) -> Self::DimWorkspace;

    /// `M(q)` into `out`.
    fn dim_mass_matrix(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, D>,
        out: &mut OMatrix<f64, D, D>,
    );

    /// `Mdot(q, q')` into `out`.
    fn dim_mass_matrix_dot(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, D>,
        qdot: &OVector<f64, D>,
        out: &mut OMatrix<f64, D, D>,
    );

    /// `M(q)` into `m` and `Mdot(q, q')` into `m_dot` (by default the two calls above; a
    /// plant whose `Mdot` algorithm yields `M` on the way overrides it).
    fn dim_mass_matrix_and_dot(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, D>,
        qdot: &OVector<f64, D>,
        m: &mut OMatrix<f64, D, D>,
        m_dot: &mut OMatrix<f64, D, D>,
    ) {
        self.dim_mass_matrix(ws, q, m);
        self.dim_mass_matrix_dot(ws, q, qdot, m_dot);
    }

    /// `G(q)` into `out`.
    fn dim_gravity(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, D>,
        out: &mut OVector<f64, D>,
    );

    /// Friction `F(q')` into `out`.
    fn dim_friction(&self, qdot: &OVector<f64, D>, out: &mut OVector<f64, D>);

    /// Inverse dynamics into `out`.
    fn dim_inverse_dynamics(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, D>,
        qdot: &OVector<f64, D>,
        qddot: &OVector<f64, D>,
        out: &mut OVector<f64, D>,
    );

    /// Forward dynamics into `out`; `false` when `M(q)` could not be factorised.
    fn dim_forward_dynamics(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, D>,
        qdot: &OVector<f64, D>,
        tau: &OVector<f64, D>,
        out: &mut OVector<f64, D>,
    ) -> bool;
}

impl<P: Plant> DimPlant<Dyn> for P {
    type DimWorkspace = P::Workspace;

    fn dim_workspace(&self) -> P::Workspace {
        self.workspace()
    }
    fn dim_mass_matrix(&self, ws: &mut P::Workspace, q: &DVector<f64>, out: &mut DMatrix<f64>) {
        self.mass_matrix(ws, q, out);
    }
    fn dim_mass_matrix_dot(
        &self,
        ws: &mut P::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        self.mass_matrix_dot(ws, q, qdot, out);
    }
    fn dim_gravity(&self, ws: &mut P::Workspace, q: &DVector<f64>, out: &mut DVector<f64>) {
        self.gravity(ws, q, out);
    }
    fn dim_friction(&self, qdot: &DVector<f64>, out: &mut DVector<f64>) {
        self.friction(qdot, out);
    }
    fn dim_inverse_dynamics(
        &self,
        ws: &mut P::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        self.inverse_dynamics(ws, q, qdot, qddot, out);
    }
    fn dim_forward_dynamics(
        &self,
        ws: &mut P::Workspace,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        self.forward_dynamics(ws, q, qdot, tau, out)
    }
}

/// An [`AnyPlant`]'s workspace at a fixed size: its own (the plants' terms on slices need no
/// buffers of the loop's size).
#[derive(Debug)]
pub struct FixedWorkspace {
    inner: AnyWorkspace,
}

impl<const N: usize> DimPlant<Const<N>> for AnyPlant {
    type DimWorkspace = FixedWorkspace;

    fn dim_workspace(&self) -> FixedWorkspace {
        FixedWorkspace {
            inner: self.workspace(),
        }
    }

    fn dim_mass_matrix(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        out: &mut OMatrix<f64, Const<N>, Const<N>>,
    ) {
        let (q, out) = (q.as_slice(), out.as_mut_slice());
        match (self, &mut ws.inner) {
            (Self::TwoLink(p), _) => p.mass_matrix_into(q, out),
            (Self::Pendulum(p), _) => p.mass_matrix_into(out),
            (Self::NLink(p), AnyWorkspace::NLink(w)) => p.mass_matrix_into(w, q, out),
            (Self::Urdf(p), AnyWorkspace::Urdf(w)) => p.mass_matrix_into(w, q, out),
            // A workspace of another plant: as the `Dyn` dispatch of `AnyPlant`.
            _ => out.fill(f64::NAN),
        }
    }

    fn dim_mass_matrix_dot(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        out: &mut OMatrix<f64, Const<N>, Const<N>>,
    ) {
        let (q, qdot, out) = (q.as_slice(), qdot.as_slice(), out.as_mut_slice());
        match (self, &mut ws.inner) {
            (Self::TwoLink(p), _) => p.mass_matrix_dot_into(q, qdot, out),
            (Self::Pendulum(_), _) => out.fill(0.0),
            (Self::NLink(p), AnyWorkspace::NLink(w)) => p.mass_matrix_dot_into(w, q, qdot, out),
            (Self::Urdf(p), AnyWorkspace::Urdf(w)) => p.mass_matrix_dot_into(w, q, qdot, out),
            _ => out.fill(f64::NAN),
        }
    }

    fn dim_mass_matrix_and_dot(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        m: &mut OMatrix<f64, Const<N>, Const<N>>,
        m_dot: &mut OMatrix<f64, Const<N>, Const<N>>,
    ) {
        if let (Self::Urdf(p), AnyWorkspace::Urdf(w)) = (self, &mut ws.inner) {
            // One kinematics pass for both (the CRBA's M is a by-product of the C(q, q') one).
            let args = [q.as_slice(), qdot.as_slice()];
            p.mass_matrix_and_dot_into(w, args, m.as_mut_slice(), m_dot.as_mut_slice());
        } else {
            self.dim_mass_matrix(ws, q, m);
            self.dim_mass_matrix_dot(ws, q, qdot, m_dot);
        }
    }

    fn dim_gravity(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) {
        let (q, out) = (q.as_slice(), out.as_mut_slice());
        match (self, &mut ws.inner) {
            (Self::TwoLink(_), _) => out.fill(0.0),
            (Self::Pendulum(p), _) => p.gravity_into(q, out),
            (Self::NLink(p), AnyWorkspace::NLink(w)) => p.gravity_into(w, q, out),
            (Self::Urdf(p), AnyWorkspace::Urdf(w)) => p.gravity_into(w, q, out),
            _ => out.fill(f64::NAN),
        }
    }

    fn dim_friction(&self, qdot: &OVector<f64, Const<N>>, out: &mut OVector<f64, Const<N>>) {
        let (qdot, out) = (qdot.as_slice(), out.as_mut_slice());
        match self {
            Self::TwoLink(p) => p.friction_into(qdot, out),
            Self::Pendulum(p) => p.friction_into(qdot, out),
            Self::NLink(p) => p.friction_into(qdot, out),
            Self::Urdf(p) => p.friction_into(qdot, out),
        }
    }

    fn dim_inverse_dynamics(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        qddot: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) {
        let args = [q.as_slice(), qdot.as_slice(), qddot.as_slice()];
        let out = out.as_mut_slice();
        match (self, &mut ws.inner) {
            (Self::TwoLink(p), _) => p.inverse_dynamics_into(args[0], args[1], args[2], out),
            (Self::Pendulum(p), _) => p.inverse_dynamics_into(args, out),
            (Self::NLink(p), AnyWorkspace::NLink(w)) => p.inverse_dynamics_into(w, args, out),
            (Self::Urdf(p), AnyWorkspace::Urdf(w)) => p.inverse_dynamics_into(w, args, out),
            _ => out.fill(f64::NAN),
        }
    }

    fn dim_forward_dynamics(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        tau: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) -> bool {
        let args = [q.as_slice(), qdot.as_slice(), tau.as_slice()];
        let out = out.as_mut_slice();
        match (self, &mut ws.inner) {
            (Self::TwoLink(p), _) => p.forward_dynamics_into(args[0], args[1], args[2], out),
            (Self::Pendulum(p), _) => p.forward_dynamics_into(args, out),
            (Self::NLink(p), AnyWorkspace::NLink(w)) => p.forward_dynamics_into(w, args, out),
            (Self::Urdf(p), AnyWorkspace::Urdf(w)) => p.forward_dynamics_into(w, args, out),
            _ => false,
        }
    }
}

/// [`ScaledModel`]'s workspace at a fixed size: the inner plant's, the friction `F(q')` and
/// the scaled torque.
#[derive(Debug)]
pub struct ScaledWorkspace<W, const N: usize> {
    inner: W,
    friction: OVector<f64, Const<N>>,
    tau: OVector<f64, Const<N>>,
}

impl<const N: usize, P> DimPlant<Const<N>> for ScaledModel<P>
where
    P: DimPlant<Const<N>> + Plant,
{
    type DimWorkspace = ScaledWorkspace<<P as DimPlant<Const<N>>>::DimWorkspace, N>;

    fn dim_workspace(&self) -> Self::DimWorkspace {
        ScaledWorkspace {
            inner: self.inner.dim_workspace(),
            friction: OVector::<f64, Const<N>>::zeros(),
            tau: OVector::<f64, Const<N>>::zeros(),
        }
    }

    fn dim_mass_matrix(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, Const<N>>,
        out: &mut OMatrix<f64, Const<N>, Const<N>>,
    ) {
        self.inner.dim_mass_matrix(&mut ws.inner, q, out);
        *out *= self.inertia_scale;
    }

    fn dim_mass_matrix_dot(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        out: &mut OMatrix<f64, Const<N>, Const<N>>,
    ) {
        self.inner.dim_mass_matrix_dot(&mut ws.inner, q, qdot, out);
        *out *= self.inertia_scale;
    }

    fn dim_mass_matrix_and_dot(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        m: &mut OMatrix<f64, Const<N>, Const<N>>,
        m_dot: &mut OMatrix<f64, Const<N>, Const<N>>,
    ) {
        self.inner
            .dim_mass_matrix_and_dot(&mut ws.inner, q, qdot, m, m_dot);
        *m *= self.inertia_scale;
        *m_dot *= self.inertia_scale;
    }

    fn dim_gravity(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) {
        self.inner.dim_gravity(&mut ws.inner, q, out);
        *out *= self.inertia_scale;
    }

    fn dim_friction(&self, qdot: &OVector<f64, Const<N>>, out: &mut OVector<f64, Const<N>>) {
        self.inner.dim_friction(qdot, out);
    }

    fn dim_inverse_dynamics(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        qddot: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) {
        // s (M q'' + Vm q' + G) + F = s (ID - F) + F, as in the Dyn implementation.
        self.inner
            .dim_inverse_dynamics(&mut ws.inner, q, qdot, qddot, out);
        self.inner.dim_friction(qdot, &mut ws.friction);
        let s = self.inertia_scale;
        for (o, f) in out.iter_mut().zip(ws.friction.iter()) {
            *o = s * (*o - f) + f;
        }
    }

    fn dim_forward_dynamics(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        tau: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) -> bool {
        // The inner plant under (tau - F) / s + F, as in the Dyn implementation.
        self.inner.dim_friction(qdot, &mut ws.friction);
        let s = self.inertia_scale;
        for ((o, t), f) in ws.tau.iter_mut().zip(tau.iter()).zip(ws.friction.iter()) {
            *o = (t - f) / s + f;
        }
        self.inner
            .dim_forward_dynamics(&mut ws.inner, q, qdot, &ws.tau, out)
    }
}
