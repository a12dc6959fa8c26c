//! Generalized gravity `G(q)`.

use nalgebra::DVector;

use super::data::Data;
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::{gravity_acceleration, placement_pass};
use super::model::Model;
use super::rnea::{Output, force_backward_pass};

/// `G(q)` (N m or N) into [`Data::gravity`], without checking sizes. O(n).
///
/// # Panics
/// If `q` or `data` does not have `model.dof()` entries.
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry point)"
)]
pub fn gravity_unchecked(model: &Model, data: &mut Data, q: &DVector<f64>) {
    placement_pass(model, data, q);
    let a0 = gravity_acceleration(model);
    for i in 0..model.dof() {
        data.f[i] = data.body_inertia[i].apply(&a0);
    }
    force_backward_pass(model, data, Output::Gravity);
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
