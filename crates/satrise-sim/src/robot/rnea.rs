//! Recursive Newton-Euler inverse dynamics, world-frame formulation (Featherstone 2008, ch. 5).

use nalgebra::DVector;

use super::data::Data;
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::{gravity_acceleration, motion_pass, placement_pass};
use super::model::Model;
use super::spatial::{Force, Motion};

/// Backward pass: `out_i = S_i . F_i` with `F_i` the subtree sum of `f` (accumulated in
/// place). Takes the fields it needs rather than `Data`, so that `out` can be a field of the
/// same `Data` or the caller's own buffer.
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry points)"
)]
#[inline]
pub(crate) fn force_backward_pass(
    parents: &[Option<usize>],
    s: &[Motion],
    f: &mut [Force],
    out: &mut [f64],
) {
    for i in (0..parents.len()).rev() {
        out[i] = s[i].dot(&f[i]);
        if let Some(p) = parents[i] {
            let fi = f[i];
            f[p] += fi;
        }
    }
}

/// [`rnea_unchecked`] on slices, into `out` (not [`Data::tau`]).
pub(crate) fn rnea_slices(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qdot: &[f64],
    qddot: &[f64],
    out: &mut [f64],
) {
    placement_pass(model, data, q);
    motion_pass(model, data, qdot, Some(qddot), &gravity_acceleration(model));
    force_backward_pass(&model.parents, &data.s, &mut data.f, out);
}

/// Rigid-body inverse dynamics `tau = M(q) q'' + C(q, q') q' + G(q)` (no friction) into
/// [`Data::tau`], without checking sizes. O(n).
///
/// # Panics
/// If a vector or `data` does not have `model.dof()` entries.
pub fn rnea_unchecked(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    qddot: &DVector<f64>,
) {
    let mut tau = core::mem::replace(&mut data.tau, DVector::zeros(0));
    rnea_slices(
        model,
        data,
        q.as_slice(),
        qdot.as_slice(),
        qddot.as_slice(),
        tau.as_mut_slice(),
    );
    data.tau = tau;
}

/// Rigid-body inverse dynamics `tau = M(q) q'' + C(q, q') q' + G(q)` (no friction) into
/// [`Data::tau`]. Arguments: `q` (rad or m), `qdot`, `qddot`, each of length `model.dof()`.
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if a vector or `data` does not match the model.
pub fn rnea(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
    qddot: &DVector<f64>,
) -> Result<(), RobotError> {
    check(model, data, &[("q", q), ("qdot", qdot), ("qddot", qddot)])?;
    rnea_unchecked(model, data, q, qdot, qddot);
    Ok(())
}

/// `C(q, q') q'` into [`Data::coriolis_product`] (RNEA with zero gravity and `q'' = 0`),
/// without checking sizes. O(n).
///
/// # Panics
/// If a vector or `data` does not have `model.dof()` entries.
pub fn coriolis_product_unchecked(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) {
    placement_pass(model, data, q.as_slice());
    motion_pass(model, data, qdot.as_slice(), None, &Motion::zero());
    force_backward_pass(
        &model.parents,
        &data.s,
        &mut data.f,
        data.coriolis_product.as_mut_slice(),
    );
}

/// `C(q, q') q'` into [`Data::coriolis_product`]. O(n).
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if a vector or `data` does not match the model.
pub fn coriolis_product(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) -> Result<(), RobotError> {
    check(model, data, &[("q", q), ("qdot", qdot)])?;
    coriolis_product_unchecked(model, data, q, qdot);
    Ok(())
}
