//! Mechanical energy.

use nalgebra::DVector;

use super::data::Data;
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::{motion_pass, placement_pass};
use super::model::Model;
use super::spatial::Motion;

/// Kinetic plus potential energy (J), `1/2 q'^T M q' - sum_i m_i g . c_i` (potential zero
/// at the world origin), without checking sizes.
///
/// # Panics
/// If a vector or `data` does not have `model.dof()` entries.
#[allow(
    clippy::indexing_slicing,
    reason = "every buffer has model.dof() entries"
)]
pub fn energy_unchecked(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) -> f64 {
    placement_pass(model, data, q.as_slice());
    motion_pass(model, data, qdot.as_slice(), None, &Motion::zero());
    let mut e = 0.0;
    for i in 0..model.dof() {
        let inertia = &data.body_inertia[i];
        e += 0.5 * data.v[i].dot(&inertia.apply(&data.v[i]))
            - model.gravity.dot(&inertia.first_moment);
    }
    e
}

/// Kinetic plus potential energy (J); see [`energy_unchecked`].
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if a vector or `data` does not match the model.
pub fn energy(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) -> Result<f64, RobotError> {
    check(model, data, &[("q", q), ("qdot", qdot)])?;
    Ok(energy_unchecked(model, data, q, qdot))
}
