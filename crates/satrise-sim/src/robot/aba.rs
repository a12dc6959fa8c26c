//! Forward dynamics by the articulated-body algorithm, O(n) (Featherstone 2008, ch. 7,
//! Table 7.1; Pinocchio's `aba`), in the world frame: every spatial quantity is expressed at
//! the world origin, so no transforms appear between bodies.
//!
//! With `S_i` the joint motion subspace, `c_i = v_i x S_i q'_i` the velocity-product
//! acceleration and `p_i = v_i x* I_i v_i` the bias force, the backward pass computes the
//! articulated inertias `I^A_i` and bias forces `p^A_i` (eqs. 7.43-7.45),
//! `U_i = I^A_i S_i`, `D_i = S_i^T U_i`, `u_i = tau_i - S_i^T p^A_i`, and hands the parent
//! `I^a = I^A_i - U_i U_i^T / D_i` and `p^a = p^A_i + I^a c_i + U_i u_i / D_i`; the forward
//! pass gives `q''_i = (u_i - U_i^T (a_parent + c_i)) / D_i` (eq. 7.46) from the base
//! acceleration `a_0 = (-g, 0)`.

use nalgebra::{DVector, Vector6};

use super::data::Data;
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::{gravity_acceleration, placement_pass};
use super::friction::friction_slices;
use super::model::Model;
use super::spatial::Motion;

/// Forward dynamics `q'' = M^-1 (tau - C q' - G [- F(q')])` into [`Data::qddot`] by the
/// articulated-body algorithm, without checking sizes. O(n); allocates nothing and never
/// forms `M`. With `with_friction` the URDF friction [`friction`](super::friction) is
/// subtracted too. Returns `false` if an articulated inertia `D_i` is not positive or a
/// result is not finite (where [`forward_dynamics`](super::forward_dynamics) would find `M`
/// not positive definite or not finite).
///
/// # Panics
/// If a vector or `data` does not have `model.dof()` entries.
pub fn aba_unchecked(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    tau: &DVector<f64>,
    with_friction: bool,
) -> bool {
    let mut qddot = core::mem::replace(&mut data.qddot, DVector::zeros(0));
    let ok = aba_slices(
        model,
        data,
        [q.as_slice(), qdot.as_slice(), tau.as_slice()],
        with_friction,
        qddot.as_mut_slice(),
    );
    data.qddot = qddot;
    ok
}

/// [`aba_unchecked`] on the slices `[q, qdot, tau]`, into `out` (not [`Data::qddot`]).
#[allow(
    clippy::indexing_slicing,
    clippy::needless_range_loop,
    reason = "hot loop over bodies; every buffer has model.dof() entries (validated by the checked entry point)"
)]
pub(crate) fn aba_slices(
    model: &Model,
    data: &mut Data,
    [q, qdot, tau]: [&[f64]; 3],
    with_friction: bool,
    out: &mut [f64],
) -> bool {
    let n = model.dof();
    placement_pass(model, data, q);
    if with_friction {
        friction_slices(model, qdot, data.friction.as_mut_slice());
    } else {
        data.friction.fill(0.0);
    }
    for i in 0..n {
        let vp = model.parents[i].map_or_else(Motion::zero, |p| data.v[p]);
        let s = data.s[i];
        let v = vp + s * qdot[i];
        data.v[i] = v;
        data.sdot[i] = v.cross(&s);
        let inertia = &data.body_inertia[i];
        data.articulated[i] = inertia.to_matrix();
        data.bias[i] = v.cross_force(&inertia.apply(&v)).to_vector();
    }
    for i in (0..n).rev() {
        let s = data.s[i].to_vector();
        let u_col = data.articulated[i] * s;
        let d = s.dot(&u_col);
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let u = tau[i] - data.friction[i] - s.dot(&data.bias[i]);
        data.aba_u[i] = u_col;
        data.aba_d[i] = d;
        data.aba_bias_u[i] = u;
        if let Some(p) = model.parents[i] {
            let c: Vector6<f64> = (data.sdot[i] * qdot[i]).to_vector();
            let ia = data.articulated[i] - u_col * u_col.transpose() / d;
            let pa = data.bias[i] + ia * c + u_col * (u / d);
            data.articulated[p] += ia;
            data.bias[p] += pa;
        }
    }
    let a0 = gravity_acceleration(model).to_vector();
    let mut finite = true;
    for i in 0..n {
        let ap = model.parents[i].map_or(a0, |p| data.aba_a[p]);
        let a = ap + (data.sdot[i] * qdot[i]).to_vector();
        let qdd = (data.aba_bias_u[i] - data.aba_u[i].dot(&a)) / data.aba_d[i];
        finite &= qdd.is_finite();
        out[i] = qdd;
        data.aba_a[i] = a + data.s[i].to_vector() * qdd;
    }
    finite
}

/// Rigid-body forward dynamics `q'' = M^-1 (tau - C q' - G)` (no friction) into
/// [`Data::qddot`] by the articulated-body algorithm, O(n). Arguments: `q` (rad or m),
/// `qdot`, `tau` (N m or N), each of length `model.dof()`. Returns `Ok(false)` if the
/// articulated inertias are not positive definite or the result is not finite.
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if a vector or `data` does not match the model.
///
/// # Example
/// ```
/// use satrise_sim::robot::{Data, Model, ModelOptions, aba, forward_dynamics, synthetic};
/// use nalgebra::DVector;
/// let model = Model::from_urdf_str(&synthetic::serial_arm_urdf(7), &ModelOptions::default())?;
/// let mut data = Data::new(&model);
/// let (q, qd, tau) = (DVector::from_element(7, 0.3), DVector::from_element(7, 0.1), DVector::zeros(7));
/// assert!(aba(&model, &mut data, &q, &qd, &tau)?);
/// let by_aba = data.qddot().clone();
/// assert!(forward_dynamics(&model, &mut data, &q, &qd, &tau)?);
/// assert!((by_aba - data.qddot()).norm() < 1e-9 * data.qddot().norm());
/// # Ok::<(), satrise_sim::robot::RobotError>(())
/// ```
pub fn aba(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    tau: &DVector<f64>,
) -> Result<bool, RobotError> {
    check(model, data, &[("q", q), ("qdot", qdot), ("tau", tau)])?;
    Ok(aba_unchecked(model, data, q, qdot, tau, false))
}
