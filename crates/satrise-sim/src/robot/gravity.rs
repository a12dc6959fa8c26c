//! Generalized gravity `G(q)`.

use nalgebra::DVector;

use super::data::Data;
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::{gravity_acceleration, placement_pass};
use super::model::Model;
use super::rnea::force_backward_pass;

/// `G(q)` (N m or N) into [`Data::gravity`], without checking sizes. O(n).
///
/// # Panics
/// If `q` or `data` does not have `model.dof()` entries.
pub fn gravity_unchecked(model: &Model, data: &mut Data, q: &DVector<f64>) {
    let mut g = core::mem::replace(&mut data.gravity, DVector::zeros(0));
    gravity_slices(model, data, q.as_slice(), g.as_mut_slice());
    data.gravity = g;
}

/// [`gravity_unchecked`] on slices, into `out` (not [`Data::gravity`]).
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry point)"
)]
pub(crate) fn gravity_slices(model: &Model, data: &mut Data, q: &[f64], out: &mut [f64]) {
    placement_pass(model, data, q);
    let a0 = gravity_acceleration(model);
    for i in 0..model.dof() {
        data.f[i] = data.body_inertia[i].apply(&a0);
    }
    force_backward_pass(&model.parents, &data.s, &mut data.f, out);
}

/// `G(q)` (N m or N) into [`Data::gravity`]. O(n).
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if `q` or `data` does not match the model.
pub fn gravity(model: &Model, data: &mut Data, q: &DVector<f64>) -> Result<(), RobotError> {
    check(model, data, &[("q", q)])?;
    gravity_unchecked(model, data, q);
    Ok(())
}
