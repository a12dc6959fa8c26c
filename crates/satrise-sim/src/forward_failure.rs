//! Why forward dynamics gave no acceleration, and which signal to name.
//!
//! [`crate::plant::Plant::forward_dynamics`] returns `false` both when `M(q)` cannot be
//! factorised and when the acceleration it solved for is not finite. On that (cold) path
//! [`diagnose`] evaluates the terms one by one, so that an error names the signal that
//! actually overflowed (`qdot0 = [1e10, 0]` overflows the Coriolis terms, a torque of `1e308`
//! the acceleration) instead of always blaming `M(q)`.

use nalgebra::allocator::Allocator;
use nalgebra::{Cholesky, Const, DefaultAllocator, Dim, OMatrix, OVector};

use crate::dim_plant::DimPlant;

/// The first term of `M(q) q'' = (tau - d) - (Vm(q, q') q' + G(q) + F(q'))` found not
/// finite (or `M(q)` not positive definite).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ForwardFailure {
    /// The applied torque `tau` has a NaN or infinity.
    Torque,
    /// The disturbance `d(t)` has a NaN or infinity.
    Disturbance,
    /// `tau` and `d(t)` are finite but `tau - d(t)` overflowed.
    NetTorque,
    /// `M(q)` has a NaN or infinity.
    MassMatrix,
    /// `M(q)` is finite but not positive definite.
    NotPositiveDefinite,
    /// `G(q)` has a NaN or infinity.
    Gravity,
    /// The velocity terms `Vm(q, q') q' + F(q')` have a NaN or infinity.
    VelocityTerms,
    /// Every term is finite and `M(q)` positive definite, but `q''` overflowed.
    Acceleration,
}

impl ForwardFailure {
    /// The signal's name: `"tau"`, `"d(t)"`, `"tau - d(t)"`, `"M(q)"` (for both
    /// [`ForwardFailure::MassMatrix`] and [`ForwardFailure::NotPositiveDefinite`]), `"G(q)"`,
    /// `"Vm(q, q') q' + F(q')"` or `"q''"`.
    ///
    /// # Example
    /// ```
    /// use satrise_sim::forward_failure::ForwardFailure;
    /// assert_eq!(ForwardFailure::Acceleration.signal(), "q''");
    /// ```
    pub const fn signal(self) -> &'static str {
        match self {
            Self::Torque => "tau",
            Self::Disturbance => "d(t)",
            Self::NetTorque => "tau - d(t)",
            Self::MassMatrix | Self::NotPositiveDefinite => "M(q)",
            Self::Gravity => "G(q)",
            Self::VelocityTerms => "Vm(q, q') q' + F(q')",
            Self::Acceleration => "q''",
        }
    }
}

impl ForwardFailure {
    /// What is wrong with [`ForwardFailure::signal`]: `"is not positive definite"` for a
    /// finite `M(q)` that is not, `"is not finite"` otherwise.
    ///
    /// # Example
    /// ```
    /// use satrise_sim::forward_failure::ForwardFailure;
    /// use satrise_sim::simulate::SimError;
    /// assert_eq!(ForwardFailure::NotPositiveDefinite.problem(), "is not positive definite");
    /// assert_eq!(ForwardFailure::MassMatrix.problem(), "is not finite");
    /// let f = ForwardFailure::NotPositiveDefinite;
    /// let e = SimError::Diverged { t: 0.5, signal: f.signal(), problem: f.problem() };
    /// assert!(e.to_string().ends_with("M(q) is not positive definite"), "{e}");
    /// ```
    pub const fn problem(self) -> &'static str {
        match self {
            Self::NotPositiveDefinite => "is not positive definite",
            _ => NOT_FINITE,
        }
    }
}

/// The usual [`crate::simulate::SimError::Diverged`] problem.
pub const NOT_FINITE: &str = "is not finite";

fn finite<'a>(x: impl IntoIterator<Item = &'a f64>) -> bool {
    x.into_iter().all(|v| v.is_finite())
}

/// Why `plant`'s forward dynamics at `(q, qdot)` under `tau - d` failed (call it after
/// [`DimPlant::dim_forward_dynamics`] returned `false`). Allocates a few buffers: an error
/// path only.
///
/// # Example
/// ```
/// use nalgebra::DVector;
/// use satrise_sim::forward_failure::{ForwardFailure, diagnose};
/// use satrise_sim::plants::TwoLinkArm;
/// let arm = TwoLinkArm::default();
/// let z = DVector::zeros(2);
/// let tau = DVector::from_element(2, 1e308);
/// assert_eq!(diagnose(&arm, &mut (), &z, &z, &tau, &z), ForwardFailure::Acceleration);
/// ```
pub fn diagnose<D: Dim, P: DimPlant<D> + ?Sized>(
    plant: &P,
    ws: &mut P::DimWorkspace,
    q: &OVector<f64, D>,
    qdot: &OVector<f64, D>,
    tau: &OVector<f64, D>,
    d: &OVector<f64, D>,
) -> ForwardFailure
where
    DefaultAllocator: Allocator<D> + Allocator<D, D>,
{
    if !finite(tau.iter()) {
        return ForwardFailure::Torque;
    }
    if !finite(d.iter()) {
        return ForwardFailure::Disturbance;
    }
    if !tau.iter().zip(d.iter()).all(|(t, x)| (t - x).is_finite()) {
        return ForwardFailure::NetTorque;
    }
    let (rows, _) = q.shape_generic();
    let mut m = OMatrix::<f64, D, D>::zeros_generic(rows, rows);
    plant.dim_mass_matrix(ws, q, &mut m);
    if !finite(m.iter()) {
        return ForwardFailure::MassMatrix;
    }
    if Cholesky::new(m).is_none() {
        return ForwardFailure::NotPositiveDefinite;
    }
    let mut v = OVector::<f64, D>::zeros_generic(rows, Const::<1>);
    plant.dim_gravity(ws, q, &mut v);
    if !finite(v.iter()) {
        return ForwardFailure::Gravity;
    }
    let zero = OVector::<f64, D>::zeros_generic(rows, Const::<1>);
    plant.dim_inverse_dynamics(ws, q, qdot, &zero, &mut v);
    if !finite(v.iter()) {
        return ForwardFailure::VelocityTerms;
    }
    ForwardFailure::Acceleration
}
