//! Fixed-step integrators for `x' = f(t, x)` on a [`DVector`] state, allocation-free per step.
//!
//! * [`Rk4`]: classical 4th-order Runge-Kutta for a generic first-order ODE.
//! * [`SemiImplicitEuler`]: 1st-order symplectic Euler for second-order systems
//!   `q'' = a(t, q, q')`, cheap (one evaluation per step) and with bounded energy error on
//!   conservative plants.
//! * [`PlantRhs`]: packs a [`Plant`]'s state as `x = [q; q']` (length `2n`) and evaluates
//!   `x' = [q'; q'']` through [`Plant::forward_dynamics`], for use with [`Rk4`].
//!
//! The derivative callbacks return `Result<(), E>`; an error aborts the step and is passed
//! through, leaving the state unspecified (the caller keeps a copy if it needs one).

use nalgebra::DVector;

use crate::plant::Plant;

/// [`Plant::forward_dynamics`] failed: `M(q)` was not positive definite or not finite.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("forward dynamics failed at t = {t} s: M(q) not positive definite or not finite")]
pub struct ForwardDynamicsError {
    /// Time (s) of the failing evaluation (an RK4 stage time, not necessarily a step time).
    pub t: f64,
}

/// Classical fixed-step 4th-order Runge-Kutta with preallocated stage buffers.
///
/// For `x' = f(t, x)`, one step of size `h` is
///
/// ```text
/// k1 = f(t, x),            k2 = f(t + h/2, x + h/2 k1),
/// k3 = f(t + h/2, x + h/2 k2),   k4 = f(t + h, x + h k3),
/// x <- x + h/6 (k1 + 2 k2 + 2 k3 + k4)
/// ```
///
/// with global error `O(h^4)`.
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use satrise_sim::integrator::Rk4;
///
/// // x' = -x, x(0) = 1.
/// let mut rk4 = Rk4::new(1);
/// let mut x = DVector::from_element(1, 1.0);
/// let h = 0.01;
/// for k in 0..100 {
///     rk4.step(|_t, x, dx| { dx.copy_from(x); dx.neg_mut(); Ok::<(), ()>(()) }, k as f64 * h, h, &mut x)
///         .unwrap();
/// }
/// assert!((x[0] - (-1.0f64).exp()).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct Rk4 {
    k1: DVector<f64>,
    k2: DVector<f64>,
    k3: DVector<f64>,
    k4: DVector<f64>,
    stage: DVector<f64>,
}

impl Rk4 {
    /// Buffers for a state of length `dim` (allocates; call once per run).
    pub fn new(dim: usize) -> Self {
        Self {
            k1: DVector::zeros(dim),
            k2: DVector::zeros(dim),
            k3: DVector::zeros(dim),
            k4: DVector::zeros(dim),
            stage: DVector::zeros(dim),
        }
    }

    /// State length the buffers are sized for.
    pub fn dim(&self) -> usize {
        self.stage.len()
    }

    /// Advances `x` from time `t` to `t + h` in place.
    ///
    /// `f(t, x, out)` must write `x'` at `(t, x)` into `out` (same length as `x`; `out` holds
    /// garbage on entry). If `x.len()` differs from [`Rk4::dim`] the buffers are resized
    /// first (that one step allocates). Otherwise allocates nothing.
    ///
    /// # Errors
    /// The first error returned by `f`; `x` is then unspecified.
    pub fn step<E, F>(&mut self, mut f: F, t: f64, h: f64, x: &mut DVector<f64>) -> Result<(), E>
    where
        F: FnMut(f64, &DVector<f64>, &mut DVector<f64>) -> Result<(), E>,
    {
        if x.len() != self.dim() {
            *self = Self::new(x.len());
        }
        let half = 0.5 * h;
        f(t, x, &mut self.k1)?;
        self.stage.copy_from(x);
        self.stage.axpy(half, &self.k1, 1.0);
        f(t + half, &self.stage, &mut self.k2)?;
        self.stage.copy_from(x);
        self.stage.axpy(half, &self.k2, 1.0);
        f(t + half, &self.stage, &mut self.k3)?;
        self.stage.copy_from(x);
        self.stage.axpy(h, &self.k3, 1.0);
        f(t + h, &self.stage, &mut self.k4)?;
        // x += h/6 (k1 + 2 k2 + 2 k3 + k4), accumulated in k1.
        self.k1.axpy(2.0, &self.k2, 1.0);
        self.k1.axpy(2.0, &self.k3, 1.0);
        self.k1 += &self.k4;
        x.axpy(h / 6.0, &self.k1, 1.0);
        Ok(())
    }
}

/// Semi-implicit (symplectic) Euler for `q'' = a(t, q, q')`:
///
/// ```text
/// q'_{k+1} = q'_k + h a(t_k, q_k, q'_k),    q_{k+1} = q_k + h q'_{k+1}
/// ```
///
/// First-order accurate, one acceleration evaluation per step; for conservative mechanical
/// systems its energy error stays bounded instead of drifting. Use [`Rk4`] for accuracy.
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use satrise_sim::integrator::SemiImplicitEuler;
///
/// // Harmonic oscillator q'' = -q.
/// let mut euler = SemiImplicitEuler::new(1);
/// let (mut q, mut v) = (DVector::from_element(1, 1.0), DVector::zeros(1));
/// for k in 0..1000 {
///     euler.step(|_t, q, _v, a| { a.copy_from(q); a.neg_mut(); Ok::<(), ()>(()) },
///                k as f64 * 1e-3, 1e-3, &mut q, &mut v).unwrap();
/// }
/// assert!((q[0] - 1f64.cos()).abs() < 1e-3);
/// ```
#[derive(Debug, Clone)]
pub struct SemiImplicitEuler {
    acc: DVector<f64>,
}

impl SemiImplicitEuler {
    /// Buffers for `n` generalised coordinates (allocates; call once per run).
    pub fn new(n: usize) -> Self {
        Self {
            acc: DVector::zeros(n),
        }
    }

    /// Advances `(q, qdot)` from `t` to `t + h` in place.
    ///
    /// `a(t, q, qdot, out)` must write `q''` into `out`. The buffer is resized if `q.len()`
    /// changed (that step allocates); otherwise allocates nothing.
    ///
    /// # Errors
    /// The error returned by `a`; `q` and `qdot` are then left unchanged.
    pub fn step<E, A>(
        &mut self,
        mut a: A,
        t: f64,
        h: f64,
        q: &mut DVector<f64>,
        qdot: &mut DVector<f64>,
    ) -> Result<(), E>
    where
        A: FnMut(f64, &DVector<f64>, &DVector<f64>, &mut DVector<f64>) -> Result<(), E>,
    {
        if self.acc.len() != q.len() {
            self.acc = DVector::zeros(q.len());
        }
        a(t, q, qdot, &mut self.acc)?;
        qdot.axpy(h, &self.acc, 1.0);
        q.axpy(h, qdot, 1.0);
        Ok(())
    }
}

/// Evaluates a [`Plant`]'s first-order dynamics `x' = [q'; q'']` for the packed state
/// `x = [q; q']` (length `2n`), with its own workspace and unpacking buffers.
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use satrise_sim::integrator::{PlantRhs, Rk4};
/// use satrise_sim::plants::TwoLinkArm;
///
/// let arm = TwoLinkArm::default();
/// let mut rhs = PlantRhs::new(&arm);
/// let mut rk4 = Rk4::new(4);
/// let tau = DVector::from_vec(vec![1.0, 0.0]);
/// let mut x = DVector::zeros(4); // [q1, q2, q1', q2']
/// rk4.step(|t, x, dx| rhs.eval(&arm, t, x, &tau, dx), 0.0, 1e-3, &mut x)?;
/// assert!(x[2] > 0.0);
/// # Ok::<(), satrise_sim::integrator::ForwardDynamicsError>(())
/// ```
pub struct PlantRhs<P: Plant> {
    ws: P::Workspace,
    q: DVector<f64>,
    qdot: DVector<f64>,
    qddot: DVector<f64>,
}

impl<P: Plant> PlantRhs<P> {
    /// Buffers for `plant` (allocates; call once per run).
    pub fn new(plant: &P) -> Self {
        let n = plant.dof();
        Self {
            ws: plant.workspace(),
            q: DVector::zeros(n),
            qdot: DVector::zeros(n),
            qddot: DVector::zeros(n),
        }
    }

    /// The plant workspace, e.g. to evaluate energy or `M(q)` between steps.
    pub fn workspace(&mut self) -> &mut P::Workspace {
        &mut self.ws
    }

    /// Writes `x' = [q'; M(q)^-1 (tau - Vm q' - G - F)]` into `xdot` for `x = [q; q']`.
    ///
    /// `x` and `xdot` have length `2n`, `tau` (N m) length `n` (the total generalised force:
    /// subtract any disturbance `d(t)` of plant (1) before calling). `t` (s) is only used in
    /// the error. Allocates nothing.
    ///
    /// # Errors
    /// [`ForwardDynamicsError`] when [`Plant::forward_dynamics`] reports failure.
    pub fn eval(
        &mut self,
        plant: &P,
        t: f64,
        x: &DVector<f64>,
        tau: &DVector<f64>,
        xdot: &mut DVector<f64>,
    ) -> Result<(), ForwardDynamicsError> {
        let n = self.q.len();
        self.q.copy_from(&x.rows(0, n));
        self.qdot.copy_from(&x.rows(n, n));
        if !plant.forward_dynamics(&mut self.ws, &self.q, &self.qdot, tau, &mut self.qddot) {
            return Err(ForwardDynamicsError { t });
        }
        xdot.rows_mut(0, n).copy_from(&self.qdot);
        xdot.rows_mut(n, n).copy_from(&self.qddot);
        Ok(())
    }
}
