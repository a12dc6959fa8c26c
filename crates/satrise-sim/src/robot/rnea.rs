//! Recursive Newton-Euler inverse dynamics, world-frame formulation (Featherstone 2008, ch. 5).

use nalgebra::DVector;

use super::data::Data;
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::{gravity_acceleration, motion_pass, placement_pass};
use super::model::Model;
use super::spatial::Motion;

/// Backward pass: `out_i = S_i . F_i` with `F_i` the subtree sum of `data.f`.
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry points)"
)]
#[inline]
pub(crate) fn force_backward_pass(model: &Model, data: &mut Data, which: Output) {
    for i in (0..model.dof()).rev() {
        let value = data.s[i].dot(&data.f[i]);
        match which {
            Output::Tau => data.tau[i] = value,
            Output::CoriolisProduct => data.coriolis_product[i] = value,
            Output::Gravity => data.gravity[i] = value,
        }
        if let Some(p) = model.parents[i] {
            let f = data.f[i];
            data.f[p] += f;
        }
    }
}

/// Which `Data` vector a backward pass writes.
#[derive(Clone, Copy)]
pub(crate) enum Output {
    Tau,
    CoriolisProduct,
    Gravity,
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
    placement_pass(model, data, q);
    motion_pass(model, data, qdot, Some(qddot), &gravity_acceleration(model));
    force_backward_pass(model, data, Output::Tau);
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
    placement_pass(model, data, q);
    motion_pass(model, data, qdot, None, &Motion::zero());
    force_backward_pass(model, data, Output::CoriolisProduct);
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
