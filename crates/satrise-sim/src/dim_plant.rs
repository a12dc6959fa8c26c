//! The plant terms the closed loop evaluates, at the loop's dimension `D`.
//!
//! [`crate::plant::Plant`] is the plants' own API, on runtime-sized vectors. The simulator
//! is generic over the dimension: for n = 1..=7 it runs on `Const<N>` vectors (no heap, loops
//! the compiler unrolls), otherwise on `Dyn`. [`DimPlant`] is what it needs of a plant at
//! `D`: every [`Plant`] is one at `Dyn`; [`AnyPlant`] and the controller's
//! [`ScaledModel`] are one at every `Const<N>`, the analytic two-link arm natively, the other
//! plants (pendulum, n-link arm, URDF robots) through their `Dyn` code with the vectors copied
//! in and out (a few numbers against their own cost).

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

    /// `G(q)` into `out`.
    fn dim_gravity(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, D>,
        out: &mut OVector<f64, D>,
    );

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

/// An [`AnyPlant`]'s workspace at a fixed size: its own, and runtime-sized copies of the
/// arguments for the plants evaluated through their `Dyn` code.
#[derive(Debug)]
pub struct FixedWorkspace {
    inner: AnyWorkspace,
    a: DVector<f64>,
    b: DVector<f64>,
    c: DVector<f64>,
    out: DVector<f64>,
    m: DMatrix<f64>,
}

impl FixedWorkspace {
    fn new(plant: &AnyPlant) -> Self {
        let n = plant.dof();
        Self {
            inner: plant.workspace(),
            a: DVector::zeros(n),
            b: DVector::zeros(n),
            c: DVector::zeros(n),
            out: DVector::zeros(n),
            m: DMatrix::zeros(n, n),
        }
    }

    /// Copies up to three arguments in (the rest of the buffers keep their values).
    fn load(&mut self, args: [Option<&[f64]>; 3]) {
        for (buf, arg) in [&mut self.a, &mut self.b, &mut self.c]
            .into_iter()
            .zip(args)
        {
            if let Some(x) = arg {
                buf.as_mut_slice().copy_from_slice_checked(x);
            }
        }
    }
}

/// A length-checked `copy_from_slice` that copies nothing on a mismatch (the simulator
/// checks every length before a run, so that never happens there).
trait CopyChecked {
    fn copy_from_slice_checked(&mut self, src: &[f64]);
}

impl CopyChecked for [f64] {
    fn copy_from_slice_checked(&mut self, src: &[f64]) {
        if self.len() == src.len() {
            self.copy_from_slice(src);
        }
    }
}

impl<const N: usize> DimPlant<Const<N>> for AnyPlant {
    type DimWorkspace = FixedWorkspace;

    fn dim_workspace(&self) -> FixedWorkspace {
        FixedWorkspace::new(self)
    }

    fn dim_mass_matrix(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        out: &mut OMatrix<f64, Const<N>, Const<N>>,
    ) {
        if let Self::TwoLink(arm) = self {
            arm.mass_matrix_into(q.as_slice(), out.as_mut_slice());
            return;
        }
        ws.load([Some(q.as_slice()), None, None]);
        self.mass_matrix(&mut ws.inner, &ws.a, &mut ws.m);
        out.as_mut_slice().copy_from_slice_checked(ws.m.as_slice());
    }

    fn dim_mass_matrix_dot(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        out: &mut OMatrix<f64, Const<N>, Const<N>>,
    ) {
        if let Self::TwoLink(arm) = self {
            arm.mass_matrix_dot_into(q.as_slice(), qdot.as_slice(), out.as_mut_slice());
            return;
        }
        ws.load([Some(q.as_slice()), Some(qdot.as_slice()), None]);
        self.mass_matrix_dot(&mut ws.inner, &ws.a, &ws.b, &mut ws.m);
        out.as_mut_slice().copy_from_slice_checked(ws.m.as_slice());
    }

    fn dim_gravity(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) {
        ws.load([Some(q.as_slice()), None, None]);
        self.gravity(&mut ws.inner, &ws.a, &mut ws.out);
        out.as_mut_slice()
            .copy_from_slice_checked(ws.out.as_slice());
    }

    fn dim_inverse_dynamics(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        qddot: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) {
        if let Self::TwoLink(arm) = self {
            arm.inverse_dynamics_into(
                q.as_slice(),
                qdot.as_slice(),
                qddot.as_slice(),
                out.as_mut_slice(),
            );
            return;
        }
        ws.load([
            Some(q.as_slice()),
            Some(qdot.as_slice()),
            Some(qddot.as_slice()),
        ]);
        self.inverse_dynamics(&mut ws.inner, &ws.a, &ws.b, &ws.c, &mut ws.out);
        out.as_mut_slice()
            .copy_from_slice_checked(ws.out.as_slice());
    }

    fn dim_forward_dynamics(
        &self,
        ws: &mut FixedWorkspace,
        q: &OVector<f64, Const<N>>,
        qdot: &OVector<f64, Const<N>>,
        tau: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) -> bool {
        if let Self::TwoLink(arm) = self {
            return arm.forward_dynamics_into(
                q.as_slice(),
                qdot.as_slice(),
                tau.as_slice(),
                out.as_mut_slice(),
            );
        }
        ws.load([
            Some(q.as_slice()),
            Some(qdot.as_slice()),
            Some(tau.as_slice()),
        ]);
        let ok = self.forward_dynamics(&mut ws.inner, &ws.a, &ws.b, &ws.c, &mut ws.out);
        out.as_mut_slice()
            .copy_from_slice_checked(ws.out.as_slice());
        ok
    }
}

/// [`ScaledModel`]'s workspace at a fixed size: the inner plant's, and runtime-sized
/// buffers for the friction `F(q')` (which [`Plant::friction`] writes).
#[derive(Debug)]
pub struct ScaledWorkspace<W, const N: usize> {
    inner: W,
    qdot: DVector<f64>,
    friction: DVector<f64>,
    tau: OVector<f64, Const<N>>,
}

impl<P: Plant> ScaledModel<P> {
    /// `F(q')` of the inner plant into `ws.friction`.
    fn friction_into<W, const N: usize>(&self, ws: &mut ScaledWorkspace<W, N>, qdot: &[f64]) {
        ws.qdot.as_mut_slice().copy_from_slice_checked(qdot);
        self.inner.friction(&ws.qdot, &mut ws.friction);
    }
}

impl<const N: usize, P> DimPlant<Const<N>> for ScaledModel<P>
where
    P: DimPlant<Const<N>> + Plant,
{
    type DimWorkspace = ScaledWorkspace<<P as DimPlant<Const<N>>>::DimWorkspace, N>;

    fn dim_workspace(&self) -> Self::DimWorkspace {
        let n = self.inner.dof();
        ScaledWorkspace {
            inner: self.inner.dim_workspace(),
            qdot: DVector::zeros(n),
            friction: DVector::zeros(n),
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

    fn dim_gravity(
        &self,
        ws: &mut Self::DimWorkspace,
        q: &OVector<f64, Const<N>>,
        out: &mut OVector<f64, Const<N>>,
    ) {
        self.inner.dim_gravity(&mut ws.inner, q, out);
        *out *= self.inertia_scale;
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
        self.friction_into(ws, qdot.as_slice());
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
        self.friction_into(ws, qdot.as_slice());
        let s = self.inertia_scale;
        for ((o, t), f) in ws.tau.iter_mut().zip(tau.iter()).zip(ws.friction.iter()) {
            *o = (t - f) / s + f;
        }
        self.inner
            .dim_forward_dynamics(&mut ws.inner, q, qdot, &ws.tau, out)
    }
}
