//! `M(q)`, `C(q, q') q'` and `G(q)` in one pass over the tree.

use nalgebra::DVector;

use super::crba::crba_backward_step;
use super::data::{Data, ensure_square};
use super::dimension_check::check;
use super::error::RobotError;
use super::forward_kinematics::{gravity_acceleration, motion_pass, placement_pass};
use super::model::Model;
use super::spatial::Motion;

/// `M(q)`, `C(q, q') q'` and `G(q)` into [`Data::mass_matrix`], [`Data::coriolis_product`]
/// and [`Data::gravity`], sharing one kinematics pass, without checking sizes.
/// O(n d) for tree depth `d` (the `M` part), O(n) for the rest.
///
/// # Panics
/// If a vector or `data` does not have `model.dof()` entries.
pub fn dynamics_terms_unchecked(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) {
    dynamics_terms_slices(model, data, q.as_slice(), qdot.as_slice());
}

/// [`dynamics_terms_unchecked`] on slices.
#[allow(
    clippy::indexing_slicing,
    reason = "hot loop; every buffer has model.dof() entries (validated by the checked entry point)"
)]
pub(crate) fn dynamics_terms_slices(model: &Model, data: &mut Data, q: &[f64], qdot: &[f64]) {
    let n = model.dof();
    ensure_square(&mut data.mass, n);
    placement_pass(model, data, q);
    motion_pass(model, data, qdot, None, &Motion::zero());
    data.composite[..n].copy_from_slice(&data.body_inertia[..n]);
    let a0 = gravity_acceleration(model);
    for i in (0..n).rev() {
        let s = data.s[i];
        data.coriolis_product[i] = s.dot(&data.f[i]);
        data.gravity[i] = s.dot(&data.composite[i].apply(&a0));
        crba_backward_step(
            &model.parents,
            &data.composite[i],
            &data.s,
            i,
            data.mass.as_mut_slice(),
        );
        if let Some(p) = model.parents[i] {
            let (c, f) = (data.composite[i], data.f[i]);
            data.composite[p] += c;
            data.f[p] += f;
        }
    }
}

/// `M(q)`, `C(q, q') q'` and `G(q)` into [`Data::mass_matrix`], [`Data::coriolis_product`]
/// and [`Data::gravity`], sharing one kinematics pass.
///
/// # Errors
/// [`RobotError::DimensionMismatch`] if a vector or `data` does not match the model.
pub fn dynamics_terms(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qdot: &DVector<f64>,
) -> Result<(), RobotError> {
    check(model, data, &[("q", q), ("qdot", qdot)])?;
    dynamics_terms_unchecked(model, data, q, qdot);
    Ok(())
}
